// `bridgegen table-bench`: run time against error for tables of several
// resolutions, next to the direct solve and the closed-form approximations,
// on the same random points. Prints one table (and optionally CSV for
// scripts/plot_pareto.py).
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <numbers>
#include <random>

#include "bridgegen/analytic.hpp"
#include "bridgegen/table_generator.hpp"
#include "commands.hpp"
#include "io.hpp"
#include "options.hpp"
#include "tables/interpolator.hpp"
#include "tables/table_file.hpp"

namespace bridge::cli {

namespace {

using std::numbers::pi;
using Clock = std::chrono::steady_clock;

struct TableBenchArgs {
  double theta_deg = 10;
  long points = 10000;
  std::string presets = "coarse,default";
  double ratio_max = 10;
  double suction_min = 1e-2;  // sampled range; the tables span [0, 1e4]
  double suction_max = 1e4;
  int threads = 0;
  unsigned seed = 2024;
  std::string csv;
  std::string keep;   // directory to keep the generated tables in
  std::string table;  // an existing table file instead of generated presets
};

enum class Subset { kUniform, kNearContact, kNearRupture };
constexpr const char* kSubsetNames[] = {"uniform", "contact", "rupture"};

struct Sample {
  BatchPoint point;
  Subset subset;
  double fraction;  // d/d_rupt
};

struct ErrorStats {
  double max = 0, p99 = 0, rms = 0;
  long count = 0;
  long missing = 0;  // no value where the exact solution has one
};

ErrorStats statistics(std::vector<double> errors, long missing) {
  ErrorStats s;
  s.count = static_cast<long>(errors.size());
  s.missing = missing;
  if (errors.empty()) return s;
  std::sort(errors.begin(), errors.end());
  s.max = errors.back();
  s.p99 = errors[static_cast<std::size_t>(0.99 * static_cast<double>(errors.size() - 1))];
  double sum = 0;
  for (double e : errors) sum += e * e;
  s.rms = std::sqrt(sum / static_cast<double>(errors.size()));
  return s;
}

// Error statistics of one method per subset, for force and volume.
struct MethodRow {
  std::string method;
  double size_mb = NAN;
  double generation_s = NAN;
  double ns_force_random = NAN, ns_all_random = NAN, ns_force_coherent = NAN, ns_all_coherent = NAN;
  ErrorStats force[3], volume[3];
  double rupture_error = NAN;  // max |d_rupt interp − exact| / exact
};

std::vector<Sample> draw_samples(const TableBenchArgs& args, BridgeSolver& solver) {
  std::mt19937_64 rng(args.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Sample> samples;
  samples.reserve(static_cast<std::size_t>(args.points));
  const double theta = args.theta_deg * pi / 180.0;
  const double log_s_lo = std::log(args.suction_min), log_s_hi = std::log(args.suction_max);
  // Ruptures are drawn once per (r, s): a DEM pair has many gaps per (r, s).
  while (static_cast<long>(samples.size()) < args.points) {
    const BridgeParams params{std::exp(unit(rng) * std::log(args.ratio_max)), theta,
                              std::exp(log_s_lo + unit(rng) * (log_s_hi - log_s_lo))};
    const Rupture fold = solver.rupture(params);
    if (fold.status != Status::kOk) continue;
    for (int k = 0; k < 10 && static_cast<long>(samples.size()) < args.points; ++k) {
      const Subset subset = k < 6   ? Subset::kUniform
                            : k < 8 ? Subset::kNearContact
                                    : Subset::kNearRupture;
      double gap = 0;
      switch (subset) {
        case Subset::kUniform: {
          // Down to the deepest overlap the tables hold at this (r, s).
          const TableOptions defaults;
          const double floor =
              fold.gap - tables::gap_span(fold.gap, defaults.gap_min, defaults.overlap_factor);
          gap = floor + unit(rng) * (0.999 * fold.gap - floor);
          break;
        }
        case Subset::kNearContact:
          gap = (unit(rng) - 0.5) * 0.02 * fold.gap;
          break;
        case Subset::kNearRupture:
          gap = fold.gap * (0.99 + 0.009 * unit(rng));
          break;
      }
      samples.push_back({{params, gap}, subset, gap / fold.gap});
    }
  }
  return samples;
}

template <class Work>
double ns_per_call(long calls, Work&& work) {
  const auto start = Clock::now();
  double sink = 0;
  for (long i = 0; i < calls; ++i) sink += work(i);
  const double ns = 1e9 * std::chrono::duration<double>(Clock::now() - start).count() /
                    static_cast<double>(calls);
  if (sink == 12345.678) fmt::print(" ");  // keep the work observable
  return ns;
}

void add_errors(MethodRow& row, const std::vector<Sample>& samples,
                const std::vector<BridgeResult>& exact, const std::vector<double>& force,
                const std::vector<double>& volume) {
  std::vector<double> ef[3], ev[3];
  long missing_f[3] = {0, 0, 0}, missing_v[3] = {0, 0, 0};
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (exact[i].status != Status::kOk) continue;
    const int k = static_cast<int>(samples[i].subset);
    const auto& q = exact[i].quantities;
    if (std::isfinite(force[i])) {
      ef[k].push_back(std::abs(force[i] - q.force) / q.force);
    } else {
      ++missing_f[k];
    }
    if (volume.empty()) continue;  // the method gives no volume
    if (std::isfinite(volume[i])) {
      ev[k].push_back(std::abs(volume[i] - q.volume) / q.volume);
    } else {
      ++missing_v[k];
    }
  }
  for (int k = 0; k < 3; ++k) {
    row.force[k] = statistics(ef[k], missing_f[k]);
    row.volume[k] = statistics(ev[k], missing_v[k]);
  }
}

// One --presets item: a preset name or a custom resolution "RxSxW" (three integers).
TableOptions parse_preset(const std::string& item) {
  if (item.find_first_of("0123456789") == std::string::npos) {
    try {
      return TableOptions::preset(item);
    } catch (const std::invalid_argument&) {
      throw UsageError(fmt::format(
          "--presets: '{}' is neither a preset (coarse, default, fine) nor RxSxW node counts",
          item));
    }
  }
  std::vector<int> nodes;
  std::size_t start = 0;
  while (nodes.size() < 4) {
    const std::size_t x = item.find('x', start);
    const std::string count = item.substr(start, x == std::string::npos ? x : x - start);
    const double value = count.empty() ? NAN : parse_number(count, "--presets");
    if (!(value == std::floor(value) && value >= 4 && value <= 4096)) {
      throw UsageError(fmt::format(
          "--presets: '{}' is not RxSxW with three node counts in [4, 4096] (e.g. 20x128x64)",
          item));
    }
    nodes.push_back(static_cast<int>(value));
    if (x == std::string::npos) break;
    start = x + 1;
  }
  if (nodes.size() != 3) {
    throw UsageError(fmt::format(
        "--presets: '{}' is not RxSxW with three node counts in [4, 4096] (e.g. 20x128x64)", item));
  }
  TableOptions options;
  options.ratio_nodes = nodes[0];
  options.suction_nodes = nodes[1];
  options.gap_nodes = nodes[2];
  return options;
}

// Every option, before the minutes of solving: an out-of-range value would otherwise surface
// as an error about a random sample, or not at all.
void check_options(const TableBenchArgs& args) {
  check_range("--theta", args.theta_deg, 0, 80, "[0, 80] degrees");
  check_range("--points", static_cast<double>(args.points), 100, 1e7, "[100, 1e7]");
  // The tables span r in [1, ratio_max]; samples are log-uniform in the same range.
  if (!(args.ratio_max > 1 && args.ratio_max <= 1000)) {
    throw UsageError(fmt::format("--ratio-max = {} is outside the allowed range (1, 1000]",
                                 format_double(args.ratio_max)));
  }
  // Samples are log-uniform in s: both bounds must be positive.
  if (!(args.suction_min > 0 && args.suction_min < 1e5)) {
    throw UsageError(fmt::format(
        "--suction-min = {} is outside the allowed range (0, 1e5) (samples are log-uniform in s)",
        format_double(args.suction_min)));
  }
  if (!(args.suction_max > args.suction_min && args.suction_max <= 1e5)) {
    throw UsageError(
        fmt::format("--suction-max = {} is outside the allowed range (--suction-min = {}, 1e5]",
                    format_double(args.suction_max), format_double(args.suction_min)));
  }
  if (!args.keep.empty() && !std::filesystem::is_directory(args.keep)) {
    throw UsageError(fmt::format("--keep: '{}' is not a directory", args.keep));
  }
}

void run_table_bench(const TableBenchArgs& args) {
  const int threads = resolve_threads(args.threads);
  check_options(args);
  // The presets to generate, each checked as generate_tables will check it.
  std::vector<std::pair<std::string, TableOptions>> presets;
  if (args.table.empty()) {
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = args.presets.find(',', start);
      const std::string item =
          args.presets.substr(start, comma == std::string::npos ? comma : comma - start);
      if (item.empty()) {
        throw UsageError(
            fmt::format("--presets: item {} of '{}' is empty", presets.size() + 1, args.presets));
      }
      TableOptions options = parse_preset(item);
      options.theta_deg = {args.theta_deg};
      options.ratio_max = args.ratio_max;
      options.threads = threads;
      try {
        options.validate();
      } catch (const std::invalid_argument& e) {
        throw UsageError(fmt::format("--presets {}: {}", item, e.what()));
      }
      presets.emplace_back(item, options);
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }
  BridgeSolver solver;
  fmt::print(
      "# table-bench: theta = {} deg, {} points (60% uniform in d in [deepest tabulated "
      "overlap, 0.999 d_rupt], 20% |d| < 0.01 d_rupt, 20% d in [0.99, 0.999] d_rupt),\n"
      "# r log-uniform in [1, {}], s log-uniform in [{}, {}]; errors relative to direct "
      "solves (rel_tol 1e-12)\n",
      args.theta_deg, args.points, args.ratio_max, args.suction_min, args.suction_max);
  const std::vector<Sample> samples = draw_samples(args, solver);
  std::vector<BatchPoint> points;
  points.reserve(samples.size());
  for (const Sample& s : samples) points.push_back(s.point);

  std::vector<MethodRow> rows;
  const auto solve_start = Clock::now();
  const std::vector<BridgeResult> exact = solve_batch(points, SolverOptions{}, threads);
  const double solve_seconds = std::chrono::duration<double>(Clock::now() - solve_start).count();
  long exact_ok = 0;
  for (const BridgeResult& r : exact) exact_ok += r.status == Status::kOk;
  {
    MethodRow row;
    row.method = "direct solve";
    // Wall time of the batch times threads: per-core cost of one solve (rupture
    // search shared by the 10 gaps of each (r, s)).
    row.ns_force_random = 1e9 * solve_seconds * threads / static_cast<double>(points.size());
    row.ns_all_random = row.ns_force_random;
    std::vector<double> f(samples.size()), v(samples.size());
    for (std::size_t i = 0; i < samples.size(); ++i) {
      f[i] = exact[i].quantities.force;
      v[i] = exact[i].quantities.volume;
    }
    add_errors(row, samples, exact, f, v);
    rows.push_back(row);
  }
  {
    MethodRow row;
    row.method = "toroidal (gorge)";
    std::vector<double> f(samples.size(), NAN), v(samples.size(), NAN);
    const auto start = Clock::now();
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const BridgeParams& p = samples[i].point.params;
      const analytic::ToroidalBridge t =
          analytic::toroidal_at_suction(p.ratio, p.theta, p.suction, samples[i].point.gap);
      if (t.ok) {
        f[i] = t.force_gorge;
        v[i] = t.volume;
      }
    }
    row.ns_force_random = row.ns_all_random =
        1e9 * std::chrono::duration<double>(Clock::now() - start).count() /
        static_cast<double>(samples.size());
    add_errors(row, samples, exact, f, v);
    rows.push_back(row);
  }
  {
    MethodRow row;
    row.method = "Willett simple (exact V)";
    std::vector<double> f(samples.size(), NAN);
    const auto start = Clock::now();
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const BridgeParams& p = samples[i].point.params;
      if (exact[i].status != Status::kOk || samples[i].point.gap < 0) continue;
      f[i] = analytic::willett_simple(p.ratio, p.theta, samples[i].point.gap,
                                      exact[i].quantities.volume)
                 .force;
    }
    row.ns_force_random = 1e9 * std::chrono::duration<double>(Clock::now() - start).count() /
                          static_cast<double>(samples.size());
    add_errors(row, samples, exact, f, {});
    rows.push_back(row);
  }

