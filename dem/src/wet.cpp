#include "dem/wet.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iterator>
#include <numbers>
#include <random>
#include <stdexcept>

#include "dem/capillary.hpp"
#include "dem/output_file.hpp"
#include "tables/gap_cell_check.hpp"
#include "tables/stated_accuracy.hpp"
#include "tables/table_file.hpp"

#if DEM_WITH_BRIDGEGEN
#include "bridgegen/bridge_geometry.hpp"
#include "bridgegen/bridge_solver.hpp"
#include "bridgegen/scene_slice.hpp"
#include "bridgegen/table_generator.hpp"
#endif

namespace dem {

namespace {

std::atomic<std::int64_t> g_table_files_opened{0};

constexpr double kDegree = std::numbers::pi / 180.0;

#if DEM_WITH_BRIDGEGEN
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto k = static_cast<std::size_t>(std::min<double>(q * (v.size() - 1) + 0.5, v.size() - 1));
  return v[k];
}

tables::TableSet generate_slice(const CapillarySpec& spec, const tables::SceneRange& need,
                                bool verbose) {
  bridge::SliceRequest request;
  request.theta_deg = spec.contact_angle;
  request.range = need;
  request.margin = spec.range_margin;
  request.ratio_nodes = spec.ratio_nodes;
  request.suction_nodes = spec.suction_nodes;
  request.gap_nodes = spec.gap_nodes;
  request.gap_min = spec.gap_min;
  request.overlap_factor = spec.overlap_factor;
  bridge::TableOptions o = bridge::slice_options(request);
  o.threads = spec.generate_threads;
  try {
    o.validate();
  } catch (const std::invalid_argument& e) {
    throw SceneError(fmt::format("capillary: cannot generate the table slice: {}", e.what()));
  }
  if (verbose)
    fmt::print(stderr,
               "[dem] generating bridge table: theta = {:g} deg, r in [1, {:.6g}] ({} nodes), "
               "s in [{:.6g}, {:.6g}] ({} nodes), {} gap nodes\n",
               spec.contact_angle, o.ratio_max, o.ratio_nodes, o.suction_min, o.suction_max,
               o.suction_nodes, o.gap_nodes);
  tables::TableSet set = bridge::generate_tables(o);
  set.provenance.generator = "dem (bridgegen_tables, scene slice)";
  set.attributes["dem_scene_ratio_max"] = need.ratio_max;
  set.attributes["dem_scene_suction_min"] = need.suction_min;
  set.attributes["dem_scene_suction_max"] = need.suction_max;
  return set;
}
#endif

}  // namespace

std::int64_t table_files_opened() {
  return g_table_files_opened.load();
}

tables::SceneRange capillary_range(const CapillarySpec& spec, double radius_min,
                                   double radius_max) {
  tables::SceneRange r;
  r.ratio_min = 1.0;
  r.ratio_max = radius_max / radius_min;
  r.suction_min = spec.suction_min() * radius_min / spec.surface_tension;
  r.suction_max = spec.suction_max() * radius_max / spec.surface_tension;
  return r;
}

double max_rupture_distance(const tables::Interpolator& table, const CapillarySpec& spec,
                            double radius_min, double radius_max) {
  // u_c samples: every schedule point and 8 per segment (d_rupt is smooth in s).
  std::vector<double> suctions;
  for (std::size_t k = 0; k < spec.suction.size(); ++k) {
    suctions.push_back(spec.suction[k].suction);
    if (k + 1 < spec.suction.size())
      for (int j = 1; j < 8; ++j)
        suctions.push_back(spec.suction[k].suction +
                           j / 8.0 * (spec.suction[k + 1].suction - spec.suction[k].suction));
  }
  constexpr int kSamples = 16;
  double best = 0.0;
  for (double uc : suctions)
    for (int a = 0; a <= kSamples; ++a) {
      const double r1 = radius_min + (radius_max - radius_min) * a / kSamples;
      for (int b = 0; b <= kSamples; ++b) {
        const double r2 = r1 + (radius_max - r1) * b / kSamples;
        double d_rupt = 0.0;
        if (table.rupture_gap(r2 / r1, uc * r1 / spec.surface_tension, d_rupt) ==
            tables::LookupStatus::kOk)
          best = std::max(best, d_rupt * r1);
      }
    }
  return best;
}

