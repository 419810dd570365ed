// The optimised lookups against a plain implementation of the documented
// scheme (README "Interpolation"): std::log / std::exp, scalar loops over the
// 64 nodes straight from the BridgeTable, no SIMD, no cached layouts. Any
// change of the kernels (instruction sets, exp/log, summation order, gap
// mapping) must keep them within rounding of it. CTest runs this binary on the
// AVX2 kernels and again with PENDULAR_TABLES_NO_AVX2=1 (the SSE2 ones).

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "kernel_sets.hpp"
#include "tables/interpolator.hpp"
#include "tables/synthetic.hpp"
#include "test_util.hpp"

namespace tables {
namespace {

/// Weights of the 4-point Lagrange stencil of an axis coordinate.
struct Stencil1 {
  int base = 0;
  std::array<double, 4> w{};
};

Stencil1 stencil(double u, int n) {
  Stencil1 st;
  st.base = std::clamp(static_cast<int>(std::floor(u)) - 1, 0, n - 4);
  const double t = u - st.base;
  for (int i = 0; i < 4; ++i) {
    double w = 1.0;
    for (int j = 0; j < 4; ++j) {
      if (j != i) w *= (t - j) / (i - j);
    }
    st.w[static_cast<std::size_t>(i)] = w;
  }
  return st;
}

Stencil1 axis_stencil(const Axis& axis, double v) {
  const double u = (axis.mapped(v) - axis.mapped_min()) * axis.inv_spacing();
  return stencil(u, axis.size());
}

/// The scheme, evaluated naively. Field modes are chosen from the table as the
/// README says: ln|v| when every ok node has one strict sign, else v / v(w = 0)
/// times the ln-interpolated column scale when the rupture nodes share one
/// sign, else v; volume minus the lens when the table says so.
class Reference {
 public:
  Reference(const BridgeTable& table, ValueMapping mapping) : table_(table) {
    const auto it = table.attributes().find(kVolumeIncludesLensAttribute);
    lens_ = it != table.attributes().end() && std::holds_alternative<double>(it->second) &&
            std::get<double>(it->second) != 0.0;
    for (std::size_t f = 0; f < kQuantityCount; ++f) {
      mode_[f] = Mode::kLinear;
      if (mapping == ValueMapping::kLinear || field_at(f) == Field::kRuptureGap) continue;
      bool pos = true, neg = true;
      for (int i = 0; i < table.ratio_size(); ++i) {
        for (int j = 0; j < table.suction_size(); ++j) {
          for (int k = 0; k < table.w_size(); ++k) {
            if (table.node_status(i, j, k) != NodeStatus::kOk) continue;
            const double v = node_value(i, j, k, f);
            pos &= v > 0.0;
            neg &= v < 0.0;
          }
        }
      }
      if (pos || neg) {
        mode_[f] = Mode::kLog;
        sign_[f] = pos ? 1.0 : -1.0;
        continue;
      }
      bool pos0 = true, neg0 = true;
      for (int i = 0; i < table.ratio_size(); ++i) {
        for (int j = 0; j < table.suction_size(); ++j) {
          const double v = table.node_quantities(i, j, 0).*kQuantities[f].member;
          pos0 &= v > 0.0;
          neg0 &= v < 0.0;
        }
      }
      if (pos0 || neg0) {
        mode_[f] = Mode::kScaled;
        sign_[f] = pos0 ? 1.0 : -1.0;
      }
    }
    rupture_log_ = mapping == ValueMapping::kLogWhereSigned;
    for (double d : table.rupture_surface()) rupture_log_ &= d > 0.0;
  }

  bool is_log(std::size_t f) const { return mode_[f] == Mode::kLog; }

  double rupture_gap(double r, double s) const {
    const Stencil1 sr = axis_stencil(table_.ratio_axis(), r);
    const Stencil1 ss = axis_stencil(table_.suction_axis(), s);
    const double x = rs_sum(sr, ss, [&](int i, int j) {
      return rupture_log_ ? std::log(table_.rupture_gap(i, j)) : table_.rupture_gap(i, j);
    });
    return rupture_log_ ? std::exp(x) : x;
  }

