// slice_options: a scene's (r, s) range into the options of its table slice, against values
// worked out by hand from the rules in bridgegen/scene_slice.hpp.

#include "bridgegen/scene_slice.hpp"

#include <gtest/gtest.h>

#include <string>

namespace bridge {
namespace {

struct SliceCase {
  const char* name;
  double ratio_max, suction_min, suction_max;  // the scene's need
  double margin;
  int suction_nodes;  // as the scene asks (0: from the decades)
  // Expected slice.
  double slice_ratio_max, slice_suction_min, slice_suction_max, slice_suction_offset;
  int slice_suction_nodes;
};

void PrintTo(const SliceCase& c, std::ostream* os) {
  *os << c.name;
}

SliceRequest request_of(const SliceCase& c) {
  SliceRequest request;
  request.theta_deg = 20.0;
  request.range = {1.0, c.ratio_max, c.suction_min, c.suction_max};
  request.margin = c.margin;
  request.ratio_nodes = 6;
  request.suction_nodes = c.suction_nodes;
  request.gap_nodes = 32;
  request.gap_min = -0.05;
  request.overlap_factor = 0.0;
  return request;
}

class SliceOptions : public testing::TestWithParam<SliceCase> {};

TEST_P(SliceOptions, MatchTheHandComputedSlice) {
  const SliceCase& c = GetParam();
  const TableOptions o = slice_options(request_of(c));
  constexpr double kRel = 1e-14;  // a few roundings of the products and quotients
  EXPECT_NEAR(o.ratio_max, c.slice_ratio_max, kRel * c.slice_ratio_max);
  EXPECT_NEAR(o.suction_min, c.slice_suction_min, kRel * c.slice_suction_min);
  EXPECT_NEAR(o.suction_max, c.slice_suction_max, kRel * c.slice_suction_max);
  EXPECT_EQ(o.suction_offset, c.slice_suction_offset);
  EXPECT_EQ(o.suction_nodes, c.slice_suction_nodes);
}

// Decades of the s axis: log10((s_hi + offset) / (s_lo + offset)); nodes 6 + ceil(24 decades).
INSTANTIATE_TEST_SUITE_P(
    Rules, SliceOptions,
    testing::Values(
        // r 1.3 * 1.05; s [3.4 / 1.05, 4.5 * 1.05]: 0.1641 decades, 6 + ceil(3.94) nodes.
        SliceCase{"MarginWidensBothRanges", 1.3, 3.4, 4.5, 0.05, 0, 1.365, 3.4 / 1.05, 4.725, 0.0,
                  10},
        // Margin 0 widens by 1e-5: r 2.00002, s [10 / 1.00001, 20.0002]: 7.22 / 24 decades.
        SliceCase{"ZeroMarginWidensByTheFloor", 2.0, 10.0, 20.0, 0.0, 0, 2.00002, 10.0 / 1.00001,
                  20.0002, 0.0, 14},
        // Equal spheres: r_max 1 (1 + 0.01) is below the narrowest axis 1.02.
        SliceCase{"EqualSpheresGetTheNarrowestRatioAxis", 1.0, 3.4, 4.5, 0.01, 0, 1.02, 3.4 / 1.01,
                  4.545, 0.0, 10},
        // A margin above 0.02 sets the narrowest axis itself: 1 + 0.05.
        SliceCase{"EqualSpheresWithAWideMargin", 1.0, 3.4, 4.5, 0.05, 0, 1.05, 3.4 / 1.05, 4.725,
                  0.0, 10},
        // s from 0: offset 0.01 * 50, s [0, 52.5]: log10(53 / 0.5) = 2.0253 decades.
        SliceCase{"SuctionFromZeroGetsAnOffset", 1.3, 0.0, 50.0, 0.05, 0, 1.365, 0.0, 52.5, 0.5,
                  55},
        // Offset floored at 1e-3 (0.01 * 0.01 is below), s_max raised to 0 + 0.1:
        // log10(0.101 / 0.001) = 2.0043 decades.
        SliceCase{"TinySuctionFromZeroGetsTheNarrowestAxis", 1.3, 0.0, 0.01, 0.05, 0, 1.365, 0.0,
                  0.1, 1e-3, 55},
        // Constant s = 100, margin 1e-4: 100 * 1.0001 is below 100 / 1.0001 + 0.1.
        SliceCase{"ConstantSuctionGetsTheNarrowestAxis", 1.3, 100.0, 100.0, 1e-4, 0, 1.3 * 1.0001,
                  100.0 / 1.0001, 100.0 / 1.0001 + 0.1, 0.0, 7},
        // Nodes the scene sets are kept, whatever the decades.
        SliceCase{"GivenSuctionNodesAreKept", 1.3, 3.4, 4.5, 0.05, 40, 1.365, 3.4 / 1.05, 4.725,
                  0.0, 40}),
    [](const testing::TestParamInfo<SliceCase>& param_info) {
      return std::string(param_info.param.name);
    });

TEST(SliceOptions, PassTheResolutionAndAngleThrough) {
  SliceRequest request = request_of({"", 1.3, 3.4, 4.5, 0.05, 0, 0, 0, 0, 0, 0});
  request.ratio_nodes = 9;
  request.gap_nodes = 17;
  request.gap_min = -0.03;
  request.overlap_factor = 2.5;
  const TableOptions o = slice_options(request);
  EXPECT_EQ(o.theta_deg, std::vector<double>{20.0});
  EXPECT_EQ(o.ratio_nodes, 9);
  EXPECT_EQ(o.gap_nodes, 17);
  EXPECT_EQ(o.gap_min, -0.03);
  EXPECT_EQ(o.overlap_factor, 2.5);
  EXPECT_EQ(o.threads, TableOptions{}.threads);
}

// The narrowest r axis holds the largest node count TableOptions accepts: equal spheres at one
// suction, margin 0, 4096 nodes in ln r (4.8e-6 apart, above the 1e-6 a file can store).
TEST(SliceOptions, NarrowestRatioAxisValidatesAtMostNodes) {
  SliceRequest request = request_of({"", 1.0, 4.0, 4.0, 0.0, 0, 0, 0, 0, 0, 0});
  request.ratio_nodes = 4096;
  const TableOptions o = slice_options(request);
  EXPECT_EQ(o.ratio_max, 1.02);
  EXPECT_NO_THROW(o.validate());
}

}  // namespace
}  // namespace bridge
