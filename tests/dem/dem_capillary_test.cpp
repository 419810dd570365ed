// Capillary bridges (issue 5): two-sphere bridges against bridgegen's exact solves, the
// hysteretic life cycle, bridges across neighbour-list rebuilds, the μUNSAT stress identity,
// the closure of Eq. 2, the saturation, determinism and restarts of wet runs, the wet scene
// keys, and that a dry scene never opens a table.
//
// The wet packing and its table slice (tests/dem/small_wet.toml, u_c = 25 kPa, θ = 10°) are
// prepared once per CTest run (dem.prepare_wet_packing); a standalone run of this binary
// prepares them itself. Tolerances on interpolated quantities follow from the table's accuracy,
// measured in SetUpTestSuite against exact solves at random points of the slice.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <string>

#include "bridgegen/bridge_geometry.hpp"
#include "bridgegen/bridge_solver.hpp"
#include "dem/capillary.hpp"
#include "dem/capillary_measure.hpp"
#include "dem/measure.hpp"
#include "dem/protocol.hpp"
#include "dem/scene.hpp"
#include "dem/wet.hpp"
#include "tables/table_file.hpp"
#include "test_util.hpp"

namespace dem {
namespace {

namespace fs = std::filesystem;

constexpr double kDegree = std::numbers::pi / 180.0;

using test::read_file;

fs::path temp_dir(const std::string& name) {
  return test::temp_dir("dem_wet_test_", name);
}

Simulation load_state(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return Simulation::load(in);
}

std::string fmt_sci(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3e", v);
  return buf;
}

double max_abs_diff(const Sym3& a, const Sym3& b) {
  return std::max({std::abs(a.xx - b.xx), std::abs(a.yy - b.yy), std::abs(a.zz - b.zz),
                   std::abs(a.xy - b.xy), std::abs(a.xz - b.xz), std::abs(a.yz - b.yz)});
}
double max_abs(const Sym3& a) {
  return max_abs_diff(a, Sym3{});
}

// ---------------------------------------------------------------------------------------------
// The wet fixture: the dry small packing (fixture/prep.state), its wet version (fixture_wet/
// wet.state), the table slice (fixture_wet/bridges.h5) and the table's measured accuracy.

class Wet : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dry_state_ = fs::path(DEM_FIXTURE_DIR) / "prep.state";
    dir_ = DEM_WET_FIXTURE_DIR;
    Scene wet_scene = load_scene(DEM_TEST_DIR "/small_wet.toml");
    if (!fs::exists(dry_state_) || !fs::exists(dir_ / "wet.state") ||
        !fs::exists(dir_ / "bridges.h5") || !fs::exists(dir_ / "accuracy.txt")) {
      // Standalone run: prepare both packings here.
      dir_ = temp_dir("fixture");
      owned_ = true;
      RunOptions opt;
      opt.progress = false;
      opt.output_dir = dir_ / "dry";
      ASSERT_TRUE(Runner(load_scene(DEM_TEST_DIR "/small_packing.toml"), opt).run());
      dry_state_ = dir_ / "dry" / "prep.state";
      wet_scene.state_file = dry_state_.string();
      wet_scene.capillary.table = (dir_ / "bridges.h5").string();
      opt.output_dir = dir_;
      ASSERT_TRUE(Runner(wet_scene, opt).run());
    }
    // The table's accuracy against 600 exact solves at random points of the slice: measured
    // by the fixture (`dem tables small_wet.toml --check 600 --report ...`), or here.
    wet_state_ = dir_ / "wet.state";
    spec_ = wet_scene.capillary;
    spec_.table = (dir_ / "bridges.h5").string();
    const Simulation sim = load_state(wet_state_);
    std::tie(r_min_, r_max_) = radius_range(sim.particles());
    setup_ = setup_capillarity(spec_, r_min_, r_max_, dir_, false);
    if (owned_) {
      accuracy_ = measure_table_accuracy(setup_, spec_, r_min_, r_max_, 600, 1, 2);
    } else {
      accuracy_ = read_table_accuracy(dir_ / "accuracy.txt");
    }
    // A table that misses these bounds is broken (or much coarser than the fixture's): the
    // tolerances below would then stop testing dem's use of it.
    ASSERT_GT(accuracy_.samples, 590);
    ASSERT_LT(accuracy_.force_max, 1e-5);
    ASSERT_LT(accuracy_.volume_max, 2e-3);
    ASSERT_LT(accuracy_.tensor_max, 1e-4);
  }
  static void TearDownTestSuite() {
    if (owned_) fs::remove_all(dir_);
  }

  /// The wet packing with its capillary model switched on again (it is not saved).
  static Simulation wet_packing() {
    Simulation sim = load_state(wet_state_);
    sim.set_threads(1);  // ctest runs two test processes at once on two cores
    sim.set_capillarity(setup_.table, spec_.surface_tension, spec_.suction_at(0.0));
    return sim;
  }

  /// Two spheres on the x axis at surface gap `gap` (m) in a box far larger than them.
  static Simulation two_spheres(double ra, double rb, double gap) {
    Particles pa;
    pa.add({0.0, 0.0, 0.0}, ra, 20000.0);
    pa.add({ra + rb + gap, 0.0, 0.0}, rb, 20000.0);
    Box box;
    const double half = 20.0 * (ra + rb);
    for (int a = 0; a < 3; ++a) {
      box.walls[2 * a].position = -half;
      box.walls[2 * a + 1].position = half;
    }
    ContactLaw law;
    Numerics nu;
    nu.time_step = 0.3 * critical_time_step(pa, law);
    nu.verlet_skin = 0.02 * std::min(ra, rb);
    nu.interaction_margin = 1.05 * setup_.rupture_distance_max;
    nu.threads = 1;
    Simulation sim(std::move(pa), box, law, nu);
    sim.set_capillarity(setup_.table, spec_.surface_tension, spec_.suction_at(0.0));
    return sim;
  }
  /// Puts the second sphere at surface gap `gap` (m), both at rest.
  static void place(Simulation& sim, double gap) {
    Particles& pa = sim.mutable_particles();
    pa.position[0] = {};
    pa.position[1] = {pa.radius[0] + pa.radius[1] + gap, 0.0, 0.0};
    for (std::size_t p = 0; p < 2; ++p) {
      pa.velocity[p] = {};
      pa.angular_velocity[p] = {};
    }
    sim.invalidate_neighbours();
  }
  /// The pair state of the two spheres, or null when the pair is not listed.
  static const PairState* pair(const Simulation& sim) {
    const Interactions& in = sim.interactions();
    return in.first.empty() ? nullptr : &in.state[0];
  }