  // Error and ns per lookup of one table, with ln and with linear value mapping.
  auto bench_table = [&](const tables::BridgeTable& source, const std::string& label,
                         MethodRow row) {
    for (const auto mapping :
         {tables::ValueMapping::kLogWhereSigned, tables::ValueMapping::kLinear}) {
      const bool log_values = mapping == tables::ValueMapping::kLogWhereSigned;
      row.method = fmt::format("{} {}x{}x{}{}", label, source.ratio_size(), source.suction_size(),
                               source.w_size(), log_values ? " ln" : " lin");
      const tables::Interpolator table(source, tables::FieldMask::all(), mapping);
      std::vector<double> f(samples.size(), NAN), v(samples.size(), NAN);
      double worst_rupture = 0;
      for (std::size_t i = 0; i < samples.size(); ++i) {
        const BridgeParams& p = samples[i].point.params;
        tables::BridgeQuantities q;
        if (table.lookup(p.ratio, p.suction, samples[i].point.gap, q) ==
            tables::LookupStatus::kOk) {
          f[i] = q.force;
          v[i] = q.volume;
        }
        double d_rupt = 0;
        if (exact[i].status == Status::kOk &&
            table.rupture_gap(p.ratio, p.suction, d_rupt) == tables::LookupStatus::kOk) {
          const double ex = exact[i].quantities.rupture_gap;
          worst_rupture = std::max(worst_rupture, std::abs(d_rupt - ex) / ex);
        }
      }
      row.rupture_error = worst_rupture;
      add_errors(row, samples, exact, f, v);

      // Timing: random order (the sample order hops between pairs) and coherent
      // (one pair's gap creeping, as a DEM contact does between steps).
      const long n = static_cast<long>(samples.size());
      const long repeats = std::max(1L, 2000000 / n);
      row.ns_force_random = ns_per_call(repeats * n, [&](long i) {
        const Sample& s = samples[static_cast<std::size_t>(i % n)];
        double force = 0;
        table.force(s.point.params.ratio, s.point.params.suction, s.point.gap, force);
        return force;
      });
      row.ns_all_random = ns_per_call(repeats * n, [&](long i) {
        const Sample& s = samples[static_cast<std::size_t>(i % n)];
        tables::BridgeQuantities q;
        table.lookup(s.point.params.ratio, s.point.params.suction, s.point.gap, q);
        return q.volume;
      });
      const Sample& pair = samples.front();
      const double d0 = -0.01, span = 0.9 * exact.front().quantities.rupture_gap + 0.01;
      const long coherent_calls = repeats * n;
      auto coherent_gap = [&](long i) {
        return d0 + span * static_cast<double>(i % 100000) / 100000.0;
      };
      row.ns_force_coherent = ns_per_call(coherent_calls, [&](long i) {
        double force = 0;
        table.force(pair.point.params.ratio, pair.point.params.suction, coherent_gap(i), force);
        return force;
      });
      row.ns_all_coherent = ns_per_call(coherent_calls, [&](long i) {
        tables::BridgeQuantities q;
        table.lookup(pair.point.params.ratio, pair.point.params.suction, coherent_gap(i), q);
        return q.volume;
      });
      rows.push_back(row);
    }
  };

