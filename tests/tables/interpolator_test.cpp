// Interpolation: exactness at nodes, convergence order, accuracy, rupture,
// out-of-range behaviour, failed nodes, the fast paths and scene slices.

#include "tables/interpolator.hpp"

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <optional>
#include <random>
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

using testing::HasSubstr;
using testing::ThrowsMessage;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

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

/// A fresh GapCell's force and status at (pair, d).
LookupStatus fresh_cell_force(const Interpolator& interp, const PairPoint& pair, double d,
                              double& f) {
  GapCell cell;
  return interp.force(pair, cell, d, f);
}

/// Bound on the relative error of a GapCell's fit on the w interval [k, k + 1) of `pair`:
/// Chebyshev's max|F⁽⁵⁾| / (5! 2⁹) on a unit interval, with F = exp(g), g the cubic ln F of the
/// interpolant there (fitted to 4 exact lookups inside the interval): F⁽⁵⁾/F = g'⁵ + 10 g'³ g''
/// + 15 g' g''² + 10 g'² g''' + 10 g'' g''', bounded with the maxima of |g'|, |g''| (201 points,
/// +2 % for the sampling), relative to the interval's smallest F (a factor exp(max|g'|)).
double fit_error_bound(const Interpolator& interp, const PairPoint& pair, int k) {
  const double x[4] = {k + 0.125, k + 0.375, k + 0.625, k + 0.875};
  double g[4];
  for (int i = 0; i < 4; ++i) {
    double f = 0;
    EXPECT_EQ(interp.force(pair, pair.rupture_gap - x[i] * x[i] / pair.gap_scale, f),
              LookupStatus::kOk);
    g[i] = std::log(std::abs(f));
  }
  // Newton's divided differences: g = g0 + d01 p0 + b p0 p1 + c p0 p1 p2, p_i = u - x_i.
  const double d01 = (g[1] - g[0]) / 0.25, d12 = (g[2] - g[1]) / 0.25, d23 = (g[3] - g[2]) / 0.25;
  const double b = (d12 - d01) / 0.5, c = ((d23 - d12) / 0.5 - b) / 0.75;
  double g1 = 0, g2 = 0;
  for (int i = 0; i <= 200; ++i) {
    const double u = k + i / 200.0, p0 = u - x[0], p1 = u - x[1], p2 = u - x[2];
    g1 = std::max(g1, std::abs(d01 + b * (p0 + p1) + c * (p1 * p2 + p0 * p2 + p0 * p1)));
    g2 = std::max(g2, std::abs(2.0 * b + 2.0 * c * (p0 + p1 + p2)));
  }
  g1 *= 1.02;
  g2 *= 1.02;
  const double g3 = std::abs(6.0 * c);
  const double b5 = std::pow(g1, 5) + 10 * std::pow(g1, 3) * g2 + 15 * g1 * g2 * g2 +
                    10 * g1 * g1 * g3 + 10 * g2 * g3;
  return b5 * std::exp(g1) / 61440.0;
}

/// What the fit adds to the Chebyshev bound: the rounding of the 5 exps, the coefficients and
/// Horner's rule (~1e-15 relative), with a margin.
constexpr double kFitRounding = 1e-14;

