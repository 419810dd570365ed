// Tests of the analytical references (bridgegen/analytic.hpp) against facts that
// do not come from the code under test: the Laplace-Young equation itself, the
// first integral, independent quadratures, published numbers (physics.md §4) and
// the exact catenoid. Tolerances are relative unless stated and justified inline.

#include "bridgegen/analytic.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace bridge::analytic {
namespace {

using testing::HasSubstr;
using testing::ThrowsMessage;

using std::numbers::pi;
constexpr double kDeg = pi / 180.0;

// ----- independent numerics ------------------------------------------------------

double simpson_step(const std::function<double(double)>& f, double a, double b, double fa,
                    double fm, double fb, double whole, double tol, int depth) {
  const double m = 0.5 * (a + b);
  const double lm = 0.5 * (a + m);
  const double rm = 0.5 * (m + b);
  const double flm = f(lm);
  const double frm = f(rm);
  const double left = (m - a) / 6.0 * (fa + 4.0 * flm + fm);
  const double right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
  if (depth <= 0 || std::abs(left + right - whole) <= 15.0 * tol) {
    return left + right + (left + right - whole) / 15.0;
  }
  return simpson_step(f, a, m, fa, flm, fm, left, 0.5 * tol, depth - 1) +
         simpson_step(f, m, b, fm, frm, fb, right, 0.5 * tol, depth - 1);
}

/// Adaptive Simpson quadrature (Richardson-corrected), absolute tolerance `tol`.
double integrate(const std::function<double(double)>& f, double a, double b, double tol) {
  if (b <= a) return 0.0;
  const double fa = f(a);
  const double fb = f(b);
  const double fm = f(0.5 * (a + b));
  const double whole = (b - a) / 6.0 * (fa + 4.0 * fm + fb);
  return simpson_step(f, a, b, fa, fm, fb, whole, tol, 40);
}

/// Solid volume inside the slab [x1, x2] by quadrature of the cross-section of the
/// union of the spheres, π max(1 − x², r² − (x − L)², 0), split at the kinks.
double solid_volume_by_quadrature(double ratio, double gap, double x1, double x2) {
  const double length = 1.0 + ratio + gap;
  const auto section = [&](double x) {
    const double s1 = 1.0 - x * x;
    const double s2 = ratio * ratio - (x - length) * (x - length);
    return pi * std::max({s1, s2, 0.0});
  };
  std::vector<double> cuts{x1, x2, 1.0, length - ratio,
                           (length * length + 1.0 - ratio * ratio) / (2.0 * length)};
  std::sort(cuts.begin(), cuts.end());
  double total = 0.0;
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    const double a = std::clamp(cuts[i], x1, x2);
    const double b = std::clamp(cuts[i + 1], x1, x2);
    total += integrate(section, a, b, 1e-14);
  }
  return total;
}

// ----- catenoid ----------------------------------------------------------------------

struct CatenoidCase {
  const char* name;
  double theta_deg;
  double delta1;
};

class CatenoidTest : public testing::TestWithParam<CatenoidCase> {
 protected:
  CatenoidBridge bridge() const {
    const auto& p = GetParam();
    return catenoid_from_filling_angle(p.theta_deg * kDeg, p.delta1);
  }
};

// Central differences of y(x) with step h. Truncation error of y'' is
// h² y''''/12 = (h/a)²/12 relative for a catenary; h = 1e-3 a gives ~1e-7, and
// rounding (~eps (a/h)²) stays below 1e-9.
struct Derivatives {
  double y, dy, d2y;
};
Derivatives differentiate(const CatenoidBridge& b, double x) {
  const double h = 1e-3 * b.neck_radius;
  const double ym = catenoid_profile(b, x - h);
  const double y0 = catenoid_profile(b, x);
  const double yp = catenoid_profile(b, x + h);
  return {y0, (yp - ym) / (2.0 * h), (yp - 2.0 * y0 + ym) / (h * h)};
}

TEST_P(CatenoidTest, SolvesLaplaceYoungWithZeroSuction) {
  // At s = 0 the Laplace-Young equation is zero mean curvature, y'' y = 1 + y'².
  const CatenoidBridge b = bridge();
  ASSERT_TRUE(b.ok) << b.reason;
  const double x1 = std::cos(b.delta1);
  const double x2 = 2.0 + b.gap - x1;
  for (int i = 0; i <= 10; ++i) {
    const double x = x1 + (x2 - x1) * i / 10.0;
    const Derivatives d = differentiate(b, x);
    const double lhs = d.d2y * d.y;
    const double rhs = 1.0 + d.dy * d.dy;
    EXPECT_NEAR(lhs / rhs, 1.0, 1e-6) << "x = " << x;
  }
}

