// Analytical reference models of a pendular bridge (see analytic.hpp for the
// conventions). The numerics are GSL's (gsl_numerics.hpp): Brent's bracketing root finder for
// the fold and the inverse problems, Brent's minimiser for the peak of the implied suction,
// fixed Gauss-Legendre for the arc volume. GSL's abort handler is off; its return codes are
// checked and reported.

#include "bridgegen/analytic.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "gsl_numerics.hpp"

namespace bridge::analytic {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kThetaMax = 80.0 * kPi / 180.0;
constexpr double kWillettThetaMax = 50.0 * kPi / 180.0;
constexpr double kWillettVolumeMax = 0.1;
constexpr double kRatioMax = 1000.0;
constexpr double kSuctionMin = -10.0;  // same range as bridge::BridgeParams
constexpr double kSuctionMax = 1e5;
constexpr double kGapMin = -2.0;  // below it sphere 1 would sit inside sphere 2

// ----- argument checks ------------------------------------------------------

std::string describe(const char* name, double value, const char* range) {
  std::ostringstream out;
  out.precision(17);
  out << name << " = " << value << " is outside the allowed range " << range;
  return out.str();
}

void check_ratio(double ratio) {
  if (!(ratio >= 1.0 && ratio <= kRatioMax)) {
    throw std::invalid_argument(describe("ratio", ratio, "[1, 1000] (r = R2/R1, R1 the smaller)"));
  }
}

void check_theta(double theta) {
  // A hair of slack so that 80 degrees converted to radians by the caller passes.
  if (!(theta >= 0.0 && theta <= kThetaMax * (1.0 + 1e-14))) {
    throw std::invalid_argument(
        describe("theta", theta, "[0, 1.3962634015954636] rad (0 to 80 degrees)"));
  }
}

void check_delta1(double delta1) {
  if (!(delta1 > 0.0 && delta1 < kPi)) {
    throw std::invalid_argument(describe("delta1", delta1, "(0, pi) rad"));
  }
}

void check_gap(double gap) {
  if (!(gap > kGapMin && std::isfinite(gap))) {
    throw std::invalid_argument(describe("gap", gap, "(-2, inf), finite (D/R1)"));
  }
}

void check_fit_gap(double gap) {
  if (!(gap >= 0.0 && std::isfinite(gap))) {
    throw std::invalid_argument(describe("gap", gap, "[0, inf), finite (S/R1)"));
  }
}

void check_volume(double volume) {
  if (!(volume > 0.0 && std::isfinite(volume))) {
    throw std::invalid_argument(describe("volume", volume, "(0, inf), finite (V/R1^3)"));
  }
}

void check_suction(double suction) {
  if (!(suction >= kSuctionMin && suction <= kSuctionMax)) {
    throw std::invalid_argument(describe("suction", suction, "[-10, 1e5] (u_c R1/gamma)"));
  }
}

void check_search(const ToroidalSearch& search) {
  if (!(search.delta1_max > 0.0 && search.delta1_max < kPi)) {
    throw std::invalid_argument(describe("delta1_max", search.delta1_max, "(0, pi) rad"));
  }
  if (!(search.scan_points >= 16 && search.scan_points <= 1000000)) {
    throw std::invalid_argument(
        describe("scan_points", static_cast<double>(search.scan_points), "[16, 1e6]"));
  }
  if (!(search.delta1_tol > 0.0 && search.delta1_tol <= 1e-6)) {
    throw std::invalid_argument(describe("delta1_tol", search.delta1_tol, "(0, 1e-6] rad"));
  }
}

// ----- numerical helpers -----------------------------------------------------

/// sin(u)/u, accurate near 0 (used to keep nearly straight arcs well conditioned).
double sinc(double u) {
  if (std::abs(u) < 1e-4) return 1.0 - u * u / 6.0;
  return std::sin(u) / u;
}

/// 24-point Gauss-Legendre, built once (GSL computes the nodes to full precision).
const detail::GaussLegendreTable& gauss_legendre() {
  static const detail::GaussLegendreTable rule(24);
  return rule;
}

// ----- volumes of the solids -------------------------------------------------

/// Spherical cap of height h on a sphere of radius R: π h² (3R − h)/3.
double cap_volume(double radius, double height) {
  if (height <= 0.0) return 0.0;
  return kPi * height * height * (3.0 * radius - height) / 3.0;
}

/// Volume of solid inside the slab between the contact planes x1 = cos δ1 and
/// x2 = L − r cos δ2: the two caps beyond the planes minus the sphere-sphere lens
/// when D < 0 (physics.md §1). The whole lens is right even when a contact plane cuts
/// it: the part of a cap outside the slab (sphere 1 beyond x2, sphere 2 before x1)
/// is exactly the part of the lens outside the slab, as long as each contact line
/// lies outside the other sphere (x1 ≤ x_i ≤ x2, x_i the radical plane).
double solid_in_slab(double ratio, double gap, double delta1, double delta2) {
  const double h1 = 2.0 * std::pow(std::sin(0.5 * delta1), 2);  // 1 − cos δ1, no cancellation
  const double h2 = 2.0 * ratio * std::pow(std::sin(0.5 * delta2), 2);
  const double caps = cap_volume(1.0, h1) + cap_volume(ratio, h2);
  if (gap >= 0.0) return caps;
  // Lens = cap of sphere 2 left of x_i + cap of sphere 1 right of it, heights
  // (1 − (1+d)²)/(2L) and (r² − (L−1)²)/(2L), factored to avoid cancellation.
  const double length = 1.0 + ratio + gap;
  const double h_lens2 = -gap * (2.0 + gap) / (2.0 * length);
  const double h_lens1 = -gap * (2.0 * ratio + gap) / (2.0 * length);
  return caps - cap_volume(ratio, h_lens2) - cap_volume(1.0, h_lens1);
}

// ----- toroidal geometry ------------------------------------------------------

ArcPoint arc_point(double x1, double y1, double phi1, double kappa, double sigma) {
  // Exact circle (or line) through (x1, y1) with tangent angle φ1 and curvature κ,
  // written with sinc so that κ → 0 needs no special case.
  const double half = 0.5 * kappa * sigma;
  const double chord = sigma * sinc(half);
  return {x1 + chord * std::cos(phi1 + half), y1 + chord * std::sin(phi1 + half),
          phi1 + 2.0 * half};
}

ToroidalBridge fail(ToroidalBridge bridge, std::string reason) {
  bridge.ok = false;
  bridge.reason = std::move(reason);
  return bridge;
}

/// Everything of the toroidal bridge but its volume. Arguments already checked.
///
/// Derivation. The arc leaves P1 = (cos δ1, sin δ1) with tangent angle φ1 = δ1 + θ − π/2,
/// so with signed curvature κ its centre is C = P1 + n/κ, n = (cos(δ1+θ), sin(δ1+θ))
/// (the normal on the left of the tangent). Two circles cut at angle θ when the
/// squared distance of their centres is ρ² + R² + 2ρR cos θ (signed ρ = 1/κ): this
/// holds at P1 since P1·n = cos θ, and imposing it for sphere 2 (centre O2 = (L, 0),
/// radius r) the ρ² terms cancel, leaving a linear equation:
///     κ = 2[(r − 1) cos θ + L cos(δ1 + θ)] / (|P1 − O2|² − r²).
/// (r = 1 recovers Lian et al.'s ρ1 = (1 − cos δ1 + d/2)/cos(δ1 + θ).) Writing the end
/// condition P(φ2) = O2 + r(−cos δ2, sin δ2) with φ2 = π/2 − θ − δ2 in complex form
/// gives mirror(C − O2) = e^{iδ2}(r + ρ e^{iθ}), mirror(x, y) = (−x, y), hence
///     δ2 = arg(κ mirror(P1 − O2) + mirror(n)) − arg(κ r + e^{iθ}),
/// unique: the arc enters sphere 2 at one point only with the liquid-side angle θ.
ToroidalBridge toroidal_geometry(double ratio, double theta, double gap, double delta1) {
  ToroidalBridge b;
  b.ratio = ratio;
  b.theta = theta;
  b.gap = gap;
  b.delta1 = delta1;
  const double length = 1.0 + ratio + gap;
  b.x1 = std::cos(delta1);
  b.y1 = std::sin(delta1);
  const double wx = b.x1 - length;
  const double dist = std::hypot(wx, b.y1);
  const double power = (dist - ratio) * (dist + ratio);  // power of P1 w.r.t. sphere 2
  if (!(power > 0.0)) {
    return fail(b,
                "the contact line on sphere 1 lies inside sphere 2 (overlap too deep for delta1)");
  }
  const double beta1 = delta1 + theta;
  const double kappa = 2.0 * ((ratio - 1.0) * std::cos(theta) + length * std::cos(beta1)) / power;
  const double ax = kappa * (length - b.x1) - std::cos(beta1);
  const double ay = kappa * b.y1 + std::sin(beta1);
  const double bx = kappa * ratio + std::cos(theta);
  const double by = std::sin(theta);
  if (std::hypot(bx, by) < 1e-12) {
    return fail(b, "degenerate arc: it coincides with sphere 2");
  }
  double delta2 = std::atan2(ay, ax) - std::atan2(by, bx);
  if (delta2 > kPi) delta2 -= 2.0 * kPi;
  if (delta2 <= -kPi) delta2 += 2.0 * kPi;
  b.delta2 = delta2;
  b.arc_curvature = kappa;
  b.arc_radius = kappa != 0.0 ? 1.0 / kappa : std::numeric_limits<double>::infinity();
  b.phi1 = beta1 - 0.5 * kPi;
  b.phi2 = 0.5 * kPi - theta - delta2;
  if (!(delta2 > 0.0 && delta2 < kPi)) {
    return fail(b, "the arc meets sphere 2 outside filling angles (0, pi)");
  }
  b.x2 = length - ratio * std::cos(delta2);
  b.y2 = ratio * std::sin(delta2);
  // The tangent turns by Δφ = κ·σ; a sweep of the wrong sign means the arc would have
  // to go round the circle (an overhanging loop), which is no bridge.
  const double sweep = b.phi2 - b.phi1;  // = π − 2θ − δ1 − δ2
  if (sweep * kappa < 0.0 && std::abs(sweep) > 1e-12) {
    return fail(b, "the arc would wrap round its circle to reach sphere 2");
  }
  // Arclength from the chord (well conditioned as κ → 0): chord = σ sinc(Δφ/2).
  const double chord = std::hypot(b.x2 - b.x1, b.y2 - b.y1);
  b.arc_length = chord / sinc(0.5 * sweep);

  // Gorge: the point of the arc nearest φ = 0 (Lian's gorge when the arc has a
  // horizontal tangent; otherwise the end nearest one, continuous in δ1).
  const double phi_lo = std::min(b.phi1, b.phi2);
  const double phi_hi = std::max(b.phi1, b.phi2);
  double sigma_g = 0.0;
  if (phi_lo < 0.0 && phi_hi > 0.0) {
    b.gorge = kappa > 0.0 ? GorgeKind::kNeck : GorgeKind::kBulge;
    sigma_g = std::clamp(-b.phi1 / kappa, 0.0, b.arc_length);
  } else if (std::abs(b.phi1) <= std::abs(b.phi2)) {
    b.gorge = GorgeKind::kEndpoint1;
    sigma_g = 0.0;
  } else {
    b.gorge = GorgeKind::kEndpoint2;
    sigma_g = b.arc_length;
  }
  ArcPoint g = arc_point(b.x1, b.y1, b.phi1, kappa, sigma_g);
  if (b.gorge == GorgeKind::kNeck || b.gorge == GorgeKind::kBulge) g.phi = 0.0;
  if (b.gorge == GorgeKind::kEndpoint1) g = {b.x1, b.y1, b.phi1};
  if (b.gorge == GorgeKind::kEndpoint2) g = {b.x2, b.y2, b.phi2};
  b.gorge_radius = g.y;
  b.gorge_x = g.x;
  b.gorge_phi = g.phi;
  // y is smallest at an end, or at the interior φ = 0 point when the arc is concave.
  b.neck_radius = std::min(b.y1, b.y2);
  if (b.gorge == GorgeKind::kNeck) b.neck_radius = std::min(b.neck_radius, g.y);
  if (!(b.neck_radius > 0.0)) {
    return fail(b, "the arc reaches the axis (the bridge has pinched off)");
  }

  // Implied Laplace pressure at the gorge, s = dφ/dσ − cos φ/y (physics.md §1).
  b.suction = kappa - std::cos(g.phi) / g.y;
  const double s = b.suction;
  // First integral F = 2π y cos φ + π s y² at the gorge (Lian et al. 1993, "gorge
  // method") and at each contact line ("boundary method"); equal for an exact profile.
  b.force_gorge = 2.0 * kPi * g.y * std::cos(g.phi) + kPi * s * g.y * g.y;
  b.force_boundary1 = 2.0 * kPi * b.y1 * std::sin(beta1) + kPi * s * b.y1 * b.y1;
  b.force_boundary2 = 2.0 * kPi * b.y2 * std::sin(delta2 + theta) + kPi * s * b.y2 * b.y2;
  b.ok = true;
  return b;
}

/// ∫ π y² dx along the arc = ∫_0^S π y² cos φ dσ: the integrand is entire in σ and
/// the tangent turns by less than ~π, so 24-point Gauss-Legendre is exact to rounding.
double arc_volume(const ToroidalBridge& b) {
  const auto integrand = [&b](double sigma) {
    const ArcPoint p = arc_point(b.x1, b.y1, b.phi1, b.arc_curvature, sigma);
    return p.y * p.y * std::cos(p.phi);
  };
  return kPi * detail::integrate_fixed(integrand, 0.0, b.arc_length, gauss_legendre());
}

// ----- catenoid ----------------------------------------------------------------

/// U = (x_m − x1)/a = −ln tan((δ1+θ)/2) = asinh(−tan φ0) ≥ 0 for δ1 + θ ≤ π/2.
double catenoid_u(double theta, double delta1) {
  return -std::log(std::tan(0.5 * (delta1 + theta)));
}

/// catenoid_gap without argument checks (for the root finders' callbacks, which must not throw).
double catenoid_gap_of(double theta, double delta1) {
  const double a = std::sin(delta1) * std::sin(delta1 + theta);
  // 2 cos δ1 − 2 written as −4 sin²(δ1/2) to keep small bridges accurate.
  return -4.0 * std::pow(std::sin(0.5 * delta1), 2) + 2.0 * a * catenoid_u(theta, delta1);
}

/// catenoid_gap_derivative without argument checks.
double catenoid_gap_derivative_of(double theta, double delta1) {
  // d/dδ1 [sin δ1 sin(δ1+θ)] = sin(2δ1+θ); d/dδ1 U = −1/sin(δ1+θ).
  return -4.0 * std::sin(delta1) + 2.0 * std::sin(2.0 * delta1 + theta) * catenoid_u(theta, delta1);
}

void check_catenoid_delta1(double theta, double delta1) {
  if (delta1 + theta > 0.5 * kPi * (1.0 + 1e-15)) {
    throw std::invalid_argument(describe("delta1", delta1, "(0, pi/2 - theta] for the catenoid"));
  }
}

}  // namespace

