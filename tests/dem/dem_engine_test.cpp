// Engine-level checks: conservation laws, time step, neighbour-list invariance, determinism
// and bit-identical save/restore.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <numeric>
#include <random>
#include <sstream>

#include "dem/generate.hpp"
#include "dem/measure.hpp"
#include "dem/simulation.hpp"
#include "test_util.hpp"

namespace dem {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// Potential energy of the normal springs (J): the shear springs are off (frictionless).
double normal_spring_energy(const Simulation& sim) {
  const auto& in = sim.interactions();
  const auto& pa = sim.particles();
  double e = 0.0;
  for (std::size_t k = 0; k < in.state.size(); ++k)
    if (in.state[k].in_contact())
      e += 0.5 * in.state[k].normal_force * in.state[k].normal_force /
           sim.law().normal_stiffness(pa.radius[in.first[k]] + pa.radius[in.second[k]]);
  for (std::size_t k = 0; k < in.wall_state.size(); ++k)
    if (in.wall_state[k].in_contact())
      e += 0.5 * in.wall_state[k].normal_force * in.wall_state[k].normal_force /
           sim.law().normal_stiffness(2.0 * pa.radius[in.wall_particle[k]]);
  return e;
}

// Kinetic energy at integer time from the two half-step velocities around it.
double kinetic_energy_between(const Particles& before, const Particles& after) {
  double e = 0.0;
  for (std::size_t p = 0; p < after.size(); ++p) {
    const Vec3 v = 0.5 * (before.velocity[p] + after.velocity[p]);
    const Vec3 w = 0.5 * (before.angular_velocity[p] + after.angular_velocity[p]);
    e += 0.5 * after.mass[p] * norm2(v) + 0.5 * after.inertia[p] * norm2(w);
  }
  return e;
}

TEST(Engine, CriticalTimeStepFromSmallestMassAndStiffestPair) {
  Particles pa;
  pa.add({}, 10.5e-6, 20000.0);
  pa.add({1e-4, 0, 0}, 12.5e-6, 20000.0);
  const ContactLaw law;
  const double m_min = 20000.0 * 4.0 / 3.0 * std::numbers::pi * std::pow(10.5e-6, 3);
  EXPECT_NEAR(critical_time_step(pa, law), std::sqrt(m_min / (10e6 * 25e-6)), 1e-20);
}

TEST(Engine, HeadOnElasticCollisionConservesEnergy) {
  // Without damping the linear spring is perfectly elastic: restitution 1.
  Particles pa;
  const double r = 11e-6;
  pa.add({5e-5, 5e-5, 5e-5}, r, 20000.0);
  pa.add({5e-5 + 2.2 * r, 5e-5, 5e-5}, r, 20000.0);
  pa.velocity[0] = {0.1, 0, 0};
  pa.velocity[1] = {-0.1, 0, 0};
  Box box;
  for (int w = 0; w < 6; ++w) box.walls[w].position = (w % 2) ? 1e-3 : -1e-3;
  ContactLaw law;
  Numerics nu;
  nu.damping = 0.0;
  nu.time_step = 0.05 * critical_time_step(pa, law);
  nu.verlet_skin = 2e-6;
  Simulation sim(std::move(pa), box, law, nu);
  // Closing the 2.2 um gap takes ~370 steps, the contact pi sqrt(m/(2k)) ~ 44 steps.
  sim.run(3000);
  ASSERT_GT(sim.timings().rebuilds, 1);
  EXPECT_NEAR(sim.particles().velocity[0].x, -0.1, 1e-3 * 0.1);
  EXPECT_NEAR(sim.particles().velocity[1].x, 0.1, 1e-3 * 0.1);
  for (const auto& st : sim.interactions().state) EXPECT_FALSE(st.in_contact());
}

// Eq. 12 both ways on a chain wall-A-B-C-wall plus a free sphere D: sphere contacts only,
// A and C have one contact (rattlers of N_1) and D none (N_0): z = (2·2 - 2) / 1 = 2. Counting
// each sphere's wall contacts (Yade), A, B and C have two each: z = (2·2 + 2) / 3, and with
// A's wall contact lost z = (2·2 + 1 - 1) / 2.
TEST(Engine, CoordinationWithAndWithoutWallContacts) {
  Particles pa;
  const double r = 10e-6, dip = 0.01 * r;
  const double y = 50e-6;
  pa.add({r - dip, y, y}, r, 20000.0);
  pa.add({3 * r - 3 * dip, y, y}, r, 20000.0);
  pa.add({5 * r - 5 * dip, y, y}, r, 20000.0);
  pa.add({3 * r, 3 * y / 2, y}, r, 20000.0);
  Box box;
  for (int w = 0; w < 6; ++w) box.walls[w].position = (w % 2) ? 2 * y : 0.0;
  box.walls[1].position = 6 * r - 6 * dip;
  ContactLaw law;
  Numerics nu;
  nu.time_step = 0.05 * critical_time_step(pa, law);
  nu.verlet_skin = 1e-6;
  Simulation sim(std::move(pa), box, law, nu);
  sim.step();
  const Measurement m = measure(sim);
  ASSERT_EQ(m.contacts, 2);
  ASSERT_EQ(m.wall_contacts, 2);
  EXPECT_EQ(m.rattlers, 3);
  EXPECT_DOUBLE_EQ(m.coordination, 2.0);
  EXPECT_DOUBLE_EQ(m.coordination_walls, 2.0);
  sim.mutable_box().walls[0].position = -0.1 * r;  // A leaves wall 0
  sim.step();
  const Measurement m2 = measure(sim);
  ASSERT_EQ(m2.wall_contacts, 1);
  ASSERT_EQ(m2.contacts, 2);
  EXPECT_DOUBLE_EQ(m2.coordination_walls, 2.0);
  EXPECT_EQ(m2.coordination, 2.0);
}

TEST(Engine, EnergyIsConservedWithoutDampingAndFriction) {
  Simulation sim = test::random_gas(300, 0.2, 0.0, 0.0, 0.05, 0.1);
  Particles before = sim.particles();
  sim.step();
  const double e0 = kinetic_energy_between(before, sim.particles()) + normal_spring_energy(sim);
  double max_dev = 0.0;
  int collisions_seen = 0;
  for (int k = 0; k < 20000; ++k) {
    before = sim.particles();
    sim.step();
    const double pe = normal_spring_energy(sim);
    if (pe > 0.0) ++collisions_seen;
    const double e = kinetic_energy_between(before, sim.particles()) + pe;
    max_dev = std::max(max_dev, std::abs(e - e0) / e0);
  }
  ASSERT_GT(collisions_seen, 1000);  // the gas really collides (incl. walls)
  // Leapfrog keeps the energy error bounded at O((ω dt)^2); at dt = 0.05 of the critical step
  // the observed worst case is a few 1e-4.
  EXPECT_LT(max_dev, 2e-3);
}

TEST(Engine, DampingDissipatesEnergy) {
  Simulation sim = test::random_gas(300, 0.2, 0.5, 0.3, 0.3, 0.1);
  const double e0 = measure(sim).kinetic_energy;
  sim.run(20000);
  EXPECT_LT(measure(sim).kinetic_energy, 0.5 * e0);
}

TEST(Engine, LinearAndAngularMomentumAreConservedWithFriction) {
  // Free spheres far from the walls, frictional and spinning, no damping.
  Simulation sim = test::random_gas(200, 0.2, 0.5, 0.0, 0.2, 0.1, 11, 0.2);
  Box& box = sim.mutable_box();
  for (int w = 0; w < 6; ++w) box.walls[w].position += Box::side_of(w) * 1.0;  // 1 m away
  auto momenta = [&](Vec3& lin, Vec3& ang) {
    const auto& pa = sim.particles();
    lin = ang = Vec3{};
    for (std::size_t p = 0; p < pa.size(); ++p) {
      lin += pa.mass[p] * pa.velocity[p];
      // Leapfrog: x(t) x v(t - dt/2) is exactly invariant under pair forces.
      ang += pa.mass[p] *
                 cross(pa.position[p] - pa.velocity[p] * sim.numerics().time_step, pa.velocity[p]) +
             pa.inertia[p] * pa.angular_velocity[p];
    }
  };
  Vec3 l0, a0;
  momenta(l0, a0);
  double scale_l = 0.0, scale_a = 0.0;
  for (std::size_t p = 0; p < sim.particles().size(); ++p) {
    scale_l += sim.particles().mass[p] * norm(sim.particles().velocity[p]);
    scale_a += sim.particles().inertia[p] * norm(sim.particles().angular_velocity[p]);
  }
  long long contacts = 0;
  for (int k = 0; k < 5000; ++k) {
    sim.step();
    for (const auto& s : sim.interactions().state) contacts += s.in_contact();
  }
  ASSERT_GT(contacts, 1000);
  Vec3 l1, a1;
  momenta(l1, a1);
  EXPECT_LT(norm(l1 - l0), 1e-12 * scale_l);
  EXPECT_LT(norm(a1 - a0), 1e-10 * scale_a);
}

// The list only has to contain every contact; its size and rebuild times must not change a
// single bit (extra pairs add exact zeros, sums run in a fixed per-particle order). This also
// checks that contact history survives rebuilds.
TEST(Engine, ResultsDoNotDependOnVerletSkin) {
  Simulation thin = test::random_gas(400, 0.2, 0.5, 0.05, 0.3, 0.02);
  Simulation thick = test::random_gas(400, 0.2, 0.5, 0.05, 0.3, 0.5);
  thin.run(6000);
  thick.run(6000);
  ASSERT_GT(thin.timings().rebuilds, 5 * thick.timings().rebuilds);
  EXPECT_TRUE(test::same_motion(thin, thick));
}

class Determinism : public ::testing::TestWithParam<int> {};

TEST_P(Determinism, SameSeedSameThreadsGivesIdenticalState) {
  const int threads = GetParam();
  Simulation a = test::random_gas(500, 0.2, 0.5, 0.05, 0.3, 0.1, 3);
  Simulation b = test::random_gas(500, 0.2, 0.5, 0.05, 0.3, 0.1, 3);
  Simulation c = test::random_gas(500, 0.2, 0.5, 0.05, 0.3, 0.1, 4);
  a.set_threads(threads);
  b.set_threads(threads);
  c.set_threads(threads);
  a.run(1000);
  b.run(1000);
  c.run(1000);
  EXPECT_EQ(test::state_bytes(a), test::state_bytes(b));
  EXPECT_FALSE(test::same_motion(a, c));  // a different seed does give a different run
}

INSTANTIATE_TEST_SUITE_P(Threads, Determinism, ::testing::Values(1, 2));

TEST(Engine, OneAndTwoThreadsGiveIdenticalResults) {
  Simulation a = test::random_gas(500, 0.2, 0.5, 0.05, 0.3, 0.1, 5);
  Simulation b = test::random_gas(500, 0.2, 0.5, 0.05, 0.3, 0.1, 5);
  a.set_threads(1);
  b.set_threads(2);
  a.run(1000);
  b.run(1000);
  EXPECT_TRUE(test::same_motion(a, b));
}

// The particle passes of every lane width the CPU runs (2 contacts per instruction with SSE2, 4
// with AVX2, 8 with AVX-512F, chosen at run time) give the same bits: states, histories and
// walls, on 1 and 2 threads, with contacts forming, sliding and opening under servo walls.
TEST(Engine, EveryLaneWidthGivesIdenticalResults) {
  auto compressed = [](int lanes, int threads) {
    Simulation sim = test::random_gas(500, 0.3, 0.5, 0.05, 0.3, 0.1, 5);
    sim.set_lane_limit(lanes);
    sim.set_threads(threads);
    for (Wall& wl : sim.mutable_box().walls) {
      wl.mode = WallMode::kStress;
      wl.target_stress = 50e3;
      wl.max_speed = 0.5;
    }
    return sim;
  };
  Simulation probe = compressed(8, 1);
  const int widest = probe.lane_width();
  probe.set_lane_limit(2);
  const int narrowest = probe.lane_width();
  if (widest == narrowest) GTEST_SKIP() << "one pass only (" << widest << " lanes)";
  for (int threads : {1, 2}) {
    Simulation reference = compressed(narrowest, threads);
    std::size_t contacts = 0, sliding = 0;
    for (int k = 0; k < 10; ++k) {
      reference.run(100);
      for (const PairState& st : reference.interactions().state) {
        contacts += st.in_contact();
        sliding += st.in_contact() && norm(st.shear_force) >=
                                          (1.0 - 1e-9) * reference.law().friction * st.normal_force;
      }
    }
    EXPECT_GT(contacts, 1000u);
    EXPECT_GT(sliding, 10u);
    for (int lanes = 2 * narrowest; lanes <= widest; lanes *= 2) {
      Simulation sim = compressed(lanes, threads);
      ASSERT_EQ(sim.lane_width(), lanes);
      for (int k = 0; k < 10; ++k) sim.run(100);  // the reference's call pattern
      EXPECT_EQ(test::state_bytes(sim), test::state_bytes(reference))
          << lanes << " lanes against " << narrowest << ", " << threads << " threads";
    }
  }
}

// Pairs across two threads' particle ranges are computed before the sweep, shared evenly by
// the threads (dry: the touching ones in the lane kernel): a packing compressed by servo walls,
// with many touching pairs at every range boundary, gives the bits of one thread on 2 and 3.
class ThreadCount : public ::testing::TestWithParam<int> {};

TEST_P(ThreadCount, CompressedPackingGivesTheBitsOfOneThread) {
  // With fewer threads than planned the engine runs on one (same bits): nothing to compare.
  if (omp_get_thread_limit() < GetParam() || omp_get_dynamic())
    GTEST_SKIP() << "OpenMP may give fewer than " << GetParam() << " threads";
  auto compressed = [](int threads) {
    Simulation sim = test::random_gas(500, 0.3, 0.5, 0.05, 0.3, 0.1, 5);
    sim.set_threads(threads);
    for (Wall& wl : sim.mutable_box().walls) {
      wl.mode = WallMode::kStress;
      wl.target_stress = 50e3;
      wl.max_speed = 0.5;
    }
    sim.run(1000);
    sim.set_threads(1);  // the state file records the thread count setting
    return sim;
  };
  const Simulation one = compressed(1);
  std::size_t contacts = 0;
  for (const PairState& st : one.interactions().state) contacts += st.in_contact();
  ASSERT_GT(contacts, 1000u);
  Simulation probe = test::random_gas(500, 0.3, 0.5, 0.05, 0.3, 0.1, 5);
  probe.set_threads(GetParam());
  ASSERT_EQ(probe.team_size(), GetParam());
  EXPECT_TRUE(test::state_bytes(compressed(GetParam())) == test::state_bytes(one));
}

INSTANTIATE_TEST_SUITE_P(Engine, ThreadCount, ::testing::Values(2, 3),
                         [](const ::testing::TestParamInfo<int>& param_info) {
                           return std::to_string(param_info.param) + "Threads";
                         });

TEST(Engine, LaneLimitIsTwoFourOrEight) {
  Simulation sim = test::random_gas(20, 0.2, 0.5, 0.05, 0.3, 0.1);
  EXPECT_THROW(sim.set_lane_limit(3), std::invalid_argument);
  EXPECT_THROW(sim.set_lane_limit(16), std::invalid_argument);
  sim.set_lane_limit(2);
#if defined(__AVX__)
  EXPECT_EQ(sim.lane_width(), 4);  // a build for an AVX CPU has no 2-lane pass
#else
  EXPECT_EQ(sim.lane_width(), 2);
#endif
}

// threads = 0 uses the OpenMP default, but one thread per 2,500 particles at most: a second
// thread gains nothing below that (measured) and waits at every step's barriers.
TEST(Engine, AutomaticThreadCountFollowsTheParticleCount) {
  Simulation small = test::random_gas(500, 0.2, 0.5, 0.05, 0.3, 0.1, 5);
  EXPECT_EQ(small.team_size(), 1);
  Simulation large = test::random_gas(5000, 0.2, 0.5, 0.05, 0.3, 0.1, 5);
  EXPECT_EQ(large.team_size(), std::min(omp_get_max_threads(), 2));
  large.set_threads(3);
  EXPECT_EQ(large.team_size(), 3);
}

TEST(Engine, RestoredStateContinuesBitIdentically) {
  Simulation whole = test::random_gas(400, 0.2, 0.5, 0.05, 0.3, 0.1, 9);
  Simulation first = test::random_gas(400, 0.2, 0.5, 0.05, 0.3, 0.1, 9);
  whole.run(4000);
  first.run(2500);
  std::stringstream buffer;
  first.save(buffer);
  Simulation resumed = Simulation::load(buffer);
  resumed.run(1500);
  EXPECT_EQ(resumed.step_count(), whole.step_count());
  EXPECT_EQ(test::state_bytes(resumed), test::state_bytes(whole));
}

// A sheared, servo-compressed packing renumbered at random runs on as the same system: every
// sphere follows its unrenumbered twin (only the summation order differs, so the two drift
// apart by rounding alone), and the inverse renumbering restores the state byte for byte.
TEST(Engine, ReorderedParticlesRunAsTheSameSystem) {
  Simulation a = test::random_gas(500, 0.3, 0.5, 0.05, 0.3, 0.1, 5);
  for (Wall& wl : a.mutable_box().walls) {
    wl.mode = WallMode::kStress;
    wl.target_stress = 50e3;
    wl.max_speed = 0.5;
  }
  a.run(1500);
  std::size_t contacts = 0, walls = 0;
  for (const PairState& st : a.interactions().state) contacts += st.in_contact();
  for (const PairState& st : a.interactions().wall_state) walls += st.in_contact();
  ASSERT_GT(contacts, 500u);
  ASSERT_GT(walls, 20u);

  const std::size_t n = a.particles().size();
  std::vector<std::uint32_t> order(n), inverse(n);
  std::iota(order.begin(), order.end(), 0u);
  std::shuffle(order.begin(), order.end(), std::mt19937_64(3));
  for (std::size_t k = 0; k < n; ++k) inverse[order[k]] = static_cast<std::uint32_t>(k);
  Simulation b = a;
  b.reorder_particles(order);
  EXPECT_EQ(test::renumbering_difference(a, b, order), "");
  Simulation back = b;
  back.reorder_particles(inverse);
  EXPECT_EQ(test::state_bytes(back), test::state_bytes(a));

  const std::vector<Vec3> x0 = a.particles().position;
  // The Verlet references moved with the spheres: the lists are rebuilt at the same steps (with
  // stale ones, at the second step already).
  for (int k = 0; k < 300; ++k) {
    a.step();
    b.step();
    ASSERT_EQ(b.timings().rebuilds, a.timings().rebuilds) << "step " << k;
  }
  double moved = 0.0, apart = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t p = order[k];
    moved = std::max(moved, norm(a.particles().position[p] - x0[p]));
    apart = std::max(apart, norm(b.particles().position[k] - a.particles().position[p]));
  }
  ASSERT_GT(moved, 1e-3 * a.particles().radius[0]);
  // Rounding differences after 300 steps stay tiny against the motion (measured 2e-11); a pair
  // history not mirrored when its spheres swap ranks moves them by about the motion itself.
  EXPECT_LT(apart, 1e-9 * moved);
  EXPECT_NEAR(b.box().walls[1].position, a.box().walls[1].position, 1e-9 * moved);
}