  if (!args.table.empty()) {
    // An existing table (e.g. one kept by --keep): the same comparison without generating.
    const tables::TableSet set = tables::read_table_file(args.table);
    const tables::BridgeTable* table = set.find(args.theta_deg * pi / 180.0, 1e-9);
    if (table == nullptr) {
      throw UsageError(
          fmt::format("--table {}: no table for --theta {} deg", args.table, args.theta_deg));
    }
    fmt::print("# table file: {}\n", args.table);
    MethodRow row;
    row.size_mb = static_cast<double>(std::filesystem::file_size(args.table)) / 1e6;
    bench_table(*table, "table file", row);
  }
  for (const auto& [preset, resolution] : presets) {
    TableOptions options = resolution;
    const auto start = Clock::now();
    tables::TableSet set = generate_tables(options);
    MethodRow row;
    row.generation_s = std::chrono::duration<double>(Clock::now() - start).count();
    const std::filesystem::path dir = args.keep.empty() ? std::filesystem::temp_directory_path()
                                                        : std::filesystem::path(args.keep);
    const std::filesystem::path file = dir / fmt::format("table-bench-{}.h5", preset);
    tables::write_table_file(file, set);
    row.size_mb = static_cast<double>(std::filesystem::file_size(file)) / 1e6;
    if (args.keep.empty()) std::filesystem::remove(file);
    bench_table(set.tables().front(), fmt::format("table {}", preset), row);
  }