TEST_P(CatenoidTest, MeetsBothSpheresAtTheContactAngle) {
  // The profile must pass through (cos δ1, sin δ1) with tangent angle δ1 + θ − π/2 and,
  // using the returned gap, through the mirror point on sphere 2 with the mirror angle.
  // This checks the gap formula, not only the catenary.
  const CatenoidBridge b = bridge();
  ASSERT_TRUE(b.ok) << b.reason;
  const double theta = GetParam().theta_deg * kDeg;
  const double phi0 = b.delta1 + theta - 0.5 * pi;
  const double length = 2.0 + b.gap;
  const double x1 = std::cos(b.delta1);
  const double x2 = length - x1;
  EXPECT_NEAR(catenoid_profile(b, x1), std::sin(b.delta1), 1e-13);
  EXPECT_NEAR(catenoid_profile(b, x2), std::sin(b.delta1), 1e-12);
  // FD slope error (h/a)²/6 · tan ≈ 1e-7; compare angles.
  EXPECT_NEAR(std::atan(differentiate(b, x1).dy), phi0, 1e-6);
  EXPECT_NEAR(std::atan(differentiate(b, x2).dy), -phi0, 1e-6);
  EXPECT_NEAR(b.neck_x, 0.5 * length, 1e-14);
}

TEST_P(CatenoidTest, ForceIsTheFirstIntegralAtTheContactLine) {
  // F = 2π y cos φ at s = 0 (physics.md §1), with cos φ from the FD slope and, in
  // closed form at sphere 1, cos φ0 = sin(δ1 + θ).
  const CatenoidBridge b = bridge();
  ASSERT_TRUE(b.ok) << b.reason;
  const double theta = GetParam().theta_deg * kDeg;
  const Derivatives d = differentiate(b, std::cos(b.delta1));
  const double fd_force = 2.0 * pi * d.y / std::sqrt(1.0 + d.dy * d.dy);
  EXPECT_NEAR(b.force / fd_force, 1.0, 1e-6);
  const double closed = 2.0 * pi * std::sin(b.delta1) * std::sin(b.delta1 + theta);
  EXPECT_NEAR(b.force / closed, 1.0, 1e-14);
  // physics.md §4: at s = 0 the neck radius is F/(2π).
  EXPECT_NEAR(b.neck_radius, b.force / (2.0 * pi), 1e-15);
}

TEST_P(CatenoidTest, VolumeMatchesQuadrature) {
  // ∫π y² dx between the contact planes minus the solid in the slab, both by
  // adaptive quadrature (1e-14-1e-15 absolute per piece). In the overlap cases the
  // liquid is a small difference of the two (down to 1e-3 of them), hence 1e-11.
  const CatenoidBridge b = bridge();
  ASSERT_TRUE(b.ok) << b.reason;
  const double x1 = std::cos(b.delta1);
  const double x2 = 2.0 + b.gap - x1;
  const double profile =
      integrate([&](double x) { return pi * std::pow(catenoid_profile(b, x), 2); }, x1, x2, 1e-15);
  const double expected = profile - solid_volume_by_quadrature(1.0, b.gap, x1, x2);
  EXPECT_NEAR(b.volume / expected, 1.0, 1e-11) << "volume " << b.volume << " gap " << b.gap;
  EXPECT_GT(b.volume, 0.0);
}

INSTANTIATE_TEST_SUITE_P(Analytic, CatenoidTest,
                         testing::Values(CatenoidCase{"theta0_small", 0.0, 0.2},
                                         CatenoidCase{"theta0_fold", 0.0, 0.6},
                                         CatenoidCase{"theta0_large", 0.0, 1.2},
                                         CatenoidCase{"theta0_overlap", 0.0, 1.5},
                                         CatenoidCase{"theta30_mid", 30.0, 0.5},
                                         CatenoidCase{"theta30_overlap", 30.0, 1.0},
                                         CatenoidCase{"theta80_small", 80.0, 0.05},
                                         CatenoidCase{"theta80_overlap", 80.0, 0.17}),
                         [](const testing::TestParamInfo<CatenoidCase>& p) {
                           return std::string(p.param.name);
                         });

TEST(CatenoidOverlap, OverlapCasesReallyOverlap) {
  // The *_overlap cases above exist to exercise the lens term: make sure they do.
  EXPECT_LT(catenoid_from_filling_angle(0.0, 1.5).gap, 0.0);
  EXPECT_LT(catenoid_from_filling_angle(30.0 * kDeg, 1.0).gap, 0.0);
  EXPECT_LT(catenoid_from_filling_angle(80.0 * kDeg, 0.17).gap, 0.0);
}

TEST(CatenoidOverlap, NoNeckBeyondHalfPiMinusTheta) {
  const CatenoidBridge b = catenoid_from_filling_angle(30.0 * kDeg, 1.1);
  EXPECT_FALSE(b.ok);
  EXPECT_FALSE(b.reason.empty());
}

class CatenoidFoldTest : public testing::TestWithParam<double> {};

TEST_P(CatenoidFoldTest, DerivativeMatchesFiniteDifferences) {
  // d'(δ1) in closed form against a central difference of d(δ1): error ~h² d'''/6,
  // with h = 1e-5 about 1e-10 absolute (rounding eps/h ~ 1e-11).
  const double theta = GetParam() * kDeg;
  const double end = 0.5 * pi - theta;
  for (double f : {0.1, 0.3, 0.5, 0.7, 0.9}) {
    const double delta = f * end;
    const double h = 1e-5;
    const double fd = (catenoid_gap(theta, delta + h) - catenoid_gap(theta, delta - h)) / (2 * h);
    EXPECT_NEAR(catenoid_gap_derivative(theta, delta), fd, 1e-8) << "delta1 = " << delta;
  }
}