  static inline bool owned_ = false;
  static inline fs::path dir_, dry_state_, wet_state_;
  static inline CapillarySpec spec_;
  static inline CapillarySetup setup_;
  static inline TableAccuracy accuracy_;
  static inline double r_min_ = 0.0, r_max_ = 0.0;
};

// ---------------------------------------------------------------------------------------------
// Two spheres: force and volume against bridgegen's direct solve.

struct PairCase {
  double ra, rb;  // m: the first and the second sphere (either may be the smaller)
};
void PrintTo(const PairCase& c, std::ostream* os) {
  *os << c.ra << " m, " << c.rb << " m";
}

class TwoSpheres : public Wet, public ::testing::WithParamInterface<PairCase> {};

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

INSTANTIATE_TEST_SUITE_P(UnequalAndEqual, TwoSpheres,
                         ::testing::Values(PairCase{10.7e-6, 12.4e-6}, PairCase{12.4e-6, 10.7e-6},
                                           PairCase{11.6e-6, 11.6e-6}, PairCase{11.0e-6, 11.9e-6}),
                         [](const auto& param_info) {
                           return "case" + std::to_string(param_info.index);
                         });

TEST_F(Wet, ASliceGeneratedWithoutMarginCoversTheScene) {
  // capillary.generate.margin = 0 is allowed: the generated file must still cover the range
  // that setup_capillarity() then asks of it (it used to reject its own file).
  CapillarySpec spec = spec_;
  spec.range_margin = 0.0;
  spec.ratio_nodes = 4;
  spec.suction_nodes = 4;  // gap nodes as the fixture's: fewer would be refused as too coarse
  const fs::path dir = temp_dir("margin0");
  spec.table = (dir / "slice.h5").string();
  CapillarySetup s;
  ASSERT_NO_THROW(s = setup_capillarity(spec, r_min_, r_max_, dir, false));
  EXPECT_TRUE(s.generated);
  EXPECT_TRUE(s.table->covers(s.range));
  ASSERT_NO_THROW(s = setup_capillarity(spec, r_min_, r_max_, dir, false));  // read back
  EXPECT_FALSE(s.generated);
  fs::remove_all(dir);
}

TEST_F(Wet, TheCachedForceFollowsTheInterpolationMeasuredAtSetUp) {
  // The fixture's table (32 gap nodes): the GapCell polynomials within rounding noise of the
  // interpolant (2e-11 measured on the paper tables).
  EXPECT_LT(setup_.cell_fit_error, 1e-9);
  // 5 gap nodes over the same span: the fit is visibly off (2e-7 measured), but still within
  // kMaxCellFitError, so accepted; the measurement is not a constant.
  CapillarySpec spec = spec_;
  spec.gap_nodes = 5;
  const fs::path dir = temp_dir("coarse");
  spec.table = (dir / "coarse.h5").string();
  const CapillarySetup coarse = setup_capillarity(spec, r_min_, r_max_, dir, false);
  EXPECT_GT(coarse.cell_fit_error, 1e-8);
  EXPECT_LT(coarse.cell_fit_error, kMaxCellFitError);
  fs::remove_all(dir);
}

