// ns per lookup of tables::Interpolator: force only and all fields, random and
// coherent access, and along drifting gaps with GapCells (BM_ForceTracked), for four resolutions of
// a synthetic table (r log-mapped, s log(s + s0), w uniform): 0-2 on r in [1, 3], s in [0, 1000],
// s0 = 0.5; 3 = the axes of `bridgegen table`'s default preset (r in [1, 10], s in [0, 1e4],
// s0 = 0.01, overlap_factor 4) at 16 × 96 × 48 nodes (the preset has 20 × 128 × 64).
// With PENDULAR_BENCH_TABLE=file.h5 the BM_File* benchmarks
// time the first table of that file (e.g. one kept by `bridgegen table-bench --keep DIR`).
// Counters: MB = heap bytes of the interpolator, file_MB = data bytes of the table (≈ HDF5 file).
//
// This machine is shared: run with --benchmark_repetitions=5 and compare
// medians of runs made alternately in one sitting.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <random>
#include <vector>

#include "tables/interpolator.hpp"
#include "tables/synthetic.hpp"
#include "tables/table_file.hpp"

namespace {

using tables::Axis;
using tables::BridgeQuantities;
using tables::Interpolator;
using tables::LookupStatus;
using tables::TableGrid;

struct Point {
  double r, s, d;
};

struct Fixture {
  TableGrid grid;
  std::unique_ptr<Interpolator> interp;
  double file_mb = 0;
};

// Resolutions: 0 coarse, 1 default (the README's suggestion), 2 fine, 3 the
// axes of the generated default preset at fewer nodes.
const Fixture& fixture(int resolution) {
  static std::map<int, Fixture> cache;
  auto [it, inserted] = cache.try_emplace(resolution);
  if (inserted) {
    static constexpr int kNodes[4][3] = {{9, 33, 17}, {13, 129, 25}, {25, 257, 49}, {16, 96, 48}};
    const int* n = kNodes[resolution];
    Fixture& f = it->second;
    f.grid.theta = 0.2;
    if (resolution == 3) {
      f.grid.ratio = Axis::log(1.0, 10.0, n[0], 0.0);
      f.grid.suction = Axis::log(0.0, 1e4, n[1], 0.01);
      f.grid.overlap_factor = 4.0;
    } else {
      f.grid.ratio = Axis::log(1.0, 3.0, n[0], 0.0);
      f.grid.suction = Axis::log(0.0, 1000.0, n[1], 0.5);
    }
    f.grid.w = Axis::linear(0.0, 1.0, n[2]);
    const tables::BridgeTable table = tables::synthetic::make_table(f.grid);
    f.interp = std::make_unique<Interpolator>(table);
    f.file_mb = static_cast<double>(table.node_count()) * 16 * 8 / 1e6;
  }
  return it->second;
}

// The first table of $PENDULAR_BENCH_TABLE (nullptr when unset).
const Fixture* file_fixture() {
  static const std::unique_ptr<Fixture> fixture = []() -> std::unique_ptr<Fixture> {
    const char* path = std::getenv("PENDULAR_BENCH_TABLE");
    if (path == nullptr || *path == '\0') return nullptr;
    const tables::TableSet set = tables::read_table_file(path);
    auto f = std::make_unique<Fixture>();
    const tables::BridgeTable& table = set.tables().front();
    f->grid = table.grid();
    f->interp = std::make_unique<Interpolator>(table);
    f->file_mb = static_cast<double>(table.node_count()) * 16 * 8 / 1e6;
    return f;
  }();
  return fixture.get();
}

// Random: independent points over the whole table (every lookup a cache miss
// on large tables). Coherent: a slow random walk, consecutive points in the
// same or neighbouring cells (a bridge followed over time steps).
std::vector<Point> points(const Interpolator& interp, const TableGrid& grid, bool coherent) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Point> out(1 << 14);
  double ur = unit(rng), us = unit(rng), uw = unit(rng);
  for (Point& p : out) {
    if (coherent) {
      auto step = [&](double u, double size) {
        return std::clamp(u + size * (unit(rng) - 0.5), 0.0, 1.0);
      };
      ur = step(ur, 1e-3);
      us = step(us, 1e-3);
      uw = step(uw, 1e-2);
    } else {
      ur = unit(rng);
      us = unit(rng);
      uw = unit(rng);
    }
    p.r = std::clamp(grid.ratio.unmapped(grid.ratio.mapped_min() +
                                         ur * (grid.ratio.mapped_max() - grid.ratio.mapped_min())),
                     grid.ratio.min(), grid.ratio.max());
    p.s = std::clamp(
        grid.suction.unmapped(grid.suction.mapped_min() +
                              us * (grid.suction.mapped_max() - grid.suction.mapped_min())),
        grid.suction.min(), grid.suction.max());
    double d_rupt = 0;
    interp.rupture_gap(p.r, p.s, d_rupt);
    const double span = tables::gap_span(d_rupt, grid.gap_min, grid.overlap_factor);
    p.d = d_rupt - uw * uw * span * (1.0 - 1e-12);
  }
  return out;
}

