#include "bridgegen/table_generator.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>

#include "bridgegen/bridge_geometry.hpp"
#include "pendular/threads.hpp"
#include "tables/interpolator.hpp"
#include "tables/stated_accuracy.hpp"
#include "tables/table_file.hpp"

namespace bridge {

namespace {

using std::numbers::pi;
// Smallest node spacing of an r or s axis, in the mapped x = ln(v + offset), relative to
// max(1, |x|). A table file stores the nodes v = exp(x) - offset and its reader checks that
// ln(v + offset) is uniform to 1e-9 of the spacing (tables::Axis::from_nodes). Rounding in exp,
// the two additions of the offset and ln moves x by at most ~3 ulp of 1 plus 1 ulp of |x|, i.e.
// 6.6e-16 max(1, |x|), so spacings below 6.6e-7 max(1, |x|) can write files that do not read
// back (over random axes, failures were seen below 3e-7). 1e-6 is above the worst case and
// still takes dem's narrowest slices (r up to 1.02 on 4096 nodes: 4.8e-6).
constexpr double kMinSpacing = 1e-6;

// The group the file gives a table of this angle, from θ in radians as generate_tables stores it.
std::string group_label(double theta_deg) {
  return tables::table_group_name(theta_deg * pi / 180.0);
}

void check_nodes(const char* name, int nodes) {
  if (nodes < TableOptions::kMinNodes || nodes > TableOptions::kMaxNodes) {
    throw std::invalid_argument(fmt::format("{} = {} is outside the allowed range [{}, {}]", name,
                                            nodes, TableOptions::kMinNodes,
                                            TableOptions::kMaxNodes));
  }
}

// `value` rounded up to two significant digits: a minimum that is safely above the bound.
double round_up(double value) {
  const double unit = std::pow(10.0, std::floor(std::log10(value)) - 1.0);
  return std::ceil(value / unit) * unit;
}

// Refuses a log axis whose nodes would be too close to be stored (kMinSpacing); names the
// options and the smallest upper bound that works with this node count.
void check_log_axis_width(const std::string& max_name, const std::string& min_text,
                          const char* nodes_name, const char* coordinate, double min, double max,
                          double offset, int nodes) {
  const double x_lo = std::log(min + offset);
  const double x_hi = std::log(max + offset);
  const double scale = std::max({1.0, std::abs(x_lo), std::abs(x_hi)});
  if ((x_hi - x_lo) / (nodes - 1) >= kMinSpacing * scale) return;
  // Here x_hi - x_lo < 4095 kMinSpacing scale, under 0.5% of the scale: the factor 1.01 covers
  // the growth of the scale with the width.
  const double width = (nodes - 1) * kMinSpacing * 1.01 * std::max(1.0, std::abs(x_lo));
  const double least = min + round_up(std::exp(x_lo) * std::expm1(width));
  throw std::invalid_argument(fmt::format(
      "{} = {} is too close to {} for {} = {}: the nodes would be less than {} apart in {}, too "
      "close to read back from a table file; the minimum is {} = {} (or use fewer nodes)",
      max_name, max, min_text, nodes_name, nodes, kMinSpacing * scale, coordinate, max_name,
      least));
}

// The reader's own check on the axis as generate_tables builds it: a file written from these
// options then reads back whatever the rounding (kMinSpacing makes this a second line of
// defence, not expected to trigger).
void check_axis_reads_back(const std::string& names, double min, double max, int nodes,
                           double offset) {
  try {
    const tables::Axis axis = tables::Axis::log(min, max, nodes, offset);
    tables::Axis::from_nodes(names, axis.mapping(), axis.offset(), axis.values());
  } catch (const std::exception& e) {
    throw std::invalid_argument(
        fmt::format("{} give an axis that a table file cannot hold: {}", names, e.what()));
  }
}

tables::NodeStatus node_status(Status status) {
  switch (status) {
    case Status::kOk:
      return tables::NodeStatus::kOk;
    case Status::kFillingAngleLimit:
      return tables::NodeStatus::kFillingAngleLimit;
    default:
      return tables::NodeStatus::kSolverFailure;
  }
}

// Points where the stated accuracy is measured: cell centres in the mapped coordinates.
constexpr int kAccuracyPoints = 64;

double cell_centre(const tables::Axis& axis, int i) {
  return axis.unmapped(0.5 * (axis.mapped(axis.value(i)) + axis.mapped(axis.value(i + 1))));
}

// The table's interpolation against exact solves at the centres of kAccuracyPoints cells from
// a fixed sequence (the same cells for the same grid), written as the table's stated accuracy
// (tables/stated_accuracy.hpp). Cells whose stencil touches a failed node are skipped.
void state_accuracy(tables::BridgeTable& table, const SolverOptions& solver_options, int threads) {
  const tables::Interpolator interpolator(table);
  const int n_r = table.ratio_size(), n_s = table.suction_size(), n_w = table.w_size();
  struct Point {
    double r, s, w;
  };
  std::vector<Point> points;
  std::uint64_t state = 0x2545f4914f6cdd1dULL;
  auto next = [&state](int n) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<int>((state >> 33) % static_cast<std::uint64_t>(n));
  };
  for (int k = 0; k < kAccuracyPoints; ++k) {
    const int i_r = next(n_r - 1), i_s = next(n_s - 1), i_w = next(n_w - 1);
    points.push_back({cell_centre(table.ratio_axis(), i_r), cell_centre(table.suction_axis(), i_s),
                      cell_centre(table.w_axis(), i_w)});
  }
  std::vector<double> force(points.size(), -1.0), volume(points.size(), -1.0),
      identity(points.size(), -1.0);
  const long n = static_cast<long>(points.size());
#pragma omp parallel num_threads(threads)
  {
    BridgeSolver solver(solver_options);
#pragma omp for schedule(dynamic, 1)
    for (long k = 0; k < n; ++k) {
      const Point& p = points[static_cast<std::size_t>(k)];
      double d_rupt = 0.0;
      if (interpolator.rupture_gap(p.r, p.s, d_rupt) != tables::LookupStatus::kOk) continue;
      const double gap =
          d_rupt - p.w * p.w * tables::gap_span(d_rupt, table.gap_min(), table.overlap_factor());
      tables::BridgeQuantities q;
      if (interpolator.lookup(p.r, p.s, gap, q) != tables::LookupStatus::kOk) continue;
      const BridgeParams params{p.r, table.theta(), p.s};
      const Rupture fold = solver.rupture(params);
      if (fold.status != Status::kOk || !(gap < fold.gap)) continue;
      const BridgeResult exact = solver.solve(params, gap, fold);
      if (exact.status != Status::kOk) continue;
      const auto i = static_cast<std::size_t>(k);
      force[i] = std::abs(q.force - exact.quantities.force) / std::abs(exact.quantities.force);
      volume[i] = std::abs(q.volume - exact.quantities.volume) / std::abs(exact.quantities.volume);
      // The μUNSAT identity of the interpolated quantities, per F L (as dem measures it).
      const double v = q.volume - tables::lens_volume(p.r, gap);
      const double moment = q.force * (1.0 + p.r + gap);
      const double axial = p.s * (v + q.mu_ssw_axial) + q.mu_snw_axial + q.mu_gamma_axial;
      const double transverse =
          p.s * (v + q.mu_ssw_transverse) + q.mu_snw_transverse + q.mu_gamma_transverse;
      identity[i] = std::max(std::abs(axial - moment), std::abs(transverse)) / std::abs(moment);
    }
  }
  int samples = 0;
  double force_max = 0.0, volume_max = 0.0, identity_max = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!(force[i] >= 0.0 && volume[i] >= 0.0 && identity[i] >= 0.0)) continue;
    ++samples;
    force_max = std::max(force_max, force[i]);
    volume_max = std::max(volume_max, volume[i]);
    identity_max = std::max(identity_max, identity[i]);
  }
  if (samples == 0) return;  // no accuracy to state (e.g. every cell touches a failed node)
  auto& attributes = table.attributes();
  attributes[tables::kAccuracyForceAttribute] = force_max;
  attributes[tables::kAccuracyVolumeAttribute] = volume_max;
  attributes[tables::kAccuracyIdentityAttribute] = identity_max;
  attributes[tables::kAccuracySamplesAttribute] = static_cast<double>(samples);
}

}  // namespace