TEST(Engine, ReorderRejectsWhatIsNotAPermutation) {
  Simulation sim = test::random_gas(20, 0.2, 0.5, 0.05, 0.3, 0.1);
  std::vector<std::uint32_t> order(20);
  std::iota(order.begin(), order.end(), 0u);
  order[3] = 4;  // 4 twice, 3 missing
  EXPECT_THROW(sim.reorder_particles(order), std::invalid_argument);
  order[3] = 20;  // out of range
  EXPECT_THROW(sim.reorder_particles(order), std::invalid_argument);
  order.pop_back();
  EXPECT_THROW(sim.reorder_particles(order), std::invalid_argument);
}

// Slabs of kLocalityTileCells cells along x, one after the other, each in (z, y, x) cell order.
TEST(Locality, OrdersSlabsThenLayersThenRowsThenCells) {
  const double cell = 2.0;
  auto at = [&](int cx, int cy, int cz) {
    return Vec3{(cx + 0.5) * cell, (cy + 0.5) * cell, (cz + 0.5) * cell};
  };
  const int t = kLocalityTileCells;
  const std::vector<Vec3> position = {
      at(t, 0, 0),      // 0: second slab
      at(0, 0, 1),      // 1: first slab, layer 1
      at(t - 1, 0, 0),  // 2: first slab, layer 0, row 0, last cell
      at(0, 1, 0),      // 3: first slab, layer 0, row 1
      at(0, 0, 0),      // 4: first slab, layer 0, row 0, first cell
      at(0, 0, 0),      // 5: same cell as 4, after it (stable)
  };
  const std::vector<std::uint32_t> expected = {4, 5, 2, 3, 1, 0};
  EXPECT_EQ(locality_order(position, cell), expected);
  EXPECT_THROW(locality_order(position, 0.0), std::invalid_argument);
}

