// `bridgegen solve`: one bridge (JSON or CSV) or a CSV batch, in parallel.
#include <fmt/format.h>

#include <memory>

#include "commands.hpp"
#include "io.hpp"
#include "options.hpp"

namespace bridge::cli {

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
    throw std::runtime_error(fmt::format("solver failure: {}", result.reason));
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
  add_point_options(*command, args->row);
  command->add_option("--format", args->format, "output of a single solve")
      ->check(CLI::IsMember({"json", "csv"}))
      ->capture_default_str();
  command->add_option("--input", args->input,
                      "CSV with columns ratio,theta,suction,gap (theta in degrees)");
  command->add_option("--output", args->output, "output file (default: stdout)")
      ->check(output_file_check());
  add_threads_option(*command, args->threads);
  add_solver_options(*command, args->options);
  command->callback([args, command] { run_solve(*args, *command); });
}

}  // namespace bridge::cli
