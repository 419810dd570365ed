// Throughput of the engine on dense packings: million particle-steps per second, on 1 and
// 2 threads, with the time split into neighbour search, the particle pass (contact forces and
// the particles' leapfrog, fused: forces%), the walls (servo and motion: integr%) and output,
// dry and wet (capillary bridges at u_c = 25 and 125 kPa on the same packing).
//
// The packings (frictionless fast servo compression of a seeded cloud to 10 kPa, then μ = 0.5)
// are prepared on first use and cached next to the binary as packing_N.state. 100k spheres
// run only with DEM_BENCH_LARGE=1 (its preparation takes minutes), 800k (2 x 2 x 2 copies of
// the 100k packing, settled) with DEM_BENCH_HUGE=1. DEM_BENCH_LANES=2|4|8 caps
// the lanes of the particle pass (default: the widest the CPU has; reported as `lanes`).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>

#include "bench_packings.hpp"
#include "dem/capillary_measure.hpp"
#include "dem/generate.hpp"
#include "dem/measure.hpp"
#include "dem/protocol.hpp"
#include "dem/scene.hpp"
#include "dem/simulation.hpp"
#include "dem/wet.hpp"

namespace {

using dem::Simulation;

// The largest packing, 2 x 2 x 2 copies of the 100k one side by side: its cost per sphere
// beyond the caches without the hours a compression of 800k spheres would take. The copies
// meet at their flat wall faces (two spheres there overlap by up to the sum of their former
// wall overlaps); the walls between them are gone, and the whole settles for 3,000 steps under
// the servo at 10 kPa.
constexpr std::size_t kTiledSize = 800000;

Simulation tiled_packing(const Simulation& base) {
  const dem::Particles& b = base.particles();
  const dem::Box& box = base.box();
  dem::Particles pa;
  for (int c = 0; c < 8; ++c) {
    const dem::Vec3 shift{(c & 1) * box.length(0), ((c >> 1) & 1) * box.length(1),
                          ((c >> 2) & 1) * box.length(2)};
    for (std::size_t i = 0; i < b.size(); ++i) {
      pa.position.push_back(b.position[i] + shift);
      pa.velocity.push_back(b.velocity[i]);
      pa.angular_velocity.push_back(b.angular_velocity[i]);
      pa.force.push_back(dem::Vec3{});
      pa.torque.push_back(dem::Vec3{});
      pa.radius.push_back(b.radius[i]);
      pa.mass.push_back(b.mass[i]);
      pa.inertia.push_back(b.inertia[i]);
    }
  }
  dem::Box tiled = box;
  for (int w = 0; w < 6; ++w) {
    dem::Wall& wl = tiled.walls[w];
    if (w % 2 == 1) wl.position = box.walls[w - 1].position + 2.0 * box.length(w / 2);
    wl.mode = dem::WallMode::kStress;
    wl.target_stress = 10e3;
    wl.max_speed = 0.5 * 10.0 * 2.0 * box.length(w / 2);  // the last preparation stage's limit
  }
  Simulation sim(std::move(pa), tiled, base.law(), base.numerics());
  sim.run(3000);
  return sim;
}

Simulation prepare_packing(std::size_t n) {
  const std::filesystem::path cache = dem_bench::packing_file(n);
  // Every packing is timed in the locality order of its compressed positions (cells one
  // maximum diameter wide), whether it was just prepared or cached, by this or an older build,
  // and with the scenes' default Verlet skin.
  auto renumbered = [](Simulation sim) {
    sim.reorder_particles(dem::locality_order(sim.particles()));
    dem_bench::use_scene_skin(sim);
    return sim;
  };
  if (std::filesystem::exists(cache)) {
    std::ifstream in(cache, std::ios::binary);
    return renumbered(Simulation::load(in));
  }
  if (n == kTiledSize) {
    Simulation sim = tiled_packing(prepare_packing(kTiledSize / 8));
    std::ofstream out(cache, std::ios::binary);
    sim.save(out);
    return renumbered(std::move(sim));
  }
  dem::CloudSpec spec;
  spec.count = n;
  spec.solid_fraction = 0.3;
  spec.seed = 42;
  dem::Box box;
  dem::Particles pa = dem::generate_cloud(spec, box);
  dem::ContactLaw law;
  law.friction = 0.0;
  dem::Numerics nu;
  nu.time_step = 0.3 * dem::critical_time_step(pa, law);
  nu.verlet_skin = 0.1 * spec.diameter_min;
  Simulation sim(std::move(pa), box, law, nu);
  const double pressure = 10e3;
  for (int stage = 0; stage < 2; ++stage) {
    for (int w = 0; w < 6; ++w) {
      dem::Wall& wl = sim.mutable_box().walls[w];
      wl.mode = dem::WallMode::kStress;
      wl.target_stress = pressure;
    }
    for (long k = 0; k < 400000; ++k) {
      if (k % 200 == 0) {
        for (int w = 0; w < 6; ++w)
          sim.mutable_box().walls[w].max_speed =
              0.5 * (stage == 0 ? 100.0 : 10.0) * sim.box().length(w / 2);
        bool ok = dem::unbalanced_force_ratio(sim) < (stage == 0 ? 0.05 : 0.01);
        for (int a = 0; a < 3; ++a)
          ok = ok && std::abs(sim.box().wall_stress(a) - pressure) < 0.02 * pressure;
        if (ok && k > 0) break;
      }
      sim.step();
    }
    sim.set_friction(0.5);
  }
  std::ofstream out(cache, std::ios::binary);
  sim.save(out);
  return renumbered(std::move(sim));
}

Simulation& packing(std::size_t n) {
  static std::map<std::size_t, std::unique_ptr<Simulation>> cache;
  auto& slot = cache[n];
  if (!slot) slot = std::make_unique<Simulation>(prepare_packing(n));
  return *slot;
}

// Wet variant: capillary bridges at u_c (kPa) = range(2) from a table slice generated on first
// use (cached next to the binary), switched on at the contacts of the same packing; the
// interaction margin covers the largest rupture distance as in the scenes. range(2) = 0: the
// dry reference; range(3) = 1: the dry reference with the wet run's margin (the list-size
// effect, nil by design: only pairs with a bridge are listed beyond contact reach).
const dem_bench::WetSetup& wet_setup(const Simulation& sim, double suction_kpa) {
  static std::map<double, std::unique_ptr<dem_bench::WetSetup>> cache;
  auto& slot = cache[suction_kpa];
  if (!slot) slot = std::make_unique<dem_bench::WetSetup>(dem_bench::wet_setup(sim, suction_kpa));
  return *slot;
}

void BM_DenseStep(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  const double suction_kpa = static_cast<double>(state.range(2));
  const bool wet_margin = state.range(3) != 0;
  Simulation sim = packing(n);  // copy: every run starts from the same state
  sim.set_threads(threads);
  // DEM_BENCH_LANES=2|4|8 caps the contacts per instruction of the particle pass (to compare).
  if (const char* lanes = std::getenv("DEM_BENCH_LANES")) sim.set_lane_limit(std::atoi(lanes));
  state.counters["lanes"] = sim.lane_width();
  if (suction_kpa > 0.0 || wet_margin)
    dem_bench::apply_wet(sim, wet_setup(sim, suction_kpa > 0.0 ? suction_kpa : 25.0),
                         suction_kpa > 0.0);
  sim.run(50);  // warm-up (first neighbour build, caches)
  sim.reset_timings();
  constexpr int kStepsPerIteration = 100;
  constexpr int kOutputEvery = 1000;  // a series row every 1000 steps, as in the scenes
  double output_seconds = 0.0;
  std::int64_t steps = 0;
  for (auto _ : state) {
    for (int k = 0; k < kStepsPerIteration; ++k) {
      sim.step();
      if (++steps % kOutputEvery == 0) {
        const auto t0 = std::chrono::steady_clock::now();
        const dem::Measurement m = dem::measure(sim);
        benchmark::DoNotOptimize(m);
        if (sim.capillary_on()) {
          std::vector<dem::BridgeSample> b = dem::collect_bridges(sim);
          dem::evaluate_with_table(*sim.capillarity().table, b);
          benchmark::DoNotOptimize(dem::measure_capillary(sim, m, b));
        }
        output_seconds +=
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      }
    }
  }
  const auto& t = sim.timings();
  const double total = t.neighbour_search + t.forces + t.integration + output_seconds;
  state.counters["Mps"] =
      benchmark::Counter(static_cast<double>(steps) * n * 1e-6, benchmark::Counter::kIsRate);
  state.counters["search%"] = 100.0 * t.neighbour_search / total;
  state.counters["forces%"] = 100.0 * t.forces / total;
  state.counters["integr%"] = 100.0 * t.integration / total;
  state.counters["output%"] = 100.0 * output_seconds / total;
  state.counters["rebuilds"] = static_cast<double>(t.rebuilds);
  state.counters["pairs/p"] =
      static_cast<double>(sim.interactions().first.size()) / static_cast<double>(n);
  if (sim.capillary_on()) {
    long long bridges = 0;
    for (const auto& st : sim.interactions().state) bridges += st.has_bridge();
    state.counters["bridges/p"] = static_cast<double>(bridges) / static_cast<double>(n);
    state.counters["lost"] = static_cast<double>(sim.capillary_counters().lost_on_rebuild);
  }
}

void sizes(benchmark::internal::Benchmark* b) {
  std::vector<long> ns = {1000, 5000, 20000};
  if (const char* large = std::getenv("DEM_BENCH_LARGE"); large && std::string(large) == "1")
    ns.push_back(100000);
  // DEM_BENCH_HUGE=1: 800k spheres (tiled_packing), dry only, on 1 and 2 threads.
  if (const char* huge = std::getenv("DEM_BENCH_HUGE"); huge && std::string(huge) == "1") {
    b->Args({static_cast<long>(kTiledSize), 1, 0, 0});
    b->Args({static_cast<long>(kTiledSize), 2, 0, 0});
  }
  // Per size and thread count: dry, dry with the wet margin, wet at 25 and 125 kPa (Tables 2-3).
  for (long n : ns)
    for (long t : {1, 2}) {
      b->Args({n, t, 0, 0});
      b->Args({n, t, 0, 1});
      b->Args({n, t, 25, 0});
      b->Args({n, t, 125, 0});
    }
}

BENCHMARK(BM_DenseStep)
    ->Apply(sizes)
    ->ArgNames({"N", "threads", "uc_kPa", "wet_margin"})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
