// dem: command-line front end. All logic lives in the dem library; each subcommand
// (commands.hpp) maps its arguments to the library's options and its errors to exit codes
// (2: bad scene or arguments, 1: run-time failure, 3: a stage stopped at max_steps before its
// end criterion, 128 + N: `dem run` stopped by signal N, SIGINT or SIGTERM, with a checkpoint).

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <array>
#include <cstdio>
#include <pendular/subcommands.hpp>
#include <pendular/version.hpp>
#include <string>

#include "commands.hpp"

namespace {

int run(int argc, char** argv) {
  CLI::App app{
      "dem: discrete element engine for dry or wet (pendular) sphere packings in a box of rigid "
      "walls"};
  app.require_subcommand(1);
  app.set_version_flag("--version",
                       fmt::format("{} ({})", pendular::kVersion, pendular::kGitCommit));
  const std::array commands{
      dem::cli::register_run_command(app), dem::cli::register_check_command(app),
      dem::cli::register_tables_command(app), dem::cli::register_export_command(app),
      dem::cli::register_coordination_command(app)};
  // CLI11 reports a mistyped subcommand only as "A subcommand is required": name it, and the
  // valid ones (before parsing, so that `dem --help rnu` says it too).
  if (const auto unknown = pendular::cli::unknown_subcommand(app, argc, argv)) {
    fmt::print(stderr, "dem: {}\nRun with --help for more information.\n", *unknown);
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  for (const dem::cli::Command& command : commands)
    if (command.app->parsed()) return command.act();
  return 2;  // unreachable: require_subcommand(1)
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (...) {
    // What run() cannot report itself: a failure while setting up the options, or while
    // printing a message (a closed stderr, std::bad_alloc).
    std::fputs("dem: failure: unexpected exception\n", stderr);
    return 1;
  }
}
