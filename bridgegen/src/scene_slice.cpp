#include "bridgegen/scene_slice.hpp"

#include <algorithm>
#include <cmath>

namespace bridge {

TableOptions slice_options(const SliceRequest& request) {
  const tables::SceneRange& need = request.range;
  const double m = std::max(request.margin, kSliceMarginMin);
  TableOptions o;
  o.theta_deg = {request.theta_deg};
  o.ratio_max = std::max(need.ratio_max * (1.0 + m), 1.0 + std::max(m, kSliceRatioWidthMin));
  o.ratio_nodes = request.ratio_nodes;
  if (need.suction_min > 0.0) {
    o.suction_min = need.suction_min / (1.0 + m);
    o.suction_offset = 0.0;  // pure ln s: the range is away from 0
  } else {
    o.suction_min = 0.0;
    o.suction_offset = std::max(1e-3, 0.01 * need.suction_max);
  }
  o.suction_max = std::max(need.suction_max * (1.0 + m), o.suction_min + kSliceSuctionWidthMin);
  const double decades =
      std::log10((o.suction_max + o.suction_offset) / (o.suction_min + o.suction_offset));
  o.suction_nodes = request.suction_nodes > 0 ? request.suction_nodes
                                              : 6 + static_cast<int>(std::ceil(24.0 * decades));
  o.gap_nodes = request.gap_nodes;
  o.gap_min = request.gap_min;
  o.overlap_factor = request.overlap_factor;
  return o;
}

}  // namespace bridge