std::string_view to_string(GorgeKind kind) {
  switch (kind) {
    case GorgeKind::kNeck:
      return "neck";
    case GorgeKind::kBulge:
      return "bulge";
    case GorgeKind::kEndpoint1:
      return "endpoint1";
    case GorgeKind::kEndpoint2:
      return "endpoint2";
  }
  return "unknown";
}

// Catenoid (exact at s = 0, r = 1). With y = a cosh((x − x_m)/a) through the contact
// point (cos δ1, sin δ1) with slope tan φ0, φ0 = δ1 + θ − π/2:
//   cosh((x1 − x_m)/a) = 1/cos φ0 = 1/sin β  (β = δ1 + θ)  ⇒  a = sin δ1 sin β,
//   (x_m − x1)/a = asinh(−tan φ0) = asinh(cot β) = −ln tan(β/2) =: U,
//   L = 2 x_m = 2(cos δ1 + a U), d = L − 2,  F = 2π y cos φ = 2π a,
//   ∫π y² dx = π a³ [U + sinh U cosh U] = π (a³ U + sin³δ1 sin β cos β),
// the last using sinh U = cot β, cosh U = 1/sin β.
CatenoidBridge catenoid_from_filling_angle(double theta, double delta1) {
  check_theta(theta);
  check_delta1(delta1);
  CatenoidBridge b;
  b.theta = theta;
  b.delta1 = delta1;
  const double beta = delta1 + theta;
  if (beta > 0.5 * kPi) {
    b.reason =
        "delta1 + theta > pi/2: the catenoid through the contact line has no neck between the "
        "spheres";
    return b;
  }
  const double u = catenoid_u(theta, delta1);
  const double a = std::sin(delta1) * std::sin(beta);
  b.neck_radius = a;
  b.neck_x = std::cos(delta1) + a * u;
  b.gap = catenoid_gap(theta, delta1);
  b.force = 2.0 * kPi * a;
  const double profile_volume =
      kPi * (a * a * a * u + std::pow(std::sin(delta1), 3) * std::sin(beta) * std::cos(beta));
  b.volume = profile_volume - solid_in_slab(1.0, b.gap, delta1, delta1);
  b.ok = true;
  return b;
}

