#pragma once
// Options shared by the subcommands, each defined once with its one help text: the bridge
// parameters (--ratio, --theta, --suction, --gap), the solver's tolerances and --threads.

#include <CLI/CLI.hpp>
#include <string>

#include "bridgegen/bridge_solver.hpp"
#include "io.hpp"

namespace bridge::cli {

/// --ratio: r = R2/R1.
CLI::Option* add_ratio_option(CLI::App& command, double& ratio);
/// --theta: one contact angle in degrees.
CLI::Option* add_theta_option(CLI::App& command, double& theta_deg);
/// --theta: comma-separated contact angles in degrees (parse_number_list reads them).
CLI::Option* add_theta_list_option(CLI::App& command, std::string& theta_deg);
/// --suction: s = u_c R1/gamma, imposed: [0, 1e5].
CLI::Option* add_suction_option(CLI::App& command, double& suction);
/// --suction: comma-separated suctions, [-10, 1e5] (references).
CLI::Option* add_suction_list_option(CLI::App& command, std::string& suctions);
/// --gap: d = D/R1.
CLI::Option* add_gap_option(CLI::App& command, double& gap);
/// --ratio, --theta, --suction and --gap of one point.
void add_point_options(CLI::App& command, InputRow& row);

/// Check of an output file option (--output, --csv) at parse time, before any work:
/// output_file_problem() (an empty path, a directory, a directory part missing or not
/// writable). Not giving the option is how to write to standard output.
CLI::Validator output_file_check();
/// The same for an output directory option (created when missing): output_directory_problem().
CLI::Validator output_directory_check();

/// --threads: OpenMP threads, 0 for all cores; resolve_threads() checks it.
CLI::Option* add_threads_option(CLI::App& command, int& threads);
/// Number of OpenMP threads to use: --threads, or all cores when 0. Throws UsageError unless
/// --threads is in [0, pendular::kMaxThreads].
int resolve_threads(int requested);

/// --rel-tol, --abs-tol and --integrator, validated when the solver is built.
void add_solver_options(CLI::App& command, SolverOptions& options);

/// `solve` and `query` take one point (--ratio, --theta, --suction, --gap, all required) or a
/// batch (--input, with none of them). Throws UsageError naming the option that breaks this.
void check_point_options(const CLI::App& command, bool batch);

}  // namespace bridge::cli
