// `bridgegen table`, `query` and `info`: generate HDF5 tables, interpolate
// them like `solve` does exactly, and describe a file.
#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>

#include "bridgegen/progress_bar.hpp"
#include "bridgegen/table_generator.hpp"
#include "commands.hpp"
#include "io.hpp"
#include "options.hpp"
#include "tables/interpolator.hpp"
#include "tables/table_file.hpp"

namespace bridge::cli {

namespace {

using std::numbers::pi;

struct TableArgs {
  std::string output;
  std::string preset = "default";
  std::string theta = "10";
  std::optional<double> ratio_max, suction_min, suction_max, suction_offset, gap_min,
      overlap_factor;
  std::optional<int> ratio_nodes, suction_nodes, gap_nodes;
  int threads = 0;
  SolverOptions solver;
};

void run_table(const TableArgs& args) {
  TableOptions options = TableOptions::preset(args.preset);
  options.theta_deg = parse_number_list(args.theta, "--theta");
  if (args.ratio_max) options.ratio_max = *args.ratio_max;
  if (args.suction_min) options.suction_min = *args.suction_min;
  if (args.suction_max) options.suction_max = *args.suction_max;
  if (args.suction_offset) options.suction_offset = *args.suction_offset;
  if (args.gap_min) options.gap_min = *args.gap_min;
  if (args.overlap_factor) options.overlap_factor = *args.overlap_factor;
  if (args.ratio_nodes) options.ratio_nodes = *args.ratio_nodes;
  if (args.suction_nodes) options.suction_nodes = *args.suction_nodes;
  if (args.gap_nodes) options.gap_nodes = *args.gap_nodes;
  options.threads = resolve_threads(args.threads);
  options.solver = args.solver;
  options.validate();

  ProgressBar bar("bridgegen table");
  const auto start = std::chrono::steady_clock::now();
  tables::TableSet set =
      generate_tables(options, [&bar](long done, long total) { bar.update(done, total); });
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  set.attributes["generation_seconds"] = seconds;
  set.attributes["generation_threads"] = static_cast<double>(options.threads);
  tables::write_table_file(args.output, set, [](const std::string& message) {
    fmt::print(stderr, "bridgegen table: {}\n", message);
  });
  const TableReport r = report(set);
  fmt::print("wrote {}: {} table(s), {} nodes, {} failed, {} profiles, {:.1f} s on {} threads\n",
             args.output, set.size(), r.nodes, r.failed_nodes, r.profiles, seconds,
             options.threads);
}

struct QueryArgs {
  std::string table;
  InputRow row;
  std::string format = "json";
  std::string input;
  std::string output;
};

// The table of the row's contact angle. Throws UsageError naming --theta, or for a row of
// --input `input` its file and line, with the angles the file holds.
const tables::BridgeTable& table_of(const tables::TableSet& set, const InputRow& row,
                                    const std::string& input) {
  const tables::BridgeTable* table = set.find(row.theta_deg * pi / 180.0, 1e-9);
  if (table != nullptr) return *table;
  std::string available;
  for (const auto& t : set.tables()) {
    available += (available.empty() ? "" : ", ") + format_double(t.theta() * 180.0 / pi);
  }
  const std::string where = input.empty()
                                ? fmt::format("--theta {}", format_double(row.theta_deg))
                                : fmt::format("--input: {}:{}: column 'theta' = {}", input,
                                              row.line, format_double(row.theta_deg));
  throw UsageError(fmt::format(
      "{}: the table has no contact angle within 1e-9 rad of it (available: {} degrees)", where,
      available));
}

ResultRecord lookup_record(const tables::TableSet& set, const InputRow& row,
                           std::vector<std::unique_ptr<tables::Interpolator>>& cache,
                           tables::LookupStatus& status) {
  ResultRecord record;
  const tables::BridgeTable* table = &table_of(set, row, "");
  const std::size_t index = static_cast<std::size_t>(table - set.tables().data());
  if (cache.size() < set.size()) cache.resize(set.size());
  if (!cache[index]) cache[index] = std::make_unique<tables::Interpolator>(*table);
  status = cache[index]->lookup(row.ratio, row.suction, row.gap, record.quantities);
  record.status = tables::status_name(status);
  record.has_bridge = status == tables::LookupStatus::kOk;
  if (status == tables::LookupStatus::kNoBridge) {
    record.rupture_known = true;
    cache[index]->rupture_gap(row.ratio, row.suction, record.quantities.rupture_gap);
  }
  if (status == tables::LookupStatus::kOutOfRange) {
    const tables::SceneRange range = cache[index]->range();
    record.reason = fmt::format(
        "(ratio, suction) outside the table: ratio in [{}, {}], suction "
        "in [{}, {}]",
        range.ratio_min, range.ratio_max, range.suction_min, range.suction_max);
  } else if (status == tables::LookupStatus::kGapBelowRange) {
    record.reason = "gap below the deepest overlap the table holds at this (ratio, suction)";
  } else if (status == tables::LookupStatus::kFailedNode) {
    record.reason = "the interpolation stencil touches a node the generator could not solve";
  } else if (status == tables::LookupStatus::kFieldNotStored) {
    record.reason = tables::to_string(status);
  }
  return record;
}

void run_query(const QueryArgs& args, const CLI::App& command) {
  const bool batch = !args.input.empty();
  check_point_options(command, batch);
  const tables::TableSet set = tables::read_table_file(args.table);
  std::vector<std::unique_ptr<tables::Interpolator>> cache;
  tables::LookupStatus status = tables::LookupStatus::kOk;
  if (batch) {
    const std::vector<InputRow> rows = read_points_csv(args.input);
    // Every row's angle is checked before the first row is written.
    for (const InputRow& row : rows) table_of(set, row, args.input);
    OutputFile output(args.output, "--output");
    std::ostream& out = output.stream();
    write_csv_header(out, false);
    for (const InputRow& row : rows) {
      write_csv_row(out, row, lookup_record(set, row, cache, status));
    }
    output.close();
    return;
  }
  validate_row(args.row);
  const ResultRecord record = lookup_record(set, args.row, cache, status);
  OutputFile output(args.output, "--output");
  std::ostream& out = output.stream();
  if (args.format == "json") {
    out << to_json(args.row, record) << '\n';
  } else {
    write_csv_header(out, false);
    write_csv_row(out, args.row, record);
  }
  output.close();
  // A point the table does not cover is a bad input, like solve's out-of-range parameters; a
  // failed node is the table's fault, like solve's solver_failure.
  if (status == tables::LookupStatus::kOutOfRange ||
      status == tables::LookupStatus::kGapBelowRange) {
    throw UsageError(record.reason);
  }
  if (status == tables::LookupStatus::kFailedNode) {
    throw std::runtime_error(fmt::format("failed node: {}", record.reason));
  }
}

std::string attribute_text(const tables::AttributeValue& value) {
  if (const auto* d = std::get_if<double>(&value)) return format_double(*d);
  return std::get<std::string>(value);
}

void run_info(const std::string& path) {
  tables::TableFileCheck check;
  const tables::TableSet set = tables::read_table_file(path, &check);
  fmt::print("file: {}\n", path);
  fmt::print("generator: {} {} (commit {}), created {}\n", set.provenance.generator,
             set.provenance.generator_version, set.provenance.git_commit, set.provenance.created);
  fmt::print(
      "integrity: {} datasets match their content digests; physics self-check on {} "
      "nodes: uUNSAT identity residual {:.2g}, contact-line force residual {:.2g}\n",
      check.datasets_verified, check.nodes_self_checked, check.identity_max,
      check.contact_force_max);
  for (const std::string& note : check.notes) fmt::print("note: {}\n", note);
  for (const auto& [key, value] : set.attributes)
    fmt::print("  {}: {}\n", key, attribute_text(value));
  for (const tables::BridgeTable& table : set.tables()) {
    fmt::print("table theta = {} deg\n", format_double(table.theta() * 180.0 / pi));
    fmt::print("  ratio:   {}\n", table.ratio_axis().describe());
    fmt::print("  suction: {}\n", table.suction_axis().describe());
    fmt::print(
        "  w:       {} (gap d = d_rupt - w^2 span, span = gap_span(d_rupt, gap_min = {}, "
        "overlap_factor = {}))\n",
        table.w_axis().describe(), format_double(table.gap_min()),
        format_double(table.overlap_factor()));
    fmt::print("  nodes: {}, not ok: {}\n", table.node_count(), table.failed_node_count());
    const auto rupture = table.rupture_surface();
    double lo = std::numeric_limits<double>::infinity(),
           hi = -std::numeric_limits<double>::infinity();
    for (double d : rupture) {
      if (std::isfinite(d)) {
        lo = std::min(lo, d);
        hi = std::max(hi, d);
      }
    }
    fmt::print("  rupture_gap range: [{}, {}]\n", format_double(lo), format_double(hi));
    std::string fields;
    for (const auto& info : tables::kQuantities) {
      fields += (fields.empty() ? "" : ", ") + std::string(info.name);
    }
    fmt::print("  fields: {}\n", fields);
    for (const auto& [key, value] : table.attributes()) {
      fmt::print("  {}: {}\n", key, attribute_text(value));
    }
  }
}

}  // namespace

void register_table_commands(CLI::App& app) {
  {
    auto args = std::make_shared<TableArgs>();
    CLI::App* command = app.add_subcommand(
        "table",
        "Generate an HDF5 table (one group per contact angle) of exact bridges over "
        "(r, s, gap), in parallel");
    command->add_option("--output,-o", args->output, "HDF5 file to write")
        ->required()
        ->check(output_file_check());
    command->add_option("--preset", args->preset, "resolution: coarse, default, fine")
        ->capture_default_str();
    add_theta_list_option(*command, args->theta)->capture_default_str();
    command->add_option("--ratio-max", args->ratio_max, "largest r = R2/R1 (axis from 1)");
    command->add_option("--ratio-nodes", args->ratio_nodes, "nodes in ln r, [4, 4096]");
    command->add_option("--suction-min", args->suction_min, "smallest s = u_c R1/gamma");
    command->add_option("--suction-max", args->suction_max, "largest s");
    command->add_option("--suction-offset", args->suction_offset,
                        "s0 of the ln(s + s0) suction axis");
    command->add_option("--suction-nodes", args->suction_nodes, "nodes in ln(s + s0), [4, 4096]");
    command->add_option("--gap-nodes", args->gap_nodes, "nodes in w (gap coordinate), [4, 4096]");
    command->add_option("--gap-min", args->gap_min, "deepest overlap d = D/R1, in [-0.1, 0)");
    command->add_option("--overlap-factor", args->overlap_factor,
                        "tabulate overlaps of small bridges to about -k d_rupt only (0: all "
                        "to gap-min)");
    add_threads_option(*command, args->threads);
    add_solver_options(*command, args->solver);
    command->callback([args] { run_table(*args); });
  }
  {
    auto args = std::make_shared<QueryArgs>();
    CLI::App* command =
        app.add_subcommand("query", "Interpolate a table: same inputs and output names as `solve`");
    command->add_option("--table", args->table, "HDF5 table file")->required();
    add_point_options(*command, args->row);
    command->add_option("--format", args->format, "output of a single query")
        ->check(CLI::IsMember({"json", "csv"}))
        ->capture_default_str();
    command->add_option("--input", args->input, "CSV with columns ratio,theta,suction,gap");
    command->add_option("--output", args->output, "output file (default: stdout)")
        ->check(output_file_check());
    command->callback([args, command] { run_query(*args, *command); });
  }
  {
    auto path = std::make_shared<std::string>();
    CLI::App* command = app.add_subcommand("info", "Show a table's axes, ranges, fields, metadata");
    command->add_option("table", *path, "HDF5 table file")->required();
    command->callback([path] { run_info(*path); });
  }
}

}  // namespace bridge::cli