TEST_P(CatenoidFoldTest, FoldIsTheUniqueMaximumOfTheGap) {
  const double theta = GetParam() * kDeg;
  const CatenoidRupture rupture = catenoid_rupture(theta);
  ASSERT_TRUE(rupture.ok) << rupture.reason;
  // Dense sampling: the largest sampled gap is next to the fold and below it.
  const double end = 0.5 * pi - theta;
  const int n = 4000;
  double best_gap = -1e300;
  double best_delta = 0.0;
  for (int i = 1; i <= n; ++i) {
    const double delta = end * i / n;
    const double g = catenoid_gap(theta, delta);
    if (g > best_gap) {
      best_gap = g;
      best_delta = delta;
    }
  }
  EXPECT_NEAR(best_delta, rupture.delta1, end / n);
  EXPECT_LE(best_gap, rupture.gap + 1e-15);
  // Quadratic maximum: d(δ_f ± ε) below d_rupt by ~|d''| ε²/2 > 0.
  EXPECT_LT(catenoid_gap(theta, rupture.delta1 - 1e-3), rupture.gap);
  EXPECT_LT(catenoid_gap(theta, rupture.delta1 + 1e-3), rupture.gap);
  EXPECT_NEAR(catenoid_gap_derivative(theta, rupture.delta1), 0.0, 1e-12);
}

TEST_P(CatenoidFoldTest, AtGapReturnsTheLargerFillingAngle) {
  const double theta = GetParam() * kDeg;
  const CatenoidRupture rupture = catenoid_rupture(theta);
  ASSERT_TRUE(rupture.ok);
  // Stable side: the round trip recovers δ1. d' ≠ 0 there, so δ1 is as accurate as d.
  for (double f : {1.1, 1.3, 1.6}) {
    const double delta = std::min(f * rupture.delta1, 0.999 * (0.5 * pi - theta));
    const CatenoidBridge from_delta = catenoid_from_filling_angle(theta, delta);
    const CatenoidBridge at_gap = catenoid_at_gap(theta, from_delta.gap);
    ASSERT_TRUE(at_gap.ok) << at_gap.reason;
    EXPECT_NEAR(at_gap.delta1, delta, 1e-10);
    EXPECT_NEAR(at_gap.gap, from_delta.gap, 1e-14);
  }
  // Unstable side: the same gap maps to the other root, with larger δ1 and volume.
  const CatenoidBridge small = catenoid_from_filling_angle(theta, 0.6 * rupture.delta1);
  const CatenoidBridge stable = catenoid_at_gap(theta, small.gap);
  ASSERT_TRUE(stable.ok) << stable.reason;
  EXPECT_GT(stable.delta1, rupture.delta1);
  EXPECT_GT(stable.volume, small.volume);
  EXPECT_NEAR(stable.gap, small.gap, 1e-12);
  // Beyond the fold: no bridge.
  EXPECT_FALSE(catenoid_at_gap(theta, rupture.gap * (1.0 + 1e-9)).ok);
}

INSTANTIATE_TEST_SUITE_P(Analytic, CatenoidFoldTest, testing::Values(0.0, 10.0, 30.0, 50.0, 80.0),
                         [](const testing::TestParamInfo<double>& p) {
                           return "theta" + std::to_string(static_cast<int>(p.param));
                         });

TEST(CatenoidRupture, AgreesWithYadeRuptureGapAtZeroSuction) {
  // physics.md §4: r = 1, θ = 0, s → 0: d_rupt = 0.3995 R2 (= R1 here), from Yade's
  // capillary-file generator. The exact fold is 0.399357; the quoted value has four
  // digits from a table at small but finite s, so 1e-3 relative is the fair bound
  // (the difference found is 3.6e-4).
  const CatenoidRupture rupture = catenoid_rupture(0.0);
  ASSERT_TRUE(rupture.ok) << rupture.reason;
  EXPECT_NEAR(rupture.gap / 0.3995, 1.0, 1e-3);
}

TEST(CatenoidInputs, InvalidArgumentsNameTheParameter) {
  const auto names = [](const char* parameter) {
    return ThrowsMessage<std::invalid_argument>(HasSubstr(parameter));
  };
  EXPECT_THAT([] { catenoid_from_filling_angle(81.0 * kDeg, 0.1); }, names("theta"));
  EXPECT_THAT([] { catenoid_from_filling_angle(-0.1, 0.1); }, names("theta"));
  EXPECT_THAT([] { catenoid_from_filling_angle(0.0, 0.0); }, names("delta1"));
  EXPECT_THAT([] { catenoid_at_gap(0.0, -2.0); }, names("gap"));
  EXPECT_THAT([] { catenoid_at_gap(0.0, std::nan("")); }, names("gap"));
  EXPECT_NO_THROW(catenoid_rupture(80.0 * kDeg));
}

// ----- toroidal --------------------------------------------------------------------------

struct ToroidalCase {
  const char* name;
  double ratio;
  double theta_deg;
  double gap;
  double delta1;
};

std::string case_name(const testing::TestParamInfo<ToroidalCase>& info) {
  return info.param.name;
}

