// Two spheres in LAMMPS with pair style pendular: the bridge force against the gap equals the
// table's interpolation (and bridgegen's exact solve within the table's accuracy), the bridge
// forms at contact and ruptures at the interpolated d_rupt, and the contact law is the paper's
// (k_n = k_n/D̄ · D̄, tangential spring k_t = ratio · k_n, Coulomb μ, μ = inf never slides).
// Runs serially and under mpirun -np 2 (the spheres then sit on either rank).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "bridgegen/bridge_solver.hpp"
#include "lammps_instance.hpp"
#include "pair_pendular.h"
#include "tables/interpolator.hpp"
#include "tables/table_file.hpp"

namespace {

using pendular::lammps::test::LammpsInstance;
using Extra = LAMMPS_NS::PairPendular::Extra;

constexpr double kR1 = 1.0e-3;    // m
constexpr double kR2 = 1.2e-3;    // m (r = 1.2)
constexpr double kGamma = 0.073;  // N/m
constexpr double kSuction = 1e4;  // Pa
constexpr double kThetaDeg = 10.0;
constexpr double kKnPerD = 1e7;  // Pa
constexpr double kRatio = 0.5;
constexpr double kDt = 1e-7;  // s

std::string table_path() {
  return PENDULAR_LAMMPS_TEST_TABLE;
}

std::string fmt_double(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// Two static spheres (no integrator: positions are set by the test), sphere 2 on the x axis.
void setup(LammpsInstance& s, const std::string& friction = "0.5", double x2 = kR1 + kR2,
           const std::string& suction = fmt_double(kSuction)) {
  s.cmd("units si");
  s.cmd("atom_style sphere");
  s.cmd("atom_modify map array");
  s.cmd("boundary f f f");
  s.cmd("comm_modify vel yes");
  s.cmd("region box block -0.004 0.006 -0.004 0.004 -0.004 0.004");
  s.cmd("create_box 1 box");
  s.cmd("create_atoms 1 single 0 0 0");
  s.cmd("create_atoms 1 single " + fmt_double(x2) + " 0 0");
  s.cmd("set atom 1 diameter " + fmt_double(2 * kR1) + " density 2500");
  s.cmd("set atom 2 diameter " + fmt_double(2 * kR2) + " density 2500");
  s.cmd("pair_style pendular " + table_path() + " theta 10 suction " + suction +
        " surface_tension 0.073 kn_per_diameter 1e7 stiffness_ratio 0.5 friction " + friction);
  s.cmd("pair_coeff * *");
  s.cmd("neighbor 1e-5 bin");
  s.cmd("timestep " + fmt_double(kDt));
  s.cmd("thermo_style custom step pe");
}

// One step at centre distance `dist` (sphere 2 moved there; the state carries over).
void step_at(LammpsInstance& s, double dist) {
  s.cmd("set atom 2 x " + fmt_double(dist));
  s.cmd("run 1");
}

struct Table {
  tables::TableSet set = tables::read_table_file(table_path());
  tables::Interpolator interp{set.at(kThetaDeg * std::numbers::pi / 180.0)};
  double ratio = kR2 / kR1;
  double s = kSuction / kGamma * kR1;
};

TEST(TwoSpheres, BridgeForceEqualsTheTableInterpolationAlongThePull) {
  LammpsInstance s;
  setup(s);
  const Table t;
  const tables::PairPoint point = t.interp.prepare(t.ratio, t.s);
  ASSERT_EQ(point.status, tables::LookupStatus::kOk);
  const double d_rupt = point.rupture_gap;
  step_at(s, kR1 + kR2 - 0.01 * kR1);  // contact: the bridge forms
  EXPECT_EQ(s.extra(Extra::kCreated), 1.0);
  bridge::BridgeSolver solver;
  const bridge::BridgeParams params{t.ratio, kThetaDeg * std::numbers::pi / 180.0, t.s};
  double worst_table = 0.0, worst_exact = 0.0, worst_fit = 0.0;
  constexpr int kSteps = 40;
  for (int k = 0; k <= kSteps; ++k) {
    const double gap = -0.004 + (d_rupt + 0.004) * k / kSteps * (1.0 - 1e-6);  // d = D/R1
    const double dist = kR1 + kR2 + gap * kR1;
    step_at(s, dist);
    const auto f1 = s.force(1);
    const double x2 = s.position(2)[0];
    // The gap as the pair style sees it (the set position, rounded).
    const double d = (x2 - (kR1 + kR2)) / kR1;  // dem::detail::bridge_gap, x1 = 0
    // The engine's lookup (dem's fast path: the GapCell polynomial of the interpolant on the
    // gap's w interval, a function of (r, s, d) alone), and the Lagrange interpolation itself.
    double f_table = 0.0, f_lagrange = 0.0;
    tables::GapCell cell;
    ASSERT_EQ(t.interp.force(point, cell, d, f_table), tables::LookupStatus::kOk) << d;
    ASSERT_EQ(t.interp.force(t.ratio, t.s, d, f_lagrange), tables::LookupStatus::kOk) << d;
    const double capillary = f_table * kGamma * kR1;  // N, attractive: +x on sphere 1
    const double overlap = d < 0.0 ? -d * kR1 : 0.0;
    const double contact = kKnPerD * (2 * kR1 + 2 * kR2) / 2.0 * overlap;  // N, -x on sphere 1
    const double expected = capillary - contact;
    // Overlapping, the contact part dominates: relative to the sum of magnitudes.
    const double rel = std::abs(f1[0] - expected) / (std::abs(capillary) + contact);
    worst_table = std::max(worst_table, rel);
    EXPECT_LT(rel, 1e-12) << "d = " << d << ": LAMMPS " << f1[0] << " N, table " << expected;
    // The polynomial's fit error: the table's gap resolution (dem refuses tables above 1e-6).
    const double fit = std::abs(f_table - f_lagrange) / f_lagrange;
    worst_fit = std::max(worst_fit, fit);
    EXPECT_LT(fit, 1e-9) << "d = " << d;
    EXPECT_EQ(f1[1], 0.0);
    EXPECT_EQ(f1[2], 0.0);
    // The exact Laplace-Young bridge (no contact part) within the table's accuracy; just below
    // the interpolated d_rupt the exact bridge may already have ruptured (the table's rupture
    // surface is itself interpolated).
    if (d > 0.0) {
      const bridge::BridgeResult ex = solver.solve(params, d);
      if (ex.status == bridge::Status::kNoBridge) {
        EXPECT_GT(d, d_rupt * (1.0 - 1e-4)) << d;
      } else {
        ASSERT_EQ(ex.status, bridge::Status::kOk) << d;
        const double e = std::abs(f_table - ex.quantities.force) / ex.quantities.force;
        worst_exact = std::max(worst_exact, e);
        EXPECT_LT(e, 1e-4) << "d = " << d;
      }
    }
    EXPECT_EQ(s.extra(Extra::kBridges), 1.0);
  }
  std::printf(
      "two spheres: worst |F_lammps - F_table| / F = %.3g, cached vs Lagrange %.3g, "
      "|F_table - F_exact| / F = %.3g\n",
      worst_table, worst_fit, worst_exact);
}

TEST(TwoSpheres, BridgeRupturesAtTheInterpolatedRuptureGap) {
  LammpsInstance s;
  setup(s);
  const Table t;
  double d_rupt = 0.0;
  ASSERT_EQ(t.interp.rupture_gap(t.ratio, t.s, d_rupt), tables::LookupStatus::kOk);
  step_at(s, kR1 + kR2 - 0.001 * kR1);
  ASSERT_EQ(s.extra(Extra::kBridges), 1.0);
  // Just inside: still a bridge with a force.
  step_at(s, kR1 + kR2 + d_rupt * (1.0 - 1e-9) * kR1);
  EXPECT_EQ(s.extra(Extra::kBridges), 1.0);
  EXPECT_GT(s.force(1)[0], 0.0);
  EXPECT_EQ(s.extra(Extra::kRuptured), 0.0);
  // Just beyond: ruptured, no force, and it does not come back when the spheres approach
  // again without touching.
  step_at(s, kR1 + kR2 + d_rupt * (1.0 + 1e-9) * kR1);
  EXPECT_EQ(s.extra(Extra::kBridges), 0.0);
  EXPECT_EQ(s.extra(Extra::kRuptured), 1.0);
  EXPECT_EQ(s.force(1)[0], 0.0);
  step_at(s, kR1 + kR2 + 0.5 * d_rupt * kR1);
  EXPECT_EQ(s.extra(Extra::kBridges), 0.0);
  EXPECT_EQ(s.force(1)[0], 0.0);
  // Contact forms a new one.
  step_at(s, kR1 + kR2 - 1e-4 * kR1);
  EXPECT_EQ(s.extra(Extra::kBridges), 1.0);
  EXPECT_EQ(s.extra(Extra::kCreated), 2.0);
}

TEST(TwoSpheres, NoBridgeBeforeFirstContact) {
  LammpsInstance s;
  setup(s, "0.5", kR1 + kR2 + 0.001 * kR1);
  s.cmd("run 1");
  EXPECT_EQ(s.extra(Extra::kBridges), 0.0);
  EXPECT_EQ(s.force(1)[0], 0.0);
}

// A suction variable: each step's u_c is the variable's value, and a bridge's cached lookup is
// re-prepared when it changes (the force is the table's at the new s, to round-off).
TEST(TwoSpheres, SuctionVariableSetsEachStepsSuction) {
  LammpsInstance s;
  s.cmd("variable u equal 1e4");
  setup(s, "0.5", kR1 + kR2, "v_u");
  const Table t;
  step_at(s, kR1 + kR2 - 0.001 * kR1);  // contact: the bridge forms
  for (double u : {1e4, 1.3e4, 6e3, 1.3e4}) {
    s.cmd("variable u equal " + fmt_double(u));
    const double dist = kR1 + kR2 + 0.003 * kR1;
    step_at(s, dist);
    const double d = (s.position(2)[0] - (kR1 + kR2)) / kR1;
    const tables::PairPoint point = t.interp.prepare(t.ratio, u / kGamma * kR1);
    tables::GapCell cell;
    double f = 0.0;
    ASSERT_EQ(t.interp.force(point, cell, d, f), tables::LookupStatus::kOk) << u;
    EXPECT_NEAR(s.force(1)[0], f * kGamma * kR1, 1e-13 * f * kGamma * kR1) << "u_c = " << u;
  }
  EXPECT_EQ(s.extra(Extra::kBridges), 1.0);
  EXPECT_EQ(s.extra(Extra::kCreated), 1.0);
}

// The tangential spring: sphere 2 given a velocity +y (positions held: no integrator) loads the
// spring by k_t dt v per step until Coulomb's μ f_n caps it; with μ = inf it never slides.
struct SpringCase {
  const char* friction;
  int steps;
  bool capped;
};
class TangentialSpring : public testing::TestWithParam<SpringCase> {};

TEST_P(TangentialSpring, GrowsByKtDtVPerStepUpToMuFn) {
  const SpringCase c = GetParam();
  LammpsInstance s;
  const double overlap = 1e-3 * kR1;
  setup(s, c.friction, kR1 + kR2 - overlap);
  constexpr double kV = 0.1;  // m/s
  s.cmd("velocity all set 0 0 0");
  s.cmd("set atom 2 vx 0 vy " + fmt_double(kV) + " vz 0");
  s.cmd("run " + std::to_string(c.steps));
  const double kn = kKnPerD * (kR1 + kR2);
  const double fn = kn * overlap;
  const double kt = kRatio * kn;
  const double spring = kt * kDt * kV * c.steps;
  const double expected = c.capped ? 0.5 * fn : spring;
  ASSERT_EQ(c.capped, spring > 0.5 * fn && std::string(c.friction) != "inf");
  const auto f1 = s.force(1);
  // The shear force on sphere 1 points along the relative motion of 2 (+y).
  EXPECT_NEAR(f1[1], expected, 1e-9 * expected);
  // Normal: the contact k_n δ against the bridge's attraction at d = -δ/R1.
  const Table t;
  double f_table = 0.0;
  ASSERT_EQ(t.interp.force(t.ratio, t.s, -overlap / kR1, f_table), tables::LookupStatus::kOk);
  EXPECT_NEAR(f1[0], f_table * kGamma * kR1 - fn, 1e-12 * fn);
  // Torques: the shear force at the contact point, arms r - δ/2, about +z on both spheres.
  EXPECT_NEAR(s.torque(1)[2], (kR1 - 0.5 * overlap) * f1[1], 1e-12 * std::abs(f1[1]) * kR1);
  EXPECT_NEAR(s.torque(2)[2], (kR2 - 0.5 * overlap) * f1[1], 1e-12 * std::abs(f1[1]) * kR2);
}

INSTANTIATE_TEST_SUITE_P(Friction, TangentialSpring,
                         testing::Values(SpringCase{"0.5", 10, false}, SpringCase{"0.5", 200, true},
                                         SpringCase{"inf", 200, false}),
                         [](const auto& p) {
                           return std::string(p.param.friction == std::string("inf") ? "inf"
                                                                                     : "mu0p5") +
                                  "_" + std::to_string(p.param.steps) + "_steps";
                         });

}  // namespace
