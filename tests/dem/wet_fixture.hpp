#pragma once
// The wet fixture shared by the capillary tests: the dry small packing (fixture/prep.state), its
// wet version (fixture_wet/wet.state), the table slice (fixture_wet/bridges.h5) and the table's
// measured accuracy.
//
// The wet packing and its table slice (tests/dem/small_wet.toml, u_c = 25 kPa, θ = 10°) are
// prepared once per CTest run (dem.prepare_wet_packing); a test binary run on its own prepares
// them itself. Tolerances on interpolated quantities follow from the table's accuracy, measured
// against exact solves at random points of the slice.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <tuple>

#include "dem/capillary.hpp"
#include "dem/capillary_measure.hpp"
#include "dem/measure.hpp"
#include "dem/protocol.hpp"
#include "dem/scene.hpp"
#include "dem/simulation.hpp"
#include "dem/wet.hpp"
#include "test_util.hpp"

namespace dem::test {

namespace fs = std::filesystem;

inline constexpr double kDegree = std::numbers::pi / 180.0;

inline fs::path wet_temp_dir(const std::string& name) {
  return temp_dir("dem_wet_test_", name);
}

inline Simulation load_state(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return Simulation::load(in);
}

/// A relative error for RecordProperty, three significant digits.
inline std::string fmt_sci(double v) {
  return fmt::format("{:.3e}", v);
}

inline double max_abs_diff(const Sym3& a, const Sym3& b) {
  return std::max({std::abs(a.xx - b.xx), std::abs(a.yy - b.yy), std::abs(a.zz - b.zz),
                   std::abs(a.xy - b.xy), std::abs(a.xz - b.xz), std::abs(a.yz - b.yz)});
}
inline double max_abs(const Sym3& a) {
  return max_abs_diff(a, Sym3{});
}

/// A wet scene on a saved packing at u_c = 25 kPa with the given table, skin (m) and stages.
inline std::string wet_scene_text(const std::string& state, const std::string& table, double skin,
                                  const std::string& stages) {
  return "[material]\nfriction = 0.5\n[sample]\nstate = \"" + state +
         "\"\n[numerics]\nverlet_skin = " + std::to_string(skin) +
         "\n[capillary]\nsuction = 25e3\ntable = \"" + table +
         "\"\n[output]\nseries_every = 100\nprogress_seconds = 0\n" + stages;
}

/// Blows the packing apart (radial velocities up to ~2 m/s, ~0.7 m/s between neighbours): enough
/// to stretch bridges beyond rupture against their attraction, and to form new ones.
inline void blow_apart(Simulation& sim) {
  Particles& pa = sim.mutable_particles();
  const Box& box = sim.box();
  for (std::size_t p = 0; p < pa.size(); ++p)
    for (int a = 0; a < 3; ++a)
      pa.velocity[p][a] =
          30000.0 *
          (pa.position[p][a] - 0.5 * (box.walls[2 * a].position + box.walls[2 * a + 1].position));
}

class WetFixture : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dry_state_ = fs::path(DEM_FIXTURE_DIR) / "prep.state";
    dir_ = DEM_WET_FIXTURE_DIR;
    Scene wet_scene = load_scene(DEM_TEST_DIR "/small_wet.toml");
    if (!fs::exists(dry_state_) || !fs::exists(dir_ / "wet.state") ||
        !fs::exists(dir_ / "bridges.h5") || !fs::exists(dir_ / "accuracy.txt")) {
      // Standalone run: prepare both packings here.
      dir_ = wet_temp_dir("fixture");
      owned_ = true;
      RunOptions opt;
      opt.progress = false;
      opt.output_dir = dir_ / "dry";
      ASSERT_TRUE(Runner(load_scene(DEM_TEST_DIR "/small_packing.toml"), opt).run());
      dry_state_ = dir_ / "dry" / "prep.state";
      wet_scene.state_file = dry_state_.string();
      wet_scene.capillary.table = (dir_ / "bridges.h5").string();
      opt.output_dir = dir_;
      ASSERT_TRUE(Runner(wet_scene, opt).run());
    }
    // The table's accuracy against 600 exact solves at random points of the slice: measured
    // by the fixture (`dem tables small_wet.toml --check 600 --report ...`), or here.
    wet_state_ = dir_ / "wet.state";
    spec_ = wet_scene.capillary;
    spec_.table = (dir_ / "bridges.h5").string();
    const Simulation sim = load_state(wet_state_);
    std::tie(r_min_, r_max_) = radius_range(sim.particles());
    setup_ = setup_capillarity(spec_, r_min_, r_max_, dir_, false);
    if (owned_) {
      accuracy_ = measure_table_accuracy(setup_, spec_, r_min_, r_max_, 600, 1, 2);
    } else {
      accuracy_ = read_table_accuracy(dir_ / "accuracy.txt");
    }
    // A table that misses these bounds is broken (or much coarser than the fixture's): the
    // tolerances below would then stop testing dem's use of it.
    ASSERT_GT(accuracy_.samples, 590);
    ASSERT_LT(accuracy_.force_max, 1e-5);
    ASSERT_LT(accuracy_.volume_max, 2e-3);
    ASSERT_LT(accuracy_.tensor_max, 1e-4);
  }
  static void TearDownTestSuite() {
    if (owned_) fs::remove_all(dir_);
  }

  /// The wet packing with its capillary model switched on again (it is not saved).
  static Simulation wet_packing() {
    Simulation sim = load_state(wet_state_);
    sim.set_threads(1);  // ctest runs two test processes at once on two cores
    sim.set_capillarity(setup_.table, spec_.surface_tension, spec_.suction_at(0.0));
    return sim;
  }

  /// Two spheres on the x axis at surface gap `gap` (m) in a box far larger than them.
  static Simulation two_spheres(double ra, double rb, double gap) {
    Particles pa;
    pa.add({0.0, 0.0, 0.0}, ra, 20000.0);
    pa.add({ra + rb + gap, 0.0, 0.0}, rb, 20000.0);
    Box box;
    const double half = 20.0 * (ra + rb);
    for (int a = 0; a < 3; ++a) {
      box.walls[2 * a].position = -half;
      box.walls[2 * a + 1].position = half;
    }
    ContactLaw law;
    Numerics nu;
    nu.time_step = 0.3 * critical_time_step(pa, law);
    nu.verlet_skin = 0.02 * std::min(ra, rb);
    nu.interaction_margin = 1.05 * setup_.rupture_distance_max;
    nu.threads = 1;
    Simulation sim(std::move(pa), box, law, nu);
    sim.set_capillarity(setup_.table, spec_.surface_tension, spec_.suction_at(0.0));
    return sim;
  }
  /// Puts the second sphere at surface gap `gap` (m), both at rest.
  static void place(Simulation& sim, double gap) {
    Particles& pa = sim.mutable_particles();
    pa.position[0] = {};
    pa.position[1] = {pa.radius[0] + pa.radius[1] + gap, 0.0, 0.0};
    for (std::size_t p = 0; p < 2; ++p) {
      pa.velocity[p] = {};
      pa.angular_velocity[p] = {};
    }
    sim.invalidate_neighbours();
  }
  /// The pair state of the two spheres, or null when the pair is not listed.
  static const PairState* pair(const Simulation& sim) {
    const Interactions& in = sim.interactions();
    return in.first.empty() ? nullptr : &in.state[0];
  }

  static inline bool owned_ = false;
  static inline fs::path dir_, dry_state_, wet_state_;
  static inline CapillarySpec spec_;
  static inline CapillarySetup setup_;
  static inline TableAccuracy accuracy_;
  static inline double r_min_ = 0.0, r_max_ = 0.0;
};

}  // namespace dem::test