double catenoid_gap(double theta, double delta1) {
  check_theta(theta);
  check_delta1(delta1);
  check_catenoid_delta1(theta, delta1);
  return catenoid_gap_of(theta, delta1);
}

double catenoid_gap_derivative(double theta, double delta1) {
  check_theta(theta);
  check_delta1(delta1);
  check_catenoid_delta1(theta, delta1);
  return catenoid_gap_derivative_of(theta, delta1);
}

CatenoidRupture catenoid_rupture(double theta) {
  check_theta(theta);
  CatenoidRupture rupture;
  // d'(δ1) > 0 as δ1 → 0 (−4δ(1 + ln(δ/2)) at θ = 0, 2 sin θ U(θ) otherwise) and
  // d'(π/2 − θ) = −4 cos θ < 0: a sign change brackets the fold.
  double lo = 1e-10;
  double hi = 0.5 * kPi - theta;
  const auto derivative = [theta](double delta1) noexcept {
    return catenoid_gap_derivative_of(theta, delta1);
  };
  if (!(derivative(lo) > 0.0 && derivative(hi) < 0.0)) {
    rupture.reason = "d'(delta1) does not change sign on (0, pi/2 - theta)";
    return rupture;
  }
  // Brent to a few ulps (SearchTolerance's default relative tolerance).
  try {
    rupture.delta1 = detail::find_root(derivative, lo, hi, {});
  } catch (const detail::GslError& e) {
    rupture.reason = std::string("fold of d(delta1): ") + e.what();
    return rupture;
  }
  const CatenoidBridge b = catenoid_from_filling_angle(theta, rupture.delta1);
  rupture.gap = b.gap;
  rupture.volume = b.volume;
  rupture.force = b.force;
  rupture.ok = true;
  return rupture;
}

