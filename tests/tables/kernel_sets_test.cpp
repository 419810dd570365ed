// The kernel sets against each other on the batched lookups: AVX-512 (8 points in lanes) and
// AVX2 (4) give the same bits, PairPoints included; SSE2 (no FMA, one point at a time) the
// same to rounding. Blocks mix common points (whole groups in lanes) with uncommon ones (out
// of range, beyond rupture, failed stencils), so that every fallback from 8 lanes to 4 to one
// point runs. The single lookups are compared across sets in reference_test.cpp.

#include "kernel_sets.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "tables/interpolator.hpp"
#include "tables/synthetic.hpp"
#include "test_util.hpp"

namespace tables {
namespace {

/// A table with lens volumes, failed nodes and a failed column.
BridgeTable damaged_table(const TableGrid& grid) {
  BridgeTable table = synthetic::make_table(grid);
  table.attributes()[kVolumeIncludesLensAttribute] = 1.0;
  const int nr = grid.ratio.size(), ns = grid.suction.size(), nw = grid.w.size();
  table.set_node_status(nr / 2, ns / 2, nw / 2, NodeStatus::kSolverFailure);
  table.set_node_status(nr - 2, ns - 3, nw - 1, NodeStatus::kSolverFailure);
  table.set_column_failed(nr - 4, 3);
  return table;
}

/// Random points with every 11th uncommon: out of range, NaN, beyond rupture or below range.
std::vector<test::Sample> mixed_samples(const TableGrid& grid, int count) {
  std::vector<test::Sample> samples = test::random_samples(grid, count, 0.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 5; k < samples.size(); k += 11) {
    switch (k % 4) {
      case 0:
        samples[k].r = 2 * grid.ratio.max();
        break;
      case 1:
        samples[k].s = nan;
        break;
      case 2:
        samples[k].d += 1.0;
        break;
      default:
        samples[k].d -= 1.0;
        break;
    }
  }
  return samples;
}

void expect_same_or_near(double fastest, double avx2, double sse2, bool bit_exact_sse2,
                         std::string_view what, std::size_t k) {
  EXPECT_EQ(std::bit_cast<std::uint64_t>(fastest), std::bit_cast<std::uint64_t>(avx2))
      << what << " at point " << k;
  if (bit_exact_sse2) {
    EXPECT_EQ(sse2, avx2) << what << " at point " << k;
  } else {
    EXPECT_NEAR(sse2, avx2, 1e-12 * (std::abs(avx2) + 1e-3)) << what << " at point " << k;
  }
}

class KernelSets : public ::testing::Test {
 protected:
  KernelSets()
      : grid_(test::kernel_sets_grid(4.0)),
        table_(damaged_table(grid_)),
        sets_(table_),
        samples_(mixed_samples(grid_, 1000)) {
    if (!fastest_.uses_avx512()) GTEST_LOG_(INFO) << "no AVX-512F here: AVX2 compared with itself";
    for (const test::Sample& p : samples_) {
      r_.push_back(p.r);
      s_.push_back(p.s);
      d_.push_back(p.d);
    }
  }
  TableGrid grid_;
  BridgeTable table_;
  test::KernelSetInterpolators sets_;
  const Interpolator &fastest_ = sets_.fastest, &avx2_ = sets_.avx2, &sse2_ = sets_.sse2;
  std::vector<test::Sample> samples_;
  std::vector<double> r_, s_, d_;
};

TEST_F(KernelSets, PairPointsAgreeBitForBit) {
  int ok = 0;
  for (const test::Sample& p : samples_) {
    const PairPoint a = fastest_.prepare(p.r, p.s), b = avx2_.prepare(p.r, p.s),
                    c = sse2_.prepare(p.r, p.s);
    ASSERT_EQ(a.status, b.status);
    ASSERT_EQ(c.status, b.status);
    if (a.status != LookupStatus::kOk) continue;
    ++ok;
    EXPECT_EQ(a.row, b.row);
    EXPECT_EQ(a.cell, b.cell);
    EXPECT_EQ(c.row, b.row);
    EXPECT_EQ(c.cell, b.cell);
    const double* members[3][4] = {{&a.rupture_gap, &a.span, &a.gap_scale, &a.ratio},
                                   {&b.rupture_gap, &b.span, &b.gap_scale, &b.ratio},
                                   {&c.rupture_gap, &c.span, &c.gap_scale, &c.ratio}};
    for (std::size_t m = 0; m < 4; ++m)
      expect_same_or_near(*members[0][m], *members[1][m], *members[2][m], false, "pair", m);
    for (std::size_t j = 0; j < 4; ++j) {
      expect_same_or_near(a.weight_r[j], b.weight_r[j], c.weight_r[j], false, "weight_r", j);
      expect_same_or_near(a.weight_s[j], b.weight_s[j], c.weight_s[j], false, "weight_s", j);
    }
  }
  EXPECT_GT(ok, 700);  // the failed column and nodes take some
}

TEST_F(KernelSets, BatchedForcesAgreeBitForBit) {
  const auto n = static_cast<int>(samples_.size());
  const Interpolator* interps[3] = {&fastest_, &avx2_, &sse2_};
  for (int chunk : {13, 64}) {
    std::vector<double> f[3];
    std::vector<LookupStatus> st[3];
    for (int k = 0; k < 3; ++k) {
      f[k].assign(samples_.size(), -1.0);
      st[k].assign(samples_.size(), LookupStatus::kOk);
      for (int k0 = 0; k0 < n; k0 += chunk) {
        const int m = std::min(chunk, n - k0);
        interps[k]->force(m, r_.data() + k0, s_.data() + k0, d_.data() + k0, f[k].data() + k0,
                          st[k].data() + k0);
      }
    }
    int ok = 0;
    for (std::size_t j = 0; j < samples_.size(); ++j) {
      ASSERT_EQ(st[1][j], st[0][j]) << "point " << j;
      ASSERT_EQ(st[2][j], st[0][j]) << "point " << j;
      ok += st[0][j] == LookupStatus::kOk;
      expect_same_or_near(f[0][j], f[1][j], f[2][j], st[0][j] != LookupStatus::kOk, "force", j);
    }
    EXPECT_GT(ok, 550);
  }
}

TEST_F(KernelSets, BatchedAllFieldsAgreeBitForBit) {
  const auto n = static_cast<int>(samples_.size());
  const Interpolator* interps[3] = {&fastest_, &avx2_, &sse2_};
  std::vector<BridgeQuantities> out[3];
  std::vector<LookupStatus> st[3];
  for (int k = 0; k < 3; ++k) {
    out[k].resize(samples_.size());
    st[k].resize(samples_.size());
    interps[k]->lookup(n, r_.data(), s_.data(), d_.data(), interps[k]->fields(), out[k].data(),
                       st[k].data());
  }
  int ok = 0;
  for (std::size_t j = 0; j < samples_.size(); ++j) {
    ASSERT_EQ(st[1][j], st[0][j]) << "point " << j;
    ASSERT_EQ(st[2][j], st[0][j]) << "point " << j;
    ok += st[0][j] == LookupStatus::kOk;
    for (const QuantityInfo& q : kQuantities) {
      expect_same_or_near(out[0][j].*q.member, out[1][j].*q.member, out[2][j].*q.member,
                          st[0][j] != LookupStatus::kOk, q.name, j);
    }
  }
  EXPECT_GT(ok, 550);
}

}  // namespace
}  // namespace tables
