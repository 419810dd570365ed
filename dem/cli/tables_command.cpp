// `dem tables SCENE [--output FILE]`: the single entry point for a wet scene's table slice:
// opens it, or generates and writes it; prints the slice and, with --check, its accuracy.
#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <memory>
#include <string>
#include <system_error>

#include "commands.hpp"
#include "dem/protocol.hpp"
#include "dem/wet.hpp"
#include "pendular/threads.hpp"

namespace dem::cli {

namespace {

struct TablesArgs {
  std::string scene_path;
  std::string table_file;
  int threads = -1;
  int accuracy_samples = 0;
  std::string accuracy_report;
  bool ignore_memory_check = false;
};

// Why `--output FILE` cannot be written, or "": FILE must name a file (not a directory) in a
// directory that exists.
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

void print_accuracy(const TableAccuracy& a) {
  fmt::print(
      "  accuracy against {} exact solves ({} below the tabulated gaps, {} without a bridge "
      "in one of them), relative:\n"
      "    force     p50 {:.2e}  p99 {:.2e}  max {:.2e}\n"
      "    volume    p50 {:.2e}  p99 {:.2e}  max {:.2e}\n"
      "    Eq.4 tensor error / (F L)        p50 {:.2e}  p99 {:.2e}  max {:.2e}\n"
      "    identity of the table / (F L)    p50 {:.2e}  p99 {:.2e}  max {:.2e}\n"
      "    rupture gap d_rupt, absolute     max {:.2e}\n",
      a.samples, a.below_range, a.skipped, a.force_p50, a.force_p99, a.force_max, a.volume_p50,
      a.volume_p99, a.volume_max, a.tensor_p50, a.tensor_p99, a.tensor_max, a.identity_p50,
      a.identity_p99, a.identity_max, a.rupture_max);
}

int open_tables(const TablesArgs& args) {
  std::optional<Scene> scene = load_scene_or_report(args.scene_path);
  if (!scene) return 2;
  try {
    if (!scene->capillary.enabled) {
      fmt::print(stderr, "dem: {}: no [capillary] section: a dry scene needs no table\n",
                 args.scene_path);
      return 2;
    }
    if (!args.table_file.empty()) {
      const std::string bad = table_file_error(args.table_file);
      if (!bad.empty()) {
        fmt::print(stderr, "dem: --output '{}': {}\n", args.table_file, bad);
        return 2;
      }
    }
    if (args.threads >= 0) scene->capillary.generate_threads = args.threads;
    const Simulation sim = make_simulation(*scene, "", !args.ignore_memory_check);
    const auto [r_min, r_max] = radius_range(sim.particles());
    // Without --output: where `dem run` looks by default (capillary.table, else its output's).
    const CapillarySetup wet =
        args.table_file.empty()
            ? setup_capillarity(scene->capillary, r_min, r_max, "dem-output", true)
            : setup_capillarity_at(scene->capillary, r_min, r_max, args.table_file,
                                   fmt::format("--output '{}'", args.table_file), true);
    const auto& t = *wet.table;
    fmt::print(
        "{}: {}\n  theta = {:g} deg, scene needs r in [1, {:.6g}], s in [{:.6g}, {:.6g}]\n"
        "  slice: {} x {} x {} nodes (r x s x w), {:.1f} kB, gap_min = {:g}, failed nodes in "
        "the file: {}\n  largest rupture distance D_rupt = {:.6g} m = {:.4g} D_min\n"
        "  cached bridge force (polynomial per w interval) against the interpolation: {:.2g} "
        "relative at most\n",
        wet.table_path.string(), wet.generated ? "generated" : "read",
        scene->capillary.contact_angle, wet.range.ratio_max, wet.range.suction_min,
        wet.range.suction_max, t.ratio_nodes(), t.suction_nodes(), t.w_nodes(),
        t.memory_bytes() / 1024.0, t.gap_min(), wet.failed_nodes, wet.rupture_distance_max,
        wet.rupture_distance_max / (2.0 * r_min), wet.cell_fit_error);
    if (args.accuracy_samples > 0) {
      const TableAccuracy a = measure_table_accuracy(
          wet, scene->capillary, r_min, r_max, args.accuracy_samples, 1, std::max(args.threads, 0));
      print_accuracy(a);
      if (!args.accuracy_report.empty()) write_table_accuracy(args.accuracy_report, a);
      const std::string failed = accuracy_failures(wet, a);
      if (!failed.empty()) {
        fmt::print(stderr, "dem: error: {}: {}\n", wet.table_path.string(), failed);
        return 1;
      }
    }
    return 0;
  } catch (const SceneError& e) {
    fmt::print(stderr, "dem: {}: {}\n", args.scene_path, e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "dem: error: {}\n", e.what());
    return 1;
  }
}

}  // namespace

Command register_tables_command(CLI::App& app) {
  auto args = std::make_shared<TablesArgs>();
  CLI::App* tables = app.add_subcommand(
      "tables",
      "open (or generate and write) the bridge table of a wet scene, print its slice and the "
      "largest rupture distance; --check N compares it with N exact solves");
  tables->add_option("SCENE", args->scene_path, "scene file (TOML) with a [capillary] section")
      ->required()
      ->check(not_a_directory());
  tables
      ->add_option("-o,--output", args->table_file,
                   "the slice's table file, read if it exists, else generated and written there "
                   "(default: capillary.table, else dem-output/bridge_table.h5)")
      ->check(not_empty());
  auto* check_samples =
      tables
          ->add_option("--check", args->accuracy_samples,
                       "random bridges of the scene's range compared with exact solves")
          ->check(CLI::Range(0, 100000000));
  tables->add_option("-j,--threads", args->threads, "threads (generation and --check)")
      ->check(CLI::Range(0, pendular::kMaxThreads));
  tables->add_flag("--ignore-memory-check", args->ignore_memory_check,
                   "build the scene's sample even when its memory estimate exceeds the "
                   "available memory");
  tables
      ->add_option("--report", args->accuracy_report,
                   "with --check: also write the accuracy as 'name value' lines to this "
                   "file (read by the wet tests)")
      ->needs(check_samples);
  return {tables, [args] { return open_tables(*args); }};
}

}  // namespace dem::cli