CapillarySetup setup_capillarity(const CapillarySpec& spec, double radius_min, double radius_max,
                                 const std::filesystem::path& default_dir, bool verbose) {
  if (spec.table.empty()) {
    const std::filesystem::path file = default_dir / "bridge_table.h5";
    return setup_capillarity_at(spec, radius_min, radius_max, file,
                                fmt::format("(generated) {}", file.string()), verbose);
  }
  return setup_capillarity_at(spec, radius_min, radius_max, spec.table,
                              fmt::format("capillary.table = '{}'", spec.table), verbose);
}

CapillarySetup setup_capillarity_at(const CapillarySpec& spec, double radius_min, double radius_max,
                                    const std::filesystem::path& table_file,
                                    const std::string& source, [[maybe_unused]] bool verbose) {
  CapillarySetup out;
  out.range = capillary_range(spec, radius_min, radius_max);
  out.theta = spec.contact_angle * kDegree;
  out.table_path = table_file;
  const std::string& name = source;
  tables::TableSet set;
  tables::TableFileCheck check;
  if (std::filesystem::exists(out.table_path)) {
    ++g_table_files_opened;
    set = tables::read_table_file(out.table_path, &check);
  } else {
#if DEM_WITH_BRIDGEGEN
    if (out.table_path.has_parent_path())
      std::filesystem::create_directories(out.table_path.parent_path());
    ++g_table_files_opened;
    // Runs started together on one missing table generate it once: the first writes it, the
    // others wait for it and read it (tables::read_or_generate_table_file).
    const auto t0 = std::chrono::steady_clock::now();
    set = tables::read_or_generate_table_file(
        out.table_path, [&] { return generate_slice(spec, out.range, verbose); },
        [](const std::string& message) { fmt::print(stderr, "[dem] {}\n", message); }, &check,
        &out.generated);
    if (out.generated) {
      out.generate_seconds = seconds_since(t0);
      if (verbose)
        fmt::print(stderr, "[dem] wrote {} ({:.1f} s)\n", out.table_path.string(),
                   out.generate_seconds);
    }
#else
    throw SceneError(fmt::format(
        "{}: the file does not exist and this dem was built without bridgegen, which generates "
        "it; create it with `bridgegen table` or rebuild with PENDULAR_WITH_BRIDGEGEN=ON",
        name));
#endif
  }
  for (const std::string& note : check.notes)
    fmt::print(stderr, "[dem] note: {}: {}\n", out.table_path.string(), note);
  const tables::BridgeTable* table = set.find(out.theta, 1e-6 * kDegree);
  if (!table) {
    std::string angles;
    for (const auto& t : set.tables())
      angles += (angles.empty() ? "" : ", ") + fmt::format("{:g}", t.theta() / kDegree);
    throw SceneError(
        fmt::format("{} has no table for capillary.contact_angle = {:g} deg (it holds: {})", name,
                    spec.contact_angle, angles.empty() ? "none" : angles));
  }
  out.failed_nodes = table->failed_node_count();
  out.accuracy = tables::stated_accuracy(*table);
  out.identity_limit = out.accuracy ? tables::kAccuracyMargin * out.accuracy->identity_max
                                    : kIdentityLimitWithoutStatedAccuracy;
  // The slice is a hair wider than the scene's range: the engine forms s = (u_c/γ) R1 and r in
  // other orders than capillary_range(), and an ulp outside would fail the extreme pairs.
  tables::SceneRange slice = out.range;
  slice.ratio_max *= 1.0 + 1e-9;
  slice.suction_min *= 1.0 - 1e-9;
  slice.suction_max *= 1.0 + 1e-9;
  try {
    out.table =
        std::make_shared<const tables::Interpolator>(*table, slice, tables::FieldMask::all());
  } catch (const std::runtime_error& e) {
    throw SceneError(fmt::format(
        "{} does not cover the scene (radii {:g} to {:g} m, capillary.suction {:g} to {:g} Pa, "
        "capillary.surface_tension {:g} N/m): {}. Point capillary.table to a new file to "
        "generate a slice that does",
        name, radius_min, radius_max, spec.suction_min(), spec.suction_max(), spec.surface_tension,
        e.what()));
  }
  out.rupture_distance_max = max_rupture_distance(*out.table, spec, radius_min, radius_max);
  out.cell_fit_error = tables::gap_cell_fit_error(*out.table, out.range);
  if (out.cell_fit_error > kMaxCellFitError)
    throw SceneError(fmt::format(
        "{}: its gap resolution is too coarse for the engine's cached bridge force (a "
        "polynomial on each w interval differs from the interpolation by {:.2g}, more than "
        "{:g}); use a table with more gap nodes (capillary.generate.gap_nodes, bridgegen table "
        "--gap-nodes)",
        name, out.cell_fit_error, kMaxCellFitError));
  return out;
}

