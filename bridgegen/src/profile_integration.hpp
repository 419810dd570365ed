#pragma once
// The bridge-profile ODE (physics.md §1) and its two integrators, private to
// bridgegen_core. Arclength σ (/R1) is the independent variable; the state is
// u = (x − 1, y, φ[, ∂x/∂δ1, ∂y/∂δ1, ∂φ/∂δ1]) and the integrals are
// (∫π y² dx, ∫2π y dσ, ∫2π y cos²φ dσ).
//
// Both integrators stop where the profile meets sphere 2 at the contact angle:
// g0 = φ + θ + asin(y/r) − π/2 crosses zero upwards. They also stop when the
// profile pinches off on the axis (y below kCollapseRadius) or grows longer
// than sigma_max.

#include <array>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>

#include "bridgegen/bridge_solver.hpp"

namespace bridge::detail {

inline constexpr int kStateSize = 3;    // x − 1, y, φ
inline constexpr int kVariational = 3;  // ∂(x, y, φ)/∂δ1
inline constexpr int kIntegrals = 3;    // ∫π y² dx, ∫2π y dσ, ∫2π y cos²φ dσ
/// A profile that comes this close to the axis has pinched off: no bridge.
inline constexpr double kCollapseRadius = 1e-9;

/// The parameters of the profile equations.
struct ProfileEquation {
  double suction = 0;  ///< s
  double theta = 0;    ///< θ [rad]
  double ratio = 1;    ///< r
};

/// g0 of the header comment: zero where the profile meets sphere 2 at angle θ.
inline double end_condition(const ProfileEquation& eq, double y, double phi) noexcept {
  return phi + eq.theta + std::asin(std::min(y / eq.ratio, 1.0)) - 0.5 * std::numbers::pi;
}

/// F/(γR1) from the first integral at any point of the profile.
inline double first_integral(const ProfileEquation& eq, double y, double phi) noexcept {
  return 2.0 * std::numbers::pi * y * std::cos(phi) + std::numbers::pi * eq.suction * y * y;
}

/// Derivatives of the state (n = 3 or 6 components) and of the integrals.
/// False when y ≤ 0, outside the equations' domain.
inline bool profile_derivatives(const ProfileEquation& eq, const double* u, bool with_derivative,
                                double* du, double* dq) noexcept {
  const double y = u[1];
  if (!(y > 0.0)) return false;
  const double c = std::cos(u[2]);
  const double sn = std::sin(u[2]);
  du[0] = c;
  du[1] = sn;
  du[2] = eq.suction + c / y;
  if (with_derivative) {
    // Variational equations: the Jacobian of the above times ∂u/∂δ1.
    du[3] = -sn * u[5];
    du[4] = c * u[5];
    du[5] = -c / (y * y) * u[4] - sn / y * u[5];
  }
  if (dq != nullptr) {
    using std::numbers::pi;
    dq[0] = pi * y * y * c;        // volume of revolution, dx = cos φ dσ
    dq[1] = 2.0 * pi * y;          // interface area
    dq[2] = 2.0 * pi * y * c * c;  // μ_Snw axial: n_x² = sin²φ
  }
  return true;
}

/// How a profile integration ended.
enum class ProfileStop {
  kContact,   ///< met sphere 2 at the contact angle
  kPinchOff,  ///< reached the axis
  kTooLong,   ///< longer than sigma_max without meeting sphere 2
  kFailure,   ///< the integrator failed; see `reason`
};

/// Initial conditions and stopping rules of one profile.
struct ProfileStart {
  std::array<double, kStateSize + kVariational> state{};  ///< the first 3 or 6 are used
  bool with_derivative = false;
  double sigma_max = 0.0;  ///< longest profile searched (/R1)
  double force = 0.0;      ///< F at sphere 1, for the drift monitor
};

/// What one profile integration produced.
struct ProfileRun {
  ProfileStop stop = ProfileStop::kFailure;
  std::string reason;  ///< set when stop == kFailure
  double sigma = 0.0;  ///< arclength at the end (/R1)
  std::array<double, kStateSize + kVariational> state{};
  std::array<double, kIntegrals> integrals{};
  long steps = 0;          ///< accepted steps
  long rhs_evals = 0;      ///< right-hand-side evaluations
  double force_drift = 0;  ///< max |F(σ) − F(0)|/|F(0)| over the accepted steps
};

/// One integrator of the profile equations, reused across profiles.
class ProfileIntegrator {
 public:
  virtual ~ProfileIntegrator() = default;
  virtual ProfileRun run(const ProfileEquation& eq, const ProfileStart& start) = 0;
};

/// CVODES (Adams, fixed-point), roots g0 and pinch-off, quadratures: the reference.
std::unique_ptr<ProfileIntegrator> make_cvodes_integrator(const SolverOptions& options);
/// DOP853 with the event located on the step: the fast default.
std::unique_ptr<ProfileIntegrator> make_dop853_integrator(const SolverOptions& options);

}  // namespace bridge::detail