CatenoidBridge catenoid_at_gap(double theta, double gap) {
  check_theta(theta);
  check_gap(gap);
  CatenoidBridge none;
  none.theta = theta;
  none.gap = gap;
  const CatenoidRupture rupture = catenoid_rupture(theta);
  if (!rupture.ok) {
    none.reason = rupture.reason;
    return none;
  }
  if (gap > rupture.gap) {
    std::ostringstream out;
    out.precision(12);
    out << "gap above the catenoid rupture gap " << rupture.gap << ": no bridge";
    none.reason = out.str();
    return none;
  }
  const double delta_end = 0.5 * kPi - theta;
  const double gap_end = catenoid_gap(theta, delta_end);
  if (gap < gap_end) {
    none.reason = "overlap deeper than the end of the catenoid family, 2 sin(theta) - 2";
    return none;
  }
  // d(δ1) decreases from d_rupt to gap_end on [δ_fold, π/2 − θ].
  const auto excess = [theta, gap](double x) noexcept { return catenoid_gap_of(theta, x) - gap; };
  try {
    return catenoid_from_filling_angle(theta,
                                       detail::find_root(excess, rupture.delta1, delta_end, {}));
  } catch (const detail::GslError& e) {
    none.reason = std::string("filling angle at the gap: ") + e.what();
    return none;
  }
}