std::size_t evaluate_exact(double theta, std::vector<BridgeSample>& samples, int threads) {
#if DEM_WITH_BRIDGEGEN
  const int nt = threads > 0 ? threads : omp_get_max_threads();
  std::size_t failed = 0;
  const long n = static_cast<long>(samples.size());
#pragma omp parallel num_threads(nt) reduction(+ : failed)
  {
    bridge::BridgeSolver solver;
#pragma omp for schedule(dynamic, 4)
    for (long k = 0; k < n; ++k) {
      BridgeSample& b = samples[static_cast<std::size_t>(k)];
      b.ok = false;
      b.beyond_rupture = false;
      try {
        const bridge::BridgeParams p{b.ratio, theta, b.suction};
        b.evaluated_gap = std::max(b.gap, bridge::kGapMin);
        const bridge::BridgeResult res = solver.solve(p, b.evaluated_gap);
        if (res.status == bridge::Status::kOk) {
          b.q = res.quantities;
          b.ok = true;
        }
        b.beyond_rupture = res.status == bridge::Status::kNoBridge;
      } catch (const std::exception&) {
        // left not ok: counted below
      }
      failed += !b.ok && !b.beyond_rupture;
    }
  }
  return failed;
#else
  (void)theta;
  (void)samples;
  (void)threads;
  throw std::runtime_error("exact bridge solves need dem built with bridgegen");
#endif
}

namespace {
// The members of TableAccuracy by name, for the report file.
struct AccuracyField {
  const char* name;
  double TableAccuracy::*value;
};
constexpr AccuracyField kAccuracyFields[] = {
    {"force_p50", &TableAccuracy::force_p50},       {"force_p99", &TableAccuracy::force_p99},
    {"force_max", &TableAccuracy::force_max},       {"volume_p50", &TableAccuracy::volume_p50},
    {"volume_p99", &TableAccuracy::volume_p99},     {"volume_max", &TableAccuracy::volume_max},
    {"rupture_max", &TableAccuracy::rupture_max},   {"tensor_p50", &TableAccuracy::tensor_p50},
    {"tensor_p99", &TableAccuracy::tensor_p99},     {"tensor_max", &TableAccuracy::tensor_max},
    {"identity_p50", &TableAccuracy::identity_p50}, {"identity_p99", &TableAccuracy::identity_p99},
    {"identity_max", &TableAccuracy::identity_max},
};
}  // namespace

