#pragma once
// The table slice a DEM scene runs on: the (r, s) range its spheres and suctions cover, widened
// by a margin, turned into the options of generate_tables (table_generator.hpp). A pure function
// of its inputs, so that the table a scene gets is decided in one place and testable alone.

#include "bridgegen/table_generator.hpp"
#include "tables/interpolator.hpp"

namespace bridge {

/// What a scene asks of its slice: the range it needs and the resolution it sets (dem's
/// [capillary] and [capillary.generate] keys, dem/include/dem/scene.hpp).
struct SliceRequest {
  double theta_deg = 0.0;     ///< contact angle [degrees]
  tables::SceneRange range;   ///< (r, s) the scene needs; ratio_min is 1
  double margin = 0.0;        ///< relative widening of the r and s ranges (>= 0)
  int ratio_nodes = 0;        ///< nodes in ln r
  int suction_nodes = 0;      ///< nodes in ln(s + offset); 0: 6 + 24 per decade of the axis
  int gap_nodes = 0;          ///< nodes in w
  double gap_min = 0.0;       ///< deepest overlap tabulated (D/R1)
  double overlap_factor = 0;  ///< k of tables::gap_span (0: every column down to gap_min)
};

/// Smallest relative widening applied, whatever SliceRequest::margin says: the engine asks the
/// slice for the scene's range widened by 1e-9, the axes' log mapping rounds, and
/// TableOptions::validate refuses nodes closer than 1e-6 in ln, so a margin of 0 (or one sphere
/// size at one suction) must still give axes that cover the scene.
inline constexpr double kSliceMarginMin = 1e-5;
/// Narrowest r axis: [1, 1 + max(margin, kSliceRatioWidthMin)], so that equal spheres sit
/// inside the axis, never on its last node.
inline constexpr double kSliceRatioWidthMin = 0.02;
/// Narrowest s axis, in s = u_c R1/γ: a constant suction over equal spheres still gets an axis.
inline constexpr double kSliceSuctionWidthMin = 0.1;

/// The options of the slice of `request` (threads and solver left at their defaults):
/// - m = max(margin, kSliceMarginMin);
/// - r in [1, max(r_max (1 + m), 1 + max(m, kSliceRatioWidthMin))];
/// - s_min > 0: s in [s_min / (1 + m), s_max (1 + m)], pure ln s (offset 0);
///   s_min = 0: s in [0, s_max (1 + m)] with offset max(1e-3, 0.01 s_max);
///   the upper bound is raised to lower bound + kSliceSuctionWidthMin when narrower;
/// - suction_nodes 0 becomes 6 + ceil(24 log10((s_hi + offset) / (s_lo + offset))).
/// Not validated: the caller's TableOptions::validate() names what is out of range.
TableOptions slice_options(const SliceRequest& request);

}  // namespace bridge
