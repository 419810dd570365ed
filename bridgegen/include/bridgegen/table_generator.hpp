#pragma once
// Fills bridge tables (tables/bridge_table.hpp) with exact solutions: one
// rupture search per (r, s) column, then the stable bridge at every gap node.
// Columns are solved in parallel; each node depends only on its own inputs, so
// the output does not depend on the thread count.

#include <string>
#include <vector>

#include "bridgegen/batch.hpp"
#include "bridgegen/bridge_solver.hpp"
#include "tables/table_set.hpp"

namespace bridge {

/// Axes and resolution of generated tables (dimensionless, physics.md §1).
struct TableOptions {
  std::vector<double> theta_deg{10.0};  ///< contact angles [degrees], each in [0, 80]
  double ratio_max = 10.0;              ///< r axis is [1, ratio_max], uniform in ln r; (1, 1000]
  int ratio_nodes = 20;                 ///< [4, 4096]
  double suction_min = 0.0;      ///< s axis [suction_min, suction_max], uniform in ln(s + offset)
  double suction_max = 1e4;      ///< (suction_min, 1e5]
  double suction_offset = 1e-2;  ///< > 0 when suction_min = 0; sets where the axis stops being log
  int suction_nodes = 128;       ///< [4, 4096]
  int gap_nodes = 64;            ///< nodes in w = sqrt((d_rupt − d)/span), [4, 4096]
  double gap_min = -0.05;        ///< deepest overlap tabulated (D/R1), [-0.1, 0)
  /// Overlaps of small bridges are tabulated down to about −k d_rupt only
  /// (tables::gap_span), [0, 1000]; 0 tabulates every column down to gap_min.
  double overlap_factor = 4.0;
  SolverOptions solver;  ///< tolerances of every node's solve
  int threads = 0;       ///< 0: all cores, else at most pendular::kMaxThreads

  /// Every axis has this many nodes at least and at most.
  static constexpr int kMinNodes = 4;
  static constexpr int kMaxNodes = 4096;

  /// Named resolutions: "coarse", "default", "fine". Throws std::invalid_argument otherwise.
  static TableOptions preset(const std::string& name);
  /// Throws std::invalid_argument naming the option and its allowed range.
  void validate() const;
};

/// Progress of a generation: columns done out of all columns of all θ.
using TableProgress = ProgressCallback;

/// Generates one table per θ. Failed nodes are kept with their status (see
/// tables::NodeStatus) so that a sweep never aborts; the returned set records
/// the options and solver tolerances as attributes.
tables::TableSet generate_tables(const TableOptions& options, const TableProgress& progress = {});

/// Statistics of a generated set, for reports.
struct TableReport {
  long nodes = 0;
  long failed_nodes = 0;
  long profiles = 0;
};
TableReport report(const tables::TableSet& set);

}  // namespace bridge
