// Cost of the menisci-overlap detection at an output step (menisci_overlaps.hpp), in µs per
// call and ns per bridge, on synthetic bridge sets shaped like the paper's wet packings: N
// spheres, 2.8 bridges per sphere (the dense wet states' 56k bridges on 20k spheres), random
// directions and filling angles of 0.50-0.56 rad. The detection runs on output steps only
// (protocol.cpp's series rows and bridge snapshots); the force loop never calls it.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "dem/menisci_overlaps.hpp"

namespace {

std::vector<dem::BridgeSample> synthetic_bridges(std::size_t spheres, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<std::uint32_t> pick(0, static_cast<std::uint32_t>(spheres - 1));
  std::vector<dem::BridgeSample> out;
  const auto count = static_cast<std::size_t>(2.8 * static_cast<double>(spheres));
  while (out.size() < count) {
    dem::BridgeSample b;
    b.first = pick(rng);
    b.second = pick(rng);
    if (b.first == b.second) continue;
    const double z = 2.0 * u(rng) - 1.0, phi = 2.0 * 3.141592653589793 * u(rng);
    const double s = std::sqrt(1.0 - z * z);
    b.direction = {s * std::cos(phi), s * std::sin(phi), z};
    b.q.delta1 = 0.50 + 0.06 * u(rng);
    b.q.delta2 = b.q.delta1 * (0.8 + 0.2 * u(rng));
    b.ok = true;
    out.push_back(b);
  }
  return out;
}

void BM_MenisciOverlaps(benchmark::State& state) {
  const auto spheres = static_cast<std::size_t>(state.range(0));
  const std::vector<dem::BridgeSample> bridges = synthetic_bridges(spheres, 11);
  long long pairs = 0;
  for (auto _ : state) {
    const dem::MenisciOverlaps o = dem::find_menisci_overlaps(spheres, bridges);
    pairs = o.cap_pairs;
    benchmark::DoNotOptimize(pairs);
  }
  state.counters["bridges"] = static_cast<double>(bridges.size());
  state.counters["overlap_pairs"] = static_cast<double>(pairs);
  // Shown as time per bridge (e.g. "20n" = 20 ns).
  state.counters["per_bridge"] = benchmark::Counter(
      static_cast<double>(bridges.size()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_MenisciOverlaps)->Arg(1000)->Arg(20000)->Arg(100000)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
