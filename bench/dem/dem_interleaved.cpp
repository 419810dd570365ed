// Two variants of one packing's step, timed in alternating blocks in one process: on a shared
// machine whose speed drifts by tens of percent within minutes, the ratio of the two is far
// steadier than two benchmark runs one after the other. The packings and tables are dem_bench's
// cache (run dem_bench once first).
//
// N is the size of a dem_bench packing, or a state file.
//   dem_interleaved wet-dry N [BLOCKS] [THREADS]     dry against wet (u_c = 25 kPa)
//   dem_interleaved fusion N [BLOCKS] [THREADS]      wet against wet with capillary.fusion =
//                                                    "yade" (25 kPa; also ns per bridge-step)
//   dem_interleaved lanes N A B [BLOCKS] [THREADS]   lane limits A against B (2, 4 or 8)
//   dem_interleaved order N [BLOCKS] [THREADS]       cached order against locality_order
//   dem_interleaved skin N A B [BLOCKS] [THREADS]    Verlet skins A against B (× D_min)
//   dem_interleaved size N M [BLOCKS] [THREADS]      packing N against packing M
//   dem_interleaved threads N A B [BLOCKS]           A threads against B
//
// Prints, per variant, the best and the median block in M particle-steps/s, and the median of
// the blocks' time ratios per particle-step (second / first; below 1: the second is faster).
// `size` measures how the cost per particle-step grows with N, in one process.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_packings.hpp"
#include "dem/generate.hpp"
#include "dem/simulation.hpp"

