// `dem run SCENE`: sample preparation and protocol stages, with outputs, checkpoints and
// restarts (docs/dem-cli.md).
#include <fmt/format.h>
#include <signal.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <exception>
#include <memory>
#include <new>
#include <string>
#include <system_error>
#include <utility>

#include "commands.hpp"
#include "dem/protocol.hpp"
#include "dem/wet.hpp"
#include "pendular/threads.hpp"

namespace dem::cli {

namespace {

// The signal (SIGINT, SIGTERM) that asks the run to stop, or 0. Set by the handler, read by the
// Runner after each step (RunOptions::stop_request).
// A lock-free atomic: the signal may land on any of the run's threads.
std::atomic<int> stop_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void request_stop(int signal_number) {
  stop_signal.store(signal_number, std::memory_order_relaxed);
}

/// SIGINT and SIGTERM stop the run after the step in progress, with a checkpoint; a second one
/// ends the process at once (the handler is reset to the default by the first). A signal the
/// process was started with ignored (nohup, a background job) stays ignored.
void install_stop_handlers() {
  struct sigaction action {};
  action.sa_handler = request_stop;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART | SA_RESETHAND;
  const auto check = [](int result) {
    if (result != 0) throw std::system_error(errno, std::generic_category(), "sigaction");
  };
  for (const int signal_number : {SIGINT, SIGTERM}) {
    struct sigaction old {};
    check(::sigaction(signal_number, nullptr, &old));
    if (old.sa_handler != SIG_IGN) check(::sigaction(signal_number, &action, nullptr));
  }
}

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
  opt.stop_request = &stop_signal;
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
    install_stop_handlers();
    const bool met = runner.run();
    const auto& t = runner.simulation().timings();
    fmt::print(
        "[dem] time split: neighbour search {:.2f} s ({} rebuilds), forces {:.2f} s, "
        "integration {:.2f} s, output {:.2f} s\n",
        t.neighbour_search, t.rebuilds, t.forces, t.integration, runner.output_seconds());
    if (const int signal_number = runner.stopped_by_signal()) {
      // 128 + N: the status a shell gives a process ended by signal N.
      fmt::print(stderr,
                 "dem: stopped by {} at step {}: series.csv holds the rows so far, checkpoint "
                 "written; continue with --restart {}\n",
                 signal_number == SIGINT ? "SIGINT" : "SIGTERM", runner.simulation().step_count(),
                 (opt.output_dir / output_files::kCheckpoint).string());
      return 128 + signal_number;
    }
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
  run->add_option("SCENE", args->scene_path, "scene file (TOML)")
      ->required()
      ->check(not_a_directory());
  run->add_option("-o,--output", args->output, "output directory (created)")
      ->check(not_empty())
      ->check(output_directory());
  RunOptions& opt = args->options;
  auto* restart =
      run->add_option("--restart", opt.restart_file, "continue from a checkpoint of the same scene")
          ->check(not_empty())
          ->check(not_a_directory());
  run->add_option("--from", opt.from_state, "start from a saved state instead of sample.*")
      ->check(not_empty())
      ->check(not_a_directory())
      ->excludes(restart);
  run->add_option("-j,--threads", opt.threads, "OpenMP threads (default: numerics.threads)")
      ->check(CLI::Range(0, pendular::kMaxThreads));
  run->add_option("--stop-after", opt.stop_after_steps,
                  "stop after this many steps of this run, writing a checkpoint")
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{1000000000000}));
  run->add_flag("-q,--quiet", args->quiet, "no progress lines");
  run->add_flag("--ignore-memory-check", args->ignore_memory_check,
                "run even when the scene's memory estimate exceeds the available memory");
  return {run, [args] { return run_scene(*args); }};
}

}  // namespace dem::cli
