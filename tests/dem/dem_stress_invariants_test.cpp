// Stress invariants and principal values against hand-computed tensors, and their invariance
// under rotations of the frame (p, sqrt(3 J2) and the principal values are invariants; the
// paper's q = σ11 − (σ22 + σ33)/2 is tied to the loading axis and is not).

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <random>
#include <string>

#include "dem/stress_invariants.hpp"

namespace dem {
namespace {

struct InvariantCase {
  const char* name;
  Sym3 stress;  // xx, yy, zz, xy, xz, yz
  double p, q, q_mises;
  std::array<double, 3> principal;
};

class StressInvariantsTest : public testing::TestWithParam<InvariantCase> {};

TEST_P(StressInvariantsTest, MatchHandComputedValues) {
  const InvariantCase& c = GetParam();
  const StressInvariants inv = stress_invariants(c.stress);
  const double scale = std::max(std::abs(c.principal[0]), std::abs(c.principal[2]));
  const double tol = 1e-14 * scale;
  EXPECT_NEAR(inv.p, c.p, tol);
  EXPECT_NEAR(inv.q, c.q, tol);
  EXPECT_NEAR(inv.q_mises, c.q_mises, tol);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(inv.principal[k], c.principal[k], tol) << k;
}

INSTANTIATE_TEST_SUITE_P(
    Dem, StressInvariantsTest,
    testing::Values(
        // Principal axes along x, y, z: deviator (1, 0, -1), J2 = 1.
        InvariantCase{"Diagonal", {3, 2, 1, 0, 0, 0}, 2, 1.5, std::sqrt(3.0), {3, 2, 1}},
        // [[2,1,0],[1,2,0],[0,0,5]]: eigenvalues 1, 3 (x ± y) and 5 (z);
        // J2 = ((5-3)² + (3-1)² + (1-5)²)/6 = 4.
        InvariantCase{"ShearInXy", {2, 2, 5, 1, 0, 0}, 3, -1.5, std::sqrt(12.0), {5, 3, 1}},
        // Isotropic: no deviator.
        InvariantCase{"Isotropic", {7e3, 7e3, 7e3, 0, 0, 0}, 7e3, 0, 0, {7e3, 7e3, 7e3}},
        // Triaxial compression along x: q = sqrt(3 J2) = σ1 − σ3.
        InvariantCase{
            "Triaxial", {30e3, 10e3, 10e3, 0, 0, 0}, 50e3 / 3, 20e3, 20e3, {30e3, 10e3, 10e3}},
        // Pure shear τ in xz: eigenvalues ±τ and 0, J2 = τ².
        InvariantCase{
            "PureShearXz", {0, 0, 0, 0, 4e3, 0}, 0, 0, std::sqrt(3.0) * 4e3, {4e3, 0, -4e3}},
        // Tension is negative (compression positive): the order is by value; deviator
        // (-2, 3, -1), J2 = 7.
        InvariantCase{"MixedSigns", {-1, 4, 0, 0, 0, 0}, 1, -3, std::sqrt(21.0), {4, 0, -1}}),
    [](const testing::TestParamInfo<InvariantCase>& param) {
      return std::string(param.param.name);
    });

Sym3 rotate(const Sym3& s, const Eigen::Matrix3d& r) {
  Eigen::Matrix3d m;
  m << s.xx, s.xy, s.xz, s.xy, s.yy, s.yz, s.xz, s.yz, s.zz;
  const Eigen::Matrix3d t = r * m * r.transpose();
  return {t(0, 0), t(1, 1), t(2, 2), t(0, 1), t(0, 2), t(1, 2)};
}

TEST(StressInvariants, InvariantUnderRotations) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Sym3 s{12e3, 9e3, 7e3, 1.5e3, -0.8e3, 2.1e3};
  const StressInvariants ref = stress_invariants(s);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Vector3d axis = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    const Eigen::Matrix3d r = Eigen::AngleAxisd(3.0 * u(rng), axis).toRotationMatrix();
    const StressInvariants inv = stress_invariants(rotate(s, r));
    const double tol = 1e-12 * ref.principal[0];
    EXPECT_NEAR(inv.p, ref.p, tol) << trial;
    EXPECT_NEAR(inv.q_mises, ref.q_mises, tol) << trial;
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(inv.principal[k], ref.principal[k], tol) << trial;
  }
  // q is not an invariant: a rotation by 90° about z swaps the roles of x and y.
  const Eigen::Matrix3d quarter =
      Eigen::AngleAxisd(0.5 * std::numbers::pi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_NEAR(stress_invariants(rotate(s, quarter)).q, s.yy - 0.5 * (s.xx + s.zz), 1e-9);
}

TEST(StressInvariants, PrincipalValuesReproduceTraceAndDeterminant) {
  const Sym3 s{12e3, 9e3, 7e3, 1.5e3, -0.8e3, 2.1e3};
  const StressInvariants inv = stress_invariants(s);
  const auto& e = inv.principal;
  EXPECT_NEAR(e[0] + e[1] + e[2], s.xx + s.yy + s.zz, 1e-11 * e[0]);
  const double det = s.xx * (s.yy * s.zz - s.yz * s.yz) - s.xy * (s.xy * s.zz - s.yz * s.xz) +
                     s.xz * (s.xy * s.yz - s.yy * s.xz);
  EXPECT_NEAR(e[0] * e[1] * e[2] / det, 1.0, 1e-12);
  EXPECT_GE(e[0], e[1]);
  EXPECT_GE(e[1], e[2]);
}

TEST(StressInvariants, NearlyRepeatedPrincipalValuesKeepTheirDigits) {
  // A nearly isotropic packing: two principal stresses 1e-9 apart, in a rotated frame.
  const double p = 10e3;
  const Sym3 diag{p, p * (1 + 1e-9), 2 * p, 0, 0, 0};
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const StressInvariants inv = stress_invariants(rotate(diag, r));
  EXPECT_NEAR(inv.principal[0], 2 * p, 1e-11 * p);
  EXPECT_NEAR(inv.principal[1], p * (1 + 1e-9), 1e-11 * p);
  EXPECT_NEAR(inv.principal[2], p, 1e-11 * p);
}

}  // namespace
}  // namespace dem