TEST(Engine, LoadRejectsForeignData) {
  std::stringstream junk("definitely not a state file");
  EXPECT_THROW(Simulation::load(junk), std::runtime_error);
  Simulation sim = test::random_gas(20, 0.2, 0.5, 0.05, 0.3, 0.1);
  std::string bytes = test::state_bytes(sim);
  std::stringstream truncated(bytes.substr(0, bytes.size() / 2));
  EXPECT_THROW(Simulation::load(truncated), std::runtime_error);
}

// The capillary event counters (six int64 before the checksum) are checked on load: a file
// whose counts are negative, with a valid checksum, is refused.
TEST(Engine, StateFileCountersAreChecked) {
  Simulation sim = test::random_gas(20, 0.2, 0.5, 0.05, 0.3, 0.1);
  std::string negative = test::state_bytes(sim);
  const std::int64_t minus_one = -1;
  std::memcpy(negative.data() + negative.size() - sizeof(std::uint64_t) - sizeof minus_one,
              &minus_one, sizeof minus_one);
  std::stringstream bad(test::reseal(negative));
  EXPECT_THAT([&] { (void)Simulation::load(bad); },
              ThrowsMessage<std::runtime_error>(HasSubstr("negative capillary event counts")));
}

// Structurally valid state files whose values would break a run: each must be refused on load
// with a message naming what is wrong.
struct BadStateCase {
  const char* name;
  const char* message;                // expected in the error
  void (*corrupt)(Particles&, Box&);  // applied before saving
  bool trailing_junk = false;
};