// Chosen to reach every gorge rule: neck (most), rising concave arc without a
// horizontal tangent (endpoint 1), barrel (bulge), convex arc ending nearer φ = 0
// at sphere 2 (endpoint 2); one overlap to exercise the lens.
constexpr std::array<ToroidalCase, 9> kToroidalCases{{
    {"r1_theta0_contact", 1.0, 0.0, 0.0, 0.3},
    {"r1_theta20_gap", 1.0, 20.0, 0.1, 0.6},
    {"r1p5_theta10_gap", 1.5, 10.0, 0.05, 0.4},
    {"r3_theta0_overlap", 3.0, 0.0, -0.02, 0.5},
    {"r3_theta40_gap", 3.0, 40.0, 0.2, 0.9},
    {"r10_theta20_rising", 10.0, 20.0, 0.05, 1.3},
    {"r100_theta60_gap", 100.0, 60.0, 0.02, 0.3},
    {"r1_theta0_bulge", 1.0, 0.0, 0.05, 1.7},
    {"r2_theta20_convexend", 2.0, 20.0, 0.05, 1.8},
}};

class ToroidalTest : public testing::TestWithParam<ToroidalCase> {
 protected:
  ToroidalBridge bridge() const {
    const auto& p = GetParam();
    return toroidal_from_filling_angle(p.ratio, p.theta_deg * kDeg, p.gap, p.delta1);
  }
};

TEST_P(ToroidalTest, ArcMeetsBothSpheresAtTheContactAngle) {
  const auto& p = GetParam();
  const ToroidalBridge b = bridge();
  ASSERT_TRUE(b.ok) << b.reason;
  const double theta = p.theta_deg * kDeg;
  const double length = 1.0 + p.ratio + p.gap;
  // Contact points on the spheres.
  EXPECT_NEAR(std::hypot(b.x1, b.y1), 1.0, 1e-14);
  EXPECT_NEAR(std::hypot(b.x2 - length, b.y2) / p.ratio, 1.0, 1e-14);
  // The parametrised arc ends exactly at the contact point on sphere 2.
  const ArcPoint end = toroidal_profile_point(b, b.arc_length);
  EXPECT_NEAR(end.x, b.x2, 1e-12);
  EXPECT_NEAR(end.y, b.y2, 1e-12);
  // Angle through the liquid between interface and solid = θ: with t the unit tangent
  // (direction of travel) and n the outward sphere normal, t·n = +sin θ where the
  // profile leaves sphere 1 and −sin θ where it enters sphere 2.
  const double t1x = std::cos(b.phi1);
  const double t1y = std::sin(b.phi1);
  EXPECT_NEAR(t1x * b.x1 + t1y * b.y1, std::sin(theta), 1e-13);
  const double n2x = (b.x2 - length) / p.ratio;
  const double n2y = b.y2 / p.ratio;
  EXPECT_NEAR(std::cos(end.phi) * n2x + std::sin(end.phi) * n2y, -std::sin(theta), 1e-12);
  // ... and the tangent there is also the sphere-2 convention φ = π/2 − θ − δ2.
  EXPECT_NEAR(end.phi, 0.5 * pi - theta - b.delta2, 1e-12);
}

TEST_P(ToroidalTest, ArcHasConstantCurvature) {
  // Circumradius of three points along the arc = 1/|κ| (a circle), from points only.
  const ToroidalBridge b = bridge();
  ASSERT_TRUE(b.ok) << b.reason;
  for (double f : {0.1, 0.5, 0.85}) {
    const ArcPoint a = toroidal_profile_point(b, (f - 0.1) * b.arc_length);
    const ArcPoint c = toroidal_profile_point(b, f * b.arc_length);
    const ArcPoint e = toroidal_profile_point(b, (f + 0.1) * b.arc_length);
    const double ab = std::hypot(a.x - c.x, a.y - c.y);
    const double bc = std::hypot(c.x - e.x, c.y - e.y);
    const double ca = std::hypot(e.x - a.x, e.y - a.y);
    const double cross = (c.x - a.x) * (e.y - a.y) - (c.y - a.y) * (e.x - a.x);
    const double curvature = 2.0 * cross / (ab * bc * ca);  // signed, left turn positive
    EXPECT_NEAR(curvature, b.arc_curvature, 1e-8 * (1.0 + std::abs(b.arc_curvature)));
  }
}

TEST_P(ToroidalTest, VolumeMatchesQuadrature) {
  // ∫π y² dx = ∫π y² cos φ dσ along the arc, minus the solid in the slab, both by
  // adaptive Simpson (independent of the Gauss-Legendre rule in the code); 1e-11 as
  // for the catenoid.
  const auto& p = GetParam();
  const ToroidalBridge b = bridge();
  ASSERT_TRUE(b.ok) << b.reason;
  const double profile = integrate(
      [&](double sigma) {
        const ArcPoint q = toroidal_profile_point(b, sigma);
        return pi * q.y * q.y * std::cos(q.phi);
      },
      0.0, b.arc_length, 1e-15);
  const double expected = profile - solid_volume_by_quadrature(p.ratio, p.gap, b.x1, b.x2);
  EXPECT_NEAR(b.volume / expected, 1.0, 1e-11);
}

