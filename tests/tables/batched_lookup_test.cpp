// Batched lookups: the forces of many pairs through their GapCells, and (r, s, d) points
// with any field mask, agree bit for bit and status for status with single lookups.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <optional>
#include <ostream>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "tables/interpolator.hpp"
#include "tables/synthetic.hpp"
#include "test_util.hpp"

namespace tables {
namespace {

using test::fresh_cell_force;
using test::kNaN;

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

}  // namespace
}  // namespace tables
