// Wet runs are deterministic: bit-identical across thread counts, lane widths and save/restore,
// a renumbered packing runs on as the same system, a suction change replaces every cached lookup
// as a restart at the new suction does, and a checkpoint restart of a wet scene with a suction
// schedule reproduces the uninterrupted run's files.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "dem/capillary.hpp"
#include "dem/protocol.hpp"
#include "dem/scene.hpp"
#include "dem/simulation.hpp"
#include "tables/table_file.hpp"
#include "test_util.hpp"
#include "wet_fixture.hpp"

namespace dem {
namespace {

namespace fs = std::filesystem;

using test::blow_apart;
using test::load_state;
using test::read_file;
using test::wet_temp_dir;

class WetDeterminism : public test::WetFixture {};

TEST_F(WetDeterminism, RunsAreBitIdenticalAcrossThreadCountsAndSaveRestore) {
  Simulation one = wet_packing();
  one.set_threads(1);
  Simulation two = wet_packing();
  two.set_threads(2);
  blow_apart(one);  // bridges stretch, break and form during the run
  blow_apart(two);
  one.run(200);
  two.run(200);
  EXPECT_TRUE(test::same_motion(one, two));
  const std::string saved = test::state_bytes(one);
  one.run(200);
  std::istringstream in(saved);
  Simulation restored = Simulation::load(in);
  restored.set_capillarity(setup_.table, spec_.surface_tension, spec_.suction_at(0.0));
  restored.run(200);
  EXPECT_TRUE(test::same_motion(one, restored));
  EXPECT_EQ(test::state_bytes(one), test::state_bytes(restored));
  EXPECT_GT(one.capillary_counters().ruptured, 0);
  // The event counts are part of the state: the restored run reports the whole run's.
  const CapillaryCounters &k1 = one.capillary_counters(), &k2 = restored.capillary_counters();
  EXPECT_EQ(k2.created, k1.created);
  EXPECT_EQ(k2.ruptured, k1.ruptured);
  EXPECT_EQ(k2.lookup_errors, k1.lookup_errors);
  EXPECT_EQ(k2.deep_overlaps, k1.deep_overlaps);
}

// A wet packing renumbered at random (Simulation::reorder_particles) runs on as the same system
// while bridges stretch, break and form: the renumbered bridges (states mirrored, lookups
// prepared again) give every sphere its twin's motion up to rounding, and the same events.
TEST_F(WetDeterminism, RenumberedBridgesRunAsTheSameSystem) {
  Simulation a = wet_packing();
  blow_apart(a);
  a.run(20);
  const std::size_t n = a.particles().size();
  std::vector<std::uint32_t> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = static_cast<std::uint32_t>(k);
  std::shuffle(order.begin(), order.end(), std::mt19937_64(5));
  Simulation b = a;
  b.reorder_particles(order);
  EXPECT_EQ(test::renumbering_difference(a, b, order), "");
  std::size_t bridges = 0;
  for (const PairState& st : b.interactions().state) bridges += st.has_bridge();
  ASSERT_GT(bridges, n);
  const std::vector<Vec3> x0 = a.particles().position;
  a.reset_capillary_counters();
  b.reset_capillary_counters();
  a.run(200);
  b.run(200);
  double moved = 0.0, apart = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t p = order[k];
    moved = std::max(moved, norm(a.particles().position[p] - x0[p]));
    apart = std::max(apart, norm(b.particles().position[k] - a.particles().position[p]));
  }
  ASSERT_GT(moved, 0.0);
  EXPECT_LT(apart, 1e-9 * moved);  // rounding alone: see the dry Engine test
  EXPECT_GT(a.capillary_counters().ruptured, 0);
  EXPECT_EQ(b.capillary_counters().ruptured, a.capillary_counters().ruptured);
  EXPECT_EQ(b.capillary_counters().created, a.capillary_counters().created);
  EXPECT_EQ(b.capillary_counters().lookup_errors, a.capillary_counters().lookup_errors);
}

// The particle passes of every lane width the CPU runs (2, 4 and 8 contacts per instruction,
// chosen at run time) give the same bits on a wet run where bridges stretch, break and form.
TEST_F(WetDeterminism, EveryLaneWidthGivesIdenticalRuns) {
  Simulation probe = wet_packing();
  const int widest = probe.lane_width();
  probe.set_lane_limit(2);
  const int narrowest = probe.lane_width();
  if (widest == narrowest) GTEST_SKIP() << "one pass only (" << widest << " lanes)";
  for (int threads : {1, 2}) {
    Simulation reference = wet_packing();
    reference.set_lane_limit(narrowest);
    reference.set_threads(threads);
    blow_apart(reference);
    reference.run(200);
    EXPECT_GT(reference.capillary_counters().ruptured, 0);
    for (int lanes = 2 * narrowest; lanes <= widest; lanes *= 2) {
      Simulation sim = wet_packing();
      sim.set_lane_limit(lanes);
      ASSERT_EQ(sim.lane_width(), lanes);
      sim.set_threads(threads);
      blow_apart(sim);
      sim.run(200);
      EXPECT_EQ(test::state_bytes(sim), test::state_bytes(reference))
          << lanes << " lanes against " << narrowest << ", " << threads << " threads";
    }
  }
}

// A change of suction replaces every bridge's cached lookup (its (r, s) half and its gap
// cell): the run continues as one restored from the state at the new suction, whose lookups all
// start afresh, and differs from the run at the old suction.
TEST_F(WetDeterminism, ASuctionChangeReplacesEveryCachedLookup) {
  // A slice of the fixture's table file (generated with a 5 % margin) covering both suctions.
  const double u1 = spec_.suction_at(0.0), u2 = 1.03 * u1;
  const tables::TableSet set = tables::read_table_file(setup_.table_path);
  const tables::BridgeTable* full = set.find(setup_.theta, 1e-9);
  ASSERT_NE(full, nullptr);
  const double gamma = spec_.surface_tension;
  const auto table = std::make_shared<const tables::Interpolator>(
      *full, tables::SceneRange{1.0, r_max_ / r_min_, u1 * r_min_ / gamma, u2 * r_max_ / gamma},
      tables::FieldMask::all());
  Simulation a = load_state(wet_state_);
  a.set_threads(1);
  a.set_capillarity(table, gamma, u1);
  a.run(100);
  const std::string saved = test::state_bytes(a);
  a.set_suction(u2);
  a.run(100);
  auto restored = [&](double suction) {
    std::istringstream in(saved);
    Simulation sim = Simulation::load(in);
    sim.set_threads(1);
    sim.set_capillarity(table, gamma, suction);
    sim.run(100);
    return sim;
  };
  const Simulation b = restored(u2);
  EXPECT_TRUE(test::same_motion(a, b));
  EXPECT_EQ(test::state_bytes(a), test::state_bytes(b));
  EXPECT_EQ(a.capillary_counters().lookup_errors, 0);
  EXPECT_NE(test::state_bytes(a), test::state_bytes(restored(u1)));
}

TEST_F(WetDeterminism, CheckpointRestartOfAWetSceneWithASuctionScheduleIsBitIdentical) {
  // Dry equilibration, then capillarity on at a slowly rising suction (within the table's
  // range), then an isochoric loading.
  const std::string text =
      "[material]\nfriction = 0.5\n[sample]\nstate = \"" + dry_state_.string() +
      "\"\n[capillary]\nsuction = [[0.0, 24.5e3], [2e-4, 25.5e3]]\ntable = \"" + spec_.table +
      "\"\n[output]\nseries_every = 100\nprogress_seconds = 0\n"
      "[[stage]]\ntype = \"compress\"\ncapillary = false\npressure = 10e3\ncheck_every = 300\n"
      "unbalanced_force = 0.02\nstress_tolerance = 0.02\n"
      "[[stage]]\ntype = \"compress\"\ncapillary = true\nstress = \"contact\"\npressure = 10e3\n"
      "unbalanced_force = 0.02\nstress_tolerance = 0.02\ncheck_every = 300\n"
      "[[stage]]\ntype = \"load\"\nR = 1.0\nstrain_rate = 5.0\ntarget_strain = 1e-3\n";
  const fs::path whole = wet_temp_dir("whole"), split = wet_temp_dir("split");
  RunOptions opt;
  opt.progress = false;
  opt.threads = 1;
  opt.output_dir = whole;
  std::int64_t steps = 0;
  {
    Runner r(parse_scene(text, "restart"), opt);
    const std::int64_t start = r.simulation().step_count();
    ASSERT_TRUE(r.run());
    steps = r.simulation().step_count() - start;
    ASSERT_GT(steps, 1500);
    EXPECT_GT(r.simulation().capillarity().suction, 25e3);  // the schedule advanced
  }
  opt.output_dir = split;
  opt.stop_after_steps = steps / 2 + 7;  // in the wet part, between rows
  {
    Runner r(parse_scene(text, "restart"), opt);
    EXPECT_FALSE(r.run());
  }
  opt.stop_after_steps = -1;
  opt.restart_file = (split / "checkpoint.state").string();
  {
    Runner r(parse_scene(text, "restart"), opt);
    ASSERT_TRUE(r.run());
  }
  EXPECT_EQ(read_file(whole / "final.state"), read_file(split / "final.state"));
  const std::string series = read_file(whole / "series.csv");
  EXPECT_EQ(series, read_file(split / "series.csv"));
  // Wet columns are there, and nonzero once capillarity is on.
  const std::string header = series.substr(0, series.find('\n'));
  for (const char* col : {"suction", "n_bridges", "saturation", "water_volume", "scap11", "scap23",
                          "scap_lw11", "p_cap", "q_cap", "scont_eq5_11", "p_cont_eq5", "closure",
                          "closure_lw", "cap_identity", "sbish11", "p_bish", "q_bish"})
    EXPECT_NE(("," + header + ",").find(std::string(",") + col + ","), std::string::npos) << col;
  // Snapshots: 0 start, 1 end of the dry stage (no bridges), 2 and 3 wet.
  const std::string vtu = read_file(whole / "snapshots" / "bridges_00001.vtu");
  EXPECT_NE(vtu.find("NumberOfCells=\"0\""), std::string::npos) << "dry stage: no bridges";
  const std::string last = read_file(whole / "snapshots" / "bridges_00003.vtu");
  EXPECT_EQ(last.find("NumberOfCells=\"0\""), std::string::npos);
  EXPECT_NE(last.find("Name=\"volume\""), std::string::npos);
  fs::remove_all(whole);
  fs::remove_all(split);
}

}  // namespace
}  // namespace dem
