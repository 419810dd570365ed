// Tests of the exact Laplace-Young solver against identities that hold for any
// true solution (physics.md §1-2) and against published numbers (§4).

#include "bridgegen/bridge_solver.hpp"

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <tuple>

#include "bridgegen/batch.hpp"
#include "bridgegen/bridge_geometry.hpp"

namespace bridge {
namespace {

using testing::AllOf;
using testing::HasSubstr;
using testing::ThrowsMessage;

using std::numbers::pi;
double degrees(double deg) {
  return deg * pi / 180.0;
}

// A point of the parameter space; the gap is a fraction of the rupture gap so
// that every point has a bridge (fraction < 0 means the overlap d = fraction/10).
struct SweepPoint {
  double ratio;
  double theta_deg;
  double suction;
  double gap_fraction;
};

using SweepParam = std::tuple<SweepPoint, Integrator>;

std::string sweep_name(const testing::TestParamInfo<SweepParam>& info) {
  auto clean = [](double v) {
    std::string s = std::to_string(v);
    s.erase(s.find_last_not_of('0') + 1);
    if (s.back() == '.') s.pop_back();
    for (char& c : s) {
      if (c == '.') c = 'p';
      if (c == '-') c = 'm';
    }
    return s;
  };
  const SweepPoint& p = std::get<0>(info.param);
  return fmt::format("r{}_theta{}_s{}_d{}_{}", clean(p.ratio), clean(p.theta_deg), clean(p.suction),
                     clean(p.gap_fraction), to_string(std::get<1>(info.param)));
}

SolverOptions with_integrator(Integrator integrator) {
  SolverOptions options;
  options.integrator = integrator;
  return options;
}

// Every identity must hold for both integrators at their default tolerances.
class SolverSweep : public testing::TestWithParam<SweepParam> {
 protected:
  SolverSweep() : solver_(with_integrator(std::get<1>(GetParam()))) {}
  BridgeResult solve_point() {
    const SweepPoint& p = std::get<0>(GetParam());
    params_ = {p.ratio, degrees(p.theta_deg), p.suction};
    const Rupture fold = solver_.rupture(params_);
    EXPECT_EQ(fold.status, Status::kOk) << fold.reason;
    gap_ = p.gap_fraction >= 0 ? p.gap_fraction * fold.gap : p.gap_fraction / 10.0;
    return solver_.solve(params_, gap_, fold);
  }
  BridgeSolver solver_;
  BridgeParams params_;
  double gap_ = 0;
};

// The first integral F = 2π y cos φ + π s y² is constant along an exact profile;
// its drift measures the integration error of the state itself.
TEST_P(SolverSweep, ForceFirstIntegralDoesNotDrift) {
  const BridgeResult result = solve_point();
  ASSERT_EQ(result.status, Status::kOk) << result.reason;
  EXPECT_LE(result.stats.force_drift, 1e-9);
}

// u_c (μ_Vw + μ_Ssw) + γ (μ_Snw + μ_Γ) = F L e1⊗e1 (physics.md §2). With an
// overlap the physical volume adds the lens V_lens, which the identity (written
// with whole caps) does not see: the residual is then exactly s·V_lens·δ.
TEST_P(SolverSweep, MuUnsatIdentityHolds) {
  const BridgeResult result = solve_point();
  ASSERT_EQ(result.status, Status::kOk) << result.reason;
  const IdentityResidual residual = identity_residual(params_, gap_, result.quantities);
  EXPECT_LE(std::abs(residual.axial), 1e-8);
  EXPECT_LE(std::abs(residual.transverse), 1e-8);
}

// The force seen from sphere 2 (first integral at the far contact line) equals
// the force at sphere 1: an end-to-end check of δ2 and of the root location.
TEST_P(SolverSweep, ForceAtBothContactLinesAgrees) {
  const BridgeResult result = solve_point();
  ASSERT_EQ(result.status, Status::kOk) << result.reason;
  const auto& q = result.quantities;
  const double r = params_.ratio;
  const double y2 = r * std::sin(q.delta2);
  const double force2 =
      2.0 * pi * y2 * std::sin(q.delta2 + params_.theta) + pi * params_.suction * y2 * y2;
  EXPECT_NEAR(force2 / q.force, 1.0, 1e-9);
}

TEST_P(SolverSweep, QuantitiesArePhysical) {
  const BridgeResult result = solve_point();
  ASSERT_EQ(result.status, Status::kOk) << result.reason;
  const auto& q = result.quantities;
  for (const auto& info : tables::kQuantities) {
    EXPECT_TRUE(std::isfinite(q.*info.member)) << info.name;
  }
  EXPECT_GT(q.force, 0.0);
  EXPECT_GT(q.volume, 0.0);
  EXPECT_GT(q.area_nw, 0.0);
  EXPECT_GT(q.neck_radius, 0.0);
  EXPECT_LE(q.neck_radius, std::sin(q.delta1) * (1 + 1e-12));
  EXPECT_GE(q.rupture_gap, gap_);
}

const SweepPoint kSweep[] = {
    SweepPoint{1, 0, 0, 0.5},      SweepPoint{1, 0, 1, 0.0},    SweepPoint{1, 0, 1, 0.99},
    SweepPoint{1, 30, 10, 0.3},    SweepPoint{1, 0, 1, -0.1},   SweepPoint{2, 10, 1, 0.7},
    SweepPoint{3, 40, 100, 0.5},   SweepPoint{5, 0, 0.01, 0.2}, SweepPoint{10, 80, 1, 0.9},
    SweepPoint{30, 20, 1000, 0.5}, SweepPoint{100, 0, 1, 0.5},  SweepPoint{100, 60, 10000, 0.999},
    SweepPoint{2, 10, 25, -0.05},  SweepPoint{1, 10, 1e4, 0.0}, SweepPoint{1, 0, -0.5, 0.5},
    SweepPoint{3, 20, -0.3, 0.3}};

INSTANTIATE_TEST_SUITE_P(Grid, SolverSweep,
                         testing::Combine(testing::ValuesIn(kSweep),
                                          testing::Values(Integrator::kDop853,
                                                          Integrator::kCvodes)),
                         sweep_name);

// DOP853 (the default) against CVODES at a tenfold tighter tolerance, an
// independent method: bench --accuracy-points 300 measures ≤ 6e-12 in force
// and δ1 and ≤ 5e-13 in d_rupt, so 1e-10 leaves room without hiding a bug (a
// misplaced end or a wrong quadrature is off by far more). Volume gets 1e-9:
// in overlaps it is a small difference of the revolution volume and the caps.
class IntegratorAgreement : public testing::TestWithParam<SweepPoint> {};

TEST_P(IntegratorAgreement, Dop853MatchesTightCvodes) {
  SolverOptions reference_options = with_integrator(Integrator::kCvodes);
  reference_options.rel_tol = 1e-13;
  reference_options.abs_tol = 1e-15;
  BridgeSolver reference(reference_options);
  BridgeSolver fast;
  ASSERT_EQ(fast.options().integrator, Integrator::kDop853);
  const SweepPoint& p = GetParam();
  const BridgeParams params{p.ratio, degrees(p.theta_deg), p.suction};
  const Rupture fold = reference.rupture(params);
  ASSERT_EQ(fold.status, Status::kOk) << fold.reason;
  const double gap = p.gap_fraction >= 0 ? p.gap_fraction * fold.gap : p.gap_fraction / 10.0;
  const BridgeResult exact = reference.solve(params, gap, fold);
  const BridgeResult result = fast.solve(params, gap);
  ASSERT_EQ(exact.status, Status::kOk) << exact.reason;
  ASSERT_EQ(result.status, Status::kOk) << result.reason;
  auto rel = [](double a, double b) { return std::abs(a - b) / std::abs(b); };
  const auto& q = result.quantities;
  const auto& e = exact.quantities;
  EXPECT_LE(rel(q.rupture_gap, e.rupture_gap), 1e-10);
  EXPECT_LE(rel(q.delta1, e.delta1), 1e-10);
  EXPECT_LE(rel(q.delta2, e.delta2), 1e-10);
  EXPECT_LE(rel(q.force, e.force), 1e-10);
  EXPECT_LE(rel(q.volume, e.volume), 1e-9);
  EXPECT_LE(rel(q.area_nw, e.area_nw), 1e-9);
  EXPECT_LE(rel(q.mu_snw_axial, e.mu_snw_axial), 1e-9);
  // Far fewer steps, or the fast path is not doing its job.
  EXPECT_LT(result.stats.steps, exact.stats.steps);
}

std::string point_name(const testing::TestParamInfo<SweepPoint>& info) {
  return sweep_name({SweepParam{info.param, Integrator::kDop853}, info.index});
}

INSTANTIATE_TEST_SUITE_P(Grid, IntegratorAgreement, testing::ValuesIn(kSweep), point_name);

TEST(BridgeSolver, EqualSpheresAreSymmetric) {
  BridgeSolver solver;
  for (double theta : {0.0, 0.4, 1.2}) {
    const BridgeResult result = solver.solve({1.0, theta, 3.0}, 0.01);
    ASSERT_EQ(result.status, Status::kOk) << result.reason;
    EXPECT_NEAR(result.quantities.delta1, result.quantities.delta2,
                1e-9 * result.quantities.delta1);
    EXPECT_NEAR(result.quantities.area_sw1, result.quantities.area_sw2,
                1e-8 * result.quantities.area_sw1);
  }
}

// Physical lengths scale with R1 and forces with γ R1: two pairs that differ
// only by a length scale λ give the same dimensionless solution, so their
// physical force, volume and area scale as λ, λ³, λ².
TEST(BridgeSolver, ScaleInvariance) {
  BridgeSolver solver;
  const double gamma = 0.073;  // N/m
  const double theta = degrees(10);
  auto physical = [&](double r1, double r2, double gap, double suction_pa) {
    const BridgeParams params{r2 / r1, theta, suction_pa * r1 / gamma};
    const BridgeResult result = solver.solve(params, gap / r1);
    EXPECT_EQ(result.status, Status::kOk) << result.reason;
    return std::array{result.quantities.force * gamma * r1, result.quantities.volume * r1 * r1 * r1,
                      result.quantities.area_nw * r1 * r1};
  };
  const double lambda = 3.7;
  const auto small = physical(10e-6, 12e-6, 0.3e-6, 25e3);
  const auto large = physical(lambda * 10e-6, lambda * 12e-6, lambda * 0.3e-6, 25e3 / lambda);
  EXPECT_NEAR(large[0] / small[0], lambda, 1e-9 * lambda);
  EXPECT_NEAR(large[1] / small[1], lambda * lambda * lambda, 1e-9 * lambda * lambda * lambda);
  EXPECT_NEAR(large[2] / small[2], lambda * lambda, 1e-9 * lambda * lambda);
}

// Nothing special happens at contact: the stable branch passes smoothly into
// a small overlap, so quantities at ±ε differ by O(ε).
TEST(BridgeSolver, ContinuousAcrossContact) {
  BridgeSolver solver;
  const BridgeParams params{2.0, degrees(10), 20.0};
  const Rupture fold = solver.rupture(params);
  const double eps = 1e-7;
  const BridgeResult below = solver.solve(params, -eps, fold);
  const BridgeResult at = solver.solve(params, 0.0, fold);
  const BridgeResult above = solver.solve(params, eps, fold);
  ASSERT_EQ(below.status, Status::kOk) << below.reason;
  ASSERT_EQ(above.status, Status::kOk) << above.reason;
  for (const auto& info : tables::kQuantities) {
    const double a = below.quantities.*info.member;
    const double b = at.quantities.*info.member;
    const double c = above.quantities.*info.member;
    const double scale = std::max(std::abs(b), 1e-3);
    EXPECT_LE(std::abs(a - b) / scale, 1e-4) << info.name;
    EXPECT_LE(std::abs(c - b) / scale, 1e-4) << info.name;
    // Centred second difference is tiny when the function is smooth through 0.
    EXPECT_LE(std::abs(a - 2 * b + c) / scale, 1e-6) << info.name;
  }
}

// The fold is where d'(δ1) = 0; d_rupt must not depend on the tolerance beyond 1e-9.
TEST(BridgeSolver, RuptureGapIsTheFoldToSolverPrecision) {
  // The reference is the other integrator at a tighter tolerance; bench
  // --accuracy-points 300 measures ≤ 5e-13, so 1e-11 catches a fold that the
  // search stopped short of (a missed d' = 0 is off by d'^2/(2|d''|) ≫ 1e-11).
  SolverOptions tight = with_integrator(Integrator::kCvodes);
  tight.rel_tol = 1e-13;
  tight.abs_tol = 1e-15;
  BridgeSolver solver;
  BridgeSolver reference(tight);
  for (const BridgeParams& params : {BridgeParams{1, 0, 1}, BridgeParams{7, degrees(35), 300},
                                     BridgeParams{100, degrees(80), 0.001}}) {
    const Rupture fold = solver.rupture(params);
    const Rupture exact = reference.rupture(params);
    ASSERT_EQ(fold.status, Status::kOk) << fold.reason;
    EXPECT_NEAR(fold.gap, exact.gap, 1e-11 * exact.gap);
    // Either side of the fold the family lies below d_rupt.
    for (double offset : {-1e-3, 1e-3}) {
      const Profile side = solver.integrate_profile(params, fold.delta1 * (1 + offset));
      ASSERT_EQ(side.status, Status::kOk) << side.reason;
      EXPECT_LT(side.gap, fold.gap);
    }
    const Profile at = solver.integrate_profile(params, fold.delta1, true);
    EXPECT_LT(std::abs(at.dgap_ddelta1), 1e-6);
  }
}

TEST(BridgeSolver, BeyondRuptureIsNoBridgeNotAnError) {
  BridgeSolver solver;
  const BridgeParams params{3, degrees(20), 5};
  const Rupture fold = solver.rupture(params);
  const BridgeResult inside = solver.solve(params, fold.gap * (1 - 1e-6), fold);
  EXPECT_EQ(inside.status, Status::kOk) << inside.reason;
  const BridgeResult outside = solver.solve(params, fold.gap * (1 + 1e-9), fold);
  EXPECT_EQ(outside.status, Status::kNoBridge);
  EXPECT_DOUBLE_EQ(outside.quantities.rupture_gap, fold.gap);
}

// Right below rupture d'(δ1) → 0 and the searches are at their most fragile:
// the δ1 returned must give the requested gap to the solver's own precision
// (its profile re-integrated), on the stable branch. A δ1 chosen by a looser
// search would miss by (δ1 error)² |d''|/2, far above 1e-13.
TEST(BridgeSolver, SolvesToTheGapRightUpToRupture) {
  BridgeSolver solver;
  for (const BridgeParams& params : {BridgeParams{3, degrees(20), 5}, BridgeParams{1, 0, 0},
                                     BridgeParams{20, degrees(60), 3000}}) {
    const Rupture fold = solver.rupture(params);
    ASSERT_EQ(fold.status, Status::kOk) << fold.reason;
    for (double below : {1e-3, 1e-6, 1e-9}) {
      const double gap = fold.gap * (1 - below);
      const BridgeResult result = solver.solve(params, gap, fold);
      ASSERT_EQ(result.status, Status::kOk) << result.reason << " at 1 - " << below;
      EXPECT_GE(result.quantities.delta1, fold.delta1);
      const Profile check = solver.integrate_profile(params, result.quantities.delta1);
      EXPECT_NEAR(check.gap, gap, 1e-13 * (1 + gap)) << "at 1 - " << below;
      EXPECT_LE(result.stats.force_drift, 1e-11);  // a full-tolerance profile
    }
  }
}

// The stable branch has the larger δ1 and the larger volume (physics.md §1).
TEST(BridgeSolver, PicksTheStableBranch) {
  BridgeSolver solver;
  const BridgeParams params{1.5, degrees(10), 2};
  const Rupture fold = solver.rupture(params);
  const BridgeResult stable = solver.solve(params, 0.5 * fold.gap, fold);
  ASSERT_EQ(stable.status, Status::kOk);
  EXPECT_GT(stable.quantities.delta1, fold.delta1);
  // The unstable partner at the same gap, found by bisection below the fold.
  double lo = 1e-4;
  double hi = fold.delta1;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (solver.integrate_profile(params, mid).gap < 0.5 * fold.gap ? lo : hi) = mid;
  }
  const Profile unstable = solver.integrate_profile(params, 0.5 * (lo + hi));
  EXPECT_NEAR(unstable.gap, 0.5 * fold.gap, 1e-8);
  EXPECT_LT(unstable.quantities.volume, stable.quantities.volume);
}

// physics.md §4: rupture gaps at s → 0, θ = 0 in units of R2, quoted to 4 digits
// (Yade's generator uses a small positive suction: allow 2e-3 relative).
TEST(PublishedNumbers, RuptureGapAtVanishingSuction) {
  BridgeSolver solver;
  for (auto [ratio, expected] : {std::pair{1.0, 0.3995}, {2.0, 0.2772}, {5.0, 0.1615}}) {
    const Rupture fold = solver.rupture({ratio, 0.0, 0.0});
    ASSERT_EQ(fold.status, Status::kOk) << fold.reason;
    EXPECT_NEAR(fold.gap / ratio, expected, 2e-3 * expected) << "r = " << ratio;
  }
}

// physics.md §4: Yade's regression, interpolated from a table (trust 1e-3).
TEST(PublishedNumbers, YadeEqualSpheresRegression) {
  BridgeSolver solver;
  const BridgeResult result = solver.solve({1.0, 0.0, 1.0}, 0.1);
  ASSERT_EQ(result.status, Status::kOk) << result.reason;
  EXPECT_NEAR(result.quantities.volume, 0.22318, 1e-3 * 0.22318);
  EXPECT_NEAR(result.quantities.force, 3.97628, 1e-3 * 3.97628);
}

// The neck radius is the exact root of the first integral at φ = 0 (§4).
TEST(BridgeSolver, NeckRadiusSatisfiesFirstIntegral) {
  BridgeSolver solver;
  for (double s : {0.0, 2.0, 500.0}) {
    const BridgeResult result = solver.solve({2.0, 0.1, s}, 0.0);
    ASSERT_EQ(result.status, Status::kOk);
    const double y0 = result.quantities.neck_radius;
    EXPECT_NEAR(2 * pi * y0 + pi * s * y0 * y0, result.quantities.force,
                1e-12 * result.quantities.force);
  }
}

TEST(BridgeSolver, DeepOverlapReportsFillingAngleLimit) {
  BridgeSolver solver;
  // θ = 80° on equal spheres: the family ends at δ1 = 10°, inside the 12.8°
  // intersection circle of a 0.05 overlap.
  const BridgeResult result = solver.solve({1.0, degrees(80), 0.0}, -0.05);
  EXPECT_EQ(result.status, Status::kFillingAngleLimit);
  EXPECT_FALSE(result.reason.empty());
}

struct BadInput {
  const char* name;
  BridgeParams params;
  double gap;
  std::string parameter;
};

void PrintTo(const BadInput& c, std::ostream* os) {
  *os << c.name;
}

class BadInputTest : public testing::TestWithParam<BadInput> {};

TEST_P(BadInputTest, ThrowsNamingTheParameter) {
  BridgeSolver solver;
  EXPECT_THAT([&] { solver.solve(GetParam().params, GetParam().gap); },
              ThrowsMessage<std::invalid_argument>(
                  AllOf(HasSubstr(GetParam().parameter), HasSubstr("allowed range"))));
}

INSTANTIATE_TEST_SUITE_P(
    Validation, BadInputTest,
    testing::Values(BadInput{"RatioBelowOne", {0.5, 0, 1}, 0.0, "ratio"},
                    BadInput{"ThetaAbove80Degrees", {1, degrees(85), 1}, 0.0, "theta"},
                    BadInput{"SuctionBelowMinus10", {1, 0, -20}, 0.0, "suction"},
                    BadInput{"SuctionNan", {1, 0, NAN}, 0.0, "suction"},
                    BadInput{"GapBelowMinusATenth", {1, 0, 1}, -0.5, "gap"},
                    BadInput{"GapNan", {1, 0, 1}, NAN, "gap"}),
    [](const testing::TestParamInfo<BadInput>& param_info) {
      return std::string(param_info.param.name);
    });

// The ranges are BridgeParams' constants, the same for validate(), validate_imposed_suction()
// and the branch-free in_imposed_range(): each limit is accepted, the next double beyond it
// refused.
struct RangeLimit {
  const char* name;
  BridgeParams params;
  bool valid;    // validate() accepts it
  bool imposed;  // validate_imposed_suction() and in_imposed_range() accept it
};

void PrintTo(const RangeLimit& c, std::ostream* os) {
  *os << c.name;
}

class RangeLimitTest : public testing::TestWithParam<RangeLimit> {};

TEST_P(RangeLimitTest, EveryCheckDrawsTheLimitAtTheConstant) {
  const RangeLimit& c = GetParam();
  if (c.valid) {
    EXPECT_NO_THROW(c.params.validate());
  } else {
    EXPECT_THROW(c.params.validate(), std::invalid_argument);
  }
  EXPECT_EQ(c.params.in_imposed_range(), c.imposed);
  if (c.imposed) {
    EXPECT_NO_THROW(c.params.validate_imposed_suction());
  } else {
    EXPECT_THROW(c.params.validate_imposed_suction(), std::invalid_argument);
  }
}

constexpr double kUp = std::numeric_limits<double>::infinity();
using P = BridgeParams;
INSTANTIATE_TEST_SUITE_P(
    Limits, RangeLimitTest,
    testing::Values(
        RangeLimit{"RatioMax", {P::kRatioMax, 0.1, 1.0}, true, true},
        RangeLimit{"AboveRatioMax", {std::nextafter(P::kRatioMax, kUp), 0.1, 1.0}, false, false},
        RangeLimit{"ThetaMax", {1.0, P::kThetaMax, 1.0}, true, true},
        // validate() allows 1e-12 rad of rounding above the maximum.
        RangeLimit{"AboveThetaMax", {1.0, P::kThetaMax + 2e-12, 1.0}, false, false},
        RangeLimit{"SuctionMax", {1.0, 0.1, P::kSuctionMax}, true, true},
        RangeLimit{
            "AboveSuctionMax", {1.0, 0.1, std::nextafter(P::kSuctionMax, kUp)}, false, false},
        RangeLimit{"ImposedSuctionMin", {1.0, 0.1, P::kImposedSuctionMin}, true, true},
        RangeLimit{"BelowImposedSuctionMin",
                   {1.0, 0.1, std::nextafter(P::kImposedSuctionMin, -kUp)},
                   true,
                   false},
        RangeLimit{"SuctionMin", {1.0, 0.1, P::kSuctionMin}, true, false},
        RangeLimit{
            "BelowSuctionMin", {1.0, 0.1, std::nextafter(P::kSuctionMin, -kUp)}, false, false}),
    [](const testing::TestParamInfo<RangeLimit>& param_info) {
      return std::string(param_info.param.name);
    });

// The message shows the value as given (shortest round trip), not as %f would: 0.9999999999
// is not "1.000000", and 1e300 is not 300 digits.
TEST(BridgeParams, ErrorShowsTheRejectedValueAsGiven) {
  for (const auto& [ratio, text] : {std::pair{0.9999999999, "ratio = 0.9999999999 is outside"},
                                    std::pair{1e300, "ratio = 1e+300 is outside"}}) {
    const BridgeParams params{ratio, 0.0, 1.0};
    EXPECT_THAT([&params] { params.validate(); },
                ThrowsMessage<std::invalid_argument>(HasSubstr(text)));
  }
}

// The imposed-suction model (solve_batch, family; the Python binding calls these) starts at
// s = 0; the profiles and the solve at a known fold keep s down to -10 (references).
TEST(ImposedSuction, BatchPointsAndFamiliesRefuseNegativeSuction) {
  const auto in_range = ThrowsMessage<std::invalid_argument>(
      HasSubstr("suction = -2 is outside the allowed range [0, 1e5]"));
  const BatchPoint point{{1.0, degrees(10), -2.0}, 0.01};
  EXPECT_THAT([&point] { point.validate(); }, in_range);
  BridgeSolver solver;
  EXPECT_THAT([&] { solver.family(point.params, 3); }, in_range);
  EXPECT_NO_THROW((BatchPoint{{1.0, degrees(10), 0.0}, 0.01}.validate()));
}

TEST(ImposedSuction, ProfilesAndSolvesAtAFoldTakeNegativeSuction) {
  BridgeSolver solver;
  const BridgeParams params{1.0, 0.0, -0.5};
  const Rupture fold = solver.rupture(params);
  ASSERT_EQ(fold.status, Status::kOk) << fold.reason;
  EXPECT_EQ(solver.solve(params, 0.5 * fold.gap, fold).status, Status::kOk);
}

TEST(SolverOptions, RejectsBadTolerances) {
  SolverOptions options;
  options.rel_tol = 0.0;
  EXPECT_THROW(BridgeSolver{options}, std::invalid_argument);
  options = {};
  options.max_order = 13;
  EXPECT_THROW(BridgeSolver{options}, std::invalid_argument);
}

}  // namespace
}  // namespace bridge
