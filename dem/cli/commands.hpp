#pragma once
// The subcommands of `dem`. Each registers its options on the CLI11 app and returns its
// action, run after parsing when the subcommand was chosen. An action returns dem's exit code:
// 0 success, 1 run-time failure, 2 bad scene or arguments, 3 a stage stopped at max_steps
// before its end criterion, 130 or 143 a run stopped by SIGINT or SIGTERM (with a checkpoint).

#include <CLI/CLI.hpp>
#include <functional>
#include <optional>
#include <string>

#include "dem/scene.hpp"

namespace dem::cli {

struct Command {
  CLI::App* app;             ///< the subcommand
  std::function<int()> act;  ///< its action, after parsing
};

Command register_run_command(CLI::App& app);
Command register_check_command(CLI::App& app);
Command register_tables_command(CLI::App& app);
Command register_export_command(CLI::App& app);
Command register_coordination_command(CLI::App& app);

/// Refuses an empty string (a file or directory name).
const CLI::Validator& not_empty();
/// Refuses a path that names an existing directory (where a file is meant).
const CLI::Validator& not_a_directory();
/// Refuses an output directory path that names an existing file, or lies under one.
const CLI::Validator& output_directory();

/// The scene of `path`, or nullopt once the reason is printed (the caller exits with 2).
std::optional<Scene> load_scene_or_report(const std::string& path);

}  // namespace dem::cli