  /// Status kOk, kNoBridge or kGapBelowRange (the tables here have no failed nodes).
  LookupStatus lookup(double r, double s, double d, BridgeQuantities& q) const {
    const Stencil1 sr = axis_stencil(table_.ratio_axis(), r);
    const Stencil1 ss = axis_stencil(table_.suction_axis(), s);
    auto rs = [&](auto&& value) { return rs_sum(sr, ss, value); };
    const double d_rupt = rupture_gap(r, s);
    if (d > d_rupt) return LookupStatus::kNoBridge;
    const double span = gap_span(d_rupt, table_.gap_min(), table_.overlap_factor());
    if (d_rupt - d > span) return LookupStatus::kGapBelowRange;
    const Stencil1 sw =
        stencil(std::sqrt((d_rupt - d) / span) * (table_.w_size() - 1), table_.w_size());
    for (std::size_t f = 0; f < kQuantityCount; ++f) {
      if (field_at(f) == Field::kRuptureGap) {
        q.rupture_gap = d_rupt;
        continue;
      }
      double sum = 0.0;
      for (int a = 0; a < 4; ++a) {
        for (int b = 0; b < 4; ++b) {
          for (int c = 0; c < 4; ++c) {
            const int i = sr.base + a, j = ss.base + b, k = sw.base + c;
            double v = node_value(i, j, k, f);
            if (mode_[f] == Mode::kLog) v = std::log(sign_[f] * v);
            if (mode_[f] == Mode::kScaled) v /= node_value(i, j, 0, f);
            sum += sr.w[static_cast<std::size_t>(a)] * ss.w[static_cast<std::size_t>(b)] *
                   sw.w[static_cast<std::size_t>(c)] * v;
          }
        }
      }
      if (mode_[f] == Mode::kLog) sum = sign_[f] * std::exp(sum);
      if (mode_[f] == Mode::kScaled) {
        sum *=
            sign_[f] *
            std::exp(rs([&](int i, int j) { return std::log(sign_[f] * node_value(i, j, 0, f)); }));
      }
      if (lens_ && field_at(f) == Field::kVolume) sum += lens_volume(r, d);
      q.*kQuantities[f].member = sum;
    }
    return LookupStatus::kOk;
  }

 private:
  enum class Mode { kLinear, kLog, kScaled };
  template <class Value>
  static double rs_sum(const Stencil1& sr, const Stencil1& ss, Value&& value) {
    double sum = 0.0;
    for (int a = 0; a < 4; ++a) {
      for (int b = 0; b < 4; ++b) {
        sum += sr.w[static_cast<std::size_t>(a)] * ss.w[static_cast<std::size_t>(b)] *
               value(sr.base + a, ss.base + b);
      }
    }
    return sum;
  }
  double node_value(int i, int j, int k, std::size_t f) const {
    double v = table_.node_quantities(i, j, k).*kQuantities[f].member;
    if (lens_ && field_at(f) == Field::kVolume) {
      v -= lens_volume(table_.ratio_axis().value(i), table_.gap_at(i, j, k));
    }
    return v;
  }

