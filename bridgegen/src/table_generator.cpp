#include "bridgegen/table_generator.hpp"

#include <omp.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "tables/interpolator.hpp"

namespace bridge {

namespace {

constexpr double kPi = std::numbers::pi;

void check_nodes(const char* name, int nodes) {
  if (nodes < 4 || nodes > 4096) {
    throw std::invalid_argument(std::string(name) + " = " + std::to_string(nodes) +
                                " is outside the allowed range [4, 4096]");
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
  throw std::invalid_argument("preset = '" + name +
                              "' is not one of the allowed values coarse, default, fine");
}

void TableOptions::validate() const {
  if (theta_deg.empty()) throw std::invalid_argument("theta: at least one contact angle needed");
  for (double theta : theta_deg) {
    if (!(theta >= 0.0 && theta <= 80.0)) {
      throw std::invalid_argument("theta = " + std::to_string(theta) +
                                  " is outside the allowed range [0, 80] degrees");
    }
  }
  if (!(ratio_max > 1.0 && ratio_max <= 1000.0)) {
    throw std::invalid_argument("ratio_max = " + std::to_string(ratio_max) +
                                " is outside the allowed range (1, 1000]");
  }
  if (!(suction_min >= 0.0 && suction_max > suction_min && suction_max <= 1e5)) {
    throw std::invalid_argument("suction range [" + std::to_string(suction_min) + ", " +
                                std::to_string(suction_max) +
                                "] is outside the allowed range 0 <= min < max <= 1e5");
  }
  if (!(suction_offset >= 0.0 && suction_min + suction_offset > 0.0)) {
    throw std::invalid_argument("suction_offset = " + std::to_string(suction_offset) +
                                " must be >= 0, and > 0 when suction_min = 0");
  }
  if (!(gap_min >= -0.1 && gap_min < 0.0)) {
    throw std::invalid_argument("gap_min = " + std::to_string(gap_min) +
                                " is outside the allowed range [-0.1, 0)");
  }
  if (!(overlap_factor >= 0.0 && overlap_factor <= 1000.0)) {
    throw std::invalid_argument("overlap_factor = " + std::to_string(overlap_factor) +
                                " is outside the allowed range [0, 1000]");
  }
  check_nodes("ratio_nodes", ratio_nodes);
  check_nodes("suction_nodes", suction_nodes);
  check_nodes("gap_nodes", gap_nodes);
  if (threads < 0) throw std::invalid_argument("threads must be >= 0 (0 = all cores)");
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
    grid.theta = theta_deg * kPi / 180.0;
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
