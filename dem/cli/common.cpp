// What the subcommands of `dem` share: the non-empty validator and the scene loader.
#include <fmt/format.h>

#include <cstdio>

#include "commands.hpp"

namespace dem::cli {

const CLI::Validator& not_empty() {
  static const CLI::Validator validator(
      [](const std::string& v) { return v.empty() ? std::string("must not be empty") : ""; },
      "NONEMPTY");
  return validator;
}

std::optional<Scene> load_scene_or_report(const std::string& path) {
  try {
    return load_scene(path);
  } catch (const SceneError& e) {
    fmt::print(stderr, "dem: {}: {}\n", path, e.what());
    return std::nullopt;
  }
}

}  // namespace dem::cli
