#include "bridgegen/batch.hpp"

#include <fmt/core.h>
#include <omp.h>

#include <cmath>
#include <exception>
#include <stdexcept>

namespace bridge {

void BatchPoint::validate() const {
  params.validate_imposed_suction();
  if (!(gap >= -0.1 && std::isfinite(gap))) {
    throw std::invalid_argument(fmt::format(
        "gap = {} is outside the allowed range [-0.1, inf) (D/R1, negative: overlap)", gap));
  }
}

std::vector<BridgeResult> solve_batch(const std::vector<BatchPoint>& points,
                                      const SolverOptions& options, int threads,
                                      const ProgressCallback& progress) {
  std::vector<BridgeResult> results(points.size());
  const long total = static_cast<long>(points.size());
  long done = 0;
  // Contiguous chunks keep rows of one family on one thread, so the cached
  // rupture is reused; dynamic scheduling balances families of unequal cost.
#pragma omp parallel num_threads(threads)
  {
    BridgeSolver solver(options);
    Rupture fold;
    BridgeParams fold_params{-1.0, -1.0, -1.0};
#pragma omp for schedule(dynamic, 16)
    for (long i = 0; i < total; ++i) {
      const BatchPoint& point = points[static_cast<std::size_t>(i)];
      BridgeResult& result = results[static_cast<std::size_t>(i)];
      try {
        const BridgeParams& p = point.params;
        if (p.ratio != fold_params.ratio || p.theta != fold_params.theta ||
            p.suction != fold_params.suction) {
          fold = solver.rupture(p);
          fold_params = p;
          result.stats = fold.stats;
        }
        const SolverStats search = result.stats;
        result = solver.solve(p, point.gap, fold);
        result.stats.profiles += search.profiles;
        result.stats.steps += search.steps;
        result.stats.rhs_evals += search.rhs_evals;
      } catch (const std::exception& e) {
        result.status = Status::kSolverFailure;
        result.reason = e.what();
        result.gap = point.gap;
      }
      if (progress) {
#pragma omp critical(bridge_batch_progress)
        progress(++done, total);
      }
    }
  }
  return results;
}

}  // namespace bridge
