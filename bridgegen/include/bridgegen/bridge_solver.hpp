#pragma once
// Exact axisymmetric Laplace-Young solver for a liquid bridge between two
// spheres (physics.md §1-2), integrated with DOP853 (default) or CVODES (the
// reference). All quantities are
// dimensionless: lengths /R1 (R1 the smaller radius), pressure /(γ/R1).

#include <memory>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

#include "tables/fields.hpp"

namespace bridge {

/// Physical parameters of one bridge family (everything but the gap).
struct BridgeParams {
  double ratio = 1.0;    ///< r = R2/R1, allowed [1, 1000]
  double theta = 0.0;    ///< contact angle [rad], allowed [0, 80°]
  double suction = 1.0;  ///< s = u_c R1/γ, allowed [-10, 1e5]; 0 is the catenoid

  /// Throws std::invalid_argument naming the parameter and its allowed range. Suction down to
  /// −10 (convex bridges): profiles, rupture and solve at a given fold, fixed-volume rupture.
  void validate() const;
  /// validate() with the imposed-suction range s in [0, 1e5] of solve_batch and family (the
  /// model of the tables and the DEM; at r = 1 no fold is found below s ≈ −1 to −1.5).
  void validate_imposed_suction() const;
  /// True exactly when validate_imposed_suction() accepts the parameters: a check of many
  /// points without exceptions, which then calls it to name the first one refused.
  bool in_imposed_range() const noexcept {
    // & rather than &&: no branch, so that a loop over many points vectorises.
    return (ratio >= 1.0) & (ratio <= kRatioMax) & (theta >= 0.0) & (theta <= kThetaMax + 1e-12) &
           (suction >= kImposedSuctionMin) & (suction <= kSuctionMax);
  }

  static constexpr double kRatioMax = 1000.0;
  static constexpr double kThetaMax = 80.0 * std::numbers::pi / 180.0;  ///< rad
  /// Negative suction (convex, barrel-shaped bridges) is allowed down to here: the
  /// fixed-volume rupture search and the references scan it.
  static constexpr double kSuctionMin = -10.0;
  /// The imposed-suction model (solve_batch, family, the tables) starts at 0.
  static constexpr double kImposedSuctionMin = 0.0;
  static constexpr double kSuctionMax = 1e5;
};

/// Integrator of the profile ODE.
enum class Integrator {
  kDop853,  ///< Dormand-Prince 8(5,3), event located on the step: ~10x faster
  kCvodes,  ///< CVODES Adams with root-finding and quadratures: the reference
};
std::string_view to_string(Integrator integrator);
/// "dop853" or "cvodes"; throws std::invalid_argument naming the allowed values.
Integrator parse_integrator(const std::string& name);

/// Integration and search tolerances. Defaults give ~1e-10 relative accuracy.
struct SolverOptions {
  Integrator integrator = Integrator::kDop853;
  double rel_tol = 1e-12;      ///< local relative tolerance per step, (0, 1e-3]
  double abs_tol = 1e-14;      ///< local absolute tolerance (lengths /R1), (0, 1e-3]
  long max_steps = 100000;     ///< step limit per profile
  int max_order = 12;          ///< CVODES Adams order limit, [1, 12]
  double delta1_max = 2.0;     ///< largest filling angle on sphere 1 searched [rad], (0, π)
  double gap_rel_tol = 1e-13;  ///< tolerance of the δ1 root for a target gap (relative to δ1)

  /// Throws std::invalid_argument naming the option and its allowed range.
  void validate() const;
};

enum class Status {
  kOk,                 ///< a stable bridge exists and was solved
  kNoBridge,           ///< gap beyond the rupture gap: no bridge (not an error)
  kFillingAngleLimit,  ///< the gap needs δ1 > delta1_max (too deep an overlap)
  kSolverFailure,      ///< the integrator or the search failed; see `reason`
};
std::string_view to_string(Status status);

/// Cost and self-check of one solve.
struct SolverStats {
  long profiles = 0;         ///< profile integrations
  long steps = 0;            ///< integrator steps, all profiles
  long rhs_evals = 0;        ///< right-hand-side evaluations, all profiles
  double force_drift = 0.0;  ///< max |F(σ) - F(0)|/F(0) along the final profile
};

/// One member of the δ1 family: the profile that leaves sphere 1 at `delta1`.
struct Profile {
  Status status = Status::kSolverFailure;
  std::string reason;
  double gap = 0.0;         ///< d = D/R1 at which sphere 2 meets the profile at angle θ
  double dgap_ddelta1 = 0;  ///< d'(δ1), from the variational equations (if requested)
  tables::BridgeQuantities quantities;  ///< rupture_gap is left at 0 here
  SolverStats stats;
};

/// Fold of the δ1 family: the largest gap with a bridge.
struct Rupture {
  Status status = Status::kSolverFailure;
  std::string reason;
  double delta1 = 0.0;         ///< filling angle at the fold [rad]
  double gap = 0.0;            ///< d_rupt
  double gap_curvature = 0.0;  ///< d''(δ1) at the fold (< 0), from the secant
  SolverStats stats;
};

/// Result of solving one bridge at a given gap, on the stable branch.
struct BridgeResult {
  Status status = Status::kSolverFailure;
  std::string reason;
  double gap = 0.0;
  tables::BridgeQuantities quantities;  ///< valid when status == kOk
  SolverStats stats;
};

/// One row of `family`: a profile with its branch.
struct FamilyPoint {
  Profile profile;
  bool stable = false;  ///< δ1 above the fold: the physical branch under imposed suction
};

/// Owns its profile integrators and reuses them across solves. Not thread-safe:
/// use one solver per thread.
class BridgeSolver {
 public:
  explicit BridgeSolver(SolverOptions options = {});
  ~BridgeSolver();
  BridgeSolver(BridgeSolver&&) noexcept;
  BridgeSolver& operator=(BridgeSolver&&) noexcept;
  BridgeSolver(const BridgeSolver&) = delete;
  BridgeSolver& operator=(const BridgeSolver&) = delete;

  const SolverOptions& options() const;

  /// Integrates the profile leaving sphere 1 at filling angle `delta1` [rad].
  Profile integrate_profile(const BridgeParams& params, double delta1,
                            bool with_derivative = false);

  /// Locates the fold of the δ1 family (d_rupt to ~1e-12 relative).
  Rupture rupture(const BridgeParams& params);

  /// Stable bridge at dimensionless gap `gap` (negative: overlap).
  BridgeResult solve(const BridgeParams& params, double gap);
  /// Same, reusing a rupture already located for these params (sweeps over gap).
  BridgeResult solve(const BridgeParams& params, double gap, const Rupture& rupture);

  /// `samples` profiles with δ1 spread over (0, delta1_max], plus the fold itself. Throws
  /// std::invalid_argument unless params.validate_imposed_suction() holds and `samples` is in
  /// [kMinFamilySamples, kMaxFamilySamples].
  std::vector<FamilyPoint> family(const BridgeParams& params, int samples);
  static constexpr int kMinFamilySamples = 2;
  static constexpr int kMaxFamilySamples = 1000000;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bridge
