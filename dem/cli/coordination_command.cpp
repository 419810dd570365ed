// `dem coordination STATE`: z_c of a saved state within detection distances, in this
// project's convention and Yade's, and over the bridged pairs.
#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "commands.hpp"
#include "dem/coordination.hpp"
#include "dem/protocol.hpp"

namespace dem::cli {

namespace {

struct CoordinationArgs {
  std::string state_path;
  std::string eps_list;  ///< --eps as given
  bool json = false;
};

/// The detection gaps of `--eps LIST` (fractions of D_mean); throws std::invalid_argument naming
/// --eps and the item that is empty, not a number, or outside [0, 1].
std::vector<double> parse_eps(const std::string& list) {
  std::vector<double> eps;
  std::size_t begin = 0;
  for (int item = 1;; ++item) {
    const std::size_t end = std::min(list.find(',', begin), list.size());
    std::string text = list.substr(begin, end - begin);
    text.erase(0, std::min(text.find_first_not_of(' '), text.size()));
    text.erase(text.find_last_not_of(' ') + 1);
    const auto fail = [&](const char* what) {
      return std::invalid_argument(
          fmt::format("--eps '{}': item {} ('{}') {}; give comma-separated numbers in [0, 1]", list,
                      item, text, what));
    };
    if (text.empty()) throw fail("is empty");
    double value = 0.0;
    const char* first = text.data() + (text[0] == '+' ? 1 : 0);
    const auto [ptr, ec] = std::from_chars(first, text.data() + text.size(), value);
    if (ec == std::errc::result_out_of_range) throw fail("is out of range");
    if (ec != std::errc() || ptr != text.data() + text.size()) throw fail("is not a number");
    if (!(value >= 0.0 && value <= 1.0)) throw fail("is out of range");
    eps.push_back(value);
    if (end == list.size()) return eps;
    begin = end + 1;
  }
}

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
      ->required()
      ->check(not_a_directory());
  CLI::Option* eps_option = command->add_option(
      "--eps", args->eps_list,
      "detection gaps as fractions of the mean diameter, comma-separated numbers in [0, 1] "
      "(default: 0,0.001,0.005,0.01,0.02)");
  command->add_flag("--json", args->json, "one JSON object on stdout");
  return {command, [args, eps_option] {
            std::vector<double> eps{0.0, 1e-3, 5e-3, 1e-2, 2e-2};
            try {
              if (eps_option->count() > 0) eps = parse_eps(args->eps_list);
            } catch (const std::invalid_argument& e) {
              fmt::print(stderr, "dem coordination: {}\n", e.what());
              return 2;
            }
            try {
              return print_coordination(args->state_path, eps, args->json);
            } catch (const std::exception& e) {
              fmt::print(stderr, "dem: error: {}\n", e.what());
              return 1;
            }
          }};
}

}  // namespace dem::cli