class BadState : public ::testing::TestWithParam<BadStateCase> {};

TEST_P(BadState, IsRefusedOnLoad) {
  const BadStateCase& c = GetParam();
  Simulation sim = test::random_gas(20, 0.2, 0.5, 0.05, 0.3, 0.1);
  c.corrupt(sim.mutable_particles(), sim.mutable_box());
  std::string bytes = test::state_bytes(sim);
  if (c.trailing_junk) bytes += "junk";
  std::stringstream in(bytes);
  EXPECT_THAT([&] { (void)Simulation::load(in); },
              ThrowsMessage<std::runtime_error>(HasSubstr(c.message)));
}

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
INSTANTIATE_TEST_SUITE_P(
    Engine, BadState,
    ::testing::Values(
        BadStateCase{"NanPosition", "sphere 3: a non-finite position",
                     [](Particles& p, Box&) { p.position[3].y = kNan; }},
        BadStateCase{
            "InfiniteVelocity", "sphere 0: a non-finite position",
            [](Particles& p, Box&) { p.velocity[0].x = std::numeric_limits<double>::infinity(); }},
        BadStateCase{"ZeroRadius", "sphere 5: radius not > 0",
                     [](Particles& p, Box&) { p.radius[5] = 0.0; }},
        BadStateCase{"NegativeRadius", "sphere 5: radius not > 0",
                     [](Particles& p, Box&) { p.radius[5] = -1e-3; }},
        BadStateCase{"NanRadius", "sphere 2: radius not > 0",
                     [](Particles& p, Box&) { p.radius[2] = kNan; }},
        BadStateCase{"ZeroMass", "sphere 1: mass or inertia",
                     [](Particles& p, Box&) { p.mass[1] = 0.0; }},
        BadStateCase{"SphereOutsideTheBox", "sphere 4 outside the box",
                     [](Particles& p, Box& b) { p.position[4].z = b.walls[5].position + 1.0; }},
        BadStateCase{
            "CrossedWalls", "walls of axis 1 crossed",
            [](Particles&, Box& b) { std::swap(b.walls[2].position, b.walls[3].position); }},
        BadStateCase{"SpheresLargerThanTheBox", "exceeds the box volume",
                     [](Particles& p, Box&) { p.radius[0] = 100.0; }},
        BadStateCase{"TrailingData", "checksum mismatch", [](Particles&, Box&) {}, true}),
    [](const ::testing::TestParamInfo<BadStateCase>& param_info) { return param_info.param.name; });

}  // namespace
}  // namespace dem
