#pragma once
// Analytical reference models of a pendular liquid bridge between two spheres,
// used to test the exact Laplace-Young solver (bridge_solver.hpp).
//
// Conventions (physics.md §1): everything is dimensionless with the smaller
// radius R1 and the surface tension γ. r = R2/R1 ≥ 1, θ the contact angle [rad],
// s = u_c R1/γ (positive for a concave neck), d = D/R1 the surface gap (negative:
// overlap), F* = F/(γ R1) (positive attractive), V* = V/R1³. Sphere 1 is centred
// at x = 0, sphere 2 at x = L = 1 + r + d; the profile leaves sphere 1 at
// (cos δ1, sin δ1) with tangent angle φ0 = δ1 + θ − π/2 and reaches sphere 2 at
// (L − r cos δ2, r sin δ2) with φ = π/2 − θ − δ2. Volumes are ∫π y² dx between
// the contact planes minus the two spherical caps beyond them, plus the
// sphere-sphere lens when d < 0 (it would be subtracted twice), physics.md §1.
//
// All functions are pure. Inputs outside the documented ranges throw
// std::invalid_argument naming the parameter and its range; a valid input for
// which the model has no bridge returns ok == false with a reason.

#include <string>
#include <string_view>

namespace bridge::analytic {

// ---------------------------------------------------------------------------
// Catenoid: the exact solution at s = 0 between equal spheres (r = 1).
// ---------------------------------------------------------------------------

/// An exact zero-suction bridge between equal spheres: y = a cosh((x − x_m)/a).
struct CatenoidBridge {
  bool ok = false;
  std::string reason;        ///< why ok is false (empty when ok)
  double theta = 0.0;        ///< contact angle [rad]
  double delta1 = 0.0;       ///< filling angle on either sphere [rad] (δ2 = δ1)
  double gap = 0.0;          ///< d = D/R1
  double force = 0.0;        ///< F/(γ R1) = 2π a
  double volume = 0.0;       ///< V/R1³ (profile volume − 2 caps + lens in the slab)
  double neck_radius = 0.0;  ///< a = sin δ1 sin(δ1 + θ), /R1
  double neck_x = 0.0;       ///< x_m = L/2, abscissa of the neck /R1 (sphere 1 at 0)
};

/// The catenoid that leaves sphere 1 at filling angle `delta1`.
/// @param theta  contact angle [rad], [0, 80°]
/// @param delta1 filling angle [rad], (0, π); the family exists for δ1 ≤ π/2 − θ
///               (a neck between the contact lines); beyond, ok == false.
/// Exact (closed form, ~1e-15 relative).
CatenoidBridge catenoid_from_filling_angle(double theta, double delta1);

/// Gap of the catenoid family, d(δ1) = 2 cos δ1 − 2 − 2 sin δ1 sin(δ1+θ) ln tan((δ1+θ)/2),
/// and its derivative d'(δ1) = −4 sin δ1 − 2 sin(2δ1+θ) ln tan((δ1+θ)/2). Lengths /R1.
/// Same ranges as catenoid_from_filling_angle, δ1 ≤ π/2 − θ.
double catenoid_gap(double theta, double delta1);
double catenoid_gap_derivative(double theta, double delta1);

/// Fold of the catenoid family: the largest gap with a zero-suction bridge.
struct CatenoidRupture {
  bool ok = false;
  std::string reason;
  double delta1 = 0.0;  ///< filling angle at the fold [rad]
  double gap = 0.0;     ///< d_rupt = D_rupt/R1
  double volume = 0.0;  ///< V/R1³ at the fold
  double force = 0.0;   ///< F/(γ R1) at the fold
};

/// Rupture (fold of d(δ1)) of the s = 0 bridge between equal spheres.
/// @param theta contact angle [rad], [0, 80°]. Root of d'(δ1) to ~1e-15 in δ1.
CatenoidRupture catenoid_rupture(double theta);

/// The stable (larger δ1, larger volume) catenoid at gap `gap`.
/// @param theta contact angle [rad], [0, 80°]
/// @param gap   d = D/R1, finite and > −2; ok == false above the rupture gap or below
///              d(π/2 − θ) = 2 sin θ − 2 (the family ends where the neck reaches the
///              contact line). δ1 to ~1e-14 (~1e-8 within 1e-12 of the fold).
CatenoidBridge catenoid_at_gap(double theta, double gap);

/// Profile radius y(x) = a cosh((x − x_m)/a) of a catenoid (x /R1, sphere 1 at 0).
double catenoid_profile(const CatenoidBridge& bridge, double x);

// ---------------------------------------------------------------------------
// Toroidal (circular-arc) approximation, unequal spheres (Lian, Thornton &
// Adams 1993, generalised to r ≠ 1): the meridian is a circle arc meeting both
// spheres at the contact angle θ.
// ---------------------------------------------------------------------------

/// Where the implied suction and the gorge force are evaluated.
enum class GorgeKind {
  kNeck,       ///< interior point with φ = 0 and a concave arc: the neck (Lian's gorge)
  kBulge,      ///< interior point with φ = 0 and a convex arc (barrel bridge)
  kEndpoint1,  ///< the arc has no horizontal tangent; evaluated at its end on sphere 1
  kEndpoint2,  ///< same, at its end on sphere 2
};
std::string_view to_string(GorgeKind kind);

/// One toroidal bridge.
struct ToroidalBridge {
  bool ok = false;
  std::string reason;
  double ratio = 1.0;   ///< r = R2/R1
  double theta = 0.0;   ///< contact angle [rad]
  double gap = 0.0;     ///< d = D/R1
  double delta1 = 0.0;  ///< filling angle on sphere 1 [rad]
  double delta2 = 0.0;  ///< filling angle on sphere 2 [rad]
  /// Signed arc curvature 1/ρ1 (R1 units): > 0 concave meniscus (centre outside the liquid).
  double arc_curvature = 0.0;
  double arc_radius = 0.0;    ///< ρ1 = 1/arc_curvature (±inf for a straight meridian), /R1
  double arc_length = 0.0;    ///< meridian length between the contact lines, /R1
  double phi1 = 0.0;          ///< tangent angle at sphere 1, δ1 + θ − π/2 [rad]
  double phi2 = 0.0;          ///< tangent angle at sphere 2, π/2 − θ − δ2 [rad]
  double x1 = 0.0, y1 = 0.0;  ///< contact point on sphere 1, /R1
  double x2 = 0.0, y2 = 0.0;  ///< contact point on sphere 2, /R1
  double neck_radius = 0.0;   ///< smallest y on the arc, /R1
  GorgeKind gorge = GorgeKind::kNeck;
  double gorge_radius = 0.0;  ///< ρ2: y at the gorge (the point of the arc nearest φ = 0), /R1
  double gorge_x = 0.0;       ///< abscissa of the gorge, /R1
  double gorge_phi = 0.0;     ///< tangent angle there (0 unless the gorge is an endpoint)
  /// Implied suction s = 1/ρ1 − cos φ_g/ρ2 (= 1/ρ1 − 1/ρ2 at an interior gorge): the
  /// Laplace pressure (physics.md §1: s = dφ/dσ − cos φ/y) evaluated at the gorge.
  double suction = 0.0;
  double force_gorge = 0.0;      ///< 2π ρ2 cos φ_g + π s ρ2², F/(γ R1)
  double force_boundary1 = 0.0;  ///< 2π sin δ1 sin(δ1+θ) + π s sin²δ1, F/(γ R1)
  double force_boundary2 = 0.0;  ///< 2π r sin δ2 sin(δ2+θ) + π s r² sin²δ2, F/(γ R1)
  double volume = 0.0;           ///< V/R1³
};

/// A point of a toroidal meridian at arclength `sigma` from sphere 1 (all /R1).
struct ArcPoint {
  double x = 0.0;
  double y = 0.0;
  double phi = 0.0;  ///< tangent angle [rad]
};

/// The toroidal bridge leaving sphere 1 at filling angle `delta1`.
/// @param ratio  r = R2/R1, [1, 1000]
/// @param theta  contact angle [rad], [0, 80°]
/// @param gap    d = D/R1, finite and > −2
/// @param delta1 filling angle on sphere 1 [rad], (0, π)
/// Closed-form geometry (δ2, ρ1, ρ2 to ~1e-15); volume by 24-point Gauss-Legendre
/// quadrature along the arc (~1e-15 relative). As a model of the true bridge the
/// force is within a few % near contact, ~10 % towards rupture (Lian et al. 1993).
/// ok == false when the contact point is inside sphere 2, the arc would have to
/// wrap round, reaches the axis, or δ2 is outside (0, π).
ToroidalBridge toroidal_from_filling_angle(double ratio, double theta, double gap, double delta1);

/// Search options of toroidal_at_suction.
struct ToroidalSearch {
  double delta1_max = 2.0;    ///< largest δ1 searched [rad], (0, π) (the solver's default)
  int scan_points = 400;      ///< samples of s(δ1) used to bracket the peak, [16, 1e6]
  double delta1_tol = 1e-14;  ///< absolute tolerance on the returned δ1 [rad], (0, 1e-6]
};

/// The toroidal bridge at gap `gap` whose implied suction equals `suction`, on the
/// stable branch. At fixed d the implied suction s(δ1) rises from −∞ (arc touching
/// the axis) or +∞ (d ≤ 0, δ1 → 0) to a maximum s_max(d) and then falls; the
/// physical bridge is the root with the larger δ1, where ds/dδ1 < 0 (the same
/// branch as the larger-δ1 root of d(δ1) at fixed s: s_max(d) is the inverse of the
/// rupture gap d_rupt(s)). ok == false when suction > s_max(d) (beyond the toroidal
/// rupture) or when the root lies beyond delta1_max.
/// @param ratio [1, 1000]; @param theta [0, 80°]; @param suction s, [−10, 1e5];
/// @param gap d, finite and > −2.
ToroidalBridge toroidal_at_suction(double ratio, double theta, double suction, double gap,
                                   const ToroidalSearch& search = {});

/// Point of the meridian of `bridge` at arclength sigma ∈ [0, arc_length] from sphere 1.
ArcPoint toroidal_profile_point(const ToroidalBridge& bridge, double sigma);

// ---------------------------------------------------------------------------
// Willett et al. (2000) closed forms and the Lian et al. (1993) rupture estimate.
// ---------------------------------------------------------------------------

/// Derjaguin radius 2 R1 R2/(R1 + R2) in units of R1: 2r/(1 + r). @param ratio [1, 1000].
double derjaguin_radius(double ratio);

/// A force from a closed-form fit.
struct FitForce {
  double force = 0.0;                 ///< F/(γ R1), attractive positive
  double separation_parameter = 0.0;  ///< S⁺ = (S/2) sqrt(R/V), R the Derjaguin radius
  double volume_ratio = 0.0;          ///< V/R³, R the Derjaguin radius
  bool in_validity_range = false;     ///< θ < 50° and V/R³ < 0.1 (Willett et al. 2000)
};

/// Willett et al. (2000), Langmuir 16:9396, eq. (12)-(13), simple closed form:
/// F = 2π R cos θ / (1 + 2.1 S⁺ + 10 S⁺²), S⁺ = (S/2) sqrt(R/V), R = 2r/(1+r).
/// Stated valid for θ < 50° and V/R³ < 0.1; its error grows with the gap (≈13 % at
/// S/R = 0.1, V/R³ = 0.01, physics.md §4). Derived for equal spheres; unequal spheres
/// through the Derjaguin radius, as Willett et al. propose.
/// @param ratio [1, 1000]; @param theta [0, 80°] (result flagged outside < 50°);
/// @param gap S/R1 ≥ 0, finite; @param volume V/R1³ > 0, finite.
FitForce willett_simple(double ratio, double theta, double gap, double volume);

/// Willett et al. (2000) full numerical fit (their appendix):
/// ln(F/(2πγR)) = f1 − f2 exp(f3 ln S⁺ + f4 ln² S⁺), f_i polynomials in θ and ln(V/R³).
/// Coefficients as implemented in Yade (ViscoelasticCapillarPM), with the L³θ² term of
/// f1 = −0.00029076 (physics.md §4; it reproduces the exact catenoid to < 2 % at
/// θ = 20-40°, V/R³ < 0.1, where −0.0029076 is 4-24 % off). The fit's own domain is
/// not confirmed from the paper: the flag is the closed form's (θ < 50°, V/R³ < 0.1).
/// Same inputs as willett_simple; at gap 0 the S⁺ → 0 limit exp(f1) is returned
/// (f4 ≤ −0.078 < 0 for θ ≤ 50°, 1e-5 ≤ V/R³ ≤ 0.1; where f4 ≥ 0 the flag is cleared).
FitForce willett_numeric(double ratio, double theta, double gap, double volume);

/// Lian, Thornton & Adams (1993) rupture estimate D_rupt = (1 + θ/2) V^(1/3), θ in rad.
/// The source states it in lengths /R and volume /R³ (equal spheres); being
/// homogeneous of degree one in length it reads the same in any unit, so with
/// lengths /R1 and V/R1³ it returns D_rupt/R1 for unequal spheres too (it does not
/// depend on r at all; it is an equal-sphere fit at fixed volume, not a fold at
/// fixed suction). @param theta [0, 80°]; @param volume V/R1³ > 0, finite.
double lian_rupture_gap(double theta, double volume);

}  // namespace bridge::analytic
