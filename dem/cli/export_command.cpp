// `dem export STATE --format lammps|yade -o FILE`: a saved state as another engine's input.
#include <fmt/format.h>

#include <cstdio>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>

#include "commands.hpp"
#include "dem/export.hpp"
#include "dem/protocol.hpp"

namespace dem::cli {

namespace {

struct ExportArgs {
  std::string state_path, format, output;
};

int export_state_file(const ExportArgs& args) {
  ExportFormat format{};
  try {
    format = parse_export_format(args.format);
    (void)export_file_names(format, args.output);
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "dem export: {}\n", e.what());
    return 2;
  }
  try {
    const Simulation sim = load_state_file(args.state_path);
    for (const auto& f : export_state(sim, format, args.output)) fmt::print("{}\n", f.string());
    return 0;
  } catch (const std::exception& e) {
    fmt::print(stderr, "dem export: error: {}\n", e.what());
    return 1;
  }
}

}  // namespace

Command register_export_command(CLI::App& app) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* command = app.add_subcommand(
      "export",
      "write a saved state as input of another engine: a LAMMPS data file and its include file "
      "(.in: walls, contact law, time step, skin), or Yade's sphere text and a Python snippet "
      "(.py: walls, law)");
  command->add_option("STATE", args->state_path, "state file (e.g. a run's final.state)")
      ->required()
      ->check(not_empty())
      ->check(not_a_directory());
  command->add_option("--format", args->format, "lammps or yade")->required();
  command
      ->add_option("-o,--output", args->output,
                   "the data file (LAMMPS) or sphere text (Yade); the second file takes the "
                   "extension .in or .py")
      ->required()
      ->check(not_empty());
  return {command, [args] { return export_state_file(*args); }};
}

}  // namespace dem::cli