double catenoid_profile(const CatenoidBridge& bridge, double x) {
  const double a = bridge.neck_radius;
  return a * std::cosh((x - bridge.neck_x) / a);
}

// ----- toroidal -------------------------------------------------------------------

ToroidalBridge toroidal_from_filling_angle(double ratio, double theta, double gap, double delta1) {
  check_ratio(ratio);
  check_theta(theta);
  check_gap(gap);
  check_delta1(delta1);
  ToroidalBridge b = toroidal_geometry(ratio, theta, gap, delta1);
  if (!b.ok) return b;
  b.volume = arc_volume(b) - solid_in_slab(ratio, gap, delta1, b.delta2);
  return b;
}

ArcPoint toroidal_profile_point(const ToroidalBridge& bridge, double sigma) {
  return arc_point(bridge.x1, bridge.y1, bridge.phi1, bridge.arc_curvature, sigma);
}

ToroidalBridge toroidal_at_suction(double ratio, double theta, double suction, double gap,
                                   const ToroidalSearch& search) {
  check_ratio(ratio);
  check_theta(theta);
  check_suction(suction);
  check_gap(gap);
  check_search(search);
  ToroidalBridge none;
  none.ratio = ratio;
  none.theta = theta;
  none.gap = gap;
  none.suction = suction;

  // excess(δ1) = s_implied(δ1) − s; NaN where the toroidal bridge does not exist.
  constexpr double kInvalid = std::numeric_limits<double>::quiet_NaN();
  const auto excess = [&](double delta1) {
    const ToroidalBridge b = toroidal_geometry(ratio, theta, gap, delta1);
    return b.ok ? b.suction - suction : kInvalid;
  };

  // 1. Scan δ1 = δmax t², t uniform: dense near 0, where s ~ 2/δ1² at contact.
  const int n = search.scan_points;
  std::vector<double> delta(n);
  std::vector<double> value(n);
  int best = -1;
  for (int i = 0; i < n; ++i) {
    const double t = static_cast<double>(i + 1) / n;
    delta[i] = search.delta1_max * t * t;
    value[i] = excess(delta[i]);
    if (!std::isnan(value[i]) && (best < 0 || value[i] > value[best])) best = i;
  }
  if (best < 0) {
    none.reason = "no toroidal bridge exists at this gap for delta1 <= delta1_max";
    return none;
  }

  // 2. Refine the maximum of s(δ1) by Brent's minimiser between the valid neighbours. Near a
  // smooth maximum s varies as (δ1 − δ_peak)², so its position is only defined to ~sqrt(ε)
  // relative (the value to ε): the position tolerance is 4 sqrt(ε) δ1 plus delta1_tol.
  double peak = delta[best];
  double peak_value = value[best];
  if (best > 0 && best + 1 < n && !std::isnan(value[best - 1]) && !std::isnan(value[best + 1])) {
    detail::SearchTolerance tol;
    tol.abs_tol = search.delta1_tol;
    tol.rel_tol = 4.0 * std::sqrt(std::numeric_limits<double>::epsilon());
    try {
      const detail::Maximum max =
          detail::find_maximum(excess, delta[best - 1], peak, delta[best + 1], tol);
      if (max.value > peak_value) {
        peak = max.x;
        peak_value = max.value;
      }
    } catch (const detail::GslError& e) {
      none.reason = std::string("maximum of the implied suction: ") + e.what();
      return none;
    }
  }

  // 3. Bracket the root on the descending side of the peak.
  double lo = peak;  // excess(lo) ≥ 0
  double hi = 0.0;   // excess(hi) ≤ 0
  if (peak_value < 0.0) {
    if (best != 0) {
      std::ostringstream out;
      out.precision(12);
      out << "suction above the toroidal maximum s_max(d) = " << peak_value + suction
          << " at this gap: the gap is beyond the toroidal rupture gap";
      none.reason = out.str();
      return none;
    }
    // The maximum is at the smallest sample (d ≤ 0: s → ∞ as δ1 → 0): look below it.
    hi = delta[0];
    lo = hi;
    double f_lo = value[0];
    while (f_lo < 0.0 && lo > 1e-12) {
      lo *= 0.5;
      f_lo = excess(lo);
      if (std::isnan(f_lo)) break;
    }
    if (!(f_lo >= 0.0)) {
      none.reason = "suction too high for any toroidal bridge at this gap";
      return none;
    }
  } else {
    int i = best + 1;
    while (i < n && !std::isnan(value[i]) && value[i] > 0.0) ++i;
    if (i == n) {
      none.reason = "the stable-branch root lies beyond delta1_max";
      return none;
    }
    if (std::isnan(value[i])) {
      none.reason = "the toroidal family ends before its implied suction falls to the target";
      return none;
    }
    hi = delta[i];
  }
  detail::SearchTolerance tol;
  tol.abs_tol = search.delta1_tol;
  try {
    const double root = detail::find_root(excess, lo, hi, tol);
    return toroidal_from_filling_angle(ratio, theta, gap, root);
  } catch (const detail::GslError& e) {
    none.reason = std::string("stable-branch root: ") + e.what();
    return none;
  }
}

