// `bridgegen family`: the δ1 family of one (r, θ, s) as CSV, branches marked.
#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <iostream>
#include <memory>
#include <numbers>
#include <stdexcept>

#include "commands.hpp"
#include "io.hpp"
#include "options.hpp"

namespace bridge::cli {

namespace {

struct FamilyArgs {
  double ratio = 1;
  double theta_deg = 0;
  double suction = 1;
  int samples = 200;
  std::string output;
  SolverOptions options;
};

void run_family(const FamilyArgs& args) {
  const BridgeParams params{args.ratio, args.theta_deg * std::numbers::pi / 180.0, args.suction};
  params.validate_imposed_suction();
  BridgeSolver solver(args.options);
  const std::vector<FamilyPoint> points = solver.family(params, args.samples);
  OutputFile output(args.output, "--output");
  std::ostream& out = output.stream();
  out << "delta1,gap,dgap_ddelta1,branch,status";
  for (const auto& info : tables::kQuantities) {
    if (info.name != "delta1") out << ',' << info.name;
  }
  out << ",force_drift\n";
  const double fold_gap = points.empty() ? 0.0 : points.front().profile.quantities.rupture_gap;
  for (const FamilyPoint& point : points) {
    const Profile& p = point.profile;
    const bool fold = p.status == Status::kOk && p.gap == fold_gap;
    out << format_double(p.quantities.delta1 != 0 ? p.quantities.delta1 : 0.0) << ','
        << (p.status == Status::kOk ? format_double(p.gap) : "") << ','
        << (p.status == Status::kOk ? format_double(p.dgap_ddelta1) : "") << ','
        << (fold           ? "fold"
            : point.stable ? "stable"
                           : "unstable")
        << ',' << to_string(p.status);
    for (const auto& info : tables::kQuantities) {
      if (info.name == "delta1") continue;
      const bool known = p.status == Status::kOk || info.name == "rupture_gap";
      out << ',' << (known ? format_double(p.quantities.*info.member) : "");
    }
    out << ',' << format_double(p.stats.force_drift) << '\n';
  }
  output.close();
  // As for `solve`: rows of nothing but failures are not a family (the CSV stays, to inspect).
  const auto failed = [](const FamilyPoint& point) {
    return point.profile.status == Status::kSolverFailure;
  };
  if (!points.empty() && std::all_of(points.begin(), points.end(), failed)) {
    throw std::runtime_error(
        fmt::format("solver failure: every profile of the family failed (first: {})",
                    points.front().profile.reason));
  }
}

}  // namespace

void register_family_command(CLI::App& app) {
  auto args = std::make_shared<FamilyArgs>();
  CLI::App* command = app.add_subcommand(
      "family",
      "The delta1 family of profiles as CSV, with the stable/unstable branch and the "
      "fold (rupture) marked. Plot with scripts/plot_family.py.");
  add_ratio_option(*command, args->ratio)->required();
  add_theta_option(*command, args->theta_deg)->required();
  add_suction_option(*command, args->suction)->required();
  command->add_option("--samples", args->samples, "profiles spread over (0, delta1_max], [2, 1e6]")
      ->capture_default_str();
  command->add_option("--output", args->output, "CSV file (default: stdout)")
      ->check(output_file_check());
  add_solver_options(*command, args->options);
  command->callback([args] { run_family(*args); });
}

}  // namespace bridge::cli