// A GapCell along a gap trajectory (as a DEM bridge: small steps, approach and separation,
// crossing w intervals in both directions, past rupture and below the deepest gap): at every
// step force(pair, d)'s status, and the same bits as a fresh cell and as a cell last used at a
// random gap (the force is a function of (pair, d) alone: what keeps DEM restarts and thread
// counts bit-identical), within the fit's bound of force(pair, d). Then gaps at the edges:
// rupture and an ulp beyond, the w nodes, the deepest gap, an ulp below it, NaN and ±inf.
TEST(Interpolator, GapCellForceIsAFunctionOfTheGapAlongTrajectories) {
  const TableGrid grid = test::small_grid();
  const Interpolator interp(synthetic::make_table(grid));
  std::mt19937_64 rng(3);
  int refits = 0, steps = 0;
  double worst = 0;  // largest deviation from force(pair, d), relative to the bound
  auto check = [&](const PairPoint& pair, GapCell& cell, GapCell& other, double d) {
    double f = -1, f_cell = -2, f_fresh = -3, f_other = -4, ignored = 0;
    const LookupStatus st = interp.force(pair, d, f);
    ASSERT_EQ(interp.force(pair, cell, d, f_cell), st) << "d = " << d;
    ASSERT_EQ(fresh_cell_force(interp, pair, d, f_fresh), st) << "d = " << d;
    std::uniform_real_distribution<double> any(pair.rupture_gap - pair.span, pair.rupture_gap);
    interp.force(pair, other, any(rng), ignored);
    ASSERT_EQ(interp.force(pair, other, d, f_other), st) << "d = " << d;
    ASSERT_EQ(std::bit_cast<std::uint64_t>(f_cell), std::bit_cast<std::uint64_t>(f_fresh))
        << "d = " << d;
    ASSERT_EQ(std::bit_cast<std::uint64_t>(f_other), std::bit_cast<std::uint64_t>(f_fresh))
        << "d = " << d;
    if (st != LookupStatus::kOk) {
      ASSERT_EQ(f_cell, 0.0);
      return;
    }
    const double bound = fit_error_bound(interp, pair, cell.interval) + kFitRounding;
    ASSERT_LE(std::abs(f_cell - f), bound * std::abs(f)) << "d = " << d;
    worst = std::max(worst, std::abs(f_cell - f) / (bound * std::abs(f)));
  };
  for (const auto& p : test::random_samples(grid, 200, 0.05)) {
    const PairPoint pair = interp.prepare(p.r, p.s);
    ASSERT_EQ(pair.status, LookupStatus::kOk);
    GapCell cell, other;
    const double lo = pair.rupture_gap - 1.05 * pair.span, hi = pair.rupture_gap * 1.02 + 1e-3;
    // Down to below the deepest gap, then up past rupture: 2·400 steps.
    for (int k = 0; k <= 800; ++k) {
      const double d =
          k <= 400 ? p.d + (lo - p.d) * (k / 400.0) : lo + (hi - lo) * ((k - 400) / 400.0);
      const int before = cell.interval;
      check(pair, cell, other, d);
      if (HasFatalFailure()) return;
      refits += cell.interval != before;
      ++steps;
    }
    const double deepest = pair.rupture_gap - pair.span;
    std::vector<double> edges = {pair.rupture_gap,
                                 std::nextafter(pair.rupture_gap, -kInf),
                                 std::nextafter(pair.rupture_gap, kInf),
                                 deepest,
                                 std::nextafter(deepest, kInf),
                                 std::nextafter(deepest, -kInf),
                                 pair.rupture_gap - pair.span * (1.0 - 1e-12),
                                 kNaN,
                                 kInf,
                                 -kInf};
    for (int j = 0; j < interp.w_nodes(); ++j) {
      const double at = pair.rupture_gap - j * j / pair.gap_scale;
      edges.insert(edges.end(), {at, std::nextafter(at, -kInf), std::nextafter(at, kInf)});
    }
    for (double d : edges) {
      check(pair, cell, other, d);
      if (HasFatalFailure()) return;
    }
  }
  // The cell is used (most steps reuse it) and refitted (intervals are crossed).
  EXPECT_GT(refits, 200 * 4) << steps;
  EXPECT_LT(refits, steps / 4) << refits;
  EXPECT_GT(worst, 0.05);  // the bound is not vacuous here (measured 0.59 at most)
}

