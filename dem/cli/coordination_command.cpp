// `dem coordination STATE`: z_c of a saved state within detection distances, in this
// project's convention and Yade's, and over the bridged pairs.
#include <fmt/format.h>

#include <cstdio>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "dem/coordination.hpp"
#include "dem/protocol.hpp"

namespace dem::cli {

namespace {

struct CoordinationArgs {
  std::string state_path;
  std::vector<double> eps{0.0, 1e-3, 5e-3, 1e-2, 2e-2};
  bool json = false;
};

/// The table (or JSON object) of coordination_within over the gaps eps D_mean, and of
/// coordination_with_bridges.
int print_coordination(const std::string& path, const std::vector<double>& eps, bool json) {
  const Simulation sim = load_state_file(path);
  const double d_mean = mean_diameter(sim.particles());
  std::vector<double> gaps(eps.size());
  for (std::size_t k = 0; k < eps.size(); ++k) gaps[k] = eps[k] * d_mean;
  const auto rows = coordination_within(sim, gaps);
  const DetectionCoordination bridged = coordination_with_bridges(sim);
  if (json) {
    auto object = [](const DetectionCoordination& d) {
      return fmt::format(
          "\"pairs\": {}, \"wall_pairs\": {}, \"rattlers\": {}, \"z\": {:.17g}, "
          "\"z_walls\": {:.17g}",
          d.pairs, d.wall_pairs, d.rattlers, d.coordination, d.coordination_walls);
    };
    std::string items;
    for (std::size_t k = 0; k < rows.size(); ++k)
      items += fmt::format("{}{{\"eps\": {:.17g}, \"gap\": {:.17g}, {}}}", k ? ", " : "", eps[k],
                           rows[k].gap, object(rows[k]));
    fmt::print(
        "{{\"state\": \"{}\", \"spheres\": {}, \"mean_diameter\": {:.17g}, \"within\": [{}], "
        "\"bridged\": {{{}}}}}\n",
        path, sim.particles().size(), d_mean, items, object(bridged));
    return 0;
  }
  fmt::print("{}: {} spheres, D_mean = {:.6g} m\n", path, sim.particles().size(), d_mean);
  fmt::print("  {:>8}  {:>11}  {:>8}  {:>6}  {:>8}  {:>7}  {:>9}\n", "eps", "gap (m)", "pairs",
             "walls", "rattlers", "z_c", "z_c Yade");
  for (std::size_t k = 0; k < rows.size(); ++k)
    fmt::print("  {:>8g}  {:>11.4g}  {:>8}  {:>6}  {:>8}  {:>7.4f}  {:>9.4f}\n", eps[k],
               rows[k].gap, rows[k].pairs, rows[k].wall_pairs, rows[k].rattlers,
               rows[k].coordination, rows[k].coordination_walls);
  fmt::print("  {:>8}  {:>11}  {:>8}  {:>6}  {:>8}  {:>7.4f}  {:>9.4f}\n", "bridged", "",
             bridged.pairs, bridged.wall_pairs, bridged.rattlers, bridged.coordination,
             bridged.coordination_walls);
  return 0;
}

}  // namespace

Command register_coordination_command(CLI::App& app) {
  auto args = std::make_shared<CoordinationArgs>();
  CLI::App* command = app.add_subcommand(
      "coordination",
      "z_c of a saved state counting the pairs whose gap is below eps D_mean, for each eps, in "
      "this project's convention and Yade's (wall contacts counted), and counting bridged pairs");
  command->add_option("STATE", args->state_path, "state file (prepared.state, final.state)")
      ->required();
  command
      ->add_option("--eps", args->eps,
                   "detection gaps as fractions of the mean diameter (comma-separated)")
      ->delimiter(',')
      ->check(CLI::Range(0.0, 1.0));
  command->add_flag("--json", args->json, "one JSON object on stdout");
  return {command, [args] {
            try {
              return print_coordination(args->state_path, args->eps, args->json);
            } catch (const std::exception& e) {
              fmt::print(stderr, "dem: error: {}\n", e.what());
              return 1;
            }
          }};
}

}  // namespace dem::cli
