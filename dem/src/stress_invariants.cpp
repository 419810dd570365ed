#include "dem/stress_invariants.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "tensor.hpp"

namespace dem {

StressInvariants stress_invariants(const Sym3& s) {
  StressInvariants inv;
  // p and q as the paper writes them (and with the roundings of the series' earlier columns).
  inv.p = (s.xx + s.yy + s.zz) / 3.0;
  inv.q = s.xx - 0.5 * (s.yy + s.zz);
  const Eigen::Matrix3d m = to_matrix(s);
  const Eigen::Matrix3d deviator = m - inv.p * Eigen::Matrix3d::Identity();
  inv.q_mises = std::sqrt(1.5 * deviator.squaredNorm());  // sqrt(3 J2), J2 = s:s / 2
  // QR iterations (compute), not the closed form (computeDirect), which loses digits when two
  // principal stresses nearly coincide, as in an isotropic packing.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(m, Eigen::EigenvaluesOnly);
  const Eigen::Vector3d& values = solver.eigenvalues();  // ascending
  inv.principal = {values[2], values[1], values[0]};
  return inv;
}

}  // namespace dem