// The fit on synthetic tables of several resolutions, gap spans and mappings, at random points
// (from rupture to the deepest gap): within the Chebyshev bound from the interpolant's own
// slopes (fit_error_bound). A wrong fit (nodes, matrix, interval or stencil) misses it by
// orders of magnitude. ln-mapped: up to ~1e-6 on 8 w nodes, |d ln F/du| up to 0.39; the paper
// scenes' tables (40 w nodes, |d ln F/du| <= 0.11) measure 2.5e-11. Linear: the degree-4 fit of
// the cubic is exact but for rounding.
TEST(Interpolator, GapCellFitIsWithinTheChebyshevBound) {
  struct Case {
    TableGrid grid;
    ValueMapping mapping;
  };
  TableGrid wide = test::small_grid(10, 12, 10);
  wide.overlap_factor = 4.0;
  for (const Case& c : {Case{test::small_grid(), ValueMapping::kLogWhereSigned},
                        Case{wide, ValueMapping::kLogWhereSigned},
                        Case{test::small_grid(8, 10, 25), ValueMapping::kLogWhereSigned},
                        Case{test::small_grid(), ValueMapping::kLinear}}) {
    const Interpolator interp(synthetic::make_table(c.grid), FieldMask{Field::kForce}, c.mapping);
    const bool linear = c.mapping == ValueMapping::kLinear;
    double worst = 0, worst_ratio = 0;
    int compared = 0;
    for (const auto& p : test::random_samples(c.grid, 20000)) {
      const PairPoint pair = interp.prepare(p.r, p.s);
      GapCell cell;
      double f = 0, f_cell = 0;
      const LookupStatus st = interp.force(pair, p.d, f);
      ASSERT_EQ(interp.force(pair, cell, p.d, f_cell), st);
      // (Near w = 0 the exact d_rupt of the samples may lie beyond the interpolated one.)
      if (st != LookupStatus::kOk) continue;
      ++compared;
      const double error = std::abs(f_cell - f) / std::abs(f);
      const double bound =
          linear ? 1e-13 : fit_error_bound(interp, pair, cell.interval) + kFitRounding;
      ASSERT_LE(error, bound) << "r " << p.r << " s " << p.s << " d " << p.d;
      worst = std::max(worst, error);
      worst_ratio = std::max(worst_ratio, error / bound);
    }
    fmt::print("[ fit      ] {} w nodes, {}: max relative deviation {:.2e}, {:.2f} of the bound\n",
               c.grid.w.size(), linear ? "linear" : "ln-mapped", worst, worst_ratio);
    EXPECT_GT(compared, 19000);
    if (!linear) {
      EXPECT_GT(worst_ratio, 0.05);  // the bound is not vacuous (measured 0.6-0.8)
    }
  }
}

// The batched form on 37 pairs (two blocks and a tail; one pair out of range) whose gaps
// follow different trajectories: the bits of single calls on cells of their own, and of fresh
// cells, and force(pair, d)'s statuses. Wide swings cross w intervals and rupture often (groups
// of cells mix every case); slow ones stay in their intervals, as most DEM bridges do (whole
// groups of 8 and 4 take the lanes).
class BatchedForces : public ::testing::TestWithParam<double> {};

TEST_P(BatchedForces, AgreeBitForBitWithSingleLookups) {
  const double swing = GetParam();  // amplitude of the gap trajectories, fraction of the span
  const TableGrid grid = test::small_grid();
  const Interpolator interp(synthetic::make_table(grid));
  const auto samples = test::random_samples(grid, 36, 0.05);
  std::vector<PairPoint> pairs;
  for (const auto& p : samples) pairs.push_back(interp.prepare(p.r, p.s));
  pairs.push_back(interp.prepare(grid.ratio.max() * 2.0, 1.0));  // kOutOfRange
  const int n = static_cast<int>(pairs.size());
  std::vector<GapCell> cells(n), single_cells(n);
  std::vector<const PairPoint*> pair_ptr;
  std::vector<GapCell*> cell_ptr;
  for (int k = 0; k < n; ++k) {
    pair_ptr.push_back(&pairs[k]);
    cell_ptr.push_back(&cells[k]);
  }
  std::vector<double> d(n), f(n);
  std::vector<LookupStatus> st(n);
  std::array<int, 7> seen{};
  for (int step = 0; step < 300; ++step) {
    for (int k = 0; k < n; ++k) {
      const PairPoint& p = pairs[k];
      const double mid = k < n - 1 ? p.rupture_gap - 0.5 * p.span : 0.0;
      const double amp = k < n - 1 ? swing * p.span : 0.1;
      d[k] = mid + amp * std::sin(0.05 * step * (1.0 + 0.1 * k) + k);
    }
    interp.force(n, pair_ptr.data(), cell_ptr.data(), d.data(), f.data(), st.data());
    for (int k = 0; k < n; ++k) {
      double f_single = -1, f_fresh = -2, f_exact = -3;
      ASSERT_EQ(st[k], interp.force(pairs[k], d[k], f_exact)) << "pair " << k << " d " << d[k];
      ASSERT_EQ(st[k], interp.force(pairs[k], single_cells[k], d[k], f_single)) << "pair " << k;
      ASSERT_EQ(st[k], fresh_cell_force(interp, pairs[k], d[k], f_fresh)) << "pair " << k;
      ASSERT_EQ(f[k], f_single) << "pair " << k << " d " << d[k];
      ASSERT_EQ(f[k], f_fresh) << "pair " << k << " d " << d[k];
      ASSERT_NEAR(f[k], f_exact, 2e-5 * std::abs(f_exact)) << "pair " << k << " d " << d[k];
      ++seen[static_cast<int>(st[k])];
    }
  }
  EXPECT_GT(seen[static_cast<int>(LookupStatus::kOk)], 1000);
  EXPECT_EQ(seen[static_cast<int>(LookupStatus::kOutOfRange)], 300);
  if (swing > 0.5) {  // beyond rupture and below the deepest gap occurred too
    EXPECT_GT(seen[static_cast<int>(LookupStatus::kNoBridge)], 100);
    EXPECT_GT(seen[static_cast<int>(LookupStatus::kGapBelowRange)], 100);
  }
}