// ----- fits ------------------------------------------------------------------------

double derjaguin_radius(double ratio) {
  check_ratio(ratio);
  return 2.0 * ratio / (1.0 + ratio);
}

namespace {

FitForce fit_inputs(double ratio, double theta, double gap, double volume) {
  check_ratio(ratio);
  check_theta(theta);
  check_fit_gap(gap);
  check_volume(volume);
  const double radius = derjaguin_radius(ratio);
  FitForce fit;
  // Willett et al. (2000): S⁺ = (S/2) sqrt(R/V), S the full surface separation.
  fit.separation_parameter = 0.5 * gap * std::sqrt(radius / volume);
  fit.volume_ratio = volume / (radius * radius * radius);
  fit.in_validity_range = theta < kWillettThetaMax && fit.volume_ratio < kWillettVolumeMax;
  return fit;
}

}  // namespace

FitForce willett_simple(double ratio, double theta, double gap, double volume) {
  FitForce fit = fit_inputs(ratio, theta, gap, volume);
  const double sp = fit.separation_parameter;
  // Willett et al. (2000), eq. (12)-(13), in units of γ R1 with R = 2r/(1+r).
  fit.force =
      2.0 * kPi * derjaguin_radius(ratio) * std::cos(theta) / (1.0 + 2.1 * sp + 10.0 * sp * sp);
  return fit;
}

