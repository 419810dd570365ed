#pragma once
// Many independent bridges solved in parallel (OpenMP), one solver per thread.
// Rows that share (r, θ, s) with the previous row of the same thread reuse its
// rupture search, so sweeps over the gap cost one fold search per family.

#include <functional>
#include <limits>
#include <vector>

#include "bridgegen/bridge_solver.hpp"

namespace bridge {

/// One bridge to solve: family parameters and dimensionless gap.
struct BatchPoint {
  BridgeParams params;
  double gap = 0.0;  ///< d = D/R1, allowed [-0.1, inf)

  /// Throws std::invalid_argument naming the parameter and its allowed range (suction
  /// [0, 1e5]: BridgeParams::validate_imposed_suction).
  void validate() const;
  /// True exactly when validate() accepts the point (no exception).
  bool in_range() const noexcept {
    return params.in_imposed_range() & (gap >= -0.1) & (gap <= std::numeric_limits<double>::max());
  }
};

/// Called from one thread at a time with the number of rows done so far.
using ProgressCallback = std::function<void(long done, long total)>;

/// Solves every point (results in input order). Inputs must be validated by the
/// caller; a row that throws anyway is returned as kSolverFailure with the reason.
std::vector<BridgeResult> solve_batch(const std::vector<BatchPoint>& points,
                                      const SolverOptions& options, int threads,
                                      const ProgressCallback& progress = {});

}  // namespace bridge