INSTANTIATE_TEST_SUITE_P(Swings, BatchedForces, ::testing::Values(0.6, 0.002),
                         [](const ::testing::TestParamInfo<double>& swing) {
                           return swing.param > 0.5 ? "Wide" : "Slow";
                         });

// Batched (r, s, d) lookups against single ones, bit for bit and status for status, on tables
// and slices of every shape the lane code distinguishes (linear or log axes, log offsets 0 and
// > 0, both gap spans, slices starting inside the table, w_base present or not (n_w > 64),
// force-less and linearly mapped interpolators), with failed nodes and a failed column. The
// points: random gaps, gaps exactly at rupture, at the deepest tabulated gap and an ulp beyond
// each, w nodes, (r, s) nodes and axis ends, out of range and NaN/inf; in random order (groups
// of 4 mixing every case) and sorted, in batches of 4, 5, 8, 12, 43 and 64 (groups, tails,
// blocks: whole blocks of 8 common points take the AVX-512 kernels' 8-lane (r, s) halves).
struct BatchedCase {
  std::string name;
  TableGrid grid;
  FieldMask fields{Field::kForce};
  ValueMapping mapping = ValueMapping::kLogWhereSigned;
  std::optional<SceneRange> slice;
  bool failures = true;
};

std::vector<BatchedCase> batched_cases() {
  TableGrid plain = test::small_grid(10, 12, 10);  // linear r, log s with offset 0.5
  TableGrid smooth = plain;
  smooth.overlap_factor = 4.0;  // bridgegen's default gap span
  TableGrid log_r = smooth;
  log_r.ratio = Axis::log(1.0, 3.0, 9, 0.3);
  log_r.suction = Axis::linear(0.0, 100.0, 11);
  TableGrid log_both = smooth;  // offset 0 over decades: the lane log's exponent k varies
  log_both.ratio = Axis::log(1.0, 3.0, 9, 0.0);
  log_both.suction = Axis::log(0.01, 1000.0, 20, 0.0);
  TableGrid fine_w = smooth;
  fine_w.w = Axis::linear(0.0, 1.0, 70);
  TableGrid minimal = smooth;
  minimal.ratio = Axis::linear(1.0, 3.0, 4);
  minimal.suction = Axis::log(0.0, 100.0, 4, 0.5);
  minimal.w = Axis::linear(0.0, 1.0, 4);
  const FieldMask force{Field::kForce};
  const auto log = ValueMapping::kLogWhereSigned;
  auto make = [](std::string name, const TableGrid& grid, FieldMask fields, ValueMapping mapping,
                 std::optional<SceneRange> slice = std::nullopt, bool failures = true) {
    return BatchedCase{std::move(name), grid, fields, mapping, slice, failures};
  };
  std::vector<BatchedCase> cases = {
      make("PlainSpan", plain, force, log),
      make("SmoothSpan", smooth, force, log),
      make("AllFields", smooth, FieldMask::all(), log),
      make("LinearValues", smooth, force, ValueMapping::kLinear),
      make("NoForceField", smooth, FieldMask{Field::kVolume}, log),
      make("LogRatioLinearSuction", log_r, force, log),
      make("LogAxesWithoutOffset", log_both, force, log),
      make("Slice", smooth, force, log, SceneRange{1.5, 2.6, 3.0, 40.0}),
      make("PointSlice", smooth, force, log, SceneRange{2.0, 2.0, 7.5, 7.5}),
      make("NoWBaseTable", fine_w, force, log),
      make("SingleStencil", minimal, force, log, std::nullopt, false),
  };
  return cases;
}

