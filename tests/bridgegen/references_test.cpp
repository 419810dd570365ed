// The exact solver against independent analytical references: the catenoid
// (exact at s = 0, r = 1), the toroidal approximation and the Willett et al.
// (2000) closed forms, each within its documented error band (physics.md §4).

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "bridgegen/analytic.hpp"
#include "bridgegen/bridge_solver.hpp"
#include "bridgegen/volume_rupture.hpp"

namespace bridge {
namespace {

using std::numbers::pi;
double degrees(double deg) {
  return deg * pi / 180.0;
}
double relative(double a, double b) {
  return std::abs(a - b) / std::abs(b);
}

struct CatenoidCase {
  double theta_deg;
  double gap_fraction;  // of the catenoid's rupture gap; < 0: overlap d = fraction/10
};

class CatenoidTest : public testing::TestWithParam<CatenoidCase> {};

// Two independent computations of the same exact bridge: the closed-form
// catenoid and the CVODES profile with s = 0.
TEST_P(CatenoidTest, SolverMatchesClosedForm) {
  const double theta = degrees(GetParam().theta_deg);
  const analytic::CatenoidRupture exact_fold = analytic::catenoid_rupture(theta);
  ASSERT_TRUE(exact_fold.ok) << exact_fold.reason;
  const double f = GetParam().gap_fraction;
  const double gap = f >= 0 ? f * exact_fold.gap : f / 10.0;
  const analytic::CatenoidBridge exact = analytic::catenoid_at_gap(theta, gap);
  ASSERT_TRUE(exact.ok) << exact.reason;

  BridgeSolver solver;
  const BridgeParams params{1.0, theta, 0.0};
  const Rupture fold = solver.rupture(params);
  ASSERT_EQ(fold.status, Status::kOk) << fold.reason;
  EXPECT_LE(relative(fold.gap, exact_fold.gap), 1e-9);

  const BridgeResult result = solver.solve(params, gap, fold);
  ASSERT_EQ(result.status, Status::kOk) << result.reason;
  const auto& q = result.quantities;
  // Near the fold δ1 is sensitive to the gap like 1/sqrt(d_rupt − d): relax
  // the bound there in proportion.
  const double conditioning = f > 0.95 ? 1e2 : 1.0;
  EXPECT_LE(relative(q.force, exact.force), 1e-8 * conditioning);
  EXPECT_LE(relative(q.volume, exact.volume), 1e-8 * conditioning);
  EXPECT_LE(relative(q.delta1, exact.delta1), 1e-8 * conditioning);
  EXPECT_LE(relative(q.delta2, exact.delta1), 1e-8 * conditioning);
  EXPECT_LE(relative(q.neck_radius, exact.neck_radius), 1e-8 * conditioning);
}

INSTANTIATE_TEST_SUITE_P(ZeroSuctionEqualSpheres, CatenoidTest,
                         testing::Values(CatenoidCase{0, 0.0}, CatenoidCase{0, 0.5},
                                         CatenoidCase{0, 0.99}, CatenoidCase{0, -0.2},
                                         CatenoidCase{15, 0.3}, CatenoidCase{40, 0.8},
                                         CatenoidCase{70, 0.5}),
                         [](const testing::TestParamInfo<CatenoidCase>& param_info) {
                           // theta0_at50pct: the gap at 50 % of d_rupt; theta0_overlap2pct: d =
                           // -0.02.
                           const CatenoidCase& c = param_info.param;
                           const double percent =
                               std::abs(c.gap_fraction) * 100.0 / (c.gap_fraction < 0 ? 10.0 : 1.0);
                           return fmt::format("theta{:g}_{}{:g}pct", c.theta_deg,
                                              c.gap_fraction < 0 ? "overlap" : "at", percent);
                         });

struct ApproximationCase {
  double ratio;
  double theta_deg;
  double suction;
};

std::string case_name(const testing::TestParamInfo<ApproximationCase>& info) {
  std::string name = "r";
  name += std::to_string(static_cast<int>(info.param.ratio));
  name += "_theta";
  name += std::to_string(static_cast<int>(info.param.theta_deg));
  name += "_s";
  name += std::to_string(static_cast<int>(info.param.suction));
  return name;
}

class ToroidalTest : public testing::TestWithParam<ApproximationCase> {};

// Lian et al. (1993): the circular-arc force is within a few percent at
// contact, the error growing to ~10 % towards rupture. Measured over this grid
// (r 1-20, θ 0-40°, s 1-1000): ≤ 4.9 % at contact, ≤ 12.3 % at half rupture,
// always an underestimate. Bands: 5 % and 15 %, and the sign.
TEST_P(ToroidalTest, GorgeForceWithinDocumentedBand) {
  const auto [ratio, theta_deg, suction] = GetParam();
  const BridgeParams params{ratio, degrees(theta_deg), suction};
  BridgeSolver solver;
  const Rupture fold = solver.rupture(params);
  ASSERT_EQ(fold.status, Status::kOk);
  for (auto [fraction, band] : {std::pair{0.0, 0.05}, {0.5, 0.15}}) {
    const double gap = fraction * fold.gap;
    const BridgeResult exact = solver.solve(params, gap, fold);
    ASSERT_EQ(exact.status, Status::kOk) << exact.reason;
    const analytic::ToroidalBridge torus =
        analytic::toroidal_at_suction(ratio, params.theta, suction, gap);
    ASSERT_TRUE(torus.ok) << torus.reason;
    const double error = torus.force_gorge / exact.quantities.force - 1.0;
    EXPECT_LT(error, 0.0) << "gap fraction " << fraction;
    EXPECT_LE(std::abs(error), band) << "gap fraction " << fraction;
  }
}

INSTANTIATE_TEST_SUITE_P(Grid, ToroidalTest,
                         testing::Values(ApproximationCase{1, 0, 1}, ApproximationCase{1, 40, 100},
                                         ApproximationCase{2, 20, 10},
                                         ApproximationCase{5, 0, 1000}, ApproximationCase{20, 0, 1},
                                         ApproximationCase{20, 40, 10}),
                         case_name);

class WillettTest : public testing::TestWithParam<ApproximationCase> {};

// Willett et al. (2000). The simple form F = 2πR cosθ/(1 + 2.1 S⁺ + 10 S⁺²) is
// a small-volume law: measured ≤ 7.0 % for V/R³ ≤ 1e-3 (θ < 50°), and 35-42 %
// off at V/R³ ~ 0.2, outside its stated range. The full numeric fit: measured
// ≤ 3.9 % over 1e-4 ≤ V/R³ ≤ 0.1, θ ≤ 40°. Bands: 8 % and 5 %.
TEST_P(WillettTest, ClosedFormsWithinDocumentedBand) {
  const auto [ratio, theta_deg, suction] = GetParam();
  const BridgeParams params{ratio, degrees(theta_deg), suction};
  BridgeSolver solver;
  const Rupture fold = solver.rupture(params);
  ASSERT_EQ(fold.status, Status::kOk);
  const double radius = analytic::derjaguin_radius(ratio);
  int checked = 0;
  for (double fraction : {0.0, 0.25, 0.5}) {
    const double gap = fraction * fold.gap;
    const BridgeResult exact = solver.solve(params, gap, fold);
    ASSERT_EQ(exact.status, Status::kOk) << exact.reason;
    const double force = exact.quantities.force;
    const double volume_ratio = exact.quantities.volume / (radius * radius * radius);
    const analytic::FitForce simple =
        analytic::willett_simple(ratio, params.theta, gap, exact.quantities.volume);
    const analytic::FitForce fit =
        analytic::willett_numeric(ratio, params.theta, gap, exact.quantities.volume);
    if (volume_ratio <= 1e-3) {
      EXPECT_LE(relative(simple.force, force), 0.08) << "gap fraction " << fraction;
      ++checked;
    }
    if (volume_ratio >= 1e-4 && volume_ratio <= 0.1) {
      EXPECT_LE(relative(fit.force, force), 0.05) << "gap fraction " << fraction;
      ++checked;
    }
  }
  EXPECT_GT(checked, 0) << "no point of this case falls in a validity range";
}

INSTANTIATE_TEST_SUITE_P(Grid, WillettTest,
                         testing::Values(ApproximationCase{1, 0, 10}, ApproximationCase{1, 20, 100},
                                         ApproximationCase{1, 40, 100},
                                         ApproximationCase{2, 0, 100}, ApproximationCase{5, 20, 10},
                                         ApproximationCase{20, 40, 100},
                                         ApproximationCase{20, 0, 1000}),
                         case_name);

// Lian et al. (1993): D_rupt ≈ (1 + θ/2) V^(1/3) for a bridge of fixed volume.
// The exact fixed-volume rupture (max over s of the gap at volume V, suction
// going negative) measured against it: 0.5-4.9 % at θ = 0 and 0.9-3.3 % at
// θ = 20° for V/R³ in [1e-4, 0.1] (equal spheres). Band: 6 %. (At θ ≥ 40° the
// comparison is not meaningful: the fixed-volume bridges at rupture are
// strongly convex, outside the fit's data.)
TEST(LianRupture, FixedVolumeRuptureWithinDocumentedBand) {
  BridgeSolver solver;
  for (auto [theta_deg, volume] : {std::pair{0.0, 1e-2}, {20.0, 1e-3}}) {
    const double theta = degrees(theta_deg);
    const VolumeRupture exact = rupture_at_volume(solver, 1.0, theta, volume);
    ASSERT_EQ(exact.status, Status::kOk) << exact.reason;
    EXPECT_LE(relative(analytic::lian_rupture_gap(theta, volume), exact.gap), 0.06)
        << "theta " << theta_deg << " V " << volume;
    // The bridge at rupture really has that volume and that gap.
    const Profile at = solver.integrate_profile({1.0, theta, exact.suction}, exact.delta1);
    EXPECT_NEAR(at.quantities.volume, volume, 1e-8 * volume);
    EXPECT_NEAR(at.gap, exact.gap, 1e-10);
  }
}

}  // namespace
}  // namespace bridge
