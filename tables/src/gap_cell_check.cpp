#include "tables/gap_cell_check.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace tables {

double gap_cell_fit_error(const Interpolator& table, const SceneRange& range) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double worst = 0.0;
  for (int k = 0; k < 4096; ++k) {
    const double r = range.ratio_min + (range.ratio_max - range.ratio_min) * unit(rng);
    const double s = range.suction_min + (range.suction_max - range.suction_min) * unit(rng);
    const PairPoint point = table.prepare(r, s);
    if (point.status != LookupStatus::kOk) continue;
    const double d = point.rupture_gap - point.span * unit(rng);
    GapCell cell;
    double exact = 0.0, cached = 0.0;
    if (table.force(point, d, exact) != LookupStatus::kOk ||
        table.force(point, cell, d, cached) != LookupStatus::kOk || exact == 0.0)
      continue;
    worst = std::max(worst, std::abs(cached - exact) / std::abs(exact));
  }
  return worst;
}

}  // namespace tables
