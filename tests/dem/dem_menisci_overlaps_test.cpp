// Overlapping wetted caps on a grain (menisci_overlaps.hpp), on hand-built bridge samples:
// the criterion angle(n_a, n_b) < δ_a + δ_b at its threshold, the filling angle each sphere
// takes, and the three counts.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "dem/menisci_overlaps.hpp"

namespace dem {
namespace {

using ::testing::ElementsAre;

// A bridge from sphere `first` to sphere `second` along the unit direction at `angle` (rad)
// from x in the xy plane, with filling angles δ1 (smaller sphere) and δ2 (larger).
BridgeSample bridge(std::uint32_t first, std::uint32_t second, double angle, double delta1,
                    double delta2, bool first_is_smaller = true) {
  BridgeSample b;
  b.first = first;
  b.second = second;
  b.first_is_smaller = first_is_smaller;
  b.direction = {std::cos(angle), std::sin(angle), 0.0};
  b.q.delta1 = delta1;
  b.q.delta2 = delta2;
  b.ok = true;
  return b;
}

struct ThresholdCase {
  std::string name;
  double delta_a, delta_b;  // rad, the two caps on the middle sphere
  double relative_angle;    // angle between the bridges / (δ_a + δ_b)
  long long expected;       // overlapping cap pairs
};

class CapsOnTheMiddleSphere : public ::testing::TestWithParam<ThresholdCase> {};

// Sphere 0 in the middle, equal radii (δ1 = δ2 per bridge), partners 1 and 2 at an angle just
// below or just above δ_a + δ_b.
TEST_P(CapsOnTheMiddleSphere, OverlapExactlyBelowTheSumOfTheFillingAngles) {
  const ThresholdCase& c = GetParam();
  const double angle = c.relative_angle * (c.delta_a + c.delta_b);
  const std::vector<BridgeSample> b = {bridge(0, 1, 0.0, c.delta_a, c.delta_a),
                                       bridge(0, 2, angle, c.delta_b, c.delta_b)};
  const MenisciOverlaps o = find_menisci_overlaps(3, b);
  EXPECT_EQ(o.cap_pairs, c.expected);
  EXPECT_EQ(o.spheres, c.expected);
  EXPECT_EQ(o.bridges, 2 * c.expected);
  EXPECT_THAT(o.per_bridge, ElementsAre(c.expected, c.expected));
}

INSTANTIATE_TEST_SUITE_P(
    Threshold, CapsOnTheMiddleSphere,
    ::testing::Values(ThresholdCase{"EqualCapsJustBelow", 0.5, 0.5, 1.0 - 1e-9, 1},
                      ThresholdCase{"EqualCapsJustAbove", 0.5, 0.5, 1.0 + 1e-9, 0},
                      ThresholdCase{"UnequalCapsJustBelow", 0.2, 0.55, 1.0 - 1e-9, 1},
                      ThresholdCase{"UnequalCapsJustAbove", 0.2, 0.55, 1.0 + 1e-9, 0},
                      ThresholdCase{"PaperLikeCapsJustBelow", 0.52, 0.55, 1.0 - 1e-9, 1},
                      ThresholdCase{"PaperLikeCapsJustAbove", 0.52, 0.55, 1.0 + 1e-9, 0},
                      ThresholdCase{"CapsWideEnoughToMeetAntipodally", 1.6, 1.6,
                                    std::numbers::pi / 3.2, 1}),
    [](const ::testing::TestParamInfo<ThresholdCase>& c) { return c.param.name; });

// With unequal radii the middle sphere's cap is δ2 when it is the larger sphere, δ1 when it is
// the smaller: δ1 = 0.6, δ2 = 0.3 at an angle of 0.65 rad meet only on the smaller sphere.
TEST(CapsOnTheMiddleSphere, TakeTheFillingAngleOfTheirOwnSphere) {
  const double angle = 0.65;
  // Middle sphere 0 larger than both partners: caps δ2 + δ2 = 0.6 < 0.65, no overlap.
  const std::vector<BridgeSample> larger = {bridge(0, 1, 0.0, 0.6, 0.3, false),
                                            bridge(0, 2, angle, 0.6, 0.3, false)};
  EXPECT_EQ(find_menisci_overlaps(3, larger).cap_pairs, 0);
  // The same, with the middle sphere listed second (the direction points to it).
  const std::vector<BridgeSample> larger_second = {
      bridge(1, 0, std::numbers::pi, 0.6, 0.3), bridge(2, 0, angle + std::numbers::pi, 0.6, 0.3)};
  EXPECT_EQ(find_menisci_overlaps(3, larger_second).cap_pairs, 0);
  // Middle sphere smaller than both: δ1 + δ1 = 1.2 > 0.65, overlap.
  const std::vector<BridgeSample> smaller = {bridge(0, 1, 0.0, 0.6, 0.3, true),
                                             bridge(0, 2, angle, 0.6, 0.3, true)};
  EXPECT_EQ(find_menisci_overlaps(3, smaller).cap_pairs, 1);
}

// Four bridges on sphere 0 at 0, 0.5, 1.0 and 2.5 rad with caps of 0.3: the first three form
// two overlapping pairs (0-0.5, 0.5-1.0; 0-1.0 is 1.0 > 0.6 apart); a fifth bridge elsewhere
// (spheres 5-6) meets nothing.
TEST(MenisciOverlaps, CountPairsSpheresAndBridgesSeparately) {
  std::vector<BridgeSample> b;
  for (std::uint32_t k = 0; k < 4; ++k)
    b.push_back(bridge(0, k + 1, std::array{0.0, 0.5, 1.0, 2.5}[k], 0.3, 0.3));
  b.push_back(bridge(5, 6, 0.0, 0.3, 0.3));
  const MenisciOverlaps o = find_menisci_overlaps(7, b);
  EXPECT_EQ(o.cap_pairs, 2);
  EXPECT_EQ(o.spheres, 1);
  EXPECT_EQ(o.bridges, 3);
  EXPECT_THAT(o.per_bridge, ElementsAre(1, 2, 1, 0, 0));
}

// A sample without filling angles (a lookup beyond rupture) wets nothing.
TEST(MenisciOverlaps, SkipSamplesThatWereNotEvaluated) {
  std::vector<BridgeSample> b = {bridge(0, 1, 0.0, 0.5, 0.5), bridge(0, 2, 0.1, 0.5, 0.5)};
  b[1].ok = false;
  const MenisciOverlaps o = find_menisci_overlaps(3, b);
  EXPECT_EQ(o.cap_pairs, 0);
  EXPECT_THAT(o.per_bridge, ElementsAre(0, 0));
}

TEST(MenisciOverlaps, AreNoneWithoutBridges) {
  const MenisciOverlaps o = find_menisci_overlaps(10, {});
  EXPECT_EQ(o.cap_pairs + o.spheres + o.bridges, 0);
  EXPECT_TRUE(o.per_bridge.empty());
}

}  // namespace
}  // namespace dem