TEST_P(ToroidalTest, GorgeIsWhereTheImpliedSuctionIsEvaluated) {
  const ToroidalBridge b = bridge();
  ASSERT_TRUE(b.ok) << b.reason;
  // physics.md §4: with F = 2π y0 + π s y0² at a horizontal tangent,
  // y0 = (−1 + sqrt(1 + s F/π))/s at a neck, which must give back the gorge radius.
  // At a bulge (s < 0) the gorge is the other root, (−1 − sqrt(1 + s F/π))/s.
  if (b.gorge == GorgeKind::kNeck || b.gorge == GorgeKind::kBulge) {
    const double s = b.suction;
    const double root = std::sqrt(1.0 + s * b.force_gorge / pi);
    const double y0 = std::abs(s) < 1e-12           ? b.force_gorge / (2.0 * pi)
                      : b.gorge == GorgeKind::kNeck ? (-1.0 + root) / s
                                                    : (-1.0 - root) / s;
    EXPECT_NEAR(y0 / b.gorge_radius, 1.0, 1e-12);
    EXPECT_NEAR(b.suction, b.arc_curvature - 1.0 / b.gorge_radius,
                1e-12 * std::abs(b.suction) + 1e-12);
    EXPECT_EQ(b.gorge_phi, 0.0);
  } else {
    // No horizontal tangent on the arc: evaluated at the end nearest φ = 0, where the
    // gorge and boundary methods coincide by construction.
    const bool end1 = b.gorge == GorgeKind::kEndpoint1;
    EXPECT_NEAR(b.force_gorge, end1 ? b.force_boundary1 : b.force_boundary2, 1e-12);
    EXPECT_EQ(b.gorge_radius, end1 ? b.y1 : b.y2);
    EXPECT_EQ(b.phi1 * b.phi2 >= 0.0, true);
  }
  // The neck is the smallest radius: check against samples of the arc.
  double smallest = 1e300;
  for (int i = 0; i <= 1000; ++i) {
    smallest = std::min(smallest, toroidal_profile_point(b, b.arc_length * i / 1000.0).y);
  }
  EXPECT_LE(b.neck_radius, smallest + 1e-14);
  EXPECT_GT(b.neck_radius, smallest - 1e-6);  // sampling resolution of the minimum
}

INSTANTIATE_TEST_SUITE_P(Analytic, ToroidalTest, testing::ValuesIn(kToroidalCases), case_name);

TEST(ToroidalKinds, CasesCoverEveryGorgeKind) {
  // The parametrised cases are meant to reach all branches of the gorge rule.
  std::vector<GorgeKind> seen;
  for (const auto& c : kToroidalCases) {
    const ToroidalBridge b =
        toroidal_from_filling_angle(c.ratio, c.theta_deg * kDeg, c.gap, c.delta1);
    ASSERT_TRUE(b.ok) << c.name << ": " << b.reason;
    seen.push_back(b.gorge);
  }
  for (GorgeKind kind :
       {GorgeKind::kNeck, GorgeKind::kBulge, GorgeKind::kEndpoint1, GorgeKind::kEndpoint2}) {
    EXPECT_NE(std::find(seen.begin(), seen.end(), kind), seen.end()) << to_string(kind);
  }
  // The barrel bridge: convex arc, negative suction (physics.md §4), the gorge is the
  // widest point and the neck sits at a contact line.
  const ToroidalBridge b = toroidal_from_filling_angle(1.0, 0.0, 0.05, 1.7);
  EXPECT_EQ(b.gorge, GorgeKind::kBulge);
  EXPECT_LT(b.arc_curvature, 0.0);
  EXPECT_LT(b.suction, 0.0);
  EXPECT_LT(b.neck_radius, b.gorge_radius);
  EXPECT_EQ(b.neck_radius, std::min(b.y1, b.y2));
}

TEST(ToroidalStraight, CylindricalMeridianHasClosedForms) {
  // r = 1, δ1 = π/2 − θ: the arc is a straight line y = cos θ (κ = 0 up to rounding),
  // a cylinder: s = −cos φ/y = −1/cos θ, F = 2π y + π s y² = π cos θ, and
  // V = π cos²θ (L − 2 sin θ) − 2 caps of height 1 − sin θ. Exercises the κ → 0 path.
  for (double theta_deg : {0.0, 30.0}) {
    const double theta = theta_deg * kDeg;
    const double gap = 0.1;
    const ToroidalBridge b = toroidal_from_filling_angle(1.0, theta, gap, 0.5 * pi - theta);
    ASSERT_TRUE(b.ok) << b.reason;
    const double y = std::cos(theta);
    const double h = 1.0 - std::sin(theta);
    const double cap = pi * h * h * (3.0 - h) / 3.0;
    EXPECT_NEAR(b.arc_curvature, 0.0, 1e-14);
    EXPECT_NEAR(b.suction, -1.0 / y, 1e-13);
    EXPECT_NEAR(b.force_gorge, pi * y, 1e-13);
    EXPECT_NEAR(b.force_boundary1, pi * y, 1e-13);
    EXPECT_NEAR(b.volume, pi * y * y * (2.0 + gap - 2.0 * std::sin(theta)) - 2.0 * cap, 1e-13);
    EXPECT_NEAR(b.arc_length, 2.0 + gap - 2.0 * std::sin(theta), 1e-13);
  }
}

struct SymmetricCase {
  const char* name;
  double theta_deg;
  double gap;
  double delta1;
};

class ToroidalSymmetricTest : public testing::TestWithParam<SymmetricCase> {};

