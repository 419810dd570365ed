#pragma once
// Each subcommand registers its options and its action on the CLI11 app.

#include <CLI/CLI.hpp>

namespace bridge::cli {

void register_solve_command(CLI::App& app);
void register_family_command(CLI::App& app);
void register_bench_command(CLI::App& app);
void register_table_commands(CLI::App& app);
void register_references_command(CLI::App& app);
void register_table_bench_command(CLI::App& app);
void register_export_yade_command(CLI::App& app);

}  // namespace bridge::cli
