// `dem run SCENE`: sample preparation and protocol stages, with outputs, checkpoints and
// restarts (docs/dem-cli.md).
#include <fmt/format.h>

#include <cstdio>
#include <exception>
#include <memory>
#include <new>
#include <string>
#include <utility>

#include "commands.hpp"
#include "dem/protocol.hpp"
#include "dem/wet.hpp"

namespace dem::cli {

namespace {

struct RunArgs {
  std::string scene_path;
  RunOptions options;
  std::string output = "dem-output";
  bool quiet = false;
  bool ignore_memory_check = false;
};

int run_scene(RunArgs& args) {
  std::optional<Scene> scene = load_scene_or_report(args.scene_path);
  if (!scene) return 2;
  RunOptions& opt = args.options;
  opt.output_dir = args.output;
  opt.progress = !args.quiet;
  opt.check_memory = !args.ignore_memory_check;
  try {
    const std::size_t n_stages = scene->stages.size();
    Runner runner(std::move(*scene), opt);
    const auto& sim = runner.simulation();
    fmt::print("[dem] {} spheres, dt = {:.4g} s, threads = {}, output {}\n", sim.particles().size(),
               sim.numerics().time_step, sim.team_size(), opt.output_dir.string());
    if (const CapillarySetup* wet = runner.capillary())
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
                 (opt.output_dir / output_files::kCheckpoint).string());
      return 0;
    }
    return met ? 0 : 3;
  } catch (const SceneError& e) {
    fmt::print(stderr, "dem: {}: {}\n", args.scene_path, e.what());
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

Command register_run_command(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* run = app.add_subcommand("run", "run a scene (sample preparation and protocol stages)");
  run->add_option("SCENE", args->scene_path, "scene file (TOML)")->required();
  run->add_option("-o,--output", args->output, "output directory (created)")->check(not_empty());
  RunOptions& opt = args->options;
  auto* restart =
      run->add_option("--restart", opt.restart_file, "continue from a checkpoint of the same scene")
          ->check(not_empty());
  run->add_option("--from", opt.from_state, "start from a saved state instead of sample.*")
      ->check(not_empty())
      ->excludes(restart);
  run->add_option("-j,--threads", opt.threads, "OpenMP threads (default: numerics.threads)")
      ->check(CLI::Range(0, 1024));
  run->add_option("--stop-after", opt.stop_after_steps,
                  "stop after this many steps of this run, writing a checkpoint")
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{1000000000000}));
  run->add_flag("-q,--quiet", args->quiet, "no progress lines");
  run->add_flag("--ignore-memory-check", args->ignore_memory_check,
                "run even when the scene's memory estimate exceeds the available memory");
  return {run, [args] { return run_scene(*args); }};
}

}  // namespace dem::cli
