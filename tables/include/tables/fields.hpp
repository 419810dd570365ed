#pragma once
// The quantities of one liquid bridge, shared by the solver (bridgegen), the
// tables (tables/) and the DEM. Everything is dimensionless with the smaller
// radius R1 and the surface tension γ (physics.md §1): lengths /R1, force
// /(γ R1), volume and volume-like tensors /R1³, areas and area-like tensors /R1².
// Tensors are diagonal in the bridge frame (e1 along the branch, sphere 1 → 2):
// "axial" is the e1 e1 component, "transverse" the e2 e2 = e3 e3 one.

#include <array>
#include <cstddef>
#include <numbers>
#include <string_view>

namespace tables {

struct BridgeQuantities {
  double delta1 = 0;               ///< filling angle on sphere 1 [rad]
  double delta2 = 0;               ///< filling angle on sphere 2 [rad]
  double force = 0;                ///< capillary force F/(γ R1), > 0 attractive
  double volume = 0;               ///< liquid volume V/R1³ (μ_Vw = volume · δ)
  double area_nw = 0;              ///< liquid-gas interface area /R1²
  double area_sw1 = 0;             ///< wetted area of sphere 1 /R1²
  double area_sw2 = 0;             ///< wetted area of sphere 2 /R1²
  double neck_radius = 0;          ///< smallest profile radius /R1
  double rupture_gap = 0;          ///< d_rupt = D_rupt/R1 of this (r, s, θ)
  double mu_ssw_axial = 0;         ///< μ_Ssw /R1³
  double mu_ssw_transverse = 0;    ///< μ_Ssw /R1³
  double mu_snw_axial = 0;         ///< μ_Snw /R1²
  double mu_snw_transverse = 0;    ///< μ_Snw /R1²
  double mu_gamma_axial = 0;       ///< μ_Γ /R1²
  double mu_gamma_transverse = 0;  ///< μ_Γ /R1²
};

/// Name, normalisation and member of each quantity, in output order. Every
/// writer (JSON, CSV, HDF5) and reader iterates this one list.
struct QuantityInfo {
  std::string_view name;
  std::string_view normalisation;
  double BridgeQuantities::*member;
};

inline constexpr std::array<QuantityInfo, 15> kQuantities{{
    {"delta1", "rad", &BridgeQuantities::delta1},
    {"delta2", "rad", &BridgeQuantities::delta2},
    {"force", "F/(gamma R1)", &BridgeQuantities::force},
    {"volume", "V/R1^3", &BridgeQuantities::volume},
    {"area_nw", "S/R1^2", &BridgeQuantities::area_nw},
    {"area_sw1", "S/R1^2", &BridgeQuantities::area_sw1},
    {"area_sw2", "S/R1^2", &BridgeQuantities::area_sw2},
    {"neck_radius", "y/R1", &BridgeQuantities::neck_radius},
    {"rupture_gap", "D/R1", &BridgeQuantities::rupture_gap},
    {"mu_ssw_axial", "mu/R1^3", &BridgeQuantities::mu_ssw_axial},
    {"mu_ssw_transverse", "mu/R1^3", &BridgeQuantities::mu_ssw_transverse},
    {"mu_snw_axial", "mu/R1^2", &BridgeQuantities::mu_snw_axial},
    {"mu_snw_transverse", "mu/R1^2", &BridgeQuantities::mu_snw_transverse},
    {"mu_gamma_axial", "mu/R1^2", &BridgeQuantities::mu_gamma_axial},
    {"mu_gamma_transverse", "mu/R1^2", &BridgeQuantities::mu_gamma_transverse},
}};

inline constexpr std::size_t kQuantityCount = kQuantities.size();

/// Volume /R1³ of the lens shared by spheres of radii 1 and r at gap d = D/R1
/// (0 when d >= 0). The liquid volume of an overlapping pair adds it back
/// (physics.md §1); it has a kink in curvature at contact, so tables
/// interpolate volume - lens, which is smooth through d = 0.
inline double lens_volume(double ratio, double gap) {
  const double overlap = -gap;
  if (!(overlap > 0.0)) return 0.0;
  const double l = 1.0 + ratio + gap;  // centre distance
  return std::numbers::pi * overlap * overlap *
         (l * l + 2.0 * l * (1.0 + ratio) - 3.0 * (ratio - 1.0) * (ratio - 1.0)) / (12.0 * l);
}

}  // namespace tables
