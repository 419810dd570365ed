#pragma once
// An in-process LAMMPS instance on MPI_COMM_WORLD with pair style pendular registered, for the
// tests (main: lammps_test_main.cpp initialises MPI). Includes LAMMPS headers: the project's fmt
// must not be included next to it (lammps_fmt_check.h).

#include <mpi.h>

#include <array>
#include <string>
#include <vector>

#include "atom.h"
#include "force.h"
#include "input.h"
#include "lammps.h"
#include "lammps_fmt_check.h"
#include "modify.h"
#include "pair.h"
#include "register.h"

namespace pendular::lammps::test {

class LammpsInstance {
 public:
  LammpsInstance() {
    std::vector<char*> argv;
    for (const char* a : {"lammps_test", "-log", "none", "-screen", "none", "-nocite"})
      argv.push_back(const_cast<char*>(a));
    lmp_ = new LAMMPS_NS::LAMMPS(static_cast<int>(argv.size()), argv.data(), MPI_COMM_WORLD);
    pendular_lammps_register(lmp_);
  }
  ~LammpsInstance() { delete lmp_; }
  LammpsInstance(const LammpsInstance&) = delete;
  LammpsInstance& operator=(const LammpsInstance&) = delete;

  void cmd(const std::string& line) { lmp_->input->one(line); }
  LAMMPS_NS::LAMMPS* lmp() { return lmp_; }

  /// Per-atom vector (x, v, f, omega, torque) of the atom with this tag, on every rank.
  std::array<double, 3> vec(double** field, int tag) {
    std::array<double, 3> local{0, 0, 0}, out{0, 0, 0};
    const int i = lmp_->atom->map(tag);
    if (i >= 0 && i < lmp_->atom->nlocal)
      for (int k = 0; k < 3; ++k) local[k] = field[i][k];
    MPI_Allreduce(local.data(), out.data(), 3, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
    return out;
  }
  std::array<double, 3> force(int tag) { return vec(lmp_->atom->f, tag); }
  std::array<double, 3> position(int tag) { return vec(lmp_->atom->x, tag); }
  std::array<double, 3> torque(int tag) { return vec(lmp_->atom->torque, tag); }

  /// The pair style's extra value k (0-based, PairPendular::Extra) summed over the ranks.
  double extra(int k) {
    double local = lmp_->force->pair->pvector[k], out = 0.0;
    MPI_Allreduce(&local, &out, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
    return out;
  }

 private:
  LAMMPS_NS::LAMMPS* lmp_ = nullptr;
};

}  // namespace pendular::lammps::test
