// Interpolation at single points: exactness at nodes, convergence order, accuracy, rupture,
// out-of-range statuses, failed nodes, the single-point fast paths and scene slices.

#include "tables/interpolator.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "tables/synthetic.hpp"
#include "test_util.hpp"

namespace tables {

// Readable parameter names in test output (found by ADL: namespace tables).
void PrintTo(Field f, std::ostream* os) {
  *os << field_name(f);
}

namespace {

using test::kInf;
using test::kNaN;
using testing::HasSubstr;
using testing::ThrowsMessage;

double get(const BridgeQuantities& q, Field f) {
  return q.*kQuantities[field_index(f)].member;
}

/// Largest |value| of each field over the table: the scale of "relative to the field".
std::array<double, kQuantityCount> field_scales(const BridgeTable& table) {
  std::array<double, kQuantityCount> scale{};
  for (const BridgeQuantities& q : table.nodes()) {
    for (std::size_t i = 0; i < kQuantityCount; ++i) {
      scale[i] = std::max(scale[i], std::abs(q.*kQuantities[i].member));
    }
  }
  return scale;
}

TEST(Interpolator, ExactAtEveryNode) {
  const BridgeTable table = synthetic::make_table(test::small_grid());
  const Interpolator interp(table);
  const auto scale = field_scales(table);
  for (int i = 0; i < table.ratio_size(); ++i) {
    for (int j = 0; j < table.suction_size(); ++j) {
      const double r = table.ratio_axis().value(i);
      const double s = table.suction_axis().value(j);
      double d_rupt = 0;
      ASSERT_EQ(interp.rupture_gap(r, s, d_rupt), LookupStatus::kOk);
      // Mapping a node back to its cell coordinate is exact to a few ulp, and
      // Lagrange weights are O(1) per unit of that error: 1e-13 of the field
      // scale bounds the result with a 100x margin over observed round-off.
      EXPECT_NEAR(d_rupt, table.rupture_gap(i, j), 1e-13 * table.rupture_gap(i, j));
      for (int k = 0; k < table.w_size(); ++k) {
        // At w = 0 ask at the interpolated d_rupt: the stored one may lie an
        // ulp above it, which is (correctly) "no bridge".
        const double d = k == 0 ? d_rupt : table.gap_at(i, j, k);
        BridgeQuantities q;
        ASSERT_EQ(interp.lookup(r, s, d, q), LookupStatus::kOk) << i << " " << j << " " << k;
        const BridgeQuantities& node = table.node_quantities(i, j, k);
        for (std::size_t f = 0; f < kQuantityCount; ++f) {
          EXPECT_NEAR(q.*kQuantities[f].member, node.*kQuantities[f].member, 1e-13 * scale[f])
              << kQuantities[f].name << " at node " << i << " " << j << " " << k;
        }
      }
    }
  }
}

// On linear axes whose nodes are exact binary fractions the cell coordinate of
// a node is exact, so the node value comes back bit for bit (when values are
// interpolated as they are; ln/exp would cost an ulp or two).
TEST(Interpolator, BitExactAtNodesOfExactAxes) {
  TableGrid grid = test::small_grid(9, 9, 9);
  grid.ratio = Axis::linear(1.0, 3.0, 9);     // h = 1/4
  grid.suction = Axis::linear(0.0, 16.0, 9);  // h = 2
  const BridgeTable table = synthetic::make_table(grid);
  const Interpolator interp(table, FieldMask::all(), ValueMapping::kLinear);
  for (int i = 0; i < 9; ++i) {
    for (int j = 0; j < 9; ++j) {
      double f = 0;
      ASSERT_EQ(
          interp.force(grid.ratio.value(i), grid.suction.value(j), table.rupture_gap(i, j), f),
          LookupStatus::kOk);
      EXPECT_EQ(f, table.node_quantities(i, j, 0).force);  // w = 0: rupture node
      ASSERT_EQ(interp.force(grid.ratio.value(i), grid.suction.value(j), grid.gap_min, f),
                LookupStatus::kOk);
      EXPECT_EQ(f, table.node_quantities(i, j, 8).force);  // w = 1: gap_min node
    }
  }
}

/// Error statistics of an interpolator against the synthetic functions.
struct Errors {
  double max = 0;
  double p99 = 0;
};

Errors measure(const Interpolator& interp, const TableGrid& grid, Field field, bool relative,
               int count = 20000) {
  // d up to 0.999 of the way to rupture in w² (the accuracy targets' range).
  const auto samples = test::random_samples(grid, count, std::sqrt(1e-3));
  std::vector<double> errors;
  errors.reserve(samples.size());
  for (const auto& p : samples) {
    BridgeQuantities q;
    EXPECT_EQ(interp.lookup(p.r, p.s, p.d, q), LookupStatus::kOk);
    const BridgeQuantities exact = synthetic::quantities(grid.theta, p.r, p.s, p.d);
    const double e = std::abs(get(q, field) - get(exact, field));
    errors.push_back(relative ? e / std::abs(get(exact, field)) : e);
  }
  std::sort(errors.begin(), errors.end());
  return {errors.back(), errors[errors.size() * 99 / 100]};
}

TableGrid scaled_grid(int factor) {
  // Suction over 4 decades, as a DEM suction sweep would need.
  TableGrid grid;
  grid.theta = 0.2;
  grid.ratio = Axis::linear(1.0, 3.0, 4 * factor + 1);
  grid.suction = Axis::log(0.0, 1000.0, 8 * factor + 1, 0.5);
  grid.w = Axis::linear(0.0, 1.0, 6 * factor + 1);
  return grid;
}

class Convergence : public ::testing::TestWithParam<Field> {};

// Halving every spacing must divide the error by about 2⁴ = 16 (4-point
// Lagrange is fourth order); a ratio above 10 (order > 3.3) passes.
TEST_P(Convergence, FourthOrderInAllDirections) {
  double previous = 0;
  for (int factor : {2, 4, 8}) {
    const TableGrid grid = scaled_grid(factor);
    const Interpolator interp(synthetic::make_table(grid));
    const double error = measure(interp, grid, GetParam(), false, 5000).max;
    if (previous > 0) {
      EXPECT_GT(previous / error, 10.0)
          << "factor " << factor << ": " << previous << " -> " << error;
    }
    previous = error;
  }
}

INSTANTIATE_TEST_SUITE_P(Fields, Convergence,
                         ::testing::Values(Field::kForce, Field::kVolume, Field::kDelta1,
                                           Field::kAreaNw, Field::kMuGammaTransverse,
                                           Field::kRuptureGap),
                         [](const auto& tp) { return std::string(field_name(tp.param)); });

// The accuracy targets on the synthetic family (power laws up to s⁻² over 4
// decades of suction) at the resolution the README suggests as a default.
TEST(Interpolator, MeetsAccuracyTargetsAtDefaultResolution) {
  TableGrid grid;
  grid.theta = 0.2;
  grid.ratio = Axis::log(1.0, 3.0, 13, 0.0);  // ln r: the Derjaguin radius 2r/(1+r) is smooth in it
  grid.suction = Axis::log(0.0, 1000.0, 129, 0.5);
  grid.w = Axis::linear(0.0, 1.0, 25);
  // The synthetic family is built smooth in the values themselves.
  const Interpolator interp(synthetic::make_table(grid), FieldMask::all(), ValueMapping::kLinear);
  for (Field f : {Field::kForce, Field::kVolume}) {
    const Errors e = measure(interp, grid, f, true);
    RecordProperty(std::string(field_name(f)) + "_p99", std::to_string(e.p99));
    EXPECT_LT(e.p99, 1e-5) << field_name(f);
    EXPECT_LT(e.max, 1e-4) << field_name(f);
  }
  const Errors rupture = measure(interp, grid, Field::kRuptureGap, false);
  EXPECT_LT(rupture.max, 1e-6);
}

// Trilinear interpolation (the established alternative) on the same nodes:
// in x_r, x_s, w with d_rupt interpolated bilinearly, so only the order differs.
double trilinear_force(const BridgeTable& t, double r, double s, double d) {
  auto cell = [](const Axis& a, double v, int& i) {
    const double u = (a.mapped(v) - a.mapped_min()) * a.inv_spacing();
    i = std::clamp(static_cast<int>(u), 0, a.size() - 2);
    return u - i;
  };
  int i = 0, j = 0, k = 0;
  const double tr = cell(t.ratio_axis(), r, i);
  const double ts = cell(t.suction_axis(), s, j);
  auto bilinear = [&](auto value) {
    return (1 - tr) * ((1 - ts) * value(i, j) + ts * value(i, j + 1)) +
           tr * ((1 - ts) * value(i + 1, j) + ts * value(i + 1, j + 1));
  };
  const double d_rupt = bilinear([&](int a, int b) { return t.rupture_gap(a, b); });
  const double w = std::sqrt(std::max(d_rupt - d, 0.0) / (d_rupt - t.gap_min()));
  const double tw = cell(t.w_axis(), w, k);
  return bilinear([&](int a, int b) {
    return (1 - tw) * t.node_quantities(a, b, k).force + tw * t.node_quantities(a, b, k + 1).force;
  });
}

TEST(Interpolator, CubicBeatsTrilinearWithEightTimesFewerNodes) {
  const TableGrid coarse = scaled_grid(4);
  const TableGrid fine = scaled_grid(8);  // 2x per axis: ~8x the bytes
  const Interpolator cubic(synthetic::make_table(coarse));
  const BridgeTable fine_table = synthetic::make_table(fine);
  const auto samples = test::random_samples(fine, 5000, std::sqrt(1e-3));
  double cubic_max = 0, linear_max = 0;
  for (const auto& p : samples) {
    const double exact = synthetic::quantities(fine.theta, p.r, p.s, p.d).force;
    double f = 0;
    ASSERT_EQ(cubic.force(p.r, p.s, p.d, f), LookupStatus::kOk);
    cubic_max = std::max(cubic_max, std::abs(f / exact - 1));
    linear_max =
        std::max(linear_max, std::abs(trilinear_force(fine_table, p.r, p.s, p.d) / exact - 1));
  }
  RecordProperty("cubic_max_rel", std::to_string(cubic_max));
  RecordProperty("trilinear_8x_max_rel", std::to_string(linear_max));
  EXPECT_LT(cubic_max * 5, linear_max);
}

TEST(Interpolator, RuptureExactlyAtTheInterpolatedSurface) {
  const TableGrid grid = test::small_grid();
  const Interpolator interp(synthetic::make_table(grid));
  for (const auto& p : test::random_samples(grid, 500)) {
    double d_rupt = 0, at = 0, below = 0, above = 1;
    ASSERT_EQ(interp.rupture_gap(p.r, p.s, d_rupt), LookupStatus::kOk);
    ASSERT_EQ(interp.force(p.r, p.s, d_rupt, at), LookupStatus::kOk);
    ASSERT_EQ(interp.force(p.r, p.s, std::nextafter(d_rupt, -kInf), below), LookupStatus::kOk);
    EXPECT_EQ(interp.force(p.r, p.s, std::nextafter(d_rupt, kInf), above), LookupStatus::kNoBridge);
    EXPECT_EQ(above, 0.0);
    // Continuous up to rupture (no blend with zero): one ulp below, the force
    // is the rupture value to the sqrt(ulp) of the singularity.
    EXPECT_NEAR(below, at, 1e-6 * at);
    // And it is the real rupture force, not a blend towards zero: the exact
    // force at the exact rupture gap, to the (r, s) interpolation error of
    // this coarse table (8 x 10 nodes).
    const double exact_rupture = synthetic::rupture_gap(grid.theta, p.r, p.s);
    const double exact = synthetic::quantities(grid.theta, p.r, p.s, exact_rupture).force;
    EXPECT_NEAR(at, exact, 1e-3 * exact);
  }
}

struct RangeCase {
  std::string name;
  double r, s, d;
  LookupStatus expected;
};

void PrintTo(const RangeCase& c, std::ostream* os) {
  *os << c.name;
}

class OutOfRange : public ::testing::TestWithParam<RangeCase> {};

// Table: r in [1, 3], s in [0, 100], gap_min = -0.05.
TEST_P(OutOfRange, DefinedStatusAndZeroOutputs) {
  const Interpolator interp(synthetic::make_table(test::small_grid()));
  const RangeCase& c = GetParam();
  double f = 123;
  EXPECT_EQ(interp.force(c.r, c.s, c.d, f), c.expected) << to_string(c.expected);
  BridgeQuantities q;
  q.volume = 123;
  q.delta1 = 123;
  EXPECT_EQ(interp.lookup(c.r, c.s, c.d, FieldMask{Field::kVolume}, q), c.expected);
  if (c.expected != LookupStatus::kOk) {
    EXPECT_EQ(f, 0.0);
    EXPECT_EQ(q.volume, 0.0);
  } else {
    EXPECT_GT(f, 0.0);
  }
  EXPECT_EQ(q.delta1, 123);  // not requested: untouched
}

INSTANTIATE_TEST_SUITE_P(
    Cases, OutOfRange,
    ::testing::Values(RangeCase{"RatioBelow", 0.999, 1.0, 0.0, LookupStatus::kOutOfRange},
                      RangeCase{"RatioAbove", 3.0001, 1.0, 0.0, LookupStatus::kOutOfRange},
                      RangeCase{"SuctionNegative", 2.0, -1e-9, 0.0, LookupStatus::kOutOfRange},
                      RangeCase{"SuctionAbove", 2.0, 100.01, 0.0, LookupStatus::kOutOfRange},
                      RangeCase{"RatioNaN", kNaN, 1.0, 0.0, LookupStatus::kOutOfRange},
                      RangeCase{"SuctionNaN", 2.0, kNaN, 0.0, LookupStatus::kOutOfRange},
                      RangeCase{"SuctionInfinite", 2.0, kInf, 0.0, LookupStatus::kOutOfRange},
                      RangeCase{"GapBelowMin", 2.0, 1.0, -0.0501, LookupStatus::kGapBelowRange},
                      RangeCase{"GapNaN", 2.0, 1.0, kNaN, LookupStatus::kGapBelowRange},
                      RangeCase{"GapMinusInfinity", 2.0, 1.0, -kInf, LookupStatus::kGapBelowRange},
                      RangeCase{"GapFarBeyondRupture", 2.0, 1.0, 5.0, LookupStatus::kNoBridge},
                      RangeCase{"GapInfinite", 2.0, 1.0, kInf, LookupStatus::kNoBridge},
                      RangeCase{"CornerMin", 1.0, 0.0, -0.05, LookupStatus::kOk},
                      RangeCase{"CornerMax", 3.0, 100.0, -0.05, LookupStatus::kOk},
                      RangeCase{"CatenoidContact", 1.0, 0.0, 0.0, LookupStatus::kOk}),
    [](const auto& tp) { return tp.param.name; });

TEST(Interpolator, FailedNodesReportedInTheirCellsOnly) {
  const TableGrid grid = test::small_grid(10, 12, 10);
  BridgeTable table = synthetic::make_table(grid);
  table.set_node_status(5, 6, 4, NodeStatus::kSolverFailure);
  table.node_quantities(5, 6, 4).force = kNaN;  // must never leak into a result
  const Interpolator interp(table);
  double f = 0;
  EXPECT_EQ(interp.force(grid.ratio.value(5), grid.suction.value(6), table.gap_at(5, 6, 4), f),
            LookupStatus::kFailedNode);
  int failed = 0, ok = 0;
  for (const auto& p : test::random_samples(grid, 4000, 0.05)) {
    const LookupStatus st = interp.force(p.r, p.s, p.d, f);
    ASSERT_TRUE(st == LookupStatus::kOk || st == LookupStatus::kFailedNode);
    if (st == LookupStatus::kOk) {
      ++ok;
      EXPECT_TRUE(std::isfinite(f));
    } else {
      ++failed;
      // A stencil spans at most 2 cells either side of the point.
      const double ur = (p.r - grid.ratio.min()) * grid.ratio.inv_spacing();
      EXPECT_LT(std::abs(ur - 5), 3.0);
    }
  }
  EXPECT_GT(failed, 0);
  EXPECT_GT(ok, 10 * failed);
}

TEST(Interpolator, FailedColumnReportedBeforeItsRupture) {
  const TableGrid grid = test::small_grid(10, 12, 10);
  BridgeTable table = synthetic::make_table(grid);
  table.set_column_failed(5, 6);
  const Interpolator interp(table);
  double d_rupt = 0;
  EXPECT_EQ(interp.rupture_gap(grid.ratio.value(5), grid.suction.value(6), d_rupt),
            LookupStatus::kFailedNode);
  double f = 0;
  EXPECT_EQ(interp.force(grid.ratio.value(5), grid.suction.value(6), 10.0, f),
            LookupStatus::kFailedNode);  // not "no bridge": the rupture is unknown there
  EXPECT_EQ(interp.force(grid.ratio.value(0), grid.suction.value(0), 0.0, f), LookupStatus::kOk);
}

TEST(Interpolator, FastPathsAgreeBitForBit) {
  const TableGrid grid = test::small_grid();
  const Interpolator interp(synthetic::make_table(grid));
  const FieldMask some{Field::kVolume, Field::kMuSswAxial, Field::kRuptureGap};
  for (const auto& p : test::random_samples(grid, 2000, 0.05)) {
    double f = 0, f_pair = 0;
    BridgeQuantities all, masked, pair_all;
    masked.force = 77;
    ASSERT_EQ(interp.force(p.r, p.s, p.d, f), LookupStatus::kOk);
    ASSERT_EQ(interp.lookup(p.r, p.s, p.d, all), LookupStatus::kOk);
    ASSERT_EQ(interp.lookup(p.r, p.s, p.d, some, masked), LookupStatus::kOk);
    const PairPoint pair = interp.prepare(p.r, p.s);
    ASSERT_EQ(interp.force(pair, p.d, f_pair), LookupStatus::kOk);
    ASSERT_EQ(interp.lookup(pair, p.d, FieldMask::all(), pair_all), LookupStatus::kOk);
    EXPECT_EQ(f, all.force);
    EXPECT_EQ(f_pair, f);
    EXPECT_EQ(masked.volume, all.volume);
    EXPECT_EQ(masked.mu_ssw_axial, all.mu_ssw_axial);
    EXPECT_EQ(masked.rupture_gap, all.rupture_gap);
    EXPECT_EQ(masked.force, 77);  // not in the mask
    for (const QuantityInfo& q : kQuantities) EXPECT_EQ(pair_all.*q.member, all.*q.member);
  }
}

TEST(Interpolator, SliceAgreesExactlyWithFullTable) {
  const TableGrid grid = test::small_grid(12, 16, 10);
  BridgeTable table = synthetic::make_table(grid);
  table.set_node_status(5, 7, 3, NodeStatus::kFillingAngleLimit);  // statuses must agree too
  const Interpolator full(table);
  const SceneRange range{1.3, 2.1, 0.5, 20.0};
  const FieldMask fields{Field::kForce, Field::kVolume, Field::kMuGammaAxial};
  const Interpolator slice(table, range, fields);
  EXPECT_LT(slice.ratio_nodes(), table.ratio_size());
  EXPECT_LT(slice.suction_nodes(), table.suction_size());
  EXPECT_LT(slice.memory_bytes() * 3, full.memory_bytes());
  EXPECT_EQ(slice.fields(), fields.with(Field::kRuptureGap));
  int compared = 0;
  for (const auto& p : test::random_samples(grid, 20000)) {
    BridgeQuantities a, b;
    double fa = 0, fb = 0;
    const LookupStatus st = slice.lookup(p.r, p.s, p.d, b);
    const bool inside = p.r >= range.ratio_min && p.r <= range.ratio_max &&
                        p.s >= range.suction_min && p.s <= range.suction_max;
    if (!inside) {
      EXPECT_EQ(st, LookupStatus::kOutOfRange);
      continue;
    }
    ++compared;
    ASSERT_EQ(st, full.lookup(p.r, p.s, p.d, a));
    EXPECT_EQ(slice.force(p.r, p.s, p.d, fb), full.force(p.r, p.s, p.d, fa));
    EXPECT_EQ(fb, fa);
    EXPECT_EQ(b.force, a.force);
    EXPECT_EQ(b.volume, a.volume);
    EXPECT_EQ(b.mu_gamma_axial, a.mu_gamma_axial);
    EXPECT_EQ(b.rupture_gap, a.rupture_gap);
  }
  EXPECT_GT(compared, 1000);
  // The edges of the range are inside it.
  for (double r : {range.ratio_min, range.ratio_max}) {
    for (double s : {range.suction_min, range.suction_max}) {
      double fa = 0, fb = 0;
      ASSERT_EQ(slice.force(r, s, 0.01, fb), LookupStatus::kOk);
      ASSERT_EQ(full.force(r, s, 0.01, fa), LookupStatus::kOk);
      EXPECT_EQ(fa, fb);
    }
  }
  BridgeQuantities q;
  EXPECT_EQ(slice.lookup(1.5, 1.0, 0.0, FieldMask{Field::kDelta1}, q),
            LookupStatus::kFieldNotStored);
}

TEST(Interpolator, PointSliceForOneSizeAndSuction) {
  // Equal spheres at one suction: the smallest scene, a 4×4 (r, s) stencil.
  const TableGrid grid = test::small_grid(12, 16, 10);
  const BridgeTable table = synthetic::make_table(grid);
  const Interpolator full(table);
  const Interpolator slice(table, SceneRange{1.0, 1.0, 7.5, 7.5}, FieldMask{Field::kForce});
  EXPECT_EQ(slice.ratio_nodes(), 4);
  EXPECT_EQ(slice.suction_nodes(), 4);
  for (double d = -0.05; d < 0.4; d += 0.001) {
    double fa = 0, fb = 0;
    EXPECT_EQ(slice.force(1.0, 7.5, d, fb), full.force(1.0, 7.5, d, fa));
    EXPECT_EQ(fa, fb);
  }
  double f = 0;
  EXPECT_EQ(slice.force(1.0, 7.6, 0.0, f), LookupStatus::kOutOfRange);
  // Nothing but the rupture surface: still answers "is there a bridge".
  const Interpolator rupture_only(table, SceneRange{1.0, 1.0, 7.5, 7.5}, FieldMask{});
  BridgeQuantities q, full_q;
  ASSERT_EQ(rupture_only.lookup(1.0, 7.5, 0.0, q), LookupStatus::kOk);
  ASSERT_EQ(full.lookup(1.0, 7.5, 0.0, full_q), LookupStatus::kOk);
  EXPECT_EQ(q.rupture_gap, full_q.rupture_gap);
  EXPECT_EQ(rupture_only.lookup(1.0, 7.5, 1.0, q), LookupStatus::kNoBridge);
  EXPECT_EQ(rupture_only.force(1.0, 7.5, 0.0, f), LookupStatus::kFieldNotStored);
}

TEST(Interpolator, SceneSetupChecksCoverage) {
  const BridgeTable table = synthetic::make_table(test::small_grid());
  const Interpolator interp(table);
  EXPECT_TRUE(interp.covers({1.0, 3.0, 0.0, 100.0}));
  EXPECT_FALSE(interp.covers({1.0, 3.5, 0.0, 100.0}));
  EXPECT_FALSE(interp.covers({2.0, 1.5, 0.0, 1.0}));  // empty range
  EXPECT_THAT(
      [&] {
        interp.require_covers({1.0, 5.0, 0.0, 10.0});
      },
      ThrowsMessage<std::runtime_error>(HasSubstr(
          "covers r in [1, 3] and s in [0, 100], but the scene needs r in [1, 5] and s in "
          "[0, 10]")));
  EXPECT_THROW(Interpolator(table, SceneRange{1.0, 2.0, 0.0, 200.0}, FieldMask::all()),
               std::runtime_error);
  BridgeTable invalid = table;
  invalid.node_quantities(0, 0, 0).force = kNaN;
  EXPECT_THROW(Interpolator{invalid}, std::runtime_error);
}

}  // namespace
}  // namespace tables