std::vector<test::Sample> batched_points(const TableGrid& grid, const Interpolator& interp,
                                         double r_lo, double r_hi, double s_lo, double s_hi) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<test::Sample> v;
  auto gaps_at = [&](double r, double s) {
    const PairPoint p = interp.prepare(r, s);
    const double rg = p.status == LookupStatus::kOk ? p.rupture_gap : 0.1;
    const double span = p.status == LookupStatus::kOk ? p.span : 0.2;
    const double w = u(rng), w_node = grid.w.value(static_cast<int>(u(rng) * (grid.w.size() - 1)));
    for (double d : {rg - w * w * span, rg, rg - span, std::nextafter(rg, 1.0),
                     std::nextafter(rg - span, -1.0), rg - w_node * w_node * span})
      v.push_back({r, s, d});
  };
  for (int k = 0; k < 400; ++k)
    gaps_at(r_lo + u(rng) * (r_hi - r_lo), s_lo + u(rng) * (s_hi - s_lo));
  for (int i = 0; i < grid.ratio.size(); ++i)
    for (int j = 0; j < grid.suction.size(); ++j) {
      const double r = grid.ratio.value(i), s = grid.suction.value(j);
      if (r >= r_lo && r <= r_hi && s >= s_lo && s <= s_hi) gaps_at(r, s);
    }
  for (double r : {r_lo, r_hi, std::nextafter(r_lo, 10.0), std::nextafter(r_hi, 0.0)})
    for (double s : {s_lo, s_hi, std::nextafter(s_lo, 1e9), std::nextafter(s_hi, 0.0)})
      gaps_at(r, s);
  const double inf = std::numeric_limits<double>::infinity();
  for (const test::Sample& q :
       std::initializer_list<test::Sample>{{std::nextafter(r_lo, 0.0), s_lo, 0.0},
                                           {r_hi, std::nextafter(s_hi, 1e9), 0.0},
                                           {kNaN, s_lo, 0.0},
                                           {r_lo, kNaN, 0.0},
                                           {r_lo, s_lo, kNaN},
                                           {r_lo, s_lo, inf},
                                           {r_lo, s_lo, -inf}})
    v.push_back(q);
  std::shuffle(v.begin(), v.end(), rng);
  std::vector<test::Sample> sorted = v;
  std::sort(sorted.begin(), sorted.end(), [](const test::Sample& a, const test::Sample& b) {
    return a.r < b.r || (a.r == b.r && a.s < b.s);
  });
  v.insert(v.end(), sorted.begin(), sorted.end());
  return v;
}

void PrintTo(const BatchedCase& c, std::ostream* os) {
  *os << c.name;
}

class BatchedPointLookups : public ::testing::TestWithParam<BatchedCase> {};

// A case's table, with its failed nodes and column.
BridgeTable batched_table(const BatchedCase& c) {
  BridgeTable table = synthetic::make_table(c.grid);
  const int nr = c.grid.ratio.size(), ns = c.grid.suction.size(), nw = c.grid.w.size();
  if (c.failures) {
    table.set_node_status(nr / 2, ns / 2, nw / 2, NodeStatus::kSolverFailure);
    table.node_quantities(nr / 2, ns / 2, nw / 2).force = kNaN;
    table.set_node_status(nr - 2, ns - 3, nw - 1, NodeStatus::kSolverFailure);
    table.set_column_failed(nr - 4, 3);
  }
  return table;
}

Interpolator batched_interpolator(const BatchedCase& c, const BridgeTable& table,
                                  FieldMask fields) {
  return c.slice ? Interpolator(table, *c.slice, fields, c.mapping)
                 : Interpolator(table, fields, c.mapping);
}