FitForce willett_numeric(double ratio, double theta, double gap, double volume) {
  FitForce fit = fit_inputs(ratio, theta, gap, volume);
  const double t1 = theta;
  const double t2 = theta * theta;
  const double l1 = std::log(fit.volume_ratio);
  const double l2 = l1 * l1;
  const double l3 = l2 * l1;
  // Willett et al. (2000), appendix; coefficients as in Yade's ViscoelasticCapillarPM,
  // with the disputed f1 L³θ² coefficient −0.00029076 (physics.md §4).
  const double f1 = (-0.44507 + 0.050832 * t1 - 1.1466 * t2) +
                    (-0.1119 - 0.000411 * t1 - 0.1490 * t2) * l1 +
                    (-0.012101 - 0.0036456 * t1 - 0.01255 * t2) * l2 +
                    (-0.0005 - 0.0003505 * t1 - 0.00029076 * t2) * l3;
  const double f2 = (1.9222 - 0.57473 * t1 - 1.2918 * t2) +
                    (-0.0668 - 0.1201 * t1 - 0.22574 * t2) * l1 +
                    (-0.0013375 - 0.0068988 * t1 - 0.01137 * t2) * l2;
  const double f3 = (1.268 - 0.01396 * t1 - 0.23566 * t2) +
                    (0.198 + 0.092 * t1 - 0.06418 * t2) * l1 +
                    (0.02232 + 0.02238 * t1 - 0.009853 * t2) * l2 +
                    (0.0008585 + 0.001318 * t1 - 0.00053 * t2) * l3;
  const double f4 = (-0.010703 + 0.073776 * t1 - 0.34742 * t2) +
                    (0.03345 + 0.04543 * t1 - 0.09056 * t2) * l1 +
                    (0.0018574 + 0.004456 * t1 - 0.006257 * t2) * l2;
  double log_force = f1;  // the S⁺ → 0 limit when f4 < 0
  const double sp = fit.separation_parameter;
  if (sp > 0.0) {
    const double ls = std::log(sp);
    log_force = f1 - f2 * std::exp(f3 * ls + f4 * ls * ls);
  } else if (!(f4 < 0.0)) {
    fit.in_validity_range = false;  // the fit has no finite contact limit here
  }
  fit.force = 2.0 * kPi * derjaguin_radius(ratio) * std::exp(log_force);
  return fit;
}

double lian_rupture_gap(double theta, double volume) {
  check_theta(theta);
  check_volume(volume);
  // Lian, Thornton & Adams (1993), J. Colloid Interface Sci. 161:138.
  return (1.0 + 0.5 * theta) * std::cbrt(volume);
}

}  // namespace bridge::analytic
