// `bridgegen references`: the exact solution next to the analytical
// approximations along the gap, as CSV (scripts/compare_references.py plots it).
#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <numbers>
#include <vector>

#include "bridgegen/analytic.hpp"
#include "commands.hpp"
#include "io.hpp"
#include "options.hpp"

namespace bridge::cli {

namespace {

struct ReferencesArgs {
  double ratio = 1;
  double theta_deg = 0;
  std::string suctions = "1,10,100";
  int points = 40;
  std::string output;
};

// A CSV cell: empty where there is no finite value (an approximation outside its domain
// overflows; the script reading the file takes an empty cell as "not computed").
std::string cell(double value) {
  return std::isfinite(value) ? format_double(value) : "";
}

void run_references(const ReferencesArgs& args) {
  if (args.points < 2 || args.points > 100000) {
    throw UsageError(
        fmt::format("--points = {} is outside the allowed range [2, 1e5]", args.points));
  }
  // Every suction is checked before the first row is written.
  std::vector<BridgeParams> families;
  for (double suction : parse_number_list(args.suctions, "--suction")) {
    families.push_back({args.ratio, args.theta_deg * std::numbers::pi / 180.0, suction});
    families.back().validate();
  }
  OutputFile output(args.output, "--output");
  std::ostream& out = output.stream();
  out << "ratio,theta,suction,gap,gap_fraction,rupture_gap,force,volume,force_toroidal,"
         "force_willett,force_willett_fit,willett_valid,rupture_gap_lian_at_volume\n";
  BridgeSolver solver;
  long written = 0;
  for (const BridgeParams& params : families) {
    const Rupture fold = solver.rupture(params);
    if (fold.status != Status::kOk) {
      throw std::runtime_error(fmt::format("rupture search: {}", fold.reason));
    }
    long dropped = 0;
    std::string first_reason;
    for (int i = 0; i < args.points; ++i) {
      // Gaps from contact to just below rupture, denser near rupture.
      const double t = static_cast<double>(i) / (args.points - 1);
      const double fraction = 1.0 - (1.0 - t) * (1.0 - t) * 0.999 - 0.001;
      const double gap = fraction * fold.gap;
      const BridgeResult exact = solver.solve(params, gap, fold);
      if (exact.status != Status::kOk) {
        // No exact bridge, nothing to compare with: the row is left out, and said so below.
        if (dropped++ == 0) {
          first_reason = fmt::format("{} at gap {}: {}", to_string(exact.status),
                                     format_double(gap), exact.reason);
        }
        continue;
      }
      const auto& q = exact.quantities;
      const analytic::ToroidalBridge torus =
          analytic::toroidal_at_suction(params.ratio, params.theta, params.suction, gap);
      const analytic::FitForce simple =
          analytic::willett_simple(params.ratio, params.theta, gap, q.volume);
      const analytic::FitForce fit =
          analytic::willett_numeric(params.ratio, params.theta, gap, q.volume);
      out << format_double(params.ratio) << ',' << format_double(args.theta_deg) << ','
          << format_double(params.suction) << ',' << format_double(gap) << ','
          << format_double(fraction) << ',' << format_double(fold.gap) << ',' << cell(q.force)
          << ',' << cell(q.volume) << ',' << (torus.ok ? cell(torus.force_gorge) : "") << ','
          << cell(simple.force) << ',' << cell(fit.force) << ','
          << (simple.in_validity_range ? 1 : 0) << ','
          << cell(analytic::lian_rupture_gap(params.theta, q.volume)) << '\n';
      ++written;
    }
    if (dropped > 0) {
      fmt::print(stderr,
                 "bridgegen references: suction {}: {} of {} gaps left out, without an exact "
                 "bridge to compare with (first: {})\n",
                 format_double(params.suction), dropped, args.points, first_reason);
    }
  }
  output.close();
  if (written == 0) throw std::runtime_error("no gap of any suction has an exact bridge");
}

}  // namespace

void register_references_command(CLI::App& app) {
  auto args = std::make_shared<ReferencesArgs>();
  CLI::App* command =
      app.add_subcommand("references",
                         "Exact bridges vs the toroidal approximation and Willett's closed forms "
                         "along the gap, as CSV (plot: scripts/compare_references.py)");
  add_ratio_option(*command, args->ratio)->capture_default_str();
  add_theta_option(*command, args->theta_deg)->capture_default_str();
  add_suction_list_option(*command, args->suctions)->capture_default_str();
  command->add_option("--points", args->points, "gaps per suction, [2, 1e5]")
      ->capture_default_str();
  command->add_option("--output", args->output, "CSV file (default: stdout)")
      ->check(output_file_check());
  command->callback([args] { run_references(*args); });
}

}  // namespace bridge::cli
