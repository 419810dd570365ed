#pragma once
// Invariants and principal values of a symmetric stress tensor (Pa, compression positive), for
// the measurements of output steps. Computed with Eigen (stress_invariants.cpp); the hot loops
// keep their own fixed-size types (vec3.hpp).

#include <array>

#include "dem/vec3.hpp"

namespace dem {

struct StressInvariants {
  double p = 0.0;        ///< Pa, mean stress tr σ / 3 (paper Eqs. 17, 19)
  double q = 0.0;        ///< Pa, σ11 − (σ22 + σ33)/2 with axis 1 = x (paper Eqs. 18, 20)
  double q_mises = 0.0;  ///< Pa, sqrt(3 J2), J2 = s:s/2 with s the deviator: frame independent
  std::array<double, 3> principal{};  ///< Pa, eigenvalues σ_I ≥ σ_II ≥ σ_III
};

/// p, q, sqrt(3 J2) and the principal stresses of `s` (an eigenvalue solver for symmetric
/// matrices: accurate to rounding relative to the largest |σ|, also for repeated eigenvalues).
StressInvariants stress_invariants(const Sym3& s);

}  // namespace dem