TableOptions TableOptions::preset(const std::string& name) {
  TableOptions options;
  if (name == "default") return options;
  // Measured with `bridgegen table-bench` (README): default (20x128x64) is the
  // smallest grid tried that meets the 1e-5 (p99) / 1e-4 (max) targets for
  // force and volume (16x128x64 misses volume p99 at 1.1e-5 in r); coarse is
  // ~20x less accurate and ~10x cheaper to build, fine a few times more accurate.
  if (name == "coarse") {
    options.ratio_nodes = 8;
    options.suction_nodes = 48;
    options.gap_nodes = 24;
    return options;
  }
  if (name == "fine") {
    options.ratio_nodes = 28;
    options.suction_nodes = 192;
    options.gap_nodes = 96;
    return options;
  }
  throw std::invalid_argument(
      fmt::format("preset = '{}' is not one of the allowed values coarse, default, fine", name));
}

void TableOptions::validate() const {
  if (theta_deg.empty()) throw std::invalid_argument("theta: at least one contact angle needed");
  for (std::size_t i = 0; i < theta_deg.size(); ++i) {
    const double theta = theta_deg[i];
    if (!(theta >= 0.0 && theta <= 80.0)) {
      throw std::invalid_argument(
          fmt::format("theta = {} is outside the allowed range [0, 80] degrees", theta));
    }
    // Each angle is one group of the file, named by the angle to 1e-4 degrees: two angles
    // with the same name would fail only when the file is written, after all the solving.
    for (std::size_t j = 0; j < i; ++j) {
      if (theta_deg[j] == theta) {
        throw std::invalid_argument(fmt::format("theta = {} is given twice", theta));
      }
      if (group_label(theta_deg[j]) == group_label(theta)) {
        throw std::invalid_argument(
            fmt::format("theta = {} and {} are the same table to 1e-4 degrees (a file names each "
                        "table by its angle to 4 decimals)",
                        theta, theta_deg[j]));
      }
    }
  }
  if (!(ratio_max > 1.0 && ratio_max <= 1000.0)) {
    throw std::invalid_argument(
        fmt::format("ratio_max = {} is outside the allowed range (1, 1000]", ratio_max));
  }
  if (!(suction_min >= 0.0 && suction_min < 1e5)) {
    throw std::invalid_argument(
        fmt::format("suction_min = {} is outside the allowed range [0, 1e5)", suction_min));
  }
  if (!(suction_max > suction_min && suction_max <= 1e5)) {
    throw std::invalid_argument(
        fmt::format("suction_max = {} is outside the allowed range (suction_min = {}, 1e5]",
                    suction_max, suction_min));
  }
  if (!(suction_offset >= 0.0 && suction_offset <= 1e5)) {
    throw std::invalid_argument(
        fmt::format("suction_offset = {} is outside the allowed range [0, 1e5]", suction_offset));
  }
  if (!(suction_min + suction_offset > 0.0)) {
    throw std::invalid_argument(
        "suction_offset = 0 is not allowed with suction_min = 0 (the axis is uniform in "
        "ln(s + suction_offset))");
  }
  if (!(gap_min >= -0.1 && gap_min < 0.0)) {
    throw std::invalid_argument(
        fmt::format("gap_min = {} is outside the allowed range [-0.1, 0)", gap_min));
  }
  if (!(overlap_factor >= 0.0 && overlap_factor <= 1000.0)) {
    throw std::invalid_argument(
        fmt::format("overlap_factor = {} is outside the allowed range [0, 1000]", overlap_factor));
  }
  check_nodes("ratio_nodes", ratio_nodes);
  check_nodes("suction_nodes", suction_nodes);
  check_nodes("gap_nodes", gap_nodes);
  check_log_axis_width("ratio_max", "1", "ratio_nodes", "ln r", 1.0, ratio_max, 0.0, ratio_nodes);
  check_log_axis_width("suction_max", fmt::format("suction_min = {}", suction_min), "suction_nodes",
                       "ln(s + suction_offset)", suction_min, suction_max, suction_offset,
                       suction_nodes);
  check_axis_reads_back("ratio_max and ratio_nodes", 1.0, ratio_max, ratio_nodes, 0.0);
  check_axis_reads_back("suction_min, suction_max, suction_offset and suction_nodes", suction_min,
                        suction_max, suction_nodes, suction_offset);
  if (!(threads >= 0 && threads <= pendular::kMaxThreads)) {
    throw std::invalid_argument(
        fmt::format("threads = {} is outside the allowed range [0, {}] (0 = all cores)", threads,
                    pendular::kMaxThreads));
  }
  solver.validate();
}

