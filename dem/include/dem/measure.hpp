#pragma once
// Packing-scale measurements (paper Eqs. 3, 11, 12, 17-21; physics.md §3). Stresses are
// compression positive; axis 1 of the paper is x (index 0), 2 and 3 are y and z.

#include <array>

#include "dem/simulation.hpp"
#include "dem/vec3.hpp"

namespace dem {

struct Measurement {
  double volume = 0.0;                     ///< m^3, box volume between the wall planes
  std::array<double, 3> box_length{};      ///< m
  std::array<double, 3> wall_stress{};     ///< Pa, Σ_aa from the wall forces
  Sym3 contact_stress;                     ///< Pa, σ^cont, Eq. 3 (symmetric part)
  double p = 0.0, q = 0.0;                 ///< Pa, (Σ11+Σ22+Σ33)/3 and Σ11 - (Σ22+Σ33)/2
  double p_cont = 0.0, q_cont = 0.0;       ///< Pa, same for σ^cont
  double q_cont_mises = 0.0;               ///< Pa, sqrt(3 J2) of σ^cont
  std::array<double, 3> principal_cont{};  ///< Pa, principal values of σ^cont, descending
  double porosity = 0.0;                   ///< n = 1 - V_s / V (-), Eq. 11
  double coordination = 0.0;               ///< z_c (-), Eq. 12, sphere-sphere contacts only
  double coordination_walls = 0.0;         ///< z_c (-), Eq. 12 with each sphere's wall contacts
                                           ///< in its count (Yade's avgNumInteractions)
  double porosity_inner = 0.0;             ///< n of the inner box one D_max from the walls, spheres
                                           ///< counted by centre (estimate free of wall layers)
  double coordination_inner = 0.0;         ///< z_c of the spheres whose centre is in that inner box
  long long contacts = 0;                  ///< N_c, sphere-sphere contacts
  long long wall_contacts = 0;             ///< sphere-wall contacts
  long long rattlers = 0;                  ///< N_0 + N_1
  double elastic_energy = 0.0;             ///< e_el (J/m^3), Eq. 21, all contacts incl. walls
  double unbalanced_force_ratio = 0.0;     ///< mean |net force| / mean |contact force| (-)
  double kinetic_energy = 0.0;             ///< J, translational + rotational (half-step v)
  double stress_mismatch = 0.0;            ///< max_a |Σ_aa - σ^cont_aa| / p (-)
  std::array<double, 3> strain_rate{};     ///< 1/s, -dL_a/dt / L_a (compression positive)
  double inertial_number = 0.0;            ///< I = max|ε̇_a| D̄ sqrt(ρ / p) (-)
};

/// Measures the current state. Serial, O(N + pairs): call at output intervals, not per step.
Measurement measure(const Simulation& sim);

/// Unbalanced force ratio alone (cheaper than measure()), used by stage termination checks.
double unbalanced_force_ratio(const Simulation& sim);

}  // namespace dem
