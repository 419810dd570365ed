// lmp_pendular: LAMMPS's lmp with pair style pendular registered. Same arguments as lmp (-in,
// -var, -log, ...), runs under mpirun.

#include <mpi.h>

#include "input.h"
#include "lammps.h"
#include "lammps_fmt_check.h"
#include "register.h"

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  auto* lmp = new LAMMPS_NS::LAMMPS(argc, argv, MPI_COMM_WORLD);
  pendular_lammps_register(lmp);
  lmp->input->file();
  delete lmp;
  MPI_Barrier(MPI_COMM_WORLD);
  MPI_Finalize();
  return 0;
}