// batched_points() over the case's table or slice.
std::vector<test::Sample> batched_points(const BatchedCase& c, const Interpolator& interp) {
  const double r_lo = c.slice ? c.slice->ratio_min : c.grid.ratio.min();
  const double r_hi = c.slice ? c.slice->ratio_max : c.grid.ratio.max();
  const double s_lo = c.slice ? c.slice->suction_min : c.grid.suction.min();
  const double s_hi = c.slice ? c.slice->suction_max : c.grid.suction.max();
  return batched_points(c.grid, interp, r_lo, r_hi, s_lo, s_hi);
}

TEST_P(BatchedPointLookups, AgreeWithSingleLookupsBitForBit) {
  const BatchedCase& c = GetParam();
  const Interpolator interp = batched_interpolator(c, batched_table(c), c.fields);
  const std::vector<test::Sample> points = batched_points(c, interp);
  std::array<std::size_t, 8> seen{};
  for (const int n : {4, 5, 8, 12, 43, 64}) {
    for (std::size_t k0 = 0; k0 < points.size(); k0 += n) {
      const int m = static_cast<int>(std::min<std::size_t>(n, points.size() - k0));
      std::vector<double> r(m), s(m), d(m), f(m, -1.0);
      std::vector<LookupStatus> st(m);
      for (int k = 0; k < m; ++k) {
        r[k] = points[k0 + k].r;
        s[k] = points[k0 + k].s;
        d[k] = points[k0 + k].d;
      }
      interp.force(m, r.data(), s.data(), d.data(), f.data(), st.data());
      for (int k = 0; k < m; ++k) {
        double f_single = -2.0;
        ASSERT_EQ(st[k], interp.force(r[k], s[k], d[k], f_single))
            << "batch " << n << ", point " << k0 + k << ": " << r[k] << " " << s[k] << " " << d[k];
        ASSERT_TRUE(std::bit_cast<std::uint64_t>(f[k]) == std::bit_cast<std::uint64_t>(f_single))
            << "batch " << n << ", point " << k0 + k << ": " << f[k] << " vs " << f_single;
        ++seen[static_cast<int>(st[k])];
      }
    }
  }
  // Every case was met (a force-less interpolator answers kFieldNotStored to everything).
  if (!c.fields.contains(Field::kForce)) {
    EXPECT_EQ(seen[static_cast<int>(LookupStatus::kFieldNotStored)], 6 * points.size());
    return;
  }
  for (LookupStatus st : {LookupStatus::kOk, LookupStatus::kNoBridge, LookupStatus::kOutOfRange,
                          LookupStatus::kGapBelowRange}) {
    EXPECT_GT(seen[static_cast<int>(st)], 0) << to_string(st);
  }
  if (c.failures && !c.slice) {
    EXPECT_GT(seen[static_cast<int>(LookupStatus::kFailedNode)], 0);
  }
}

