// The cost of opening a table file and of its verification (docs/reliability.md "Tables"):
// read_table_file on a table of the default preset's shape (20 × 128 × 64 nodes, 21 MB), and,
// on the same data, the two verifications it includes: the content digests (XXH3-64 of every
// dataset) and the physics self-check. The file is written to $TMPDIR once; the reads hit the
// page cache, so the numbers are the CPU cost, not the disk's.
//
//   ./build/bench/tables/table_file_bench --benchmark_repetitions=5

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "digest.hpp"
#include "tables/self_check.hpp"
#include "tables/synthetic.hpp"
#include "tables/table_file.hpp"

namespace {

tables::TableGrid default_shape() {
  tables::TableGrid grid;
  grid.theta = 10.0 * 3.14159265358979323846 / 180.0;
  grid.ratio = tables::Axis::log(1.0, 10.0, 20, 0.0);
  grid.suction = tables::Axis::log(0.0, 1e4, 128, 1e-2);
  grid.w = tables::Axis::linear(0.0, 1.0, 64);
  grid.gap_min = -0.05;
  grid.overlap_factor = 4.0;
  return grid;
}

struct Fixture {
  tables::TableSet set;
  std::filesystem::path path;
  Fixture() {
    set.add(tables::synthetic::make_table(default_shape()));
    path = std::filesystem::temp_directory_path() /
           ("table_file_bench_" + std::to_string(::getpid()) + ".h5");
    tables::write_table_file(path, set);
  }
  ~Fixture() {
    std::filesystem::remove(path);
    std::filesystem::remove(path.string() + ".lock");
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void BM_ReadTableFile(benchmark::State& state) {
  const Fixture& f = fixture();
  for (auto _ : state) benchmark::DoNotOptimize(tables::read_table_file(f.path));
  state.counters["file_MB"] = static_cast<double>(std::filesystem::file_size(f.path)) / 1e6;
}

// What read_table_file spends on digests: XXH3-64 over the 21 MB of all datasets.
void BM_DigestsOfAllDatasets(benchmark::State& state) {
  const tables::BridgeTable& table = fixture().set.tables().front();
  std::vector<std::vector<double>> fields;
  for (const tables::QuantityInfo& q : tables::kQuantities) {
    fields.emplace_back(table.node_count());
    for (std::size_t i = 0; i < table.node_count(); ++i)
      fields.back()[i] = table.nodes()[i].*q.member;
  }
  std::size_t bytes = 0;
  for (const auto& field : fields) bytes += field.size() * sizeof(double);
  for (auto _ : state)
    for (const auto& field : fields)
      benchmark::DoNotOptimize(tables::detail::digest_text(std::span<const double>(field)));
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes) * state.iterations());
}

void BM_SelfCheck(benchmark::State& state) {
  tables::BridgeTable table = fixture().set.tables().front();
  table.attributes().erase(tables::kSyntheticAttribute);
  for (auto _ : state) benchmark::DoNotOptimize(tables::self_check(table));
}

BENCHMARK(BM_ReadTableFile)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DigestsOfAllDatasets)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SelfCheck)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
