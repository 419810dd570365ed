// Entry point for `plugin load libpendular_lammps.so` in a LAMMPS built with the PLUGIN package.
// LAMMPS checks that the plugin was built for its version (LAMMPS_VERSION of the headers used).

#include "lammpsplugin.h"
#include "pair_pendular.h"
#include "version.h"

namespace {
void* create_pendular(void* lmp) {
  return new LAMMPS_NS::PairPendular(static_cast<LAMMPS_NS::LAMMPS*>(lmp));
}
}  // namespace

extern "C" void lammpsplugin_init(void* lmp, void* handle, void* regfunc) {
  lammpsplugin_t plugin;
  plugin.version = LAMMPS_VERSION;
  plugin.style = "pair";
  plugin.name = "pendular";
  plugin.info = "pendular: linear contact law and table-driven capillary bridges";
  plugin.author = "pendular project";
  plugin.creator.v1 = &create_pendular;
  plugin.handle = handle;
  (*reinterpret_cast<lammpsplugin_regfunc>(regfunc))(&plugin, lmp);
}
