#pragma once
// Each subcommand registers its options and its action on the CLI11 app.

#include <CLI/CLI.hpp>

#include "bridgegen/bridge_solver.hpp"

namespace bridge::cli {

void register_solve_command(CLI::App& app);
void register_family_command(CLI::App& app);
void register_bench_command(CLI::App& app);
void register_table_commands(CLI::App& app);
void register_references_command(CLI::App& app);
void register_table_bench_command(CLI::App& app);
void register_export_yade_command(CLI::App& app);

/// --rel-tol, --abs-tol and friends, validated when the solver is built.
void add_solver_options(CLI::App& command, SolverOptions& options);

/// Number of OpenMP threads to use: --threads, or all cores when 0. Throws UsageError unless
/// --threads is in [0, 1024].
int resolve_threads(int requested);

/// `solve` and `query` take one point (--ratio, --theta, --suction, --gap, all required) or a
/// batch (--input, with none of them). Throws UsageError naming the option that breaks this.
void check_point_options(const CLI::App& command, bool batch);

}  // namespace bridge::cli
