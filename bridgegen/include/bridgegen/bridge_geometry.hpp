#pragma once
// Closed-form pieces of a bridge (physics.md §1-2): everything that depends
// only on the filling angles, plus the assembly of a profile's quadratures into
// the full set of quantities. Dimensionless with R1 and γ.

#include "bridgegen/bridge_solver.hpp"
#include "tables/fields.hpp"

namespace bridge {

/// Smallest gap accepted by the solver (D/R1): a small overlap.
inline constexpr double kGapMin = -0.1;

/// Profile state where it meets sphere 2.
struct ProfileEnd {
  double x_from_pole = 0;  ///< axial position /R1 minus 1 (sphere 1 centred at 0, pole at 1)
  double y = 0;            ///< distance from the axis /R1
  double phi = 0;          ///< tangent angle to the axis [rad]
};

/// Integrals along the profile (arclength σ /R1).
struct ProfileIntegrals {
  double revolution_volume = 0;  ///< ∫ π y² dx
  double area = 0;               ///< ∫ 2π y dσ
  double snw_axial = 0;          ///< ∫ 2π y cos²φ dσ
};

/// F/(γR1) from the first integral at the contact line on sphere 1.
double capillary_force_at_sphere1(const BridgeParams& params, double delta1);

/// Volume of the cap of a sphere of radius `radius` beyond the plane of filling angle `delta`.
double cap_volume(double radius, double delta);

/// 1 − cos(angle), accurate for tiny angles.
double one_minus_cos(double angle);

/// Volume of the lens shared by spheres of radii 1 and r at gap d (0 when d ≥ 0).
double lens_volume(double ratio, double gap);

/// Gap d = L − 1 − r implied by a profile ending at `end` on sphere 2.
double gap_at_end(const BridgeParams& params, const ProfileEnd& end);

/// All quantities of the bridge that leaves sphere 1 at `delta1` and ends at `end`
/// (rupture_gap left at 0).
tables::BridgeQuantities bridge_quantities(const BridgeParams& params, double delta1,
                                           const ProfileEnd& end,
                                           const ProfileIntegrals& integrals);

/// Residuals of the per-bridge μUNSAT identity (physics.md §2),
/// s (μ_Vw + μ_Ssw) + (μ_Snw + μ_Γ) − F L e1⊗e1, relative to its largest term.
/// μ_Vw here excludes the overlap lens (the identity is written with whole caps),
/// so both residuals vanish for any exact solution, overlapping or not.
struct IdentityResidual {
  double axial = 0;
  double transverse = 0;
};
IdentityResidual identity_residual(const BridgeParams& params, double gap,
                                   const tables::BridgeQuantities& q);

}  // namespace bridge
