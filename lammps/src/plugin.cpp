// Entry point of `plugin load libpendular_lammps.so` in a LAMMPS built with the PLUGIN package
// (and as a shared library). LAMMPS looks up lammpsplugin_init with dlsym and calls it with the
// instance, the library's handle and its registration function; the style's creator is called as
// a Force::PairCreator (Pair* from LAMMPS*). LAMMPS notes in its log when the version of the
// headers the plugin was built with (LAMMPS_VERSION) differs from its own.

#include "lammps_fmt_check.h"
#include "lammpsplugin.h"
#include "pair_pendular.h"
#include "version.h"

namespace {
// lammpsplugin_factory1: void* (void*). The pointer LAMMPS receives is used as a Pair*, so the
// object is converted to its Pair base before it leaves as void*.
void* create_pendular(void* lmp) {
  LAMMPS_NS::Pair* pair = new LAMMPS_NS::PairPendular(static_cast<LAMMPS_NS::LAMMPS*>(lmp));
  return pair;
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