  const BridgeTable& table_;
  bool lens_ = false;
  bool rupture_log_ = false;
  std::array<Mode, kQuantityCount> mode_{};
  std::array<double, kQuantityCount> sign_{};
};

struct Case {
  const char* name;
  double overlap_factor;
  bool lens;  // volume_includes_lens set: volume - lens changes sign, so it is scaled
  ValueMapping mapping;
};

class MatchesReference : public ::testing::TestWithParam<Case> {};

// Every field, every path (r, s, d), prepared pairs, masks and a slice, at
// random points from the deepest tabulated overlap to rupture, and at nodes.
TEST_P(MatchesReference, EveryFieldToRounding) {
  const Case c = GetParam();
  TableGrid grid;
  grid.theta = 0.3;
  grid.ratio = Axis::log(1.0, 4.0, 9, 0.0);
  grid.suction = Axis::log(0.0, 300.0, 17, 0.5);
  grid.w = Axis::linear(0.0, 1.0, 11);
  grid.gap_min = -0.05;
  grid.overlap_factor = c.overlap_factor;
  BridgeTable table = synthetic::make_table(grid);
  if (c.lens) table.attributes()[kVolumeIncludesLensAttribute] = 1.0;
  const Reference ref(table, c.mapping);
  const Interpolator interp(table, FieldMask::all(), c.mapping);
  const SceneRange range{1.2, 2.5, 2.0, 40.0};
  const Interpolator slice(table, range, FieldMask{Field::kForce, Field::kVolume}, c.mapping);
  const Interpolator volume_only(table, FieldMask{Field::kVolume}, c.mapping);
  std::array<double, kQuantityCount> scale{};
  for (const BridgeQuantities& q : table.nodes()) {
    for (std::size_t f = 0; f < kQuantityCount; ++f) {
      scale[f] = std::max(scale[f], std::abs(q.*kQuantities[f].member));
    }
  }
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double worst = 0.0;  // largest deviation in units of the tolerance's scale
  int compared = 0;
  for (int n = 0; n < 6000; ++n) {
    double r, s;
    if (n % 10 == 0) {  // a node of the table
      r = grid.ratio.value(static_cast<int>(unit(rng) * grid.ratio.size()) % grid.ratio.size());
      s = grid.suction.value(static_cast<int>(unit(rng) * grid.suction.size()) %
                             grid.suction.size());
    } else {
      r = grid.ratio.unmapped(grid.ratio.mapped_min() +
                              unit(rng) * (grid.ratio.mapped_max() - grid.ratio.mapped_min()));
      s = grid.suction.unmapped(grid.suction.mapped_min() +
                                unit(rng) *
                                    (grid.suction.mapped_max() - grid.suction.mapped_min()));
      r = std::clamp(r, grid.ratio.min(), grid.ratio.max());
      s = std::clamp(s, grid.suction.min(), grid.suction.max());
    }
    double d_rupt = 0.0;
    ASSERT_EQ(interp.rupture_gap(r, s, d_rupt), LookupStatus::kOk);
    const double d_rupt_ref = ref.rupture_gap(r, s);
    EXPECT_NEAR(d_rupt, d_rupt_ref, 1e-13 * d_rupt);
    // Compared at the same distance to rupture, num = d_rupt - d: near rupture
    // the quantities go like sqrt(num), so the ulp by which the two surfaces
    // may differ would dominate a comparison at the same d.
    const double span = gap_span(d_rupt, grid.gap_min, grid.overlap_factor);
    const double w = n % 7 == 0 ? 0.0 : n % 7 == 1 ? 1e-7 * unit(rng) : unit(rng) * (1.0 - 1e-9);
    const double d = d_rupt - w * w * span;
    BridgeQuantities expected, got, pair_got, volume;
    const LookupStatus st_ref = ref.lookup(r, s, d_rupt_ref - (d_rupt - d), expected);
    ASSERT_EQ(st_ref, LookupStatus::kOk) << r << " " << s << " " << d;
    ASSERT_EQ(interp.lookup(r, s, d, got), LookupStatus::kOk);
    const PairPoint pair = interp.prepare(r, s);
    ASSERT_EQ(interp.lookup(pair, d, FieldMask::all(), pair_got), LookupStatus::kOk);
    double force = 0.0, pair_force = 0.0;
    ASSERT_EQ(interp.force(r, s, d, force), LookupStatus::kOk);
    ASSERT_EQ(interp.force(pair, d, pair_force), LookupStatus::kOk);
    ASSERT_EQ(volume_only.lookup(r, s, d, volume), LookupStatus::kOk);
    ++compared;
    for (std::size_t f = 0; f < kQuantityCount; ++f) {
      const double e = expected.*kQuantities[f].member;
      const double g = got.*kQuantities[f].member;
      // ln-interpolated fields to 1e-13 relative; others (which may cross 0)
      // to 1e-13 of their largest node value.
      const double tol_scale =
          ref.is_log(f) || field_at(f) == Field::kRuptureGap ? std::abs(e) : std::abs(e) + scale[f];
      EXPECT_LE(std::abs(g - e), 1e-13 * tol_scale) << kQuantities[f].name << " at r " << r << " s "
                                                    << s << " d " << d << ": " << g << " vs " << e;
      worst = std::max(worst, std::abs(g - e) / tol_scale);
      EXPECT_EQ(pair_got.*kQuantities[f].member, g) << kQuantities[f].name;
    }
    EXPECT_EQ(force, got.force);
    EXPECT_EQ(pair_force, got.force);
    EXPECT_EQ(volume.volume, got.volume);
    const bool inside = r >= range.ratio_min && r <= range.ratio_max && s >= range.suction_min &&
                        s <= range.suction_max;
    if (inside) {
      BridgeQuantities sliced;
      ASSERT_EQ(slice.lookup(r, s, d, sliced), LookupStatus::kOk);
      EXPECT_EQ(sliced.force, got.force);
      EXPECT_EQ(sliced.volume, got.volume);
    }
  }
  EXPECT_GT(compared, 5000);
  fmt::print("[ worst    ] {:.2e} (relative to the tolerance's scale) on {} kernels\n", worst,
             interp.uses_avx512() ? "AVX-512"
             : interp.uses_avx2() ? "AVX2"
                                  : "SSE2");
}

INSTANTIATE_TEST_SUITE_P(
    Tables, MatchesReference,
    ::testing::Values(Case{"Plain", 0.0, false, ValueMapping::kLogWhereSigned},
                      Case{"OverlapFactor", 4.0, false, ValueMapping::kLogWhereSigned},
                      Case{"ScaledVolume", 4.0, true, ValueMapping::kLogWhereSigned},
                      Case{"Linear", 0.0, true, ValueMapping::kLinear}),
    [](const ::testing::TestParamInfo<Case>& param) { return std::string(param.param.name); });

// The AVX-512 all-fields kernels do the AVX2 operations on wider registers:
// the same bits. SSE2 (no FMA) differs by rounding only.
TEST(Interpolator, KernelSetsAgree) {
  const TableGrid grid = test::kernel_sets_grid(4.0);
  BridgeTable table = synthetic::make_table(grid);
  table.attributes()[kVolumeIncludesLensAttribute] = 1.0;
  const test::KernelSetInterpolators kernel_sets(table);
  const Interpolator &fastest = kernel_sets.fastest, &avx2 = kernel_sets.avx2,
                     &sse2 = kernel_sets.sse2;
  EXPECT_FALSE(avx2.uses_avx512());
  EXPECT_FALSE(sse2.uses_avx2());
  if (!fastest.uses_avx512()) GTEST_LOG_(INFO) << "no AVX-512F here: AVX2 compared with itself";
  for (const auto& p : test::random_samples(grid, 3000, 0.0)) {
    BridgeQuantities a, b, c;
    const LookupStatus st = fastest.lookup(p.r, p.s, p.d, a);
    ASSERT_EQ(avx2.lookup(p.r, p.s, p.d, b), st);
    ASSERT_EQ(sse2.lookup(p.r, p.s, p.d, c), st);
    if (st != LookupStatus::kOk) continue;
    for (const QuantityInfo& q : kQuantities) {
      EXPECT_EQ(a.*q.member, b.*q.member) << q.name;
      EXPECT_NEAR(c.*q.member, b.*q.member, 1e-12 * (std::abs(b.*q.member) + 1e-3)) << q.name;
    }
  }
}

// GapCell lookups, single and batched (groups of 8 and 4 in lanes, refits one by one) along
// drifting gaps: AVX-512 and AVX2 give the same bits (the DEM's results must not depend on
// the CPU's kernel set), SSE2 (no FMA) the same to rounding.
TEST(Interpolator, GapCellKernelSetsAgree) {
  const TableGrid grid = test::kernel_sets_grid();
  const BridgeTable table = synthetic::make_table(grid);
  const test::KernelSetInterpolators kernel_sets(table);
  const Interpolator &fastest = kernel_sets.fastest, &avx2 = kernel_sets.avx2,
                     &sse2 = kernel_sets.sse2;
  const Interpolator* sets[3] = {&fastest, &avx2, &sse2};
  const auto samples = test::random_samples(grid, 61, 0.05);
  const int n = static_cast<int>(samples.size());
  std::vector<PairPoint> pairs[3];
  std::vector<GapCell> batched[3], single[3];
  std::vector<const PairPoint*> pair_ptr[3];
  std::vector<GapCell*> cell_ptr[3];
  for (int k = 0; k < 3; ++k) {
    for (const auto& p : samples) pairs[k].push_back(sets[k]->prepare(p.r, p.s));
    batched[k].resize(n);
    single[k].resize(n);
    for (int j = 0; j < n; ++j) {
      pair_ptr[k].push_back(&pairs[k][j]);
      cell_ptr[k].push_back(&batched[k][j]);
    }
  }
  std::vector<double> d(n), f[3];
  std::vector<LookupStatus> st[3];
  for (int k = 0; k < 3; ++k) {
    f[k].resize(n);
    st[k].resize(n);
  }
  int compared = 0;
  for (int step = 0; step < 400; ++step) {
    for (int j = 0; j < n; ++j) {
      const PairPoint& p = pairs[0][j];
      const double swing = j % 3 == 0 ? 0.6 : 0.01;  // some cross rupture and the deepest gap
      d[j] = p.rupture_gap - 0.5 * p.span + swing * p.span * std::sin(0.03 * step + j);
    }
    for (int k = 0; k < 3; ++k)
      sets[k]->force(n, pair_ptr[k].data(), cell_ptr[k].data(), d.data(), f[k].data(),
                     st[k].data());
    for (int j = 0; j < n; ++j) {
      ASSERT_EQ(st[1][j], st[0][j]);
      ASSERT_EQ(st[2][j], st[0][j]);
      ASSERT_EQ(f[1][j], f[0][j]) << "pair " << j << " d " << d[j];
      ASSERT_NEAR(f[2][j], f[0][j], 1e-13 * std::abs(f[0][j])) << "pair " << j << " d " << d[j];
      double one[3];
      for (int k = 0; k < 3; ++k)
        ASSERT_EQ(sets[k]->force(pairs[k][j], single[k][j], d[j], one[k]), st[0][j]);
      ASSERT_EQ(one[0], f[0][j]);
      ASSERT_EQ(one[1], f[0][j]);
      ASSERT_EQ(one[2], f[2][j]);
      compared += st[0][j] == LookupStatus::kOk;
    }
  }
  EXPECT_GT(compared, 10000);
}

}  // namespace
}  // namespace tables