TEST_P(ToroidalSymmetricTest, EqualSpheresGiveLianClosedForms) {
  // r = 1 (Lian et al. 1993): δ2 = δ1, ρ1 = (1 − cos δ + d/2)/cos(δ + θ),
  // ρ2 = sin δ − ρ1 (1 − sin(δ + θ)), F = π ρ2 (1 + ρ2/ρ1), neck at mid-gap.
  const auto& p = GetParam();
  const double theta = p.theta_deg * kDeg;
  const ToroidalBridge b = toroidal_from_filling_angle(1.0, theta, p.gap, p.delta1);
  ASSERT_TRUE(b.ok) << b.reason;
  const double rho1 = (1.0 - std::cos(p.delta1) + 0.5 * p.gap) / std::cos(p.delta1 + theta);
  const double rho2 = std::sin(p.delta1) - rho1 * (1.0 - std::sin(p.delta1 + theta));
  EXPECT_NEAR(b.delta2, p.delta1, 1e-13);
  EXPECT_NEAR(b.arc_radius / rho1, 1.0, 1e-12);
  EXPECT_NEAR(b.gorge_radius / rho2, 1.0, 1e-12);
  EXPECT_NEAR(b.gorge_x, 0.5 * (2.0 + p.gap), 1e-13);
  EXPECT_NEAR(b.force_gorge / (pi * rho2 * (1.0 + rho2 / rho1)), 1.0, 1e-12);
  EXPECT_NEAR(b.force_boundary1, b.force_boundary2, 1e-12);
  EXPECT_EQ(b.gorge, GorgeKind::kNeck);
}

INSTANTIATE_TEST_SUITE_P(Analytic, ToroidalSymmetricTest,
                         testing::Values(SymmetricCase{"theta0_contact", 0.0, 0.0, 0.2},
                                         SymmetricCase{"theta0_gap", 0.0, 0.2, 0.8},
                                         SymmetricCase{"theta30_gap", 30.0, 0.1, 0.5},
                                         SymmetricCase{"theta60_overlap", 60.0, -0.01, 0.3},
                                         SymmetricCase{"theta80_gap", 80.0, 0.01, 0.05}),
                         [](const testing::TestParamInfo<SymmetricCase>& p) {
                           return std::string(p.param.name);
                         });

struct ContactCase {
  const char* name;
  double ratio;
  double theta_deg;
};

class ToroidalContactTest : public testing::TestWithParam<ContactCase> {};

