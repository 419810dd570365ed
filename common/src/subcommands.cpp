#include "pendular/subcommands.hpp"

#include <fmt/format.h>

namespace pendular::cli {

std::string subcommand_names(const CLI::App& app) {
  std::string names;
  for (const CLI::App* command : app.get_subcommands({})) {
    names += (names.empty() ? "" : ", ") + command->get_name();
  }
  return names;
}

std::optional<std::string> unknown_subcommand(const CLI::App& app, int argc,
                                              const char* const* argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word.starts_with('-')) continue;
    for (const CLI::App* command : app.get_subcommands({})) {
      if (command->check_name(word)) return std::nullopt;
    }
    return fmt::format("unknown subcommand '{}' (one of: {})", word, subcommand_names(app));
  }
  return std::nullopt;
}

std::string missing_subcommand(const CLI::App& app) {
  return fmt::format("a subcommand is required (one of: {})", subcommand_names(app));
}

}  // namespace pendular::cli
