// Two spheres joined by a capillary bridge: the engine's force and the output step's volume
// against bridgegen's exact solves across the gap up to rupture, the pairs at the corners of the
// scene's (r, s) range, overlaps deeper than tabulated, a bridge just beyond rupture at an output
// step, the lens volume of overlapping spheres, and the cached lookup after a radius change.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "bridgegen/bridge_geometry.hpp"
#include "bridgegen/bridge_solver.hpp"
#include "dem/capillary.hpp"
#include "dem/capillary_measure.hpp"
#include "dem/measure.hpp"
#include "dem/simulation.hpp"
#include "wet_fixture.hpp"

namespace dem {
namespace {

namespace fs = std::filesystem;

using test::fmt_sci;
using test::kDegree;
using test::wet_temp_dir;

class TwoSphereBridge : public test::WetFixture {};

// ---------------------------------------------------------------------------------------------
// Two spheres: force and volume against bridgegen's direct solve.

struct PairCase {
  double ra, rb;  // m: the first and the second sphere (either may be the smaller)
};
void PrintTo(const PairCase& c, std::ostream* os) {
  *os << c.ra << " m, " << c.rb << " m";
}

class TwoSpheres : public test::WetFixture, public ::testing::WithParamInterface<PairCase> {};

TEST_P(TwoSpheres, ForceAndVolumeMatchTheExactSolveAcrossTheGapUpToRupture) {
  const PairCase c = GetParam();
  const double r1 = std::min(c.ra, c.rb);
  const double ratio = std::max(c.ra, c.rb) / r1;
  const double uc = spec_.suction_at(0.0), gamma = spec_.surface_tension;
  const bridge::BridgeParams params{ratio, spec_.contact_angle * kDegree, uc * r1 / gamma};
  bridge::BridgeSolver solver;
  const bridge::Rupture fold = solver.rupture(params);
  ASSERT_EQ(fold.status, bridge::Status::kOk);
  // Sampled-maximum errors of the table (600 random bridges); a factor 3 covers points between
  // the samples where the smooth error field exceeds its sampled maximum.
  const double tol_force = 3.0 * accuracy_.force_max;
  const double tol_volume = 3.0 * accuracy_.volume_max;

  Simulation sim = two_spheres(c.ra, c.rb, -1e-3 * r1);
  sim.step();  // touching: the bridge forms
  ASSERT_NE(pair(sim), nullptr);
  ASSERT_TRUE(pair(sim)->has_bridge());
  double worst_force = 0.0, worst_volume = 0.0;
  for (double d : {-0.01, -2e-3, -1e-4, 0.0, 1e-4, 0.05 * fold.gap, 0.3 * fold.gap, 0.6 * fold.gap,
                   0.9 * fold.gap, 0.99 * fold.gap, 0.999 * fold.gap}) {
    SCOPED_TRACE("d = " + std::to_string(d));
    const bridge::BridgeResult exact = solver.solve(params, d, fold);
    ASSERT_EQ(exact.status, bridge::Status::kOk);
    place(sim, d * r1);
    // Volume at the placed positions (output-step path).
    std::vector<BridgeSample> b = collect_bridges(sim);
    ASSERT_EQ(b.size(), 1u);
    ASSERT_EQ(evaluate_with_table(*setup_.table, b), 0u);
    const double v_exact = exact.quantities.volume * r1 * r1 * r1;
    const double v_dem = b[0].q.volume * b[0].r1 * b[0].r1 * b[0].r1;
    EXPECT_NEAR(v_dem, v_exact, tol_volume * v_exact);
    worst_volume = std::max(worst_volume, std::abs(v_dem / v_exact - 1.0));
    // Force of the step (computed at the placed positions).
    sim.step();
    ASSERT_NE(pair(sim), nullptr);
    ASSERT_TRUE(pair(sim)->has_bridge());
    const double f_exact = exact.quantities.force * gamma * r1;
    EXPECT_NEAR(pair(sim)->bridge_force, f_exact, tol_force * f_exact);
    worst_force = std::max(worst_force, std::abs(pair(sim)->bridge_force / f_exact - 1.0));
    if (d > 0.0) {
      // No contact: the spheres feel the bridge alone, attractive along the branch.
      const Particles& pa = sim.particles();
      EXPECT_FALSE(pair(sim)->in_contact());
      EXPECT_NEAR(pa.force[0].x, f_exact, tol_force * f_exact);
      EXPECT_NEAR(pa.force[1].x, -f_exact, tol_force * f_exact);
      EXPECT_EQ(pa.force[0].y, 0.0);
    }
  }
  RecordProperty("worst_force_error", fmt_sci(worst_force));
  RecordProperty("worst_volume_error", fmt_sci(worst_volume));
  // Just beyond the exact rupture (and the interpolated one, within 1e-6): no bridge.
  place(sim, fold.gap * (1.0 + 1e-4) * r1 + 1e-6 * r1);
  sim.step();
  ASSERT_NE(pair(sim), nullptr);
  EXPECT_FALSE(pair(sim)->has_bridge());
  EXPECT_EQ(pair(sim)->bridge_force, 0.0);
  EXPECT_EQ(sim.particles().force[0].x, 0.0);
}

// e.g. "Radii10p7And12p4um": the two radii in µm, in order.
std::string pair_case_name(const ::testing::TestParamInfo<PairCase>& info) {
  auto um = [](double r) {
    std::string s = fmt::format("{:.1f}", r * 1e6);
    s[s.find('.')] = 'p';
    return s;
  };
  return "Radii" + um(info.param.ra) + "And" + um(info.param.rb) + "um";
}

INSTANTIATE_TEST_SUITE_P(UnequalAndEqual, TwoSpheres,
                         ::testing::Values(PairCase{10.7e-6, 12.4e-6}, PairCase{12.4e-6, 10.7e-6},
                                           PairCase{11.6e-6, 11.6e-6}, PairCase{11.0e-6, 11.9e-6}),
                         pair_case_name);

TEST_F(TwoSphereBridge, TheCachedForceFollowsTheInterpolationMeasuredAtSetUp) {
  // The fixture's table (32 gap nodes): the GapCell polynomials within rounding noise of the
  // interpolant (2e-11 measured on the paper tables).
  EXPECT_LT(setup_.cell_fit_error, 1e-9);
  // 5 gap nodes over the same span: the fit is visibly off (2e-7 measured), but still within
  // kMaxCellFitError, so accepted; the measurement is not a constant.
  CapillarySpec spec = spec_;
  spec.gap_nodes = 5;
  const fs::path dir = wet_temp_dir("coarse");
  spec.table = (dir / "coarse.h5").string();
  const CapillarySetup coarse = setup_capillarity(spec, r_min_, r_max_, dir, false);
  EXPECT_GT(coarse.cell_fit_error, 1e-8);
  EXPECT_LT(coarse.cell_fit_error, kMaxCellFitError);
  fs::remove_all(dir);
}

TEST_F(TwoSphereBridge, ThePairsAtTheCornersOfTheScenesRangeGetTheirForce) {
  // The engine forms s = (u_c/γ) R1, the scene range u_c R_min/γ: one ulp apart for some radii.
  // A scene whose smallest sphere has such a radius must still find its bridges in the slice.
  const double uc = spec_.suction_at(0.0), gamma = spec_.surface_tension;
  double r_low = 0.0;
  for (int k = 0; k < 100000 && r_low == 0.0; ++k) {
    const double r = r_min_ * (1.0 + 1e-7 * k);
    if (uc / gamma * r < uc * r / gamma) r_low = r;
  }
  ASSERT_GT(r_low, 0.0);
  const CapillarySetup corner = setup_capillarity(spec_, r_low, r_max_, dir_, false);
  ASSERT_EQ(corner.range.suction_min, uc * r_low / gamma);
  for (auto [ra, rb] : {std::pair{r_low, r_max_}, std::pair{r_max_, r_low}, std::pair{r_low, r_low},
                        std::pair{r_max_, r_max_}}) {
    SCOPED_TRACE(std::to_string(ra) + " " + std::to_string(rb));
    Simulation sim = two_spheres(ra, rb, -1e-3 * std::min(ra, rb));
    sim.set_capillarity(corner.table, gamma, uc);
    sim.step();
    ASSERT_NE(pair(sim), nullptr);
    EXPECT_TRUE(pair(sim)->has_bridge());
    EXPECT_GT(pair(sim)->bridge_force, 0.0);
    EXPECT_EQ(sim.capillary_counters().lookup_errors, 0);
  }
}

TEST_F(TwoSphereBridge, AnOverlapDeeperThanTabulatedHoldsTheDeepestValue) {
  const double ra = 11.0e-6, rb = 12.0e-6;
  // s = (u_c / γ) R1, rounded as the engine and collect_bridges() do, so that `deepest` is
  // theirs to the last bit.
  const tables::PairPoint point =
      setup_.table->prepare(rb / ra, spec_.suction_at(0.0) / spec_.surface_tension * ra);
  ASSERT_EQ(point.status, tables::LookupStatus::kOk);
  const double deepest = deepest_gap(point);
  // The engine's force is the GapCell's, a function of (pair, gap): bit for bit that of a
  // fresh cell at the deepest gap, and force(point, deepest) to the cell's fit error.
  double f_deepest = 0.0, f_exact = 0.0;
  tables::GapCell cell;
  ASSERT_EQ(setup_.table->force(point, cell, deepest, f_deepest), tables::LookupStatus::kOk);
  ASSERT_EQ(setup_.table->force(point, deepest, f_exact), tables::LookupStatus::kOk);
  EXPECT_NEAR(f_deepest, f_exact, 1e-9 * f_exact);  // measured 1.1e-12
  Simulation sim = two_spheres(ra, rb, 1.5 * deepest * ra);
  sim.step();
  ASSERT_TRUE(pair(sim)->has_bridge());
  EXPECT_EQ(pair(sim)->bridge_force, f_deepest * spec_.surface_tension * ra);
  EXPECT_EQ(sim.capillary_counters().deep_overlaps, 1);
  EXPECT_EQ(sim.capillary_counters().lookup_errors, 0);
  // The output step evaluates it there too, consistently with the identity.
  place(sim, 1.5 * deepest * ra);
  std::vector<BridgeSample> b = collect_bridges(sim);
  ASSERT_EQ(evaluate_with_table(*setup_.table, b), 0u);
  EXPECT_EQ(b[0].evaluated_gap, deepest);
  const CapillaryMeasurement c = measure_capillary(sim, measure(sim), b);
  EXPECT_LT(c.identity_residual, 3.0 * accuracy_.identity_max);
  EXPECT_EQ(c.deep_bridges, 1);  // the series' n_bridges_deep
  EXPECT_EQ(c.failed_bridges, 0);
  // Within the table again: not deep.
  place(sim, 0.5 * deepest * ra);
  b = collect_bridges(sim);
  ASSERT_EQ(evaluate_with_table(*setup_.table, b), 0u);
  EXPECT_EQ(measure_capillary(sim, measure(sim), b).deep_bridges, 0);
}

TEST_F(TwoSphereBridge, ABridgeJustBeyondRuptureAtAnOutputStepIsNotAFailure) {
  // Output steps measure at the positions after the step's integration, which may put a
  // bridge beyond rupture before the next force evaluation deletes it.
  const double ra = 11.0e-6, rb = 12.0e-6;
  double d_rupt = 0.0;
  ASSERT_EQ(setup_.table->rupture_gap(rb / ra, spec_.suction_at(0.0) / spec_.surface_tension * ra,
                                      d_rupt),
            tables::LookupStatus::kOk);
  Simulation sim = two_spheres(ra, rb, -1e-3 * ra);
  sim.step();
  ASSERT_TRUE(pair(sim)->has_bridge());
  place(sim, d_rupt * (1.0 + 1e-6) * ra);  // moved, not yet stepped: still a bridge
  ASSERT_TRUE(pair(sim)->has_bridge());
  std::vector<BridgeSample> b = collect_bridges(sim);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(evaluate_with_table(*setup_.table, b), 0u);
  EXPECT_FALSE(b[0].ok);
  EXPECT_TRUE(b[0].beyond_rupture);
  const CapillaryMeasurement c = measure_capillary(sim, measure(sim), b);
  EXPECT_EQ(c.bridges, 1);
  EXPECT_EQ(c.failed_bridges, 0);
  EXPECT_EQ(c.water_volume, 0.0);
}

TEST(LensVolume, EqualsBridgegensAtOverlapsAndGaps) {
  for (double r : {1.0, 1.1, 1.19, 3.0})
    for (double d : {-0.05, -1e-3, -1e-6, 0.0, 0.1}) {
      const double expected = bridge::lens_volume(r, d);
      EXPECT_NEAR(lens_volume(r, d), expected, 1e-14 * std::max(expected, 1e-300)) << r << d;
    }
  EXPECT_GT(lens_volume(1.0, -0.01), 0.0);
}

// A radius changed through mutable_particles() changes r = R2/R1 of the pair: the bridge's
// cached lookup is prepared again, so its force is the table's at the new radii.
TEST_F(TwoSphereBridge, ARadiusChangeReplacesTheCachedLookup) {
  const double ra = 11.0e-6, rb = 12.0e-6;
  const double suction_per_radius = spec_.suction_at(0.0) / spec_.surface_tension;
  Simulation sim = two_spheres(ra, rb, 0.0);
  place(sim, -1e-3 * ra);
  sim.step();  // the bridge forms, its lookup is cached
  ASSERT_TRUE(pair(sim)->has_bridge());
  place(sim, 0.02 * ra);
  sim.step();
  const double rb2 = 12.3e-6;  // inside the fixture's radius range
  sim.mutable_particles().radius[1] = rb2;
  place(sim, 0.02 * ra);
  sim.step();
  ASSERT_TRUE(pair(sim)->has_bridge());
  double f = 0.0;
  ASSERT_EQ(setup_.table->force(rb2 / ra, suction_per_radius * ra, 0.02, f),
            tables::LookupStatus::kOk);
  // (1e-12: the engine forms the gap from positions, to a few ulps of 0.02.)
  EXPECT_NEAR(pair(sim)->bridge_force, f * spec_.surface_tension * ra,
              1e-12 * f * spec_.surface_tension * ra);
}

}  // namespace
}  // namespace dem
