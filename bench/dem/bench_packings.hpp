#pragma once
// What dem_bench and dem_interleaved share: the bench packings' cache files and their wet
// set-up (a table slice cached next to the binaries, the scenes' interaction margin).

#include <algorithm>
#include <cstddef>
#include <filesystem>
#include <string>

#include "dem/protocol.hpp"
#include "dem/scene.hpp"
#include "dem/simulation.hpp"
#include "dem/wet.hpp"

namespace dem_bench {

/// The cached bench packing of n spheres (dem_bench prepares it on first use).
inline std::filesystem::path packing_file(std::size_t n) {
  return std::filesystem::path(DEM_BENCH_CACHE) / ("packing_" + std::to_string(n) + ".state");
}

/// The scenes' default Verlet skin (dem::Scene: 0.05 D_min), which every packing is timed with
/// (the results do not depend on it, the list size does): the cached packings keep the larger
/// skin of their preparation.
inline void use_scene_skin(dem::Simulation& sim) {
  const auto& r = sim.particles().radius;
  dem::Numerics nu = sim.numerics();
  nu.verlet_skin = dem::Scene{}.verlet_skin * 2.0 * *std::min_element(r.begin(), r.end());
  sim.configure(sim.law(), nu);
}

/// Capillary bridges at u_c = suction_kpa (kPa) for the spheres of `sim`: the table slice
/// bridges_uc<u_c>kPa.h5 in the cache, generated on first use.
struct WetSetup {
  dem::CapillarySpec spec;
  dem::CapillarySetup setup;
};

inline WetSetup wet_setup(const dem::Simulation& sim, double suction_kpa) {
  WetSetup wet;
  wet.spec.enabled = true;
  wet.spec.suction = {{0.0, suction_kpa * 1e3}};
  wet.spec.table = (std::filesystem::path(DEM_BENCH_CACHE) /
                    ("bridges_uc" + std::to_string(static_cast<int>(suction_kpa)) + "kPa.h5"))
                       .string();
  const auto [r_min, r_max] = dem::radius_range(sim.particles());
  wet.setup = dem::setup_capillarity(wet.spec, r_min, r_max, DEM_BENCH_CACHE, false);
  return wet;
}

/// Widens the interaction margin to cover the largest rupture distance, as the scenes do, then
/// (with `bridges`) switches the bridges on at the contacts, and lets the bridges form and the
/// packing settle under them for 2,000 steps.
inline void apply_wet(dem::Simulation& sim, const WetSetup& wet, bool bridges) {
  dem::Numerics nu = sim.numerics();
  nu.interaction_margin = 1.05 * wet.setup.rupture_distance_max;
  sim.configure(sim.law(), nu);
  if (bridges)
    sim.set_capillarity(wet.setup.table, wet.spec.surface_tension, wet.spec.suction_at(0.0));
  sim.run(2000);
}

}  // namespace dem_bench
