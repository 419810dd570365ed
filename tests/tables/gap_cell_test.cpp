// GapCell, the cached fit of a pair's force along its gap: a function of the gap alone,
// within the fit's Chebyshev error bound, with failed nodes and unusable pairs reported.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "tables/interpolator.hpp"
#include "tables/synthetic.hpp"
#include "test_util.hpp"

namespace tables {
namespace {

using test::fresh_cell_force;
using test::kInf;
using test::kNaN;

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

}  // namespace
}  // namespace tables
