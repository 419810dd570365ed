// `dem check SCENE`: validates a scene file and prints its stages.
#include <fmt/format.h>

#include <memory>
#include <string>

#include "commands.hpp"

namespace dem::cli {

Command register_check_command(CLI::App& app) {
  auto scene_path = std::make_shared<std::string>();
  CLI::App* check = app.add_subcommand("check", "validate a scene file and print its stages");
  check->add_option("SCENE", *scene_path, "scene file (TOML)")
      ->required()
      ->check(not_a_directory());
  return {check, [scene_path] {
            const std::optional<Scene> scene = load_scene_or_report(*scene_path);
            if (!scene) return 2;
            fmt::print("{}: ok, {} stage(s)\n", *scene_path, scene->stages.size());
            for (std::size_t k = 0; k < scene->stages.size(); ++k)
              fmt::print("  {}: {} ({})\n", k, scene->stages[k].name,
                         stage_type_name(scene->stages[k].type));
            return 0;
          }};
}

}  // namespace dem::cli
