// Registration of pair style pendular in a LAMMPS instance without the PLUGIN package: the style
// map of Force is public, so the style is added to it before the input runs.

#include "register.h"

#include "force.h"
#include "lammps.h"
#include "lammps_fmt_check.h"
#include "pair_pendular.h"

namespace {
LAMMPS_NS::Pair* create_pendular(LAMMPS_NS::LAMMPS* lmp) {
  return new LAMMPS_NS::PairPendular(lmp);
}
}  // namespace

void pendular_lammps_register(LAMMPS_NS::LAMMPS* lmp) {
  (*lmp->force->pair_map)["pendular"] = &create_pendular;
}

extern "C" void pendular_lammps_register_handle(void* handle) {
  pendular_lammps_register(static_cast<LAMMPS_NS::LAMMPS*>(handle));
}