tables::TableSet generate_tables(const TableOptions& options, const TableProgress& progress) {
  options.validate();
  tables::TableSet set;
  set.provenance.generator = "bridgegen table";
  const int n_r = options.ratio_nodes;
  const int n_s = options.suction_nodes;
  const long columns_per_table = static_cast<long>(n_r) * n_s;
  const long total = columns_per_table * static_cast<long>(options.theta_deg.size());
  long done = 0;
  const int threads = options.threads == 0 ? omp_get_max_threads() : options.threads;

  for (double theta_deg : options.theta_deg) {
    tables::TableGrid grid;
    grid.theta = theta_deg * pi / 180.0;
    grid.ratio = tables::Axis::log(1.0, options.ratio_max, n_r, 0.0);
    grid.suction =
        tables::Axis::log(options.suction_min, options.suction_max, n_s, options.suction_offset);
    grid.w = tables::Axis::linear(0.0, 1.0, options.gap_nodes);
    grid.gap_min = options.gap_min;
    grid.overlap_factor = options.overlap_factor;
    tables::BridgeTable table(grid);
    long profiles = 0;

#pragma omp parallel num_threads(threads) reduction(+ : profiles)
    {
      BridgeSolver solver(options.solver);
#pragma omp for schedule(dynamic, 1)
      for (long column = 0; column < columns_per_table; ++column) {
        const int i_r = static_cast<int>(column / n_s);
        const int i_s = static_cast<int>(column % n_s);
        const BridgeParams params{grid.ratio.value(i_r), grid.theta, grid.suction.value(i_s)};
        const Rupture fold = solver.rupture(params);
        profiles += fold.stats.profiles;
        if (fold.status != Status::kOk || !(fold.gap > options.gap_min)) {
          table.set_column_failed(i_r, i_s);
        } else {
          table.set_rupture_gap(i_r, i_s, fold.gap);
          for (int i_w = 0; i_w < options.gap_nodes; ++i_w) {
            BridgeResult result;
            if (i_w == 0) {
              // w = 0 is the fold itself, where d(δ1) is flat: take its profile.
              const Profile at_fold = solver.integrate_profile(params, fold.delta1);
              result.status = at_fold.status;
              result.quantities = at_fold.quantities;
              result.stats = at_fold.stats;
            } else {
              result = solver.solve(params, table.gap_at(i_r, i_s, i_w), fold);
            }
            profiles += result.stats.profiles;
            table.set_node(i_r, i_s, i_w, result.quantities, node_status(result.status));
          }
        }
        if (progress) {
#pragma omp critical(bridge_table_progress)
          progress(++done, total);
        }
      }
    }
    const SolverOptions& s = options.solver;
    auto& attributes = table.attributes();
    attributes["solver"] =
        std::string(s.integrator == Integrator::kCvodes
                        ? "CVODES Adams, fixed-point corrector (bridgegen)"
                        : "DOP853 Dormand-Prince 8(5,3), end located on the step (bridgegen)");
    attributes["solver_integrator"] = std::string(to_string(s.integrator));
    attributes["solver_rel_tol"] = s.rel_tol;
    attributes["solver_abs_tol"] = s.abs_tol;
    attributes["solver_gap_rel_tol"] = s.gap_rel_tol;
    attributes["solver_delta1_max"] = s.delta1_max;
    attributes["theta_degrees"] = theta_deg;
    attributes["profiles_integrated"] = static_cast<double>(profiles);
    attributes[tables::kVolumeIncludesLensAttribute] = 1.0;
    state_accuracy(table, options.solver, threads);
    set.add(std::move(table));
  }
  set.attributes["normalisation"] = std::string(
      "lengths /R1 (smaller radius), force /(gamma R1), volume /R1^3, areas /R1^2, "
      "suction s = u_c R1/gamma");
  set.attributes["ratio_mapping"] = std::string("ln(r), r = R2/R1");
  set.attributes["suction_mapping"] = std::string("ln(s + suction_offset)");
  set.attributes["gap_mapping"] =
      std::string("w = sqrt((d_rupt - d)/span), d = D/R1, span = tables::gap_span");
  return set;
}

TableReport report(const tables::TableSet& set) {
  TableReport r;
  for (const tables::BridgeTable& table : set.tables()) {
    r.nodes += static_cast<long>(table.node_count());
    r.failed_nodes += static_cast<long>(table.failed_node_count());
    const auto it = table.attributes().find("profiles_integrated");
    if (it != table.attributes().end() && std::holds_alternative<double>(it->second)) {
      r.profiles += static_cast<long>(std::get<double>(it->second));
    }
  }
  return r;
}

}  // namespace bridge