TEST_P(ToroidalContactTest, GorgeAndBoundaryForcesConvergeAtContact) {
  // An exact profile has one first integral; the arc does not have constant mean
  // curvature, so the gorge and boundary values differ. At contact the difference
  // vanishes like δ1²: observed coefficient ≤ 0.25 over r ∈ [1, 100], θ ∈ [0, 80°]
  // (largest at r = 1, θ = 0); the bound 0.3 δ1² would fail for any O(1) error, e.g.
  // a sign slip in the implied suction.
  const auto& p = GetParam();
  double previous = 1e300;
  for (double delta : {0.2, 0.1, 0.05, 0.02}) {
    const ToroidalBridge b = toroidal_from_filling_angle(p.ratio, p.theta_deg * kDeg, 0.0, delta);
    ASSERT_TRUE(b.ok) << b.reason;
    const double diff1 = std::abs(b.force_boundary1 / b.force_gorge - 1.0);
    const double diff2 = std::abs(b.force_boundary2 / b.force_gorge - 1.0);
    EXPECT_LE(diff1, 0.3 * delta * delta) << "delta1 = " << delta;
    EXPECT_LE(diff2, 0.3 * delta * delta) << "delta1 = " << delta;
    EXPECT_LE(diff1, previous * 1.0000001);
    previous = diff1;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Analytic, ToroidalContactTest,
    testing::Values(ContactCase{"r1_theta0", 1.0, 0.0}, ContactCase{"r1_theta30", 1.0, 30.0},
                    ContactCase{"r2_theta0", 2.0, 0.0}, ContactCase{"r10_theta60", 10.0, 60.0},
                    ContactCase{"r100_theta0", 100.0, 0.0}),
    [](const testing::TestParamInfo<ContactCase>& p) { return std::string(p.param.name); });

class ToroidalInverseTest : public testing::TestWithParam<ToroidalCase> {};

TEST_P(ToroidalInverseTest, AtSuctionRecoversTheStableBranch) {
  const auto& p = GetParam();
  const double theta = p.theta_deg * kDeg;
  const ToroidalBridge b = toroidal_from_filling_angle(p.ratio, theta, p.gap, p.delta1);
  ASSERT_TRUE(b.ok) << b.reason;
  const ToroidalBridge found = toroidal_at_suction(p.ratio, theta, b.suction, p.gap);
  ASSERT_TRUE(found.ok) << found.reason;
  EXPECT_NEAR(found.suction, b.suction, 1e-9 * (1.0 + std::abs(b.suction)));
  // Which branch δ1 is on: the sign of ds/dδ1 at fixed gap (central difference).
  const double h = 1e-6;
  const double slope = toroidal_from_filling_angle(p.ratio, theta, p.gap, p.delta1 + h).suction -
                       toroidal_from_filling_angle(p.ratio, theta, p.gap, p.delta1 - h).suction;
  if (slope < 0.0) {
    EXPECT_NEAR(found.delta1, p.delta1, 1e-9);
  } else {
    EXPECT_GT(found.delta1, p.delta1);
    // ... and the found root is on the descending side.
    const double found_slope =
        toroidal_from_filling_angle(p.ratio, theta, p.gap, found.delta1 + h).suction -
        toroidal_from_filling_angle(p.ratio, theta, p.gap, found.delta1 - h).suction;
    EXPECT_LT(found_slope, 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Analytic, ToroidalInverseTest,
    testing::Values(ToroidalCase{"r1_theta0_stable", 1.0, 0.0, 0.1, 0.9},
                    ToroidalCase{"r1_theta0_unstable", 1.0, 0.0, 0.1, 0.25},
                    ToroidalCase{"r1_theta0_contact", 1.0, 0.0, 0.0, 0.05},
                    ToroidalCase{"r3_theta30_stable", 3.0, 30.0, 0.05, 0.7},
                    ToroidalCase{"r3_theta30_unstable", 3.0, 30.0, 0.05, 0.2},
                    ToroidalCase{"r10_theta10_overlap", 10.0, 10.0, -0.01, 0.3},
                    ToroidalCase{"r2_theta0_negative_suction", 2.0, 0.0, 0.05, 1.6}),
    case_name);

TEST(ToroidalVersusCatenoid, ForceWithinAFewPercentNearContact) {
  // At s = 0, r = 1 the catenoid is exact. Lian et al. (1993): the toroidal force is
  // within a few percent near contact; 4 % bounds the 1.3-2.8 % found at d ≤ 0.05.
  for (double theta_deg : {0.0, 30.0}) {
    for (double gap : {0.0, 0.05}) {
      const double theta = theta_deg * kDeg;
      const CatenoidBridge exact = catenoid_at_gap(theta, gap);
      const ToroidalBridge approx = toroidal_at_suction(1.0, theta, 0.0, gap);
      ASSERT_TRUE(exact.ok && approx.ok) << exact.reason << approx.reason;
      EXPECT_NEAR(approx.force_gorge / exact.force, 1.0, 0.04)
          << "theta " << theta_deg << " gap " << gap;
    }
  }
}

TEST(ToroidalVersusCatenoid, NoBridgeBeyondRupture) {
  // The catenoid ruptures at d = 0.3994 (θ = 0); well beyond, neither model has a bridge.
  EXPECT_FALSE(toroidal_at_suction(1.0, 0.0, 0.0, 0.5).ok);
  EXPECT_FALSE(catenoid_at_gap(0.0, 0.5).ok);
}

TEST(ToroidalInputs, InvalidArgumentsThrow) {
  EXPECT_THROW(toroidal_from_filling_angle(0.5, 0.0, 0.1, 0.3), std::invalid_argument);
  EXPECT_THROW(toroidal_from_filling_angle(1.0, 0.0, 0.1, pi), std::invalid_argument);
  EXPECT_THROW(toroidal_from_filling_angle(1.0, 0.0, -2.5, 0.3), std::invalid_argument);
  EXPECT_THROW(toroidal_at_suction(1.0, 0.0, 1e6, 0.1), std::invalid_argument);
  EXPECT_THROW(toroidal_at_suction(1.0, 0.0, 1.0, 0.1, ToroidalSearch{4.0, 400, 1e-14}),
               std::invalid_argument);
}

// ----- Willett and Lian ------------------------------------------------------------------

struct ContactForceCase {
  const char* name;
  double ratio;
  double theta_deg;
};

class WillettContactTest : public testing::TestWithParam<ContactForceCase> {};

TEST_P(WillettContactTest, SimpleFormIsDerjaguinAtContact) {
  // S = 0: F = 2π R cos θ with R = 2 R1 R2/(R1 + R2) (Willett et al. 2000, eq. 12).
  const auto& p = GetParam();
  const double theta = p.theta_deg * kDeg;
  const double radius = 2.0 * p.ratio / (1.0 + p.ratio);
  const FitForce fit = willett_simple(p.ratio, theta, 0.0, 0.01);
  EXPECT_NEAR(fit.force / (2.0 * pi * radius * std::cos(theta)), 1.0, 1e-15);
  EXPECT_EQ(fit.in_validity_range, p.theta_deg < 50.0);
  // S⁺ = 0.5 exactly: 1/(1 + 1.05 + 2.5).
  const double gap = 2.0 * 0.5 * std::sqrt(0.01 / radius);
  const FitForce at_half = willett_simple(p.ratio, theta, gap, 0.01);
  EXPECT_NEAR(at_half.separation_parameter, 0.5, 1e-15);
  EXPECT_NEAR(at_half.force / fit.force, 1.0 / 4.55, 1e-15);
}

TEST_P(WillettContactTest, NumericFitIsContinuousAtContact) {
  // At S = 0 the code returns the S⁺ → 0 limit exp(f1); tiny gaps must approach it.
  const auto& p = GetParam();
  const double theta = p.theta_deg * kDeg;
  const double at_contact = willett_numeric(p.ratio, theta, 0.0, 0.01).force;
  const double near_contact = willett_numeric(p.ratio, theta, 1e-9, 0.01).force;
  EXPECT_NEAR(near_contact / at_contact, 1.0, 1e-6);
  EXPECT_LT(willett_numeric(p.ratio, theta, 0.05, 0.01).force, at_contact);
}

INSTANTIATE_TEST_SUITE_P(Analytic, WillettContactTest,
                         testing::Values(ContactForceCase{"r1_theta0", 1.0, 0.0},
                                         ContactForceCase{"r1_theta40", 1.0, 40.0},
                                         ContactForceCase{"r3_theta10", 3.0, 10.0},
                                         ContactForceCase{"r100_theta60", 100.0, 60.0}),
                         [](const testing::TestParamInfo<ContactForceCase>& p) {
                           return std::string(p.param.name);
                         });

struct WillettCatenoidCase {
  const char* name;
  double theta_deg;
  double fold_fraction;  ///< δ1 as a fraction of the catenoid fold
};

class WillettNumericTest : public testing::TestWithParam<WillettCatenoidCase> {};

TEST_P(WillettNumericTest, NumericFitMatchesExactCatenoid) {
  // Every (S, V) catenoid is an exact bridge, so the fit must reproduce its force.
  // Found: ≤ 1.7 % for these cases (V/R³ < 0.1, θ = 20-40°, S⁺ ≈ 0.35-1.1); 3 % keeps a
  // margin yet rejects the mis-copied f1 coefficient −0.0029076 (4-24 % off at all
  // θ ≥ 30° cases below).
  const auto& p = GetParam();
  const double theta = p.theta_deg * kDeg;
  const CatenoidRupture rupture = catenoid_rupture(theta);
  const CatenoidBridge b = catenoid_from_filling_angle(theta, p.fold_fraction * rupture.delta1);
  ASSERT_TRUE(b.ok) << b.reason;
  const FitForce fit = willett_numeric(1.0, theta, b.gap, b.volume);
  ASSERT_TRUE(fit.in_validity_range) << "V/R^3 = " << fit.volume_ratio;
  EXPECT_NEAR(fit.force / b.force, 1.0, 0.03)
      << "V = " << b.volume << " S+ = " << fit.separation_parameter;
}

INSTANTIATE_TEST_SUITE_P(Analytic, WillettNumericTest,
                         testing::Values(WillettCatenoidCase{"theta20_f04", 20.0, 0.4},
                                         WillettCatenoidCase{"theta20_f06", 20.0, 0.6},
                                         WillettCatenoidCase{"theta20_f08", 20.0, 0.8},
                                         WillettCatenoidCase{"theta30_f04", 30.0, 0.4},
                                         WillettCatenoidCase{"theta30_f06", 30.0, 0.6},
                                         WillettCatenoidCase{"theta30_f08", 30.0, 0.8},
                                         WillettCatenoidCase{"theta40_f04", 40.0, 0.4},
                                         WillettCatenoidCase{"theta40_f06", 40.0, 0.6},
                                         WillettCatenoidCase{"theta40_f08", 40.0, 0.8},
                                         WillettCatenoidCase{"theta40_f10", 40.0, 1.0}),
                         [](const testing::TestParamInfo<WillettCatenoidCase>& p) {
                           return std::string(p.param.name);
                         });

TEST(Willett, InvalidArgumentsThrow) {
  EXPECT_THROW(willett_simple(1.0, 0.0, -0.01, 0.01), std::invalid_argument);
  EXPECT_THROW(willett_simple(1.0, 0.0, 0.01, 0.0), std::invalid_argument);
  EXPECT_THROW(willett_numeric(1.0, 1.5, 0.01, 0.01), std::invalid_argument);
  EXPECT_THROW(derjaguin_radius(0.9), std::invalid_argument);
}

TEST(Willett, ValidityFlagFollowsVolumeOverDerjaguinRadiusCubed) {
  // R = 2r/(1+r) = 1.8 at r = 9: V/R³ < 0.1 ⇔ V < 0.5832.
  EXPECT_TRUE(willett_simple(9.0, 0.0, 0.01, 0.58).in_validity_range);
  EXPECT_FALSE(willett_simple(9.0, 0.0, 0.01, 0.59).in_validity_range);
  EXPECT_NEAR(willett_simple(9.0, 0.0, 0.01, 0.58).volume_ratio, 0.58 / (1.8 * 1.8 * 1.8), 1e-15);
}

TEST(Lian, RuptureGapInRadiansAndCubeRoot) {
  // D_rupt = (1 + θ/2) V^(1/3), θ in radians: V = 0.001 → 0.1 at θ = 0; a degree-based
  // slip would give 1 + 22.5 at θ = π/4.
  EXPECT_NEAR(lian_rupture_gap(0.0, 0.001), 0.1, 1e-15);
  EXPECT_NEAR(lian_rupture_gap(pi / 4.0, 0.001), 0.1 * (1.0 + pi / 8.0), 1e-15);
  // Homogeneous of degree one in length: scaling lengths by λ scales it by λ, which
  // is why the choice of length unit (R1 or the Derjaguin radius) does not matter.
  const double lambda = 1.7;
  EXPECT_NEAR(lian_rupture_gap(0.3, 0.02 * lambda * lambda * lambda),
              lambda * lian_rupture_gap(0.3, 0.02), 1e-14);
  EXPECT_THROW(lian_rupture_gap(0.0, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace bridge::analytic