std::string accuracy_failures(const CapillarySetup& setup, const TableAccuracy& a) {
  const double m = tables::kAccuracyMargin;
  struct Limit {
    const char* name;
    double measured, stated, fallback;
  };
  const Limit limits[] = {
      {"force", a.force_max, setup.accuracy ? setup.accuracy->force_max : -1.0,
       kErrorLimitWithoutStatedAccuracy},
      {"volume", a.volume_max, setup.accuracy ? setup.accuracy->volume_max : -1.0,
       kErrorLimitWithoutStatedAccuracy},
      {"identity", a.identity_max, setup.accuracy ? setup.accuracy->identity_max : -1.0,
       kIdentityLimitWithoutStatedAccuracy},
  };
  std::string out;
  for (const Limit& l : limits) {
    const double limit = l.stated >= 0.0 ? m * l.stated : l.fallback;
    if (l.measured <= limit) continue;  // NaN fails too
    out += fmt::format("{}{} error {:.2e} is above {:.2e} ({})", out.empty() ? "" : "; ", l.name,
                       l.measured, limit,
                       l.stated >= 0.0 ? fmt::format("{:g} x the stated {:.2e}", m, l.stated)
                                       : std::string("the table states no accuracy"));
  }
  if (!out.empty())
    out +=
        ": the table is less accurate than it states (a corrupted or altered file, or a "
        "wrong generator)";
  return out;
}

void write_table_accuracy(const std::filesystem::path& path, const TableAccuracy& a) {
  write_file_atomically(path, [&](std::ostream& os) {
    os << "samples " << a.samples << "\nbelow_range " << a.below_range << "\nskipped " << a.skipped
       << '\n';
    for (const auto& f : kAccuracyFields)
      os << f.name << ' ' << fmt::format("{}", a.*f.value) << '\n';
  });
}

TableAccuracy read_table_accuracy(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("cannot open {}", path.string()));
  TableAccuracy a;
  std::string name;
  double value = 0.0;
  int found = 0;
  while (in >> name >> value) {
    if (name == "samples") {
      a.samples = static_cast<int>(value);
      ++found;
    } else if (name == "below_range") {
      a.below_range = static_cast<int>(value);
      ++found;
    } else if (name == "skipped") {
      a.skipped = static_cast<int>(value);
      ++found;
    }
    for (const auto& f : kAccuracyFields)
      if (name == f.name) {
        a.*f.value = value;
        ++found;
      }
  }
  if (found != 3 + static_cast<int>(std::size(kAccuracyFields)))
    throw std::runtime_error(
        fmt::format("{} is not a complete table accuracy report", path.string()));
  return a;
}