TEST_F(Wet, ThePairsAtTheCornersOfTheScenesRangeGetTheirForce) {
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

TEST_F(Wet, AnOverlapDeeperThanTabulatedHoldsTheDeepestValue) {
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

TEST_F(Wet, ABridgeJustBeyondRuptureAtAnOutputStepIsNotAFailure) {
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

TEST_F(Wet, LensVolumeEqualsBridgegens) {
  for (double r : {1.0, 1.1, 1.19, 3.0})
    for (double d : {-0.05, -1e-3, -1e-6, 0.0, 0.1}) {
      const double expected = bridge::lens_volume(r, d);
      EXPECT_NEAR(lens_volume(r, d), expected, 1e-14 * std::max(expected, 1e-300)) << r << d;
    }
  EXPECT_GT(lens_volume(1.0, -0.01), 0.0);
}

// ---------------------------------------------------------------------------------------------
// Hysteresis (paper §3.1).

TEST_F(Wet, BridgeFormsAtContactPersistsAfterSeparationBreaksAtRuptureAndReforms) {
  const double ra = 11.0e-6, rb = 12.0e-6, r1 = ra;
  const double uc = spec_.suction_at(0.0);
  double d_rupt = 0.0;
  ASSERT_EQ(setup_.table->rupture_gap(rb / ra, uc * r1 / spec_.surface_tension, d_rupt),
            tables::LookupStatus::kOk);
  Simulation sim = two_spheres(ra, rb, 0.5 * d_rupt * r1);
  auto at = [&](double d) {
    place(sim, d * r1);
    sim.step();
    return pair(sim);
  };
  // A pair without a bridge is listed only within contact reach (it cannot interact
  // otherwise), so "no bridge" may also be "not listed".
  auto bridged = [](const PairState* s) { return s != nullptr && s->has_bridge(); };
  // Within the rupture distance but never touched: no bridge.
  const PairState* s = at(0.5 * d_rupt);
  EXPECT_FALSE(bridged(s));
  EXPECT_EQ(sim.particles().force[0].x, 0.0);
  // Touching: it forms.
  s = at(-1e-3);
  EXPECT_TRUE(s->has_bridge());
  EXPECT_EQ(sim.capillary_counters().created, 1);
  // Pulled apart: it persists, attractive.
  s = at(0.5 * d_rupt);
  EXPECT_TRUE(s->has_bridge());
  EXPECT_FALSE(s->in_contact());
  EXPECT_GT(sim.particles().force[0].x, 0.0);
  s = at(d_rupt * (1.0 - 1e-6));
  EXPECT_TRUE(s->has_bridge());
  // Beyond rupture: it breaks.
  s = at(d_rupt * (1.0 + 1e-6));
  EXPECT_FALSE(s->has_bridge());
  EXPECT_EQ(sim.capillary_counters().ruptured, 1);
  EXPECT_EQ(sim.particles().force[0].x, 0.0);
  // Back within the rupture distance: still dry until the next contact.
  s = at(0.5 * d_rupt);
  EXPECT_FALSE(bridged(s));
  EXPECT_EQ(sim.particles().force[0].x, 0.0);
  s = at(0.0);  // D = 0 counts as touching
  EXPECT_TRUE(s->has_bridge());
  EXPECT_EQ(sim.capillary_counters().created, 2);
  EXPECT_EQ(sim.capillary_counters().lost_on_rebuild, 0);
}

// A radius changed through mutable_particles() changes r = R2/R1 of the pair: the bridge's
// cached lookup is prepared again, so its force is the table's at the new radii.
TEST_F(Wet, ARadiusChangeReplacesTheCachedLookup) {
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

// ---------------------------------------------------------------------------------------------
// Neighbour lists.

TEST_F(Wet, BridgeSurvivesListRebuildsOnlyWhenTheMarginCoversRupture) {
  const double ra = 11.0e-6, rb = 12.0e-6;
  double d_rupt = 0.0;
  ASSERT_EQ(setup_.table->rupture_gap(rb / ra, spec_.suction_at(0.0) * ra / spec_.surface_tension,
                                      d_rupt),
            tables::LookupStatus::kOk);
  for (const bool covered : {true, false}) {
    SCOPED_TRACE(covered ? "margin covers rupture" : "no margin");
    Simulation sim = two_spheres(ra, rb, -1e-3 * ra);
    if (!covered) {
      Numerics nu = sim.numerics();
      nu.interaction_margin = 0.0;
      sim.configure(sim.law(), nu);
    }
    sim.step();
    ASSERT_TRUE(pair(sim)->has_bridge());
    place(sim, 0.8 * d_rupt * ra);  // forces a rebuild at the next step
    sim.step();
    if (covered) {
      ASSERT_NE(pair(sim), nullptr);
      EXPECT_TRUE(pair(sim)->has_bridge());
      EXPECT_EQ(sim.capillary_counters().lost_on_rebuild, 0);
    } else {
      // The control: without the margin the separated pair leaves the list with its bridge.
      EXPECT_EQ(pair(sim), nullptr);
      EXPECT_EQ(sim.capillary_counters().lost_on_rebuild, 1);
    }
  }
}

// The interaction margin is for bridges: a pair without one is listed only within contact reach
// (the skin), so the wet list is about as long as the dry one; with a bridge it stays listed up
// to rupture; create_bridges_within_rupture() lists (and bridges) every pair within the margin.
TEST_F(Wet, OnlyBridgedPairsAreListedBeyondContactReach) {
  const double ra = 11.0e-6, rb = 12.0e-6;
  double d_rupt = 0.0;
  ASSERT_EQ(setup_.table->rupture_gap(rb / ra, spec_.suction_at(0.0) / spec_.surface_tension * ra,
                                      d_rupt),
            tables::LookupStatus::kOk);
  ASSERT_GT(0.5 * d_rupt, 2.0 * 0.02);  // well beyond the skin of two_spheres()
  Simulation sim = two_spheres(ra, rb, 0.5 * d_rupt * ra);
  sim.step();
  EXPECT_EQ(pair(sim), nullptr);  // within the margin, no bridge: not listed
  place(sim, -1e-3 * ra);
  sim.step();
  ASSERT_NE(pair(sim), nullptr);
  EXPECT_TRUE(pair(sim)->has_bridge());
  place(sim, 0.5 * d_rupt * ra);
  sim.step();
  ASSERT_NE(pair(sim), nullptr);  // with its bridge: listed
  EXPECT_TRUE(pair(sim)->has_bridge());

  Simulation fresh = two_spheres(ra, rb, 0.5 * d_rupt * ra);
  EXPECT_EQ(fresh.create_bridges_within_rupture(), 1);
  fresh.step();
  ASSERT_NE(pair(fresh), nullptr);
  EXPECT_TRUE(pair(fresh)->has_bridge());
}

std::string wet_scene_text(const std::string& state, const std::string& table, double skin,
                           const std::string& stages) {
  return "[material]\nfriction = 0.5\n[sample]\nstate = \"" + state +
         "\"\n[numerics]\nverlet_skin = " + std::to_string(skin) +
         "\n[capillary]\nsuction = 25e3\ntable = \"" + table +
         "\"\n[output]\nseries_every = 100\nprogress_seconds = 0\n" + stages;
}

/// Blows the packing apart (radial velocities up to ~2 m/s, ~0.7 m/s between neighbours): enough
/// to stretch bridges beyond rupture against their attraction, and to form new ones.
void blow_apart(Simulation& sim) {
  Particles& pa = sim.mutable_particles();
  const Box& box = sim.box();
  for (std::size_t p = 0; p < pa.size(); ++p)
    for (int a = 0; a < 3; ++a)
      pa.velocity[p][a] =
          30000.0 *
          (pa.position[p][a] - 0.5 * (box.walls[2 * a].position + box.walls[2 * a + 1].position));
}

TEST_F(Wet, BridgesSurviveListRebuildsAndTheMotionDoesNotDependOnTheSkin) {
  // A tiny skin rebuilds the list every few steps, a large one rarely: a bridge lost (or a
  // state mixed up) on a rebuild would change the motion.
  Simulation small = wet_packing(), large = wet_packing();
  const double d_min = 2.0 * r_min_;
  for (auto [sim, skin] : {std::pair{&small, 0.002 * d_min}, std::pair{&large, 0.3 * d_min}}) {
    Numerics nu = sim->numerics();
    nu.verlet_skin = skin;
    nu.threads = 1;
    sim->configure(sim->law(), nu);
    blow_apart(*sim);
    sim->reset_timings();
    sim->run(300);
  }
  EXPECT_GT(small.timings().rebuilds, 5 * large.timings().rebuilds);
  EXPECT_GT(small.timings().rebuilds, 50);
  EXPECT_TRUE(test::same_motion(small, large));
  for (const Simulation* s : {&small, &large}) {
    EXPECT_EQ(s->capillary_counters().lost_on_rebuild, 0);
    EXPECT_EQ(s->capillary_counters().lookup_errors, 0);
    EXPECT_GT(s->capillary_counters().ruptured, 100);  // the motion did break bridges ...
    EXPECT_GT(s->capillary_counters().created, 100);   // ... and form new ones
  }
  std::vector<BridgeSample> b = collect_bridges(small);
  EXPECT_EQ(evaluate_with_table(*setup_.table, b), 0u);
  const CapillaryMeasurement m = measure_capillary(small, measure(small), b);
  EXPECT_GT(m.separated_bridges, 50);
}

// ---------------------------------------------------------------------------------------------
// Stresses of the wet packing.

TEST_F(Wet, CapillaryStressFromTensorsEqualsLoveWeberWithExactSolves) {
  const Simulation sim = wet_packing();
  const Measurement m = measure(sim);
  std::vector<BridgeSample> exact = collect_bridges(sim);
  ASSERT_GT(exact.size(), 300u);
  ASSERT_EQ(evaluate_exact(spec_.contact_angle * kDegree, exact, 2), 0u);
  const CapillaryMeasurement ce = measure_capillary(sim, m, exact);
  EXPECT_LT(ce.identity_residual, 1e-6);
  RecordProperty("identity_exact", fmt_sci(ce.identity_residual));

  // Table path: per bridge the tensor error is at most tensor_max · F L; summed over the
  // packing and compared with the largest Love-Weber component (>= trace / 3 = Σ F L / 3V),
  // the relative error is at most 3 tensor_max (identity_max for the table's own identity).
  std::vector<BridgeSample> table = collect_bridges(sim);
  ASSERT_EQ(evaluate_with_table(*setup_.table, table), 0u);
  const CapillaryMeasurement ct = measure_capillary(sim, m, table);
  EXPECT_LT(ct.identity_residual, 3.0 * accuracy_.identity_max);
  EXPECT_LT(ct.identity_residual, 1e-6);  // issue 5's target, whatever the table's accuracy
  EXPECT_LT(max_abs_diff(ct.cap_stress, ce.cap_stress) / max_abs(ce.cap_stress),
            3.0 * accuracy_.tensor_max);
  RecordProperty("identity_table", fmt_sci(ct.identity_residual));
  // The applied (table) forces and the exact ones: the force accuracy.
  EXPECT_LT(max_abs_diff(ct.cap_stress_forces, ce.cap_stress) / max_abs(ce.cap_stress),
            3.0 * (accuracy_.force_max + accuracy_.tensor_max));
  // Suction pulls the grains together: σ^cap is tensile.
  EXPECT_LT(ct.p_cap, 0.0);
}

TEST_F(Wet, EquationTwoClosesInTheQuasiStaticWetPacking) {
  const Simulation sim = wet_packing();
  const Measurement m = measure(sim);
  ASSERT_LT(m.unbalanced_force_ratio, 0.005);  // quasi-static (the fixture's end criterion)
  std::vector<BridgeSample> b = collect_bridges(sim);
  evaluate_with_table(*setup_.table, b);
  const CapillaryMeasurement c = measure_capillary(sim, m, b);
  EXPECT_LT(c.closure, 0.01);
  EXPECT_LT(c.closure_forces, 0.01);
  RecordProperty("closure", fmt_sci(c.closure));
  // The wet preparation held σ^cont at 10 kPa (stress = "contact") with a lower total p.
  EXPECT_NEAR(m.p_cont, 10e3, 0.01 * 10e3);
  EXPECT_NEAR(c.p_cont_eq5, m.p_cont, 0.01 * m.p_cont);
  EXPECT_LT(m.p, 0.7 * 10e3);
  EXPECT_NEAR(m.p, m.p_cont + c.p_cap, 0.01 * m.p_cont);
  // Bishop: Σ + u_c S_w δ.
  EXPECT_DOUBLE_EQ(c.p_bishop, m.p + c.suction * c.saturation);
  EXPECT_DOUBLE_EQ(c.q_bishop, m.q);
}

TEST_F(Wet, SaturationIsTheBridgeVolumeOverTheVoidVolume) {
  const Simulation sim = wet_packing();
  const Measurement m = measure(sim);
  std::vector<BridgeSample> b = collect_bridges(sim);
  ASSERT_EQ(evaluate_with_table(*setup_.table, b), 0u);
  const CapillaryMeasurement c = measure_capillary(sim, m, b);
  // Independently: each bridge's volume by a direct (r, s, d) lookup, the void volume from the
  // box and the spheres.
  const Particles& pa = sim.particles();
  const Interactions& in = sim.interactions();
  double water = 0.0, solid = 0.0;
  long long bridges = 0;
  for (std::size_t k = 0; k < in.state.size(); ++k) {
    if (!in.state[k].has_bridge()) continue;
    ++bridges;
    const double ra = pa.radius[in.first[k]], rb = pa.radius[in.second[k]];
    const double r1 = std::min(ra, rb);
    const double gap = (norm(pa.position[in.second[k]] - pa.position[in.first[k]]) - ra - rb) / r1;
    tables::BridgeQuantities q;
    ASSERT_EQ(setup_.table->lookup(std::max(ra, rb) / r1,
                                   spec_.suction_at(0.0) * r1 / spec_.surface_tension, gap,
                                   tables::FieldMask{tables::Field::kVolume}, q),
              tables::LookupStatus::kOk);
    water += q.volume * r1 * r1 * r1;
  }
  for (double r : pa.radius) solid += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double voids = sim.box().volume() - solid;
  EXPECT_EQ(c.bridges, bridges);
  EXPECT_NEAR(c.water_volume, water, 1e-12 * water);
  EXPECT_NEAR(c.saturation, water / voids, 1e-12 * water / voids);
  // Pendular regime at 25 kPa: a few percent (paper Table 2: 4-7 %).
  EXPECT_GT(c.saturation, 0.005);
  EXPECT_LT(c.saturation, 0.2);
  // Exact volumes: S_w to the table's volume accuracy.
  std::vector<BridgeSample> exact = collect_bridges(sim);
  ASSERT_EQ(evaluate_exact(spec_.contact_angle * kDegree, exact, 2), 0u);
  const CapillaryMeasurement ce = measure_capillary(sim, m, exact);
  EXPECT_NEAR(c.saturation, ce.saturation, accuracy_.volume_max * ce.saturation);
}

// ---------------------------------------------------------------------------------------------
// Determinism, save/restore, protocol.

TEST_F(Wet, RunsAreBitIdenticalAcrossThreadCountsAndSaveRestore) {
  Simulation one = wet_packing();
  one.set_threads(1);
  Simulation two = wet_packing();
  two.set_threads(2);
  blow_apart(one);  // bridges stretch, break and form during the run
  blow_apart(two);
  one.run(200);
  two.run(200);
  EXPECT_TRUE(test::same_motion(one, two));
  const std::string saved = test::state_bytes(one);
  one.run(200);
  std::istringstream in(saved);
  Simulation restored = Simulation::load(in);
  restored.set_capillarity(setup_.table, spec_.surface_tension, spec_.suction_at(0.0));
  restored.run(200);
  EXPECT_TRUE(test::same_motion(one, restored));
  EXPECT_EQ(test::state_bytes(one), test::state_bytes(restored));
  EXPECT_GT(one.capillary_counters().ruptured, 0);
  // The event counts are part of the state: the restored run reports the whole run's.
  const CapillaryCounters &k1 = one.capillary_counters(), &k2 = restored.capillary_counters();
  EXPECT_EQ(k2.created, k1.created);
  EXPECT_EQ(k2.ruptured, k1.ruptured);
  EXPECT_EQ(k2.lookup_errors, k1.lookup_errors);
  EXPECT_EQ(k2.deep_overlaps, k1.deep_overlaps);
}

// A wet packing renumbered at random (Simulation::reorder_particles) runs on as the same system
// while bridges stretch, break and form: the renumbered bridges (states mirrored, lookups
// prepared again) give every sphere its twin's motion up to rounding, and the same events.
TEST_F(Wet, RenumberedBridgesRunAsTheSameSystem) {
  Simulation a = wet_packing();
  blow_apart(a);
  a.run(20);
  const std::size_t n = a.particles().size();
  std::vector<std::uint32_t> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = static_cast<std::uint32_t>(k);
  std::shuffle(order.begin(), order.end(), std::mt19937_64(5));
  Simulation b = a;
  b.reorder_particles(order);
  EXPECT_EQ(test::renumbering_difference(a, b, order), "");
  std::size_t bridges = 0;
  for (const PairState& st : b.interactions().state) bridges += st.has_bridge();
  ASSERT_GT(bridges, n);
  const std::vector<Vec3> x0 = a.particles().position;
  a.reset_capillary_counters();
  b.reset_capillary_counters();
  a.run(200);
  b.run(200);
  double moved = 0.0, apart = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t p = order[k];
    moved = std::max(moved, norm(a.particles().position[p] - x0[p]));
    apart = std::max(apart, norm(b.particles().position[k] - a.particles().position[p]));
  }
  ASSERT_GT(moved, 0.0);
  EXPECT_LT(apart, 1e-9 * moved);  // rounding alone: see the dry Engine test
  EXPECT_GT(a.capillary_counters().ruptured, 0);
  EXPECT_EQ(b.capillary_counters().ruptured, a.capillary_counters().ruptured);
  EXPECT_EQ(b.capillary_counters().created, a.capillary_counters().created);
  EXPECT_EQ(b.capillary_counters().lookup_errors, a.capillary_counters().lookup_errors);
}

// The particle passes of every lane width the CPU runs (2, 4 and 8 contacts per instruction,
// chosen at run time) give the same bits on a wet run where bridges stretch, break and form.
TEST_F(Wet, EveryLaneWidthGivesIdenticalRuns) {
  Simulation probe = wet_packing();
  const int widest = probe.lane_width();
  probe.set_lane_limit(2);
  const int narrowest = probe.lane_width();
  if (widest == narrowest) GTEST_SKIP() << "one pass only (" << widest << " lanes)";
  for (int threads : {1, 2}) {
    Simulation reference = wet_packing();
    reference.set_lane_limit(narrowest);
    reference.set_threads(threads);
    blow_apart(reference);
    reference.run(200);
    EXPECT_GT(reference.capillary_counters().ruptured, 0);
    for (int lanes = 2 * narrowest; lanes <= widest; lanes *= 2) {
      Simulation sim = wet_packing();
      sim.set_lane_limit(lanes);
      ASSERT_EQ(sim.lane_width(), lanes);
      sim.set_threads(threads);
      blow_apart(sim);
      sim.run(200);
      EXPECT_EQ(test::state_bytes(sim), test::state_bytes(reference))
          << lanes << " lanes against " << narrowest << ", " << threads << " threads";
    }
  }
}

// A change of suction replaces every bridge's cached lookup (its (r, s) half and its gap
// cell): the run continues as one restored from the state at the new suction, whose lookups all
// start afresh, and differs from the run at the old suction.
TEST_F(Wet, ASuctionChangeReplacesEveryCachedLookup) {
  // A slice of the fixture's table file (generated with a 5 % margin) covering both suctions.
  const double u1 = spec_.suction_at(0.0), u2 = 1.03 * u1;
  const tables::TableSet set = tables::read_table_file(setup_.table_path);
  const tables::BridgeTable* full = set.find(setup_.theta, 1e-9);
  ASSERT_NE(full, nullptr);
  const double gamma = spec_.surface_tension;
  const auto table = std::make_shared<const tables::Interpolator>(
      *full, tables::SceneRange{1.0, r_max_ / r_min_, u1 * r_min_ / gamma, u2 * r_max_ / gamma},
      tables::FieldMask::all());
  Simulation a = load_state(wet_state_);
  a.set_threads(1);
  a.set_capillarity(table, gamma, u1);
  a.run(100);
  const std::string saved = test::state_bytes(a);
  a.set_suction(u2);
  a.run(100);
  auto restored = [&](double suction) {
    std::istringstream in(saved);
    Simulation sim = Simulation::load(in);
    sim.set_threads(1);
    sim.set_capillarity(table, gamma, suction);
    sim.run(100);
    return sim;
  };
  const Simulation b = restored(u2);
  EXPECT_TRUE(test::same_motion(a, b));
  EXPECT_EQ(test::state_bytes(a), test::state_bytes(b));
  EXPECT_EQ(a.capillary_counters().lookup_errors, 0);
  EXPECT_NE(test::state_bytes(a), test::state_bytes(restored(u1)));
}

TEST_F(Wet, CheckpointRestartOfAWetSceneWithASuctionScheduleIsBitIdentical) {
  // Dry equilibration, then capillarity on at a slowly rising suction (within the table's
  // range), then an isochoric loading.
  const std::string text =
      "[material]\nfriction = 0.5\n[sample]\nstate = \"" + dry_state_.string() +
      "\"\n[capillary]\nsuction = [[0.0, 24.5e3], [2e-4, 25.5e3]]\ntable = \"" + spec_.table +
      "\"\n[output]\nseries_every = 100\nprogress_seconds = 0\n"
      "[[stage]]\ntype = \"compress\"\ncapillary = false\npressure = 10e3\ncheck_every = 300\n"
      "unbalanced_force = 0.02\nstress_tolerance = 0.02\n"
      "[[stage]]\ntype = \"compress\"\ncapillary = true\nstress = \"contact\"\npressure = 10e3\n"
      "unbalanced_force = 0.02\nstress_tolerance = 0.02\ncheck_every = 300\n"
      "[[stage]]\ntype = \"load\"\nR = 1.0\nstrain_rate = 5.0\ntarget_strain = 1e-3\n";
  const fs::path whole = temp_dir("whole"), split = temp_dir("split");
  RunOptions opt;
  opt.progress = false;
  opt.threads = 1;
  opt.output_dir = whole;
  std::int64_t steps = 0;
  {
    Runner r(parse_scene(text, "restart"), opt);
    const std::int64_t start = r.simulation().step_count();
    ASSERT_TRUE(r.run());
    steps = r.simulation().step_count() - start;
    ASSERT_GT(steps, 1500);
    EXPECT_GT(r.simulation().capillarity().suction, 25e3);  // the schedule advanced
  }
  opt.output_dir = split;
  opt.stop_after_steps = steps / 2 + 7;  // in the wet part, between rows
  {
    Runner r(parse_scene(text, "restart"), opt);
    EXPECT_FALSE(r.run());
  }
  opt.stop_after_steps = -1;
  opt.restart_file = (split / "checkpoint.state").string();
  {
    Runner r(parse_scene(text, "restart"), opt);
    ASSERT_TRUE(r.run());
  }
  EXPECT_EQ(read_file(whole / "final.state"), read_file(split / "final.state"));
  const std::string series = read_file(whole / "series.csv");
  EXPECT_EQ(series, read_file(split / "series.csv"));
  // Wet columns are there, and nonzero once capillarity is on.
  const std::string header = series.substr(0, series.find('\n'));
  for (const char* col : {"suction", "n_bridges", "saturation", "water_volume", "scap11", "scap23",
                          "scap_lw11", "p_cap", "q_cap", "scont_eq5_11", "p_cont_eq5", "closure",
                          "closure_lw", "cap_identity", "sbish11", "p_bish", "q_bish"})
    EXPECT_NE(("," + header + ",").find(std::string(",") + col + ","), std::string::npos) << col;
  // Snapshots: 0 start, 1 end of the dry stage (no bridges), 2 and 3 wet.
  const std::string vtu = read_file(whole / "snapshots" / "bridges_00001.vtu");
  EXPECT_NE(vtu.find("NumberOfCells=\"0\""), std::string::npos) << "dry stage: no bridges";
  const std::string last = read_file(whole / "snapshots" / "bridges_00003.vtu");
  EXPECT_EQ(last.find("NumberOfCells=\"0\""), std::string::npos);
  EXPECT_NE(last.find("Name=\"volume\""), std::string::npos);
  fs::remove_all(whole);
  fs::remove_all(split);
}

TEST_F(Wet, ExactOutputsSolveEveryBridgeAtTheOutputSteps) {
  // Three touching spheres in a row (two bridges), saved, then run by a scene with
  // exact_outputs: the series reports the identity of the exact solutions.
  const fs::path dir = temp_dir("exact");
  {
    Simulation sim = two_spheres(r_min_, r_max_, -1e-3 * r_min_);
    Particles pa = sim.particles();
    pa.add({2.0 * (r_min_ + r_max_) - 2e-3 * r_min_, 0.0, 0.0}, r_min_, 20000.0);
    Simulation three(std::move(pa), sim.box(), sim.law(), sim.numerics());
    std::ofstream os(dir / "three.state", std::ios::binary);
    three.save(os);
  }
  const std::string text = "[sample]\nstate = \"" + (dir / "three.state").string() +
                           "\"\n[capillary]\nsuction = 25e3\nexact_outputs = true\ntable = \"" +
                           spec_.table +
                           "\"\n[output]\nprogress_seconds = 0\nsnapshots = false\n"
                           "[[stage]]\ntype = \"compress\"\npressure = 1.0\nmax_steps = 3\n";
  RunOptions opt;
  opt.progress = false;
  opt.threads = 1;
  opt.output_dir = dir;
  Runner r(parse_scene(text, "exact"), opt);
  r.run();
  const std::string series = read_file(dir / "series.csv");
  std::istringstream lines(series);
  std::string header, row, last;
  std::getline(lines, header);
  while (std::getline(lines, row)) last = row;
  auto column = [&](const std::string& name) {
    std::istringstream h(header), v(last);
    std::string key, value;
    while (std::getline(h, key, ',') && std::getline(v, value, ','))
      if (key == name) return std::stod(value);
    ADD_FAILURE() << "no column " << name;
    return 0.0;
  };
  EXPECT_EQ(column("n_bridges"), 2.0);
  EXPECT_EQ(column("n_bridges_failed"), 0.0);
  EXPECT_LT(column("cap_identity"), 1e-9);
  EXPECT_LT(column("p_cap"), 0.0);
  fs::remove_all(dir);
}

TEST_F(Wet, WithinRuptureCreatesBridgesAtSeparatedPairsThatSurviveTheFirstStep) {
  Simulation sim = load_state(dry_state_);
  Numerics nu = sim.numerics();
  nu.threads = 1;
  nu.interaction_margin = 1.05 * setup_.rupture_distance_max;
  sim.configure(sim.law(), nu);
  sim.set_capillarity(setup_.table, spec_.surface_tension, spec_.suction_at(0.0));
  const long long contacts = measure(sim).contacts;
  const std::int64_t created = sim.create_bridges_within_rupture();
  EXPECT_GT(created, contacts);
  sim.step();
  EXPECT_EQ(sim.capillary_counters().ruptured, 0);
  std::vector<BridgeSample> b = collect_bridges(sim);
  EXPECT_EQ(static_cast<std::int64_t>(b.size()), created);
  const CapillaryMeasurement c = measure_capillary(sim, measure(sim), b);
  EXPECT_GT(c.separated_bridges, 0);
}

// ---------------------------------------------------------------------------------------------
// Scenes.

TEST_F(Wet, DryScenesOpenNoTableAndWetScenesDo) {
  RunOptions opt;
  opt.write_files = false;
  opt.progress = false;
  opt.threads = 1;
  const std::string stage =
      "[[stage]]\ntype = \"compress\"\npressure = 10e3\ncheck_every = 50\nmax_steps = 100\n";
  const std::int64_t before = table_files_opened();
  {
    Runner dry(parse_scene("[sample]\nstate = \"" + wet_state_.string() + "\"\n" + stage, "dry"),
               opt);
    EXPECT_EQ(dry.capillary(), nullptr);
    dry.run();
    // A wet saved state loaded by a dry scene loses its bridges.
    EXPECT_FALSE(dry.simulation().capillary_on());
    for (const PairState& s : dry.simulation().interactions().state) EXPECT_FALSE(s.has_bridge());
  }
  EXPECT_EQ(table_files_opened(), before);
  {
    Runner wet(parse_scene(wet_scene_text(wet_state_.string(), spec_.table, 0.1, stage), "wet"),
               opt);
    ASSERT_NE(wet.capillary(), nullptr);
    EXPECT_TRUE(wet.simulation().capillary_on());
  }
  EXPECT_EQ(table_files_opened(), before + 1);
}

TEST_F(Wet, ARunWhoseBridgeLookupsFailStops) {
  // A table whose nodes all failed covers the scene's range but gives no force: the run must
  // stop with an error rather than finish as a dry run under a wet label.
  tables::TableSet set = tables::read_table_file(spec_.table);
  for (tables::BridgeTable& t : set.tables())
    for (int i = 0; i < t.ratio_size(); ++i)
      for (int j = 0; j < t.suction_size(); ++j)
        for (int k = 0; k < t.w_size(); ++k)
          t.set_node_status(i, j, k, tables::NodeStatus::kSolverFailure);
  const fs::path dir = temp_dir("failed_table");
  const fs::path table = dir / "failed.h5";
  tables::write_table_file(table, set);
  RunOptions opt;
  opt.write_files = false;
  opt.progress = false;
  opt.threads = 1;
  const std::string text =
      wet_scene_text(wet_state_.string(), table.string(), 0.1,
                     "[[stage]]\ntype = \"load\"\nR = 1\nstrain_rate = 1\ntarget_strain = 0.01\n");
  try {
    Runner r(parse_scene(text, "failed"), opt);
    r.run();
    FAIL() << "the run finished";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bridge force lookups failed"), std::string::npos)
        << e.what();
  }
  fs::remove_all(dir);
}

TEST_F(Wet, ATableThatDoesNotCoverTheSceneIsASceneError) {
  RunOptions opt;
  opt.write_files = false;
  opt.progress = false;
  opt.threads = 1;
  std::string text = wet_scene_text(wet_state_.string(), spec_.table, 0.1,
                                    "[[stage]]\ntype = \"save\"\nfile = \"x\"\n");
  text.replace(text.find("25e3"), 4, "125e3");
  try {
    Runner r(parse_scene(text, "uncovered"), opt);
    FAIL() << "accepted a table for 25 kPa at 125 kPa";
  } catch (const SceneError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("capillary.table"), std::string::npos) << what;
    EXPECT_NE(what.find("does not cover"), std::string::npos) << what;
  }
}

class WetSceneValidation : public ::testing::TestWithParam<test::BadScene> {};

TEST_P(WetSceneValidation, NamesTheKeyAndTheAllowedValues) {
  const auto& c = GetParam();
  try {
    parse_scene(c.text, "test.toml");
    FAIL() << "accepted: " << c.text;
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find(c.expected), std::string::npos) << e.what();
  }
}

const std::string kSave = "\n[[stage]]\ntype = \"save\"\nfile = \"x\"\n";
INSTANTIATE_TEST_SUITE_P(
    Errors, WetSceneValidation,
    ::testing::Values(
        test::BadScene{"[capillary]\nsuction = 1e3\nsurface_tensoin = 0.07" + kSave,
                       "unknown key capillary.surface_tensoin"},
        test::BadScene{"[capillary]\ntable = \"t.h5\"" + kSave,
                       "missing required key capillary.suction"},
        test::BadScene{"[capillary]\nsuction = -5.0" + kSave,
                       "capillary.suction = -5 is out of range; allowed [0, 1e+08] Pa"},
        test::BadScene{"[capillary]\nsuction = 1e3\ncontact_angle = 90" + kSave,
                       "capillary.contact_angle = 90 is out of range; allowed [0, 80]"},
        test::BadScene{"[capillary]\nsuction = 1e3\nsurface_tension = 0" + kSave,
                       "capillary.surface_tension = 0 is out of range"},
        test::BadScene{"[capillary]\nsuction = [[0.0, 1e3], [0.0, 2e3]]" + kSave,
                       "capillary.suction times must increase strictly"},
        test::BadScene{"[capillary]\nsuction = [[0.0, 1e3, 5.0]]" + kSave,
                       "capillary.suction[0] must be a [time, suction] pair"},
        test::BadScene{"[capillary]\nsuction = \"high\"" + kSave,
                       "capillary.suction must be a number"},
        test::BadScene{"[capillary]\nsuction = 1e3\n[capillary.generate]\ngap_nodes = 2" + kSave,
                       "capillary.generate.gap_nodes = 2 is out of range"},
        test::BadScene{"[capillary]\nsuction = 1e3\n[capillary.generate]\nnodes = 2" + kSave,
                       "unknown key capillary.generate.nodes"},
        test::BadScene{"[[stage]]\ntype = \"compress\"\npressure = 1e3\ncapillary = true",
                       "stage[0].capillary needs a [capillary] section"},
        test::BadScene{
            "[capillary]\nsuction = 1e3\n[[stage]]\ntype = \"compress\"\npressure = 1e3\n"
            "capillary = false\nbridges = \"within_rupture\"",
            "stage[0].bridges = \"within_rupture\" needs capillarity on"},
        test::BadScene{
            "[capillary]\nsuction = 1e3\n[[stage]]\ntype = \"compress\"\npressure = 1e3\n"
            "bridges = \"all\"",
            "stage[0].bridges = \"all\" is not allowed; allowed: contact, within_rupture"},
        test::BadScene{"[[stage]]\ntype = \"compress\"\npressure = 1e3\nstress = \"walls\"",
                       "stage[0].stress = \"walls\" is not allowed; allowed: total, contact"},
        test::BadScene{"[[stage]]\ntype = \"load\"\nR = 1\nstrain_rate = 1\ntarget_strain = 0.01\n"
                       "stress = \"contact\"",
                       "unknown key stage[0].stress"}),
    [](const auto& param_info) { return "case" + std::to_string(param_info.index); });

// capillary.table naming a directory says so; it used to be reported as "no such file".
TEST(WetScene, ATableThatIsADirectoryIsReportedAsOne) {
  CapillarySpec spec = parse_scene("[capillary]\nsuction = 1e3" + kSave, "dir").capillary;
  const fs::path dir = temp_dir("table_dir");
  spec.table = dir.string();
  try {
    setup_capillarity(spec, 1e-3, 2e-3, dir, false);
    FAIL() << "read a directory as a table";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(
        std::string(e.what()).find("'" + dir.string() + "': is a directory, not a table file"),
        std::string::npos)
        << e.what();
  }
  fs::remove_all(dir);
}

TEST(WetScene, SuctionScheduleIsPiecewiseLinearAndHeldAtItsEnds) {
  const Scene sc = parse_scene(
      "[capillary]\nsuction = [[1.0, 10.0], [3.0, 30.0], [4.0, 20.0]]" + kSave, "schedule");
  const CapillarySpec& c = sc.capillary;
  EXPECT_EQ(c.suction_at(0.0), 10.0);
  EXPECT_EQ(c.suction_at(1.0), 10.0);
  EXPECT_DOUBLE_EQ(c.suction_at(2.0), 20.0);
  EXPECT_DOUBLE_EQ(c.suction_at(3.5), 25.0);
  EXPECT_EQ(c.suction_at(9.0), 20.0);
  EXPECT_EQ(c.suction_min(), 10.0);
  EXPECT_EQ(c.suction_max(), 30.0);
  EXPECT_FALSE(c.constant_suction());
  // Without stage switches, capillarity is on from the start; with them, as switched.
  EXPECT_TRUE(sc.capillary_on_at(0));
  const Scene sw = parse_scene(
      "[capillary]\nsuction = 1e3\n[[stage]]\ntype = \"compress\"\npressure = 1e3\n"
      "capillary = false\n[[stage]]\ntype = \"compress\"\npressure = 1e3\n"
      "[[stage]]\ntype = \"compress\"\npressure = 1e3\ncapillary = true\n",
      "switches");
  EXPECT_FALSE(sw.capillary_on_at(0));
  EXPECT_FALSE(sw.capillary_on_at(1));
  EXPECT_TRUE(sw.capillary_on_at(2));
}

}  // namespace
}  // namespace dem
