// dem: command-line front end. All logic lives in the dem library; this file maps arguments
// to RunOptions and errors to exit codes (2: bad scene or arguments, 1: run-time failure,
// 3: a stage stopped at max_steps before its end criterion).

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <new>
#include <pendular/version.hpp>
#include <string>
#include <system_error>
#include <vector>

#include "dem/coordination.hpp"
#include "dem/export.hpp"
#include "dem/protocol.hpp"
#include "dem/scene.hpp"
#include "dem/wet.hpp"

namespace {

/// `dem coordination`: the table (or JSON object) of coordination_within over the gaps
/// eps D_mean, and of coordination_with_bridges.
int print_coordination(const std::string& path, const std::vector<double>& eps, bool json) {
  const dem::Simulation sim = dem::load_state_file(path);
  const double d_mean = dem::mean_diameter(sim.particles());
  std::vector<double> gaps;
  for (double e : eps) gaps.push_back(e * d_mean);
  const auto rows = dem::coordination_within(sim, gaps);
  const dem::DetectionCoordination bridged = dem::coordination_with_bridges(sim);
  if (json) {
    auto object = [](const dem::DetectionCoordination& d) {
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
  fmt::print("  {:>8}  {:>11}  {:>8}  {:>6}  {:>8}  {:>7.4f}  {:>9.4f}\n", "bridged", "", bridged.pairs,
             bridged.wall_pairs, bridged.rattlers, bridged.coordination,
             bridged.coordination_walls);
  return 0;
}

// Why `dem tables --output FILE` cannot write FILE, or "": FILE must name a file (not a
// directory) in a directory that exists.
std::string table_file_error(const std::filesystem::path& file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec))
    return fmt::format("is a directory; name the table file, e.g. '{}'",
                       (file / "bridge_table.h5").string());
  const std::filesystem::path dir = file.parent_path();
  if (!dir.empty() && !std::filesystem::is_directory(dir, ec))
    return fmt::format("its directory '{}' does not exist", dir.string());
  return "";
}

int run(int argc, char** argv) {
  CLI::App app{
      "dem: discrete element engine for dry or wet (pendular) sphere packings in a box of rigid "
      "walls"};
  app.require_subcommand(1);
  app.set_version_flag("--version",
                       fmt::format("{} ({})", pendular::kVersion, pendular::kGitCommit));

  std::string scene_path;
  dem::RunOptions opt;
  std::string output = "dem-output";
  bool quiet = false;
  auto* run = app.add_subcommand("run", "run a scene (sample preparation and protocol stages)");
  run->add_option("SCENE", scene_path, "scene file (TOML)")->required();
  const auto not_empty = CLI::Validator(
      [](const std::string& v) { return v.empty() ? std::string("must not be empty") : ""; },
      "NONEMPTY");
  run->add_option("-o,--output", output, "output directory (created)")->check(not_empty);
  auto* restart =
      run->add_option("--restart", opt.restart_file, "continue from a checkpoint of the same scene")
          ->check(not_empty);
  run->add_option("--from", opt.from_state, "start from a saved state instead of sample.*")
      ->check(not_empty)
      ->excludes(restart);
  run->add_option("-j,--threads", opt.threads, "OpenMP threads (default: numerics.threads)")
      ->check(CLI::Range(0, 1024));
  run->add_option("--stop-after", opt.stop_after_steps,
                  "stop after this many steps of this run, writing a checkpoint")
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{1000000000000}));
  run->add_flag("-q,--quiet", quiet, "no progress lines");
  bool ignore_memory_check = false;
  run->add_flag("--ignore-memory-check", ignore_memory_check,
                "run even when the scene's memory estimate exceeds the available memory");

  auto* check = app.add_subcommand("check", "validate a scene file and print its stages");
  check->add_option("SCENE", scene_path, "scene file (TOML)")->required();

  int accuracy_samples = 0;
  auto* tables_cmd = app.add_subcommand(
      "tables",
      "open (or generate and write) the bridge table of a wet scene, print its slice and the "
      "largest rupture distance; --check N compares it with N exact solves");
  tables_cmd->add_option("SCENE", scene_path, "scene file (TOML) with a [capillary] section")
      ->required();
  std::string table_file;
  tables_cmd
      ->add_option("-o,--output", table_file,
                   "the slice's table file, read if it exists, else generated and written there "
                   "(default: capillary.table, else dem-output/bridge_table.h5)")
      ->check(not_empty);
  auto* check_samples =
      tables_cmd
          ->add_option("--check", accuracy_samples,
                       "random bridges of the scene's range compared with exact solves")
          ->check(CLI::Range(0, 100000000));
  tables_cmd->add_option("-j,--threads", opt.threads, "threads (generation and --check)")
      ->check(CLI::Range(0, 1024));
  tables_cmd->add_flag("--ignore-memory-check", ignore_memory_check,
                       "build the scene's sample even when its memory estimate exceeds the "
                       "available memory");
  std::string accuracy_report;
  tables_cmd
      ->add_option("--report", accuracy_report,
                   "with --check: also write the accuracy as 'name value' lines to this "
                   "file (read by the wet tests)")
      ->needs(check_samples);

  std::string state_path, export_format, export_output;
  auto* export_cmd = app.add_subcommand(
      "export",
      "write a saved state as input of another engine: a LAMMPS data file and its include file "
      "(.in: walls, contact law, time step, skin), or Yade's sphere text and a Python snippet "
      "(.py: walls, law)");
  export_cmd->add_option("STATE", state_path, "state file (e.g. a run's final.state)")
      ->required()
      ->check(not_empty);
  export_cmd->add_option("--format", export_format, "lammps or yade")->required();
  export_cmd
      ->add_option("-o,--output", export_output,
                   "the data file (LAMMPS) or sphere text (Yade); the second file takes the "
                   "extension .in or .py")
      ->required()
      ->check(not_empty);

  std::vector<double> detection_eps{0.0, 1e-3, 5e-3, 1e-2, 2e-2};
  bool json = false;
  auto* coordination_cmd = app.add_subcommand(
      "coordination",
      "z_c of a saved state counting the pairs whose gap is below eps D_mean, for each eps, in "
      "this project's convention and Yade's (wall contacts counted), and counting bridged pairs");
  coordination_cmd->add_option("STATE", state_path, "state file (prepared.state, final.state)")
      ->required();
  coordination_cmd
      ->add_option("--eps", detection_eps,
                   "detection gaps as fractions of the mean diameter (comma-separated)")
      ->delimiter(',')
      ->check(CLI::Range(0.0, 1.0));
  coordination_cmd->add_flag("--json", json, "one JSON object on stdout");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }

  if (coordination_cmd->parsed()) {
    try {
      return print_coordination(state_path, detection_eps, json);
    } catch (const std::exception& e) {
      fmt::print(stderr, "dem: error: {}\n", e.what());
      return 1;
    }
  }

  if (export_cmd->parsed()) {
    dem::ExportFormat format{};
    try {
      format = dem::parse_export_format(export_format);
      (void)dem::export_file_names(format, export_output);
    } catch (const std::invalid_argument& e) {
      fmt::print(stderr, "dem export: {}\n", e.what());
      return 2;
    }
    try {
      const dem::Simulation sim = dem::load_state_file(state_path);
      for (const auto& f : dem::export_state(sim, format, export_output))
        fmt::print("{}\n", f.string());
      return 0;
    } catch (const std::exception& e) {
      fmt::print(stderr, "dem export: error: {}\n", e.what());
      return 1;
    }
  }

  dem::Scene scene;
  try {
    scene = dem::load_scene(scene_path);
  } catch (const dem::SceneError& e) {
    fmt::print(stderr, "dem: {}: {}\n", scene_path, e.what());
    return 2;
  }
  if (check->parsed()) {
    fmt::print("{}: ok, {} stage(s)\n", scene_path, scene.stages.size());
    for (std::size_t k = 0; k < scene.stages.size(); ++k)
      fmt::print("  {}: {} ({})\n", k, scene.stages[k].name,
                 dem::stage_type_name(scene.stages[k].type));
    return 0;
  }
  if (tables_cmd->parsed()) {
    try {
      if (!scene.capillary.enabled) {
        fmt::print(stderr, "dem: {}: no [capillary] section: a dry scene needs no table\n",
                   scene_path);
        return 2;
      }
      if (!table_file.empty()) {
        const std::string bad = table_file_error(table_file);
        if (!bad.empty()) {
          fmt::print(stderr, "dem: --output '{}': {}\n", table_file, bad);
          return 2;
        }
      }
      if (opt.threads >= 0) scene.capillary.generate_threads = opt.threads;
      const dem::Simulation sim = dem::make_simulation(scene, "", !ignore_memory_check);
      const auto [r_min, r_max] = dem::radius_range(sim.particles());
      const dem::CapillarySetup wet =
          table_file.empty()
              ? dem::setup_capillarity(scene.capillary, r_min, r_max, output, true)
              : dem::setup_capillarity_at(scene.capillary, r_min, r_max, table_file,
                                          fmt::format("--output '{}'", table_file), true);
      const auto& t = *wet.table;
      fmt::print(
          "{}: {}\n  theta = {:g} deg, scene needs r in [1, {:.6g}], s in [{:.6g}, {:.6g}]\n"
          "  slice: {} x {} x {} nodes (r x s x w), {:.1f} kB, gap_min = {:g}, failed nodes in "
          "the file: {}\n  largest rupture distance D_rupt = {:.6g} m = {:.4g} D_min\n"
          "  cached bridge force (polynomial per w interval) against the interpolation: {:.2g} "
          "relative at most\n",
          wet.table_path.string(), wet.generated ? "generated" : "read",
          scene.capillary.contact_angle, wet.range.ratio_max, wet.range.suction_min,
          wet.range.suction_max, t.ratio_nodes(), t.suction_nodes(), t.w_nodes(),
          t.memory_bytes() / 1024.0, t.gap_min(), wet.failed_nodes, wet.rupture_distance_max,
          wet.rupture_distance_max / (2.0 * r_min), wet.cell_fit_error);
      if (accuracy_samples > 0) {
        const dem::TableAccuracy a = dem::measure_table_accuracy(
            wet, scene.capillary, r_min, r_max, accuracy_samples, 1, std::max(opt.threads, 0));
        fmt::print(
            "  accuracy against {} exact solves ({} below the tabulated gaps, {} without a bridge "
            "in one of them), relative:\n"
            "    force     p50 {:.2e}  p99 {:.2e}  max {:.2e}\n"
            "    volume    p50 {:.2e}  p99 {:.2e}  max {:.2e}\n"
            "    Eq.4 tensor error / (F L)        p50 {:.2e}  p99 {:.2e}  max {:.2e}\n"
            "    identity of the table / (F L)    p50 {:.2e}  p99 {:.2e}  max {:.2e}\n"
            "    rupture gap d_rupt, absolute     max {:.2e}\n",
            a.samples, a.below_range, a.skipped, a.force_p50, a.force_p99, a.force_max,
            a.volume_p50, a.volume_p99, a.volume_max, a.tensor_p50, a.tensor_p99, a.tensor_max,
            a.identity_p50, a.identity_p99, a.identity_max, a.rupture_max);
        if (!accuracy_report.empty()) dem::write_table_accuracy(accuracy_report, a);
        const std::string failed = dem::accuracy_failures(wet, a);
        if (!failed.empty()) {
          fmt::print(stderr, "dem: error: {}: {}\n", wet.table_path.string(), failed);
          return 1;
        }
      }
      return 0;
    } catch (const dem::SceneError& e) {
      fmt::print(stderr, "dem: {}: {}\n", scene_path, e.what());
      return 2;
    } catch (const std::exception& e) {
      fmt::print(stderr, "dem: error: {}\n", e.what());
      return 1;
    }
  }
  opt.output_dir = output;
  opt.progress = !quiet;
  opt.check_memory = !ignore_memory_check;
  try {
    const std::size_t n_stages = scene.stages.size();
    dem::Runner runner(std::move(scene), opt);
    const auto& sim = runner.simulation();
    fmt::print("[dem] {} spheres, dt = {:.4g} s, threads = {}, output {}\n", sim.particles().size(),
               sim.numerics().time_step, sim.team_size(), opt.output_dir.string());
    if (const dem::CapillarySetup* wet = runner.capillary())
      fmt::print(
          "[dem] capillary bridges: table {} ({}), r in [1, {:.5g}], s in [{:.5g}, {:.5g}], "
          "largest rupture distance {:.4g} m, interaction margin {:.4g} m, cached force within "
          "{:.2g} of the interpolation\n",
          wet->table_path.string(), wet->generated ? "generated" : "read", wet->range.ratio_max,
          wet->range.suction_min, wet->range.suction_max, wet->rupture_distance_max,
          sim.numerics().interaction_margin, wet->cell_fit_error);
    const bool met = runner.run();
    const auto& t = runner.simulation().timings();
    fmt::print(
        "[dem] time split: neighbour search {:.2f} s ({} rebuilds), forces {:.2f} s, "
        "integration {:.2f} s, output {:.2f} s\n",
        t.neighbour_search, t.rebuilds, t.forces, t.integration, runner.output_seconds());
    if (runner.protocol().stage < n_stages) {
      fmt::print("[dem] stopped at step {} (--stop-after); continue with --restart {}\n",
                 runner.simulation().step_count(),
                 (opt.output_dir / dem::output_files::kCheckpoint).string());
      return 0;
    }
    return met ? 0 : 3;
  } catch (const dem::SceneError& e) {
    fmt::print(stderr, "dem: {}: {}\n", scene_path, e.what());
    return 2;
  } catch (const std::bad_alloc&) {
    fmt::print(stderr,
               "dem: error: out of memory: the scene needs more memory than is available "
               "(sample.count, or the table's node counts)\n");
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "dem: error: {}\n", e.what());
    return 1;
  }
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
