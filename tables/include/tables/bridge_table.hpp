#pragma once
// The tabulated quantities of one contact angle θ over the (r, s, w) grid, as
// a generator fills it and as a file stores it. Lookups go through an
// Interpolator built from it (interpolator.hpp).
//
// Gap coordinate: per (r, s) node, w = sqrt((d_rupt - d) / span) in [0, 1];
// w = 0 is the rupture gap (the fold of the bridge family), w = 1 the deepest
// tabulated overlap d_rupt - span. Near rupture every quantity behaves like
// sqrt(d_rupt - d), i.e. linearly in w, so the quantities are smooth in w.
// span = d_rupt - gap_min, or, with overlap_factor k > 0, d_rupt plus a smooth
// minimum of -gap_min and k d_rupt (gap_span): small bridges (high suction)
// then tabulate overlaps in proportion to their own size instead of spending
// most nodes on overlaps many times deeper than the bridge is long.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "tables/axis.hpp"
#include "tables/fields.hpp"

namespace tables {

/// Outcome of the solve at one node, stored as int8 in files.
enum class NodeStatus : std::int8_t {
  kOk = 0,                 ///< solved; every quantity is finite
  kSolverFailure = 1,      ///< the solver (or the rupture search of this column) failed
  kFillingAngleLimit = 2,  ///< the gap needs a filling angle beyond the solver's limit
  kNotComputed = 3,        ///< never filled (fresh table, or interrupted generation)
};
inline constexpr int kNodeStatusCount = 4;
std::string_view to_string(NodeStatus status);

/// Free-form metadata (solver tolerances, generator options, ...): written as
/// HDF5 attributes, a double or a UTF-8 string each.
using AttributeValue = std::variant<double, std::string>;
using Attributes = std::map<std::string, AttributeValue, std::less<>>;

/// Where the table's nodes are.
struct TableGrid {
  double theta = 0.0;                        ///< contact angle θ [rad], in [0, π)
  Axis ratio = Axis::linear(1.0, 2.0, 4);    ///< r = R2/R1 ≥ 1
  Axis suction = Axis::log(0.0, 1.0, 4, 1);  ///< s = u_c R1/γ
  Axis w = Axis::linear(0.0, 1.0, 4);        ///< gap coordinate; must be linear on [0, 1]
  double gap_min = -0.05;                    ///< deepest tabulated gap d = D/R1 (w = 1)
  double overlap_factor = 0.0;               ///< k of gap_span(); 0 = span is d_rupt - gap_min

  /// Throws std::invalid_argument on an unusable grid (message names the member).
  void validate() const;
  bool operator==(const TableGrid&) const = default;
};

/// Width of the gap range of a column, d_rupt + depth, where depth is the
/// deepest tabulated overlap: -gap_min when overlap_factor is 0, else the smooth
/// minimum g kd / (g + kd) of g = -gap_min and kd = overlap_factor d_rupt.
/// So large bridges go down to about gap_min, small ones (high suction) to
/// about -k d_rupt, contact (d = 0) is always inside, and the span is smooth in
/// d_rupt, keeping quantities at fixed w smooth in (r, s).
inline double gap_span(double rupture_gap, double gap_min, double overlap_factor) {
  const double g = -gap_min;
  const double kd = overlap_factor * rupture_gap;
  if (!(overlap_factor > 0.0) || !(kd > 0.0)) return rupture_gap + g;
  return rupture_gap + g * kd / (g + kd);
}

/// One θ: axes, the rupture surface d_rupt(r, s), and per node its 15
/// quantities and a status. Nodes are indexed (i_r, i_s, i_w), i_w fastest.
class BridgeTable {
 public:
  /// All nodes kNotComputed, rupture gaps NaN. Throws if the grid is invalid.
  explicit BridgeTable(TableGrid grid);

