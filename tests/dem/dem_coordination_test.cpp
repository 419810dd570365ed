// coordination_within and coordination_with_bridges (dem/coordination.hpp): a lattice whose
// counts are known by construction, and the contacts of measure() on the small packing.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "dem/coordination.hpp"
#include "dem/measure.hpp"
#include "dem/protocol.hpp"

namespace dem {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

constexpr double kRadius = 10e-6;         // m
constexpr double kPairGap = 2e-3 * 2e-5;  // m, surface gap of lattice neighbours (2e-3 D)
constexpr double kWallGap = 5e-3 * 2e-5;  // m, surface gap of the outer spheres to the walls

/// A 4 x 4 x 4 simple cubic lattice of equal spheres, neighbours kPairGap apart, the walls
/// kWallGap from the outer layers: 3 x 16 x 3 = 144 lattice pairs and 6 x 16 = 96 wall pairs.
Simulation lattice() {
  Particles pa;
  const double spacing = 2.0 * kRadius + kPairGap;
  const double origin = kWallGap + kRadius;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k)
        pa.add({origin + i * spacing, origin + j * spacing, origin + k * spacing}, kRadius, 2e4);
  Box box;
  const double length = 2.0 * kWallGap + 3.0 * spacing + 2.0 * kRadius;
  for (int w = 0; w < 6; ++w) box.walls[w].position = (w % 2) ? length : 0.0;
  ContactLaw law;
  Numerics nu;
  nu.time_step = 0.1 * critical_time_step(pa, law);
  nu.verlet_skin = 1e-6;
  return Simulation(std::move(pa), box, law, nu);
}

struct LatticeCase {
  const char* name;
  double gap;  // m
  long long pairs, wall_pairs, rattlers;
  double z, z_walls;
};

class CoordinationOfALattice : public ::testing::TestWithParam<LatticeCase> {};

// Below the neighbours' gap nothing counts; between it and the walls' gap, the lattice bonds
// (corner spheres 3, edges 4, faces 5, inside 6: z = 288/64); beyond, every sphere has 6
// counting its walls.
TEST_P(CoordinationOfALattice, CountsThePairsCloserThanTheGap) {
  const LatticeCase& c = GetParam();
  const Simulation sim = lattice();
  const auto rows = coordination_within(sim, {c.gap});
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].gap, c.gap);
  EXPECT_EQ(rows[0].pairs, c.pairs);
  EXPECT_EQ(rows[0].wall_pairs, c.wall_pairs);
  EXPECT_EQ(rows[0].rattlers, c.rattlers);
  EXPECT_DOUBLE_EQ(rows[0].coordination, c.z);
  EXPECT_DOUBLE_EQ(rows[0].coordination_walls, c.z_walls);
}

INSTANTIATE_TEST_SUITE_P(
    Dem, CoordinationOfALattice,
    ::testing::Values(LatticeCase{"NoneAtZeroGap", 0.0, 0, 0, 64, 0.0, 0.0},
                      LatticeCase{"NoneBelowTheNeighbourGap", 0.5 * kPairGap, 0, 0, 64, 0.0, 0.0},
                      LatticeCase{"LatticeBondsOnly", 0.5 * (kPairGap + kWallGap), 144, 0, 0, 4.5,
                                  4.5},
                      LatticeCase{"BondsAndWalls", 2.0 * kWallGap, 144, 96, 0, 4.5, 6.0}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

TEST(Coordination, SeveralGapsInOneCallMatchOneCallEach) {
  const Simulation sim = lattice();
  const std::vector<double> gaps{2.0 * kWallGap, 0.0, 0.5 * (kPairGap + kWallGap)};
  const auto rows = coordination_within(sim, gaps);
  ASSERT_EQ(rows.size(), gaps.size());
  for (std::size_t k = 0; k < gaps.size(); ++k) {
    const auto one = coordination_within(sim, {gaps[k]});
    EXPECT_EQ(rows[k].pairs, one[0].pairs) << "gap " << gaps[k];
    EXPECT_EQ(rows[k].wall_pairs, one[0].wall_pairs) << "gap " << gaps[k];
  }
}

TEST(Coordination, AnOverlappingPairCountsAtZeroGap) {
  Particles pa;
  pa.add({20e-6, 20e-6, 20e-6}, kRadius, 2e4);
  pa.add({20e-6 + 2.0 * kRadius - 1e-8, 20e-6, 20e-6}, kRadius, 2e4);
  Box box;
  for (int w = 0; w < 6; ++w) box.walls[w].position = (w % 2) ? 60e-6 : 0.0;
  ContactLaw law;
  Numerics nu;
  nu.time_step = 0.1 * critical_time_step(pa, law);
  nu.verlet_skin = 1e-6;
  const Simulation sim(std::move(pa), box, law, nu);
  const auto rows = coordination_within(sim, {0.0});
  EXPECT_EQ(rows[0].pairs, 1);
  // Two spheres with one contact each are both rattlers (N_1): z_c of no active sphere is 0.
  EXPECT_EQ(rows[0].rattlers, 2);
  EXPECT_EQ(rows[0].coordination, 0.0);
}

TEST(Coordination, NegativeOrNonFiniteGapsAreRefused) {
  const Simulation sim = lattice();
  EXPECT_THAT(
      [&] {
        coordination_within(sim, {1e-8, -1e-9});
      },
      ThrowsMessage<std::invalid_argument>(HasSubstr("allowed [0, inf)")));
  EXPECT_THAT([&] { coordination_within(sim, {std::nan("")}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("gap = nan m")));
}

TEST(Coordination, MeanDiameterOfTwoSizes) {
  Particles pa;
  pa.add({0, 0, 0}, 10e-6, 2e4);
  pa.add({1e-4, 0, 0}, 12e-6, 2e4);
  EXPECT_DOUBLE_EQ(mean_diameter(pa), 22e-6);
}

// The small packing (dry, 250 spheres at 10 kPa): the pair states' contacts are measure()'s
// exactly; at zero gap the positions give the same contacts up to the pairs whose overlap
// changed sign in the last half step (the flags are those of the last force evaluation):
// at most 1 % of them in an equilibrated packing.
TEST(Coordination, ZeroGapAndBridgedPairsAreTheContactsOfAPacking) {
  const Simulation sim = load_state_file(std::filesystem::path(DEM_FIXTURE_DIR) / "prep.state");
  const Measurement m = measure(sim);
  const DetectionCoordination c = coordination_with_bridges(sim);
  EXPECT_EQ(c.pairs, m.contacts);
  EXPECT_EQ(c.wall_pairs, m.wall_contacts);
  EXPECT_DOUBLE_EQ(c.coordination, m.coordination);
  EXPECT_DOUBLE_EQ(c.coordination_walls, m.coordination_walls);
  const auto rows = coordination_within(sim, {0.0, 1e-2 * mean_diameter(sim.particles())});
  EXPECT_NEAR(static_cast<double>(rows[0].pairs), static_cast<double>(m.contacts),
              0.01 * static_cast<double>(m.contacts));
  EXPECT_NEAR(rows[0].coordination, m.coordination, 0.01 * m.coordination);
  EXPECT_NEAR(static_cast<double>(rows[0].wall_pairs), static_cast<double>(m.wall_contacts),
              0.01 * static_cast<double>(m.wall_contacts) + 1.0);
  // A detection distance only adds pairs.
  EXPECT_GT(rows[1].pairs, rows[0].pairs);
  EXPECT_GE(rows[1].coordination, rows[0].coordination);
}

}  // namespace
}  // namespace dem