void set_counters(benchmark::State& state, const Fixture& f) {
  state.counters["MB"] = static_cast<double>(f.interp->memory_bytes()) / 1e6;
  state.counters["file_MB"] = f.file_mb;
}

void force_loop(benchmark::State& state, const Fixture& f, bool coherent) {
  const std::vector<Point> pts = points(*f.interp, f.grid, coherent);
  std::size_t i = 0;
  int failures = 0;
  for (auto _ : state) {
    const Point& p = pts[i++ & (pts.size() - 1)];
    double force = 0;
    failures += f.interp->force(p.r, p.s, p.d, force) != LookupStatus::kOk;
    benchmark::DoNotOptimize(force);
  }
  if (failures > 0) state.SkipWithError("lookups failed");
  set_counters(state, f);
}

void all_fields_loop(benchmark::State& state, const Fixture& f, bool coherent) {
  const std::vector<Point> pts = points(*f.interp, f.grid, coherent);
  std::size_t i = 0;
  int failures = 0;
  BridgeQuantities q;
  for (auto _ : state) {
    const Point& p = pts[i++ & (pts.size() - 1)];
    failures += f.interp->lookup(p.r, p.s, p.d, q) != LookupStatus::kOk;
    benchmark::DoNotOptimize(q);
  }
  if (failures > 0) state.SkipWithError("lookups failed");
  set_counters(state, f);
}

void BM_Force(benchmark::State& state) {
  force_loop(state, fixture(static_cast<int>(state.range(0))), state.range(1) != 0);
}

void BM_AllFields(benchmark::State& state) {
  all_fields_loop(state, fixture(static_cast<int>(state.range(0))), state.range(1) != 0);
}

// A generated table ($PENDULAR_BENCH_TABLE), default resolution and real data.
void BM_FileForce(benchmark::State& state) {
  const Fixture* f = file_fixture();
  if (f == nullptr) {
    state.SkipWithError("PENDULAR_BENCH_TABLE is not set");
    return;
  }
  force_loop(state, *f, state.range(0) != 0);
}

void BM_FileAllFields(benchmark::State& state) {
  const Fixture* f = file_fixture();
  if (f == nullptr) {
    state.SkipWithError("PENDULAR_BENCH_TABLE is not set");
    return;
  }
  all_fields_loop(state, *f, state.range(0) != 0);
}

// The (r, s) half precomputed per pair (a DEM bridge at constant suction).
void prepared_loop(benchmark::State& state, const Fixture& f, bool coherent) {
  const std::vector<Point> pts = points(*f.interp, f.grid, coherent);
  std::vector<tables::PairPoint> pairs(pts.size());
  for (std::size_t k = 0; k < pts.size(); ++k) pairs[k] = f.interp->prepare(pts[k].r, pts[k].s);
  std::size_t i = 0;
  int failures = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & (pts.size() - 1);
    double force = 0;
    failures += f.interp->force(pairs[k], pts[k].d, force) != LookupStatus::kOk;
    benchmark::DoNotOptimize(force);
  }
  if (failures > 0) state.SkipWithError("lookups failed");
  set_counters(state, f);
}

void BM_ForcePrepared(benchmark::State& state) {
  prepared_loop(state, fixture(static_cast<int>(state.range(0))), state.range(1) != 0);
}

void BM_FileForcePrepared(benchmark::State& state) {
  const Fixture* f = file_fixture();
  if (f == nullptr) {
    state.SkipWithError("PENDULAR_BENCH_TABLE is not set");
    return;
  }
  prepared_loop(state, *f, state.range(0) != 0);
}

