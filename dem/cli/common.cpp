// What the subcommands of `dem` share: the path validators and the scene loader.
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <system_error>

#include "commands.hpp"

namespace dem::cli {

const CLI::Validator& not_empty() {
  static const CLI::Validator validator(
      [](const std::string& v) { return v.empty() ? std::string("must not be empty") : ""; },
      "NONEMPTY");
  return validator;
}

const CLI::Validator& not_a_directory() {
  static const CLI::Validator validator(
      [](const std::string& v) {
        std::error_code ec;
        return std::filesystem::is_directory(v, ec)
                   ? fmt::format("'{}' is a directory; it must name a file", v)
                   : std::string();
      },
      "FILE");
  return validator;
}

const CLI::Validator& output_directory() {
  static const CLI::Validator validator(
      [](const std::string& v) {
        // The nearest part of the path that exists must be a directory (create_directories
        // makes the rest).
        std::error_code ec;
        for (std::filesystem::path p(v); !p.empty(); p = p.parent_path()) {
          const auto status = std::filesystem::status(p, ec);
          if (std::filesystem::is_directory(status)) return std::string();
          if (std::filesystem::exists(status))
            return p == std::filesystem::path(v)
                       ? fmt::format("'{}' is a file; it must name the output directory", v)
                       : fmt::format(
                             "'{}' is a file, so the output directory '{}' cannot be made in it",
                             p.string(), v);
          if (p == p.parent_path()) break;
        }
        return std::string();
      },
      "DIR");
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