  fmt::print(
      "# exact solutions: {} of {} points have a bridge; direct solves took {:.1f} s on "
      "{} threads\n",
      exact_ok, points.size(), solve_seconds, threads);
  fmt::print("{:<30} {:>8} {:>7} | {:>9} {:>9} {:>9} {:>9} | ", "method", "size_MB", "gen_s",
             "ns_F_rnd", "ns_all_rnd", "ns_F_coh", "ns_all_coh");
  fmt::print("{:>8} {:>8} {:>8} | {:>8} {:>8} {:>8} | {:>8} {:>8} | {:>8}\n", "F_max", "F_p99",
             "F_rms", "V_max", "V_p99", "V_rms", "Fc_max", "Fr_max", "drupt");
  for (const MethodRow& r : rows) {
    const auto& u = r.force[0];
    const auto& uv = r.volume[0];
    auto num = [](double v, const char* f) {
      return std::isfinite(v) ? fmt::format(fmt::runtime(f), v) : std::string("-");
    };
    fmt::print("{:<30} {:>8} {:>7} | {:>9} {:>9} {:>9} {:>9} | ", r.method,
               num(r.size_mb, "{:.2f}"), num(r.generation_s, "{:.1f}"),
               num(r.ns_force_random, "{:.1f}"), num(r.ns_all_random, "{:.1f}"),
               num(r.ns_force_coherent, "{:.1f}"), num(r.ns_all_coherent, "{:.1f}"));
    fmt::print("{:>8.1e} {:>8.1e} {:>8.1e} | {:>8} {:>8} {:>8} | {:>8.1e} {:>8.1e} | {:>8}", u.max,
               u.p99, u.rms, uv.count ? fmt::format("{:.1e}", uv.max) : "-",
               uv.count ? fmt::format("{:.1e}", uv.p99) : "-",
               uv.count ? fmt::format("{:.1e}", uv.rms) : "-", r.force[1].max, r.force[2].max,
               num(r.rupture_error, "{:.1e}"));
    long missing = 0;
    for (int k = 0; k < 3; ++k) missing += r.force[k].missing;
    fmt::print("{}\n", missing ? fmt::format("  ({} points without a value)", missing) : "");
  }
  fmt::print(
      "# F/V: force/volume relative error on the uniform subset; Fc/Fr: max force error "
      "near contact / near rupture;\n# ns per lookup on one core; 'direct solve' ns is "
      "per solve.\n");