TableAccuracy measure_table_accuracy(const CapillarySetup& setup, const CapillarySpec& spec,
                                     double radius_min, double radius_max, int count,
                                     std::uint64_t seed, int threads) {
#if DEM_WITH_BRIDGEGEN
  struct Point {
    double ratio, suction, u_c, r1, u_gap;
  };
  std::mt19937_64 rng(seed);
  auto uni = [&] { return static_cast<double>(rng() >> 11) * 0x1p-53; };
  std::vector<Point> pts(static_cast<std::size_t>(count));
  for (Point& p : pts) {
    double ra = radius_min + (radius_max - radius_min) * uni();
    double rb = radius_min + (radius_max - radius_min) * uni();
    if (ra > rb) std::swap(ra, rb);
    p.r1 = ra;
    p.ratio = rb / ra;
    p.u_c = spec.suction_min() + (spec.suction_max() - spec.suction_min()) * uni();
    p.suction = p.u_c * ra / spec.surface_tension;
    p.u_gap = uni();
  }
  const tables::Interpolator& table = *setup.table;
  std::vector<int> skip(pts.size(), 0);  // 1: gap below the table's range, 2: other
  std::vector<double> e_force(pts.size(), -1), e_volume(pts.size(), -1), e_tensor(pts.size(), -1),
      e_identity(pts.size(), -1), e_rupt(pts.size(), -1);
  const int nt = threads > 0 ? threads : omp_get_max_threads();
  const long n = count;
#pragma omp parallel num_threads(nt)
  {
    bridge::BridgeSolver solver;
#pragma omp for schedule(dynamic, 4)
    for (long k = 0; k < n; ++k) {
      const Point& p = pts[static_cast<std::size_t>(k)];
      const bridge::BridgeParams bp{p.ratio, setup.theta, p.suction};
      const bridge::Rupture fold = solver.rupture(bp);
      if (fold.status != bridge::Status::kOk) continue;
      double d_rupt = 0.0;
      if (table.rupture_gap(p.ratio, p.suction, d_rupt) == tables::LookupStatus::kOk)
        e_rupt[static_cast<std::size_t>(k)] = std::abs(d_rupt - fold.gap);
      constexpr double kGapLo = -0.01;
      const double gap = kGapLo + p.u_gap * (fold.gap - kGapLo);
      const bridge::BridgeResult ex = solver.solve(bp, gap, fold);
      tables::BridgeQuantities q;
      const tables::LookupStatus ls = table.lookup(p.ratio, p.suction, gap, table.fields(), q);
      if (ex.status != bridge::Status::kOk || ls != tables::LookupStatus::kOk) {
        skip[static_cast<std::size_t>(k)] = ls == tables::LookupStatus::kGapBelowRange ? 1 : 2;
        continue;
      }
      const tables::BridgeQuantities& x = ex.quantities;
      const std::size_t i = static_cast<std::size_t>(k);
      e_force[i] = std::abs(q.force - x.force) / std::abs(x.force);
      e_volume[i] = std::abs(q.volume - x.volume) / std::abs(x.volume);
      // Eq. 4 tensor per unit γ R1² (dimensionless): s (V - lens + μ_Ssw) + μ_Snw + μ_Γ.
      const double lens = lens_volume(p.ratio, gap);
      auto tensor = [&](const tables::BridgeQuantities& b, bool axial) {
        return axial ? p.suction * (b.volume - lens + b.mu_ssw_axial) + b.mu_snw_axial +
                           b.mu_gamma_axial
                     : p.suction * (b.volume - lens + b.mu_ssw_transverse) + b.mu_snw_transverse +
                           b.mu_gamma_transverse;
      };
      const double fl = x.force * (1.0 + p.ratio + gap);
      e_tensor[i] = std::max(std::abs(tensor(q, true) - tensor(x, true)),
                             std::abs(tensor(q, false) - tensor(x, false))) /
                    fl;
      const double fl_table = q.force * (1.0 + p.ratio + gap);
      e_identity[i] =
          std::max(std::abs(tensor(q, true) - fl_table), std::abs(tensor(q, false))) / fl_table;
    }
  }
  TableAccuracy a;
  auto valid = [](const std::vector<double>& v) {
    std::vector<double> o;
    for (double x : v)
      if (x >= 0.0) o.push_back(x);
    return o;
  };
  const auto f = valid(e_force), v = valid(e_volume), t = valid(e_tensor), id = valid(e_identity),
             ru = valid(e_rupt);
  a.samples = static_cast<int>(f.size());
  a.below_range = static_cast<int>(std::count(skip.begin(), skip.end(), 1));
  a.skipped = count - a.samples - a.below_range;
  a.force_p50 = percentile(f, 0.5);
  a.force_p99 = percentile(f, 0.99);
  a.force_max = f.empty() ? 0.0 : *std::max_element(f.begin(), f.end());
  a.volume_p50 = percentile(v, 0.5);
  a.volume_p99 = percentile(v, 0.99);
  a.volume_max = v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
  a.tensor_p50 = percentile(t, 0.5);
  a.tensor_p99 = percentile(t, 0.99);
  a.tensor_max = t.empty() ? 0.0 : *std::max_element(t.begin(), t.end());
  a.identity_p50 = percentile(id, 0.5);
  a.identity_p99 = percentile(id, 0.99);
  a.identity_max = id.empty() ? 0.0 : *std::max_element(id.begin(), id.end());
  a.rupture_max = ru.empty() ? 0.0 : *std::max_element(ru.begin(), ru.end());
  return a;
#else
  (void)setup;
  (void)spec;
  (void)radius_min;
  (void)radius_max;
  (void)count;
  (void)seed;
  (void)threads;
  throw std::runtime_error("measuring the table accuracy needs dem built with bridgegen");
#endif
}

}  // namespace dem
