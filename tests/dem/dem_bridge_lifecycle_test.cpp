// The life cycle of capillary bridges (paper §3.1): a bridge forms at contact, persists after
// separation and breaks at rupture; it survives neighbour-list rebuilds when the interaction
// margin covers rupture; only bridged pairs are listed beyond contact reach; the start of a
// drying path bridges every pair within rupture.

#include <gtest/gtest.h>

#include <cstdint>
#include <utility>
#include <vector>

#include "dem/capillary.hpp"
#include "dem/capillary_measure.hpp"
#include "dem/measure.hpp"
#include "dem/simulation.hpp"
#include "test_util.hpp"
#include "wet_fixture.hpp"

namespace dem {
namespace {

namespace fs = std::filesystem;

using test::blow_apart;
using test::load_state;

class BridgeLifeCycle : public test::WetFixture {};

TEST_F(BridgeLifeCycle, BridgeFormsAtContactPersistsAfterSeparationBreaksAtRuptureAndReforms) {
  const double ra = 11.0e-6, rb = 12.0e-6, r1 = ra;
  const double uc = spec_.suction_at(0.0);
  double d_rupt = 0.0;
  ASSERT_EQ(setup_.table->rupture_gap(rb / ra, uc * r1 / spec_.surface_tension, d_rupt),
            tables::LookupStatus::kOk);
  Simulation sim = two_spheres(ra, rb, 0.5 * d_rupt * r1);
  auto at = [&](double d) {
    place(sim, d * r1);
    sim.step();
    return pair(sim);
  };
  // A pair without a bridge is listed only within contact reach (it cannot interact
  // otherwise), so "no bridge" may also be "not listed".
  auto bridged = [](const PairState* s) { return s != nullptr && s->has_bridge(); };
  // Within the rupture distance but never touched: no bridge.
  const PairState* s = at(0.5 * d_rupt);
  EXPECT_FALSE(bridged(s));
  EXPECT_EQ(sim.particles().force[0].x, 0.0);
  // Touching: it forms.
  s = at(-1e-3);
  EXPECT_TRUE(s->has_bridge());
  EXPECT_EQ(sim.capillary_counters().created, 1);
  // Pulled apart: it persists, attractive.
  s = at(0.5 * d_rupt);
  EXPECT_TRUE(s->has_bridge());
  EXPECT_FALSE(s->in_contact());
  EXPECT_GT(sim.particles().force[0].x, 0.0);
  s = at(d_rupt * (1.0 - 1e-6));
  EXPECT_TRUE(s->has_bridge());
  // Beyond rupture: it breaks.
  s = at(d_rupt * (1.0 + 1e-6));
  EXPECT_FALSE(s->has_bridge());
  EXPECT_EQ(sim.capillary_counters().ruptured, 1);
  EXPECT_EQ(sim.particles().force[0].x, 0.0);
  // Back within the rupture distance: still dry until the next contact.
  s = at(0.5 * d_rupt);
  EXPECT_FALSE(bridged(s));
  EXPECT_EQ(sim.particles().force[0].x, 0.0);
  s = at(0.0);  // D = 0 counts as touching
  EXPECT_TRUE(s->has_bridge());
  EXPECT_EQ(sim.capillary_counters().created, 2);
  EXPECT_EQ(sim.capillary_counters().lost_on_rebuild, 0);
}

TEST_F(BridgeLifeCycle, BridgeSurvivesListRebuildsOnlyWhenTheMarginCoversRupture) {
  const double ra = 11.0e-6, rb = 12.0e-6;
  double d_rupt = 0.0;
  ASSERT_EQ(setup_.table->rupture_gap(rb / ra, spec_.suction_at(0.0) * ra / spec_.surface_tension,
                                      d_rupt),
            tables::LookupStatus::kOk);
  for (const bool covered : {true, false}) {
    SCOPED_TRACE(covered ? "margin covers rupture" : "no margin");
    Simulation sim = two_spheres(ra, rb, -1e-3 * ra);
    if (!covered) {
      Numerics nu = sim.numerics();
      nu.interaction_margin = 0.0;
      sim.configure(sim.law(), nu);
    }
    sim.step();
    ASSERT_TRUE(pair(sim)->has_bridge());
    place(sim, 0.8 * d_rupt * ra);  // forces a rebuild at the next step
    sim.step();
    if (covered) {
      ASSERT_NE(pair(sim), nullptr);
      EXPECT_TRUE(pair(sim)->has_bridge());
      EXPECT_EQ(sim.capillary_counters().lost_on_rebuild, 0);
    } else {
      // The control: without the margin the separated pair leaves the list with its bridge.
      EXPECT_EQ(pair(sim), nullptr);
      EXPECT_EQ(sim.capillary_counters().lost_on_rebuild, 1);
    }
  }
}

// The interaction margin is for bridges: a pair without one is listed only within contact reach
// (the skin), so the wet list is about as long as the dry one; with a bridge it stays listed up
// to rupture; create_bridges_within_rupture() lists (and bridges) every pair within the margin.
TEST_F(BridgeLifeCycle, OnlyBridgedPairsAreListedBeyondContactReach) {
  const double ra = 11.0e-6, rb = 12.0e-6;
  double d_rupt = 0.0;
  ASSERT_EQ(setup_.table->rupture_gap(rb / ra, spec_.suction_at(0.0) / spec_.surface_tension * ra,
                                      d_rupt),
            tables::LookupStatus::kOk);
  ASSERT_GT(0.5 * d_rupt, 2.0 * 0.02);  // well beyond the skin of two_spheres()
  Simulation sim = two_spheres(ra, rb, 0.5 * d_rupt * ra);
  sim.step();
  EXPECT_EQ(pair(sim), nullptr);  // within the margin, no bridge: not listed
  place(sim, -1e-3 * ra);
  sim.step();
  ASSERT_NE(pair(sim), nullptr);
  EXPECT_TRUE(pair(sim)->has_bridge());
  place(sim, 0.5 * d_rupt * ra);
  sim.step();
  ASSERT_NE(pair(sim), nullptr);  // with its bridge: listed
  EXPECT_TRUE(pair(sim)->has_bridge());

  Simulation fresh = two_spheres(ra, rb, 0.5 * d_rupt * ra);
  EXPECT_EQ(fresh.create_bridges_within_rupture(), 1);
  fresh.step();
  ASSERT_NE(pair(fresh), nullptr);
  EXPECT_TRUE(pair(fresh)->has_bridge());
}

TEST_F(BridgeLifeCycle, BridgesSurviveListRebuildsAndTheMotionDoesNotDependOnTheSkin) {
  // A tiny skin rebuilds the list every few steps, a large one rarely: a bridge lost (or a
  // state mixed up) on a rebuild would change the motion.
  Simulation small = wet_packing(), large = wet_packing();
  const double d_min = 2.0 * r_min_;
  for (auto [sim, skin] : {std::pair{&small, 0.002 * d_min}, std::pair{&large, 0.3 * d_min}}) {
    Numerics nu = sim->numerics();
    nu.verlet_skin = skin;
    nu.threads = 1;
    sim->configure(sim->law(), nu);
    blow_apart(*sim);
    sim->reset_timings();
    sim->run(300);
  }
  EXPECT_GT(small.timings().rebuilds, 5 * large.timings().rebuilds);
  EXPECT_GT(small.timings().rebuilds, 50);
  EXPECT_TRUE(test::same_motion(small, large));
  for (const Simulation* s : {&small, &large}) {
    EXPECT_EQ(s->capillary_counters().lost_on_rebuild, 0);
    EXPECT_EQ(s->capillary_counters().lookup_errors, 0);
    EXPECT_GT(s->capillary_counters().ruptured, 100);  // the motion did break bridges ...
    EXPECT_GT(s->capillary_counters().created, 100);   // ... and form new ones
  }
  std::vector<BridgeSample> b = collect_bridges(small);
  EXPECT_EQ(evaluate_with_table(*setup_.table, b), 0u);
  const CapillaryMeasurement m = measure_capillary(small, measure(small), b);
  EXPECT_GT(m.separated_bridges, 50);
}

TEST_F(BridgeLifeCycle, WithinRuptureCreatesBridgesAtSeparatedPairsThatSurviveTheFirstStep) {
  Simulation sim = load_state(dry_state_);
  Numerics nu = sim.numerics();
  nu.threads = 1;
  nu.interaction_margin = 1.05 * setup_.rupture_distance_max;
  sim.configure(sim.law(), nu);
  sim.set_capillarity(setup_.table, spec_.surface_tension, spec_.suction_at(0.0));
  const long long contacts = measure(sim).contacts;
  const std::int64_t created = sim.create_bridges_within_rupture();
  EXPECT_GT(created, contacts);
  sim.step();
  EXPECT_EQ(sim.capillary_counters().ruptured, 0);
  std::vector<BridgeSample> b = collect_bridges(sim);
  EXPECT_EQ(static_cast<std::int64_t>(b.size()), created);
  const CapillaryMeasurement c = measure_capillary(sim, measure(sim), b);
  EXPECT_GT(c.separated_bridges, 0);
}

}  // namespace
}  // namespace dem