  if (!args.csv.empty()) {
    OutputFile output(args.csv, "--csv");
    std::ostream& out = output.stream();
    out << "method,subset,size_mb,generation_s,ns_force_random,ns_all_random,ns_force_coherent,"
           "ns_all_coherent,force_max,force_p99,force_rms,volume_max,volume_p99,volume_rms\n";
    for (const MethodRow& r : rows) {
      for (int k = 0; k < 3; ++k) {
        out << r.method << ',' << kSubsetNames[k] << ',' << format_double(r.size_mb) << ','
            << format_double(r.generation_s) << ',' << format_double(r.ns_force_random) << ','
            << format_double(r.ns_all_random) << ',' << format_double(r.ns_force_coherent) << ','
            << format_double(r.ns_all_coherent) << ',' << format_double(r.force[k].max) << ','
            << format_double(r.force[k].p99) << ',' << format_double(r.force[k].rms) << ','
            << format_double(r.volume[k].max) << ',' << format_double(r.volume[k].p99) << ','
            << format_double(r.volume[k].rms) << '\n';
      }
    }
    output.close();
  }
}

}  // namespace

void register_table_bench_command(CLI::App& app) {
  auto args = std::make_shared<TableBenchArgs>();
  CLI::App* command =
      app.add_subcommand("table-bench",
                         "Benchmark: table size, generation time, ns per lookup and error against "
                         "direct solves, for several resolutions, beside the direct solve, the "
                         "toroidal approximation and Willett's closed form");
  add_theta_option(*command, args->theta_deg)->capture_default_str();
  command->add_option("--points", args->points, "random points, [100, 1e7]")->capture_default_str();
  command
      ->add_option("--presets", args->presets,
                   "comma-separated table presets (coarse, default, fine) or RxSxW node counts")
      ->capture_default_str();
  command->add_option("--ratio-max", args->ratio_max, "largest r of tables and samples, (1, 1000]")
      ->capture_default_str();
  command->add_option("--suction-min", args->suction_min, "smallest sampled s, (0, 1e5)")
      ->capture_default_str();
  command->add_option("--suction-max", args->suction_max, "largest sampled s, (--suction-min, 1e5]")
      ->capture_default_str();
  add_threads_option(*command, args->threads);
  command->add_option("--seed", args->seed, "random seed")->capture_default_str();
  command->add_option("--csv", args->csv, "also write the rows as CSV (scripts/plot_pareto.py)")
      ->check(output_file_check());
  command->add_option("--keep", args->keep, "directory where the generated tables are kept");
  command->add_option("--table", args->table,
                      "benchmark this table file (its --theta table) instead of generating "
                      "--presets, e.g. one kept by --keep");
  command->callback([args] { run_table_bench(*args); });
}

}  // namespace bridge::cli