  /// Adopts complete data (a file reader, or a generator that fills arrays
  /// itself). Sizes must match the grid; the result is validate()d.
  /// Throws std::runtime_error describing the first problem.
  static BridgeTable assemble(TableGrid grid, std::vector<double> rupture_surface,
                              std::vector<NodeStatus> status, std::vector<BridgeQuantities> nodes,
                              Attributes attributes);

  const TableGrid& grid() const { return grid_; }
  double theta() const { return grid_.theta; }
  const Axis& ratio_axis() const { return grid_.ratio; }
  const Axis& suction_axis() const { return grid_.suction; }
  const Axis& w_axis() const { return grid_.w; }
  double gap_min() const { return grid_.gap_min; }
  double overlap_factor() const { return grid_.overlap_factor; }
  int ratio_size() const { return grid_.ratio.size(); }
  int suction_size() const { return grid_.suction.size(); }
  int w_size() const { return grid_.w.size(); }
  std::size_t node_count() const { return nodes_.size(); }
  /// Row-major index of a node, i_w fastest (the order of the file datasets).
  std::size_t node_index(int i_r, int i_s, int i_w) const;

  // --- Filling (generator side). Indices are checked: std::out_of_range. ---

  /// Sets d_rupt(r_i, s_j) = D_rupt/R1 (finite, > gap_min, else
  /// std::invalid_argument) and copies it into the rupture_gap of the column.
  void set_rupture_gap(int i_r, int i_s, double rupture_gap);
  /// Marks a whole column as failed (its rupture search failed); d_rupt = NaN.
  void set_column_failed(int i_r, int i_s, NodeStatus status = NodeStatus::kSolverFailure);
  /// d_rupt of a column; NaN until set.
  double rupture_gap(int i_r, int i_s) const;
  /// Gap d = D/R1 of a node: d_rupt - w² span (gap_span()), exactly d_rupt at
  /// w = 0 (and gap_min at w = 1 when overlap_factor is 0). Throws
  /// std::logic_error if d_rupt is not set.
  double gap_at(int i_r, int i_s, int i_w) const;
  /// Stores the solved quantities of a node (rupture_gap is overwritten with
  /// the column's d_rupt) with the given status. Throws std::logic_error when
  /// status is kOk and the column's d_rupt is not set.
  void set_node(int i_r, int i_s, int i_w, const BridgeQuantities& quantities,
                NodeStatus status = NodeStatus::kOk);
  /// Direct access; the caller keeps rupture_gap equal to the column's d_rupt.
  BridgeQuantities& node_quantities(int i_r, int i_s, int i_w);
  const BridgeQuantities& node_quantities(int i_r, int i_s, int i_w) const;
  NodeStatus node_status(int i_r, int i_s, int i_w) const;
  void set_node_status(int i_r, int i_s, int i_w, NodeStatus status);

  Attributes& attributes() { return attributes_; }
  const Attributes& attributes() const { return attributes_; }

  /// Nodes whose status is not kOk (interpolation reports kFailedNode in the
  /// cells whose stencil touches one).
  std::size_t failed_node_count() const;

  /// Checks what a reader or an interpolator relies on: d_rupt finite and >
  /// gap_min wherever a node is ok, ok nodes finite with rupture_gap equal to
  /// their column's d_rupt. Throws std::runtime_error naming the node.
  void validate() const;

  // Raw arrays, in node_index order (rupture surface: i_r * n_s + i_s).
  std::span<const double> rupture_surface() const { return rupture_surface_; }
  std::span<const NodeStatus> statuses() const { return status_; }
  std::span<const BridgeQuantities> nodes() const { return nodes_; }

  bool operator==(const BridgeTable& other) const;  ///< bit-exact (NaN == NaN)

 private:
  std::size_t column_index_(int i_r, int i_s) const;
  std::string node_label_(std::size_t index) const;

  TableGrid grid_;
  std::vector<double> rupture_surface_;  // n_r × n_s
  std::vector<NodeStatus> status_;       // n_r × n_s × n_w
  std::vector<BridgeQuantities> nodes_;  // n_r × n_s × n_w
  Attributes attributes_;
};

}  // namespace tables
