// `bridgegen solve`: one bridge (JSON or CSV) or a CSV batch, in parallel.
#include <omp.h>

#include <memory>

#include "commands.hpp"
#include "io.hpp"

namespace bridge::cli {

void add_solver_options(CLI::App& command, SolverOptions& options) {
  // A tolerance per step, in [1e-15, 1e-3].
  auto add_tolerance = [&command](const char* name, double& tolerance, const std::string& help) {
    command
        .add_option_function<double>(
            name,
            [name, &tolerance](double value) {
              check_range(name, value, 1e-15, 1e-3, "[1e-15, 1e-3]");
              tolerance = value;
            },
            help + ", [1e-15, 1e-3]")
        ->default_str(format_double(tolerance));
  };
  // Below 1e-15 a relative tolerance is below the rounding of doubles: the integrators give the
  // same digits at 1e-16, 1e-20 or 1e-300, so such a value would be silently ignored.
  add_tolerance("--rel-tol", options.rel_tol, "Local relative tolerance per step");
  // Below 1e-15 an absolute tolerance is under the rounding noise of the error estimate on the
  // components that start at 0 (the integrals): DOP853 then fails every profile on a step
  // underflow (from 1e-18 at --rel-tol 1e-3, 1e-24 at 1e-12) and CVODES at a loose --rel-tol
  // loses the fold. [1e-15, 1e-3] gives the default's outcome at random points of the domain.
  add_tolerance("--abs-tol", options.abs_tol, "Local absolute tolerance per step (lengths /R1)");
  command
      .add_option_function<std::string>(
          "--integrator",
          [&options](const std::string& name) { options.integrator = parse_integrator(name); },
          "Profile integrator: dop853 (fast) or cvodes (reference)")
      ->default_str(to_string(options.integrator));
}

int resolve_threads(int requested) {
  // dem's bound: libgomp crashes or runs out of memory creating many more threads than cores.
  check_range("--threads", requested, 0, 1024, "[0, 1024] (0 = all cores)");
  return requested == 0 ? omp_get_max_threads() : requested;
}

void check_point_options(const CLI::App& command, bool batch) {
  for (const char* single : {"--ratio", "--theta", "--suction", "--gap"}) {
    if (batch && command.count(single) > 0) {
      throw UsageError(std::string(single) + " cannot be combined with --input");
    }
    if (!batch && command.count(single) == 0) {
      throw UsageError(std::string(single) + " is required (or give --input points.csv)");
    }
  }
}

namespace {

struct SolveArgs {
  InputRow row;
  std::string format = "json";
  std::string input;
  std::string output;
  int threads = 0;
  SolverOptions options;
};

void run_solve(const SolveArgs& args, const CLI::App& command) {
  // Checked in both modes: a bad value is an error even where it would not be used.
  const int threads = resolve_threads(args.threads);
  const bool batch = !args.input.empty();
  check_point_options(command, batch);
  if (batch) {
    const std::vector<InputRow> rows = read_points_csv(args.input);
    std::vector<BatchPoint> points;
    points.reserve(rows.size());
    for (const InputRow& row : rows) points.push_back(to_batch_point(row));
    const std::vector<BridgeResult> results = solve_batch(points, args.options, threads);
    OutputFile output(args.output, "--output");
    std::ostream& out = output.stream();
    write_csv_header(out, true);
    for (std::size_t i = 0; i < rows.size(); ++i)
      write_csv_row(out, rows[i], record_of(results[i]));
    output.close();
    return;
  }
  validate_row(args.row);
  const BatchPoint point = to_batch_point(args.row);
  BridgeSolver solver(args.options);
  const BridgeResult result = solver.solve(point.params, point.gap);
  OutputFile output(args.output, "--output");
  std::ostream& out = output.stream();
  if (args.format == "json") {
    out << to_json(args.row, record_of(result)) << '\n';
  } else {
    write_csv_header(out, true);
    write_csv_row(out, args.row, record_of(result));
  }
  output.close();
  if (result.status == Status::kSolverFailure) {
    throw std::runtime_error("solver failure: " + result.reason);
  }
}

}  // namespace

void register_solve_command(CLI::App& app) {
  auto args = std::make_shared<SolveArgs>();
  CLI::App* command = app.add_subcommand(
      "solve",
      "Solve one bridge on the stable branch (or a CSV batch with --input).\n"
      "Outputs: delta1, delta2 [rad], force F/(gamma R1), volume V/R1^3, areas /R1^2,\n"
      "neck_radius, rupture_gap (D/R1), mu_* tensor components, status and statistics.");
  command->add_option("--ratio", args->row.ratio, "radius ratio r = R2/R1, [1, 1000]");
  command->add_option("--theta", args->row.theta_deg, "contact angle [degrees], [0, 80]");
  command->add_option("--suction", args->row.suction, "s = u_c R1/gamma, [0, 1e5]");
  command->add_option("--gap", args->row.gap, "gap d = D/R1, >= -0.1 (negative = overlap)");
  command->add_option("--format", args->format, "output of a single solve")
      ->check(CLI::IsMember({"json", "csv"}))
      ->capture_default_str();
  command->add_option("--input", args->input,
                      "CSV with columns ratio,theta,suction,gap (theta in degrees)");
  command->add_option("--output", args->output, "output file (default: stdout)");
  command->add_option("--threads", args->threads, "threads for a batch, [0, 1024] (0 = all cores)")
      ->capture_default_str();
  add_solver_options(*command, args->options);
  command->callback([args, command] { run_solve(*args, *command); });
}

}  // namespace bridge::cli
