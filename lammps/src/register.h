#pragma once
// Adds pair style pendular to a LAMMPS instance (before its input runs).

namespace LAMMPS_NS {
class LAMMPS;
}

void pendular_lammps_register(LAMMPS_NS::LAMMPS* lmp);

/// The same for a handle of LAMMPS's C library interface (lammps_open), e.g. from Python:
/// ctypes.CDLL("libpendular_lammps.so").pendular_lammps_register_handle(lmp.lmp).
extern "C" void pendular_lammps_register_handle(void* handle);