// Counter s/lookup: seconds per lookup, for `per_iteration` lookups an iteration.
void set_time_per_lookup(benchmark::State& state, std::size_t per_iteration) {
  state.counters["s/lookup"] =
      benchmark::Counter(static_cast<double>(state.iterations() * per_iteration),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// The points of BM_Force/BM_AllFields as arrays, for the batched overloads, 64 per call.
struct PointArrays {
  std::vector<double> r, s, d;
  explicit PointArrays(const std::vector<Point>& pts) {
    for (const Point& p : pts) {
      r.push_back(p.r);
      s.push_back(p.s);
      d.push_back(p.d);
    }
  }
};
constexpr std::size_t kBatch = 64;

// A batched overload on the points of BM_Force/BM_AllFields, 64 per call: lookup(k0) looks up
// points [k0, k0 + 64) and returns its failures; s/lookup is the time per point.
template <class Lookup>
void batched_loop(benchmark::State& state, const Fixture& f, const PointArrays& a, Lookup lookup) {
  const std::size_t n = a.r.size();
  std::size_t k0 = 0;
  int failures = 0;
  for (auto _ : state) {
    failures += lookup(k0);
    k0 = (k0 + kBatch) & (n - 1);
  }
  if (failures > 0) state.SkipWithError("lookups failed");
  set_counters(state, f);
  set_time_per_lookup(state, kBatch);
}

// force(r, s, d) for 64 points per call (the batched overload), random or
// coherent points as BM_Force.
void BM_ForceBatched(benchmark::State& state) {
  const Fixture& f = fixture(static_cast<int>(state.range(0)));
  const PointArrays a(points(*f.interp, f.grid, state.range(1) != 0));
  std::vector<double> force(a.r.size());
  std::vector<LookupStatus> status(a.r.size());
  batched_loop(state, f, a, [&](std::size_t k0) {
    f.interp->force(static_cast<int>(kBatch), a.r.data() + k0, a.s.data() + k0, a.d.data() + k0,
                    force.data() + k0, status.data() + k0);
    benchmark::DoNotOptimize(force.data() + k0);
    return status[k0] != LookupStatus::kOk ? 1 : 0;
  });
}

// All fields for 64 points per call (lookup(n, r, s, d, mask, ...)), the points of
// BM_AllFields, into one buffer of 64 as BM_AllFields reuses one BridgeQuantities.
void BM_AllFieldsBatched(benchmark::State& state) {
  const Fixture& f = fixture(static_cast<int>(state.range(0)));
  const PointArrays a(points(*f.interp, f.grid, state.range(1) != 0));
  std::vector<BridgeQuantities> q(kBatch);
  std::vector<LookupStatus> status(kBatch);
  batched_loop(state, f, a, [&](std::size_t k0) {
    f.interp->lookup(static_cast<int>(kBatch), a.r.data() + k0, a.s.data() + k0, a.d.data() + k0,
                     f.interp->fields(), q.data(), status.data());
    benchmark::DoNotOptimize(q.data());
    int failures = 0;
    for (LookupStatus st : status) failures += st != LookupStatus::kOk;
    return failures;
  });
}

// A DEM's bridges: 16,384 pairs at fixed (r, s), each with its PairPoint and
// GapCell, whose gaps drift (quasi-static motion: 1e-4 of the gap span per step
// at most, reflected inside the tabulated range), looked up a chunk of 32 at a
// time as the engine does (batched = 1) or one call per bridge (batched = 0).
// The counter s/lookup is the time per bridge lookup, drift included.
void BM_ForceTracked(benchmark::State& state) {
  const Fixture& f = fixture(static_cast<int>(state.range(0)));
  const bool batched = state.range(1) != 0;
  const std::vector<Point> pts = points(*f.interp, f.grid, false);
  const std::size_t n = pts.size();
  std::vector<tables::PairPoint> pairs(n);
  std::vector<tables::GapCell> cells(n);
  std::vector<double> d(n), v(n), lo(n), hi(n), force(n);
  std::vector<LookupStatus> status(n);
  std::vector<const tables::PairPoint*> pair_ptr(n);
  std::vector<tables::GapCell*> cell_ptr(n);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (std::size_t k = 0; k < n; ++k) {
    pairs[k] = f.interp->prepare(pts[k].r, pts[k].s);
    lo[k] = pairs[k].rupture_gap - 0.95 * pairs[k].span;
    hi[k] = pairs[k].rupture_gap - 0.05 * pairs[k].span;
    d[k] = std::clamp(pts[k].d, lo[k], hi[k]);
    v[k] = 1e-4 * pairs[k].span * unit(rng);
    pair_ptr[k] = &pairs[k];
    cell_ptr[k] = &cells[k];
  }
  constexpr std::size_t kChunk = 32;
  std::size_t k0 = 0;
  int failures = 0;
  for (auto _ : state) {
    for (std::size_t k = k0; k < k0 + kChunk; ++k) {
      d[k] += v[k];
      if (d[k] < lo[k] || d[k] > hi[k]) v[k] = -v[k];
    }
    if (batched) {
      f.interp->force(static_cast<int>(kChunk), pair_ptr.data() + k0, cell_ptr.data() + k0,
                      d.data() + k0, force.data() + k0, status.data() + k0);
      for (std::size_t k = k0; k < k0 + kChunk; ++k) failures += status[k] != LookupStatus::kOk;
    } else {
      for (std::size_t k = k0; k < k0 + kChunk; ++k)
        failures += f.interp->force(pairs[k], cells[k], d[k], force[k]) != LookupStatus::kOk;
    }
    benchmark::DoNotOptimize(force.data() + k0);
    k0 = (k0 + kChunk) & (n - 1);
  }
  if (failures > 0) state.SkipWithError("lookups failed");
  set_counters(state, f);
  set_time_per_lookup(state, kChunk);
}

// A paper-like scene: diameters 21-25 μm (r in [1, 25/21]), one suction, a
// slice holding force, volume and the μ tensors; bridges visited at random.
void BM_SceneSlice(benchmark::State& state) {
  const Fixture& f = fixture(1);
  const tables::SceneRange range{1.0, 25.0 / 21.0, 10.0, 10.0};
  const tables::FieldMask fields =
      state.range(0) != 0 ? tables::FieldMask::all() : tables::FieldMask{tables::Field::kForce};
  const tables::BridgeTable table = tables::synthetic::make_table(f.grid);
  const Interpolator slice(table, range, fields);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Point> pts(1 << 14);
  for (Point& p : pts) {
    p.r = 1.0 + unit(rng) * (range.ratio_max - 1.0);
    p.s = 10.0;
    double d_rupt = 0;
    slice.rupture_gap(p.r, p.s, d_rupt);
    p.d = -0.01 + unit(rng) * (d_rupt + 0.01);
  }
  std::size_t i = 0;
  int failures = 0;
  BridgeQuantities q;
  for (auto _ : state) {
    const Point& p = pts[i++ & (pts.size() - 1)];
    if (state.range(0) != 0) {
      failures += slice.lookup(p.r, p.s, p.d, q) != LookupStatus::kOk;
      benchmark::DoNotOptimize(q);
    } else {
      failures += slice.force(p.r, p.s, p.d, q.force) != LookupStatus::kOk;
      benchmark::DoNotOptimize(q.force);
    }
  }
  if (failures > 0) state.SkipWithError("lookups failed");
  state.counters["MB"] = static_cast<double>(slice.memory_bytes()) / 1e6;
}

// Besides the default mean/median/stddev: the minimum, the least disturbed run.
double minimum(const std::vector<double>& v) {
  return *std::min_element(v.begin(), v.end());
}

void resolutions_and_access(benchmark::internal::Benchmark* b) {
  b->ArgNames({"res", "coherent"})->ComputeStatistics("min", minimum);
  for (int res : {0, 1, 2, 3}) {
    for (int coherent : {0, 1}) b->Args({res, coherent});
  }
}

BENCHMARK(BM_Force)->Apply(resolutions_and_access);
BENCHMARK(BM_AllFields)->Apply(resolutions_and_access);
BENCHMARK(BM_ForcePrepared)->Apply(resolutions_and_access);
BENCHMARK(BM_ForceBatched)->Apply(resolutions_and_access);
BENCHMARK(BM_AllFieldsBatched)->Apply(resolutions_and_access);
BENCHMARK(BM_ForceTracked)
    ->ArgNames({"res", "batched"})
    ->ArgsProduct({{1, 3}, {0, 1}})
    ->ComputeStatistics("min", minimum);
BENCHMARK(BM_SceneSlice)->ArgName("all_fields")->Arg(0)->Arg(1)->ComputeStatistics("min", minimum);
BENCHMARK(BM_FileForce)->ArgName("coherent")->Arg(0)->Arg(1)->ComputeStatistics("min", minimum);
BENCHMARK(BM_FileAllFields)->ArgName("coherent")->Arg(0)->Arg(1)->ComputeStatistics("min", minimum);
BENCHMARK(BM_FileForcePrepared)
    ->ArgName("coherent")
    ->Arg(0)
    ->Arg(1)
    ->ComputeStatistics("min", minimum);

}  // namespace

BENCHMARK_MAIN();