// lookup(n, r, s, d, mask, out, status) against n single lookup(r, s, d, mask, out), memcmp'd
// over the whole BridgeQuantities (fields outside the mask untouched, requested ones zeroed on
// failure), on the case's tables and points with the case's fields and with all fields held,
// for masks of every field, the held ones, a subset and force alone, in batches of 1, 5, 16
// and 64 (one call of 0 writes nothing).
TEST_P(BatchedPointLookups, AllFieldsAgreeWithSingleLookupsBitForBit) {
  const BatchedCase& c = GetParam();
  const BridgeTable table = batched_table(c);
  BridgeQuantities before;  // what the outputs hold before a lookup: set, distinct bits
  for (std::size_t i = 0; i < kQuantityCount; ++i) before.*kQuantities[i].member = -1.0 - i;
  std::array<std::size_t, 8> seen{};
  for (const FieldMask fields : {c.fields, FieldMask::all()}) {
    const Interpolator interp = batched_interpolator(c, table, fields);
    const std::vector<test::Sample> points = batched_points(c, interp);
    const FieldMask subset{Field::kVolume, Field::kRuptureGap, Field::kMuSnwAxial,
                           Field::kMuGammaTransverse};
    for (const FieldMask mask :
         {FieldMask::all(), interp.fields(), subset, FieldMask{Field::kForce}}) {
      BridgeQuantities untouched = before;
      LookupStatus st_untouched = LookupStatus::kOk;
      interp.lookup(0, nullptr, nullptr, nullptr, mask, &untouched, &st_untouched);
      ASSERT_EQ(std::memcmp(&untouched, &before, sizeof before), 0);
      for (const int n : {1, 5, 16, 64}) {
        for (std::size_t k0 = 0; k0 < points.size(); k0 += n) {
          const int m = static_cast<int>(std::min<std::size_t>(n, points.size() - k0));
          std::vector<double> r(m), s(m), d(m);
          std::vector<BridgeQuantities> q(m, before);
          std::vector<LookupStatus> st(m);
          for (int k = 0; k < m; ++k) {
            r[k] = points[k0 + k].r;
            s[k] = points[k0 + k].s;
            d[k] = points[k0 + k].d;
          }
          interp.lookup(m, r.data(), s.data(), d.data(), mask, q.data(), st.data());
          for (int k = 0; k < m; ++k) {
            BridgeQuantities single = before;
            ASSERT_EQ(st[k], interp.lookup(r[k], s[k], d[k], mask, single))
                << "batch " << n << ", point " << k0 + k << ": " << r[k] << " " << s[k] << " "
                << d[k];
            ASSERT_EQ(std::memcmp(&q[k], &single, sizeof single), 0)
                << "batch " << n << ", point " << k0 + k << ": " << r[k] << " " << s[k] << " "
                << d[k] << ", mask " << mask.bits();
            ++seen[static_cast<int>(st[k])];
          }
        }
      }
    }
  }
  for (LookupStatus st : {LookupStatus::kOk, LookupStatus::kNoBridge, LookupStatus::kOutOfRange,
                          LookupStatus::kGapBelowRange, LookupStatus::kFieldNotStored}) {
    if (st == LookupStatus::kFieldNotStored && c.fields == FieldMask::all()) continue;
    EXPECT_GT(seen[static_cast<int>(st)], 0) << to_string(st);
  }
  if (c.failures && !c.slice) {
    EXPECT_GT(seen[static_cast<int>(LookupStatus::kFailedNode)], 0);
  }
}

INSTANTIATE_TEST_SUITE_P(Interpolator, BatchedPointLookups, ::testing::ValuesIn(batched_cases()),
                         [](const ::testing::TestParamInfo<BatchedCase>& param) {
                           return param.param.name;
                         });

TEST(Interpolator, GapCellReportsFailedNodesAndEmptyPairs) {
  const TableGrid grid = test::small_grid(10, 12, 10);
  BridgeTable table = synthetic::make_table(grid);
  table.set_node_status(5, 6, 4, NodeStatus::kSolverFailure);
  table.node_quantities(5, 6, 4).force = kNaN;
  const Interpolator interp(table);
  const PairPoint pair = interp.prepare(grid.ratio.value(5), grid.suction.value(6));
  ASSERT_EQ(pair.status, LookupStatus::kOk);
  GapCell cell;
  double f = 0;
  // From a good stencil into the failed one and back: the failure is reported each time.
  // (Node 1, not the rupture node 0: the interpolated d_rupt may be an ulp below node 0's.)
  const double good = table.gap_at(5, 6, 1), bad = table.gap_at(5, 6, 4);
  double f_pair = 0, f_fresh = 0;
  ASSERT_EQ(interp.force(pair, good, f_pair), LookupStatus::kOk);
  ASSERT_EQ(fresh_cell_force(interp, pair, good, f_fresh), LookupStatus::kOk);
  EXPECT_EQ(interp.force(pair, cell, good, f), LookupStatus::kOk);
  EXPECT_EQ(f, f_fresh);
  EXPECT_NEAR(f, f_pair, 1e-5 * f_pair);  // the fit's error (GapCellFitIsWithinTheChebyshevBound)
  EXPECT_EQ(interp.force(pair, cell, bad, f), LookupStatus::kFailedNode);
  EXPECT_EQ(f, 0.0);
  EXPECT_EQ(interp.force(pair, cell, bad, f), LookupStatus::kFailedNode);
  EXPECT_EQ(interp.force(pair, cell, good, f), LookupStatus::kOk);
  EXPECT_EQ(f, f_fresh);
  // An unusable pair leaves an empty cell empty.
  GapCell empty;
  EXPECT_EQ(interp.force(interp.prepare(-1.0, 1.0), empty, good, f), LookupStatus::kOutOfRange);
  EXPECT_EQ(empty.interval, -1);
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
