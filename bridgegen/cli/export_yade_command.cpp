// `bridgegen export-yade`: capillary files for Yade's Law2_ScGeom_CapillaryPhys_Capillarity,
// solved exactly on the grid of Yade's own generator.
#include <fmt/core.h>

#include <chrono>
#include <string>

#include "bridgegen/progress_bar.hpp"
#include "bridgegen/yade_export.hpp"
#include "commands.hpp"
#include "io.hpp"
#include "options.hpp"

namespace bridge::cli {

namespace {

struct ExportArgs {
  double theta = 0.0;
  std::string ratios;
  std::string output;
  YadeExportOptions options;
  int threads = 0;
  bool quiet = false;
};

void run_export(const ExportArgs& args) {
  YadeExportOptions options = args.options;
  options.theta_deg = args.theta;
  if (!args.ratios.empty()) options.ratios = parse_number_list(args.ratios, "--ratios");
  options.threads = resolve_threads(args.threads);
  options.validate();

  ProgressBar bar("bridgegen export-yade");
  const auto start = std::chrono::steady_clock::now();
  const std::vector<YadeFile> files = export_yade(options, [&](long done, long total) {
    if (!args.quiet) bar.update(done, total);
  });
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto paths = write_yade_files(files, args.output, options.suffix);
  long rows = 0, failed = 0;
  for (std::size_t i = 0; i < files.size(); ++i) {
    const YadeFile& f = files[i];
    rows += f.rows;
    failed += f.failed;
    fmt::print(
        "wrote {}: r = {}, {} distances in [0, {:.6g}] R2, pressures up to {:.6g} (contact "
        "filling angle {:.3g} deg), {} rows, {} failed\n",
        paths[i].string(), format_double(f.grid.ratio), f.blocks.size(), f.grid.rupture_distance,
        f.grid.max_pressure, f.grid.contact_filling_angle, f.rows, f.failed);
  }
  fmt::print("theta = {} deg: {} files, {} rows, {} failed, {:.1f} s on {} threads\n",
             format_double(options.theta_deg), files.size(), rows, failed, seconds,
             options.threads);
}

}  // namespace

void register_export_yade_command(CLI::App& app) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* command = app.add_subcommand(
      "export-yade",
      "Write capillary files for Yade's Law2_ScGeom_CapillaryPhys_Capillarity (files "
      "M(r=...), dimensionless with the larger radius R2), solved exactly on the grid of "
      "Yade's generator");
  command->add_option("--theta", args->theta, "contact angle [degrees], [0, 80]")->required();
  command->add_option("--ratios", args->ratios,
                      "radius ratios R2/R1, comma-separated and increasing (default: Yade's "
                      "set 1,1.1,1.25,1.5,1.75,2,3,4,5,10, the files its law loads)");
  command->add_option("--output,-o", args->output, "directory to write the files into (created)")
      ->required()
      ->check(output_directory_check());
  command
      ->add_option("--distances", args->options.distances,
                   "distance blocks per file, uniform from 0 to the rupture distance at "
                   "zero pressure, [2, 100000]")
      ->capture_default_str();
  command
      ->add_option("--pressures", args->options.pressures,
                   "pressures per distance at most (0, then geometric), [3, 100000]")
      ->capture_default_str();
  command
      ->add_option("--first-pressure", args->options.first_pressure,
                   "second pressure of the geometric sequence, u_c R2/gamma, (0, 1]")
      ->capture_default_str();
  command
      ->add_option("--contact-filling-angle", args->options.contact_filling_angle,
                   "the largest pressure is the first whose contact bridge has at most this "
                   "mean filling angle [degrees], (0, 45]")
      ->capture_default_str();
  command->add_option("--suffix", args->options.suffix,
                      "appended to every file name (Yade's suffCapFiles)");
  add_threads_option(*command, args->threads);
  command->add_flag("--quiet,-q", args->quiet, "no progress bar");
  add_solver_options(*command, args->options.solver);
  command->callback([args] { run_export(*args); });
}

}  // namespace bridge::cli
