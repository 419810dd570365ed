#include "options.hpp"

#include <fmt/format.h>
#include <omp.h>

#include "pendular/threads.hpp"

namespace bridge::cli {

namespace {

constexpr const char* kRatioHelp = "radius ratio r = R2/R1 (R1 the smaller radius), [1, 1000]";
constexpr const char* kThetaHelp = "contact angle [degrees], [0, 80]";
// Imposed suction (solve, family, query) starts at 0; references scans convex bridges too.
constexpr const char* kSuctionHelp = "suction s = u_c R1/gamma, [0, 1e5]";
constexpr const char* kSuctionListHelp = "suction s = u_c R1/gamma, [-10, 1e5]";
constexpr const char* kGapHelp = "gap d = D/R1, >= -0.1 (negative: overlap)";

std::string list_help(const char* help) {
  return fmt::format("{}; a comma-separated list", help);
}

}  // namespace

CLI::Option* add_ratio_option(CLI::App& command, double& ratio) {
  return command.add_option("--ratio", ratio, kRatioHelp);
}

CLI::Option* add_theta_option(CLI::App& command, double& theta_deg) {
  return command.add_option("--theta", theta_deg, kThetaHelp);
}

CLI::Option* add_theta_list_option(CLI::App& command, std::string& theta_deg) {
  return command.add_option("--theta", theta_deg, list_help(kThetaHelp));
}

CLI::Option* add_suction_option(CLI::App& command, double& suction) {
  return command.add_option("--suction", suction, kSuctionHelp);
}

CLI::Option* add_suction_list_option(CLI::App& command, std::string& suctions) {
  return command.add_option("--suction", suctions, list_help(kSuctionListHelp));
}

CLI::Option* add_gap_option(CLI::App& command, double& gap) {
  return command.add_option("--gap", gap, kGapHelp);
}

void add_point_options(CLI::App& command, InputRow& row) {
  add_ratio_option(command, row.ratio);
  add_theta_option(command, row.theta_deg);
  add_suction_option(command, row.suction);
  add_gap_option(command, row.gap);
}

CLI::Validator output_file_check() {
  return {[](const std::string& path) { return output_file_problem(path); }, "FILE"};
}

CLI::Validator output_directory_check() {
  return {[](const std::string& path) { return output_directory_problem(path); }, "DIR"};
}

CLI::Option* add_threads_option(CLI::App& command, int& threads) {
  return command
      .add_option("--threads", threads,
                  fmt::format("OpenMP threads, [0, {}] (0: all cores)", pendular::kMaxThreads))
      ->capture_default_str();
}

int resolve_threads(int requested) {
  check_range("--threads", requested, 0, pendular::kMaxThreads,
              fmt::format("[0, {}] (0 = all cores)", pendular::kMaxThreads));
  return requested == 0 ? omp_get_max_threads() : requested;
}

void add_solver_options(CLI::App& command, SolverOptions& options) {
  // A tolerance per step, in [1e-15, 1e-3].
  auto add_tolerance = [&command](const char* name, double& tolerance, const char* help) {
    command
        .add_option_function<double>(
            name,
            [name, &tolerance](double value) {
              check_range(name, value, 1e-15, 1e-3, "[1e-15, 1e-3]");
              tolerance = value;
            },
            fmt::format("{}, [1e-15, 1e-3]", help))
        ->default_str(format_double(tolerance));
  };
  // Below 1e-15 a relative tolerance is below the rounding of doubles: the integrators give the
  // same digits at 1e-16, 1e-20 or 1e-300, so such a value would be silently ignored.
  add_tolerance("--rel-tol", options.rel_tol, "Local relative tolerance per step");
  // Below 1e-15 an absolute tolerance is under the rounding noise of the error estimate on the
  // components that start at 0 (the integrals): DOP853 then fails every profile on a step
  // underflow (from 1e-18 at --rel-tol 1e-3, 1e-24 at 1e-12) and CVODES at a loose --rel-tol
  // loses the fold. [1e-15, 1e-3] gives the default's outcome at random points of the domain.
  add_tolerance("--abs-tol", options.abs_tol, "Local absolute tolerance per step (lengths /R1)");
  command
      .add_option_function<std::string>(
          "--integrator",
          [&options](const std::string& name) { options.integrator = parse_integrator(name); },
          "Profile integrator: dop853 (fast) or cvodes (reference)")
      ->default_str(std::string(to_string(options.integrator)));
}

void check_point_options(const CLI::App& command, bool batch) {
  for (const char* single : {"--ratio", "--theta", "--suction", "--gap"}) {
    if (batch && command.count(single) > 0) {
      throw UsageError(fmt::format("{} cannot be combined with --input", single));
    }
    if (!batch && command.count(single) == 0) {
      throw UsageError(fmt::format("{} is required (or give --input points.csv)", single));
    }
  }
}

}  // namespace bridge::cli
