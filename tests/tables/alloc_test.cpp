// Lookups must never allocate: count every global operator new while they run.
// A separate executable, so that the replaced operator new affects nothing else.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "tables/interpolator.hpp"
#include "tables/synthetic.hpp"
#include "test_util.hpp"

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}

namespace tables {
namespace {

TEST(Interpolator, LookupsNeverAllocate) {
  const TableGrid grid = test::small_grid();
  BridgeTable table = synthetic::make_table(grid);
  table.set_node_status(3, 3, 3, NodeStatus::kSolverFailure);  // exercise the failure path too
  const Interpolator interp(table);
  const Interpolator slice(table, SceneRange{1.2, 1.8, 0.0, 5.0}, FieldMask{Field::kForce});
  auto samples = test::random_samples(grid, 3000);
  samples.push_back({0.5, 1.0, 0.0});   // out of range
  samples.push_back({2.0, 1.0, 9.0});   // no bridge
  samples.push_back({2.0, 1.0, -1.0});  // below gap_min
  double sum = 0;
  long statuses = 0;
  allocations = 0;
  counting = true;
  for (const auto& p : samples) {
    double f = 0;
    BridgeQuantities q;
    statuses += static_cast<int>(interp.force(p.r, p.s, p.d, f));
    statuses += static_cast<int>(interp.lookup(p.r, p.s, p.d, q));
    statuses += static_cast<int>(interp.lookup(p.r, p.s, p.d, FieldMask{Field::kVolume}, q));
    statuses += static_cast<int>(slice.force(p.r, p.s, p.d, f));
    const PairPoint pair = interp.prepare(p.r, p.s);
    statuses += static_cast<int>(interp.force(pair, p.d, f));
    GapCell cell;
    statuses += static_cast<int>(interp.force(pair, cell, p.d, f));
    // 9 cells: empty ones refitted one by one, then, filled, a group of 8 (AVX-512) or two of
    // 4 (AVX2) in lanes, and a tail.
    constexpr int kCells = 9;
    const PairPoint* pairs[kCells];
    GapCell cells[kCells];
    GapCell* cell_ptr[kCells];
    double gaps[kCells];
    for (int k = 0; k < kCells; ++k) {
      pairs[k] = &pair;
      cell_ptr[k] = cells + k;
      gaps[k] = p.d;
    }
    double forces[kCells];
    LookupStatus batch[kCells];
    interp.force(kCells, pairs, cell_ptr, gaps, forces, batch);
    interp.force(kCells, pairs, cell_ptr, gaps, forces, batch);
    statuses += static_cast<int>(batch[kCells - 1]);
    const double rs[1] = {p.r}, ss[1] = {p.s}, ds[1] = {p.d};
    interp.force(1, rs, ss, ds, forces, batch);
    statuses += static_cast<int>(batch[0]);
    interp.lookup(1, rs, ss, ds, FieldMask::all(), &q, batch);
    statuses += static_cast<int>(batch[0]);
    sum += f + q.volume;
  }
  counting = false;
  EXPECT_EQ(allocations.load(), 0);
  EXPECT_GT(statuses, 0);
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
}  // namespace tables