namespace {

using dem::Simulation;

// N: dem_bench's cached packing of N spheres; else a state file (e.g. a prepared paper packing).
Simulation load_packing(const std::string& packing) {
  const bool count =
      !packing.empty() && packing.find_first_not_of("0123456789") == std::string::npos;
  const std::filesystem::path file =
      count ? dem_bench::packing_file(std::stoul(packing)) : std::filesystem::path(packing);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + " missing: run dem_bench first");
  Simulation sim = Simulation::load(in);
  dem_bench::use_scene_skin(sim);  // as dem_bench times it (skin mode sets its own)
  return sim;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

int usage() {
  std::fprintf(stderr,
               "usage: dem_interleaved wet-dry N [BLOCKS] [THREADS]\n"
               "       dem_interleaved fusion N [BLOCKS] [THREADS]\n"
               "       dem_interleaved lanes N A B [BLOCKS] [THREADS]\n"
               "       dem_interleaved order N [BLOCKS] [THREADS]\n"
               "       dem_interleaved skin N A B [BLOCKS] [THREADS]\n"
               "       dem_interleaved size N M [BLOCKS] [THREADS]\n"
               "       dem_interleaved threads N A B [BLOCKS]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) return usage();
  const std::string mode = argv[1];
  const std::string packing = argv[2];
  int next = 3;
  int lanes_a = 8, lanes_b = 8;
  double skin_a = 0.0, skin_b = 0.0;  // × the smallest diameter
  int threads_a = 1, threads_b = 1;
  if (mode == "lanes") {
    if (argc < 5) return usage();
    lanes_a = std::atoi(argv[3]);
    lanes_b = std::atoi(argv[4]);
    next = 5;
  } else if (mode == "threads") {
    if (argc < 5) return usage();
    threads_a = std::atoi(argv[3]);
    threads_b = std::atoi(argv[4]);
    if (threads_a < 1 || threads_b < 1 || argc > 6) return usage();  // no THREADS here
    next = 5;
  } else if (mode == "skin") {
    if (argc < 5) return usage();
    skin_a = std::atof(argv[3]);
    skin_b = std::atof(argv[4]);
    if (!(skin_a > 0.0 && skin_b > 0.0)) return usage();
    next = 5;
  } else if (mode == "size") {
    if (argc < 4) return usage();
    next = 4;
  } else if (mode != "wet-dry" && mode != "order" && mode != "fusion") {
    return usage();
  }
  const int blocks = argc > next ? std::atoi(argv[next]) : 30;
  const int threads = argc > next + 1 ? std::atoi(argv[next + 1]) : 1;
  if (blocks < 1 || threads < 1) return usage();
  try {
    Simulation first = load_packing(packing);
    const std::size_t n = first.particles().size();
    first.set_threads(threads);
    if (mode != "order") first.reorder_particles(dem::locality_order(first.particles()));
    Simulation second = mode == "size" ? load_packing(argv[3]) : first;
    std::string names[2] = {"dry", "wet 25 kPa"};
    if (mode == "size") {
      second.set_threads(threads);
      second.reorder_particles(dem::locality_order(second.particles()));
      names[0] = std::to_string(n) + " spheres";
      names[1] = std::to_string(second.particles().size()) + " spheres";
    } else if (mode == "wet-dry") {
      dem_bench::apply_wet(second, dem_bench::wet_setup(second, 25.0), true);
    } else if (mode == "fusion") {
      // The same wet packing twice, the second with Yade's fusion convention from here on.
      dem_bench::apply_wet(first, dem_bench::wet_setup(first, 25.0), true);
      second = first;
      second.set_menisci_fusion(dem::MenisciFusion::kYade);
      names[0] = "wet 25 kPa";
      names[1] = "wet, fusion yade";
    } else if (mode == "threads") {
      first.set_threads(threads_a);
      second.set_threads(threads_b);
      names[0] = std::to_string(threads_a) + " thread(s)";
      names[1] = std::to_string(threads_b) + " thread(s)";
    } else if (mode == "lanes") {
      first.set_lane_limit(lanes_a);
      second.set_lane_limit(lanes_b);
      names[0] = std::to_string(first.lane_width()) + " lanes";
      names[1] = std::to_string(second.lane_width()) + " lanes";
    } else if (mode == "skin") {
      const auto& r = first.particles().radius;
      const double d_min = 2.0 * *std::min_element(r.begin(), r.end());
      for (auto [sim, skin] : {std::pair{&first, skin_a}, std::pair{&second, skin_b}}) {
        dem::Numerics nu = sim->numerics();
        nu.verlet_skin = skin * d_min;
        sim->configure(sim->law(), nu);
      }
      names[0] = "skin " + std::to_string(skin_a).substr(0, 5) + " D_min";
      names[1] = "skin " + std::to_string(skin_b).substr(0, 5) + " D_min";
    } else {
      second.reorder_particles(dem::locality_order(second.particles()));
      names[0] = "cached order";
      names[1] = "locality_order";
    }
    // Blocks of ~2e6 particle-steps (a fraction of a second), warm-up first.
    const std::size_t sizes[2] = {n, second.particles().size()};
    int steps[2];
    for (int v = 0; v < 2; ++v) steps[v] = std::max(10, static_cast<int>(2000000 / sizes[v]));
    first.run(steps[0]);
    second.run(steps[1]);
    std::vector<double> t[2], ratio;
    for (int b = 0; b < blocks; ++b) {
      double block[2];
      for (int k = 0; k < 2; ++k) {
        const int v = (b + k) % 2;  // alternate which goes first
        Simulation& sim = v == 0 ? first : second;
        const auto t0 = std::chrono::steady_clock::now();
        sim.run(steps[v]);
        block[v] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() /
                   (static_cast<double>(sizes[v]) * steps[v] / 1e6);  // s per 1e6 particle-steps
      }
      t[0].push_back(block[0]);
      t[1].push_back(block[1]);
      ratio.push_back(block[1] / block[0]);
    }
    std::printf("N %zu, %s thread(s), %d blocks of %d / %d steps\n", n,
                mode == "threads"
                    ? (std::to_string(threads_a) + " / " + std::to_string(threads_b)).c_str()
                    : std::to_string(threads).c_str(),
                blocks, steps[0], steps[1]);
    for (int v = 0; v < 2; ++v)
      std::printf("  %-18s best %6.2f  median %6.2f M particle-steps/s\n", names[v].c_str(),
                  1.0 / *std::min_element(t[v].begin(), t[v].end()), 1.0 / median(t[v]));
    std::printf("  time %s / %s: median of the blocks' ratios %.3f\n", names[1].c_str(),
                names[0].c_str(), median(ratio));
    if (mode == "fusion") {
      // The fusion mode's extra time per bridge and step: the blocks' differences (ns per
      // particle-step) times the spheres per bridge.
      long long bridges = 0, fused = 0;
      const auto numbers = second.fusion_numbers();
      for (std::size_t k = 0; k < second.interactions().first.size(); ++k) {
        bridges += second.interactions().state[k].has_bridge();
        fused += numbers[k] > 0;
      }
      std::vector<double> extra;
      for (int b = 0; b < blocks; ++b)
        extra.push_back((t[1][b] - t[0][b]) * 1e3 * static_cast<double>(n) /
                        static_cast<double>(bridges));
      std::printf(
          "  %lld bridges (%.2f per sphere), %lld with a fusion number > 0: fusion "
          "costs %.1f ns per bridge-step (median of the blocks)\n",
          bridges, static_cast<double>(bridges) / static_cast<double>(n), fused, median(extra));
    }
    std::printf("  list pairs per sphere %.2f / %.2f, rebuilds in the blocks %lld / %lld\n",
                static_cast<double>(first.interactions().first.size()) / sizes[0],
                static_cast<double>(second.interactions().first.size()) / sizes[1],
                static_cast<long long>(first.timings().rebuilds),
                static_cast<long long>(second.timings().rebuilds));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dem_interleaved: %s\n", e.what());
    return 1;
  }
  return 0;
}
