#pragma once
// What the kernel-set comparisons share (kernel_sets_test.cpp, reference_test.cpp): one table's
// interpolators on each kernel set the CPU offers, and the grid they compare on.

#include <cstdlib>
#include <string>

#include "tables/bridge_table.hpp"
#include "tables/interpolator.hpp"
#include "test_util.hpp"

namespace tables::test {

/// An interpolator built with the environment variable `variable` set to 1 (the kernel set is
/// chosen at construction: PENDULAR_TABLES_NO_AVX512, PENDULAR_TABLES_NO_AVX2), then restored.
inline Interpolator built_with(const char* variable, const BridgeTable& table) {
  const char* old = std::getenv(variable);
  const std::string saved = old != nullptr ? old : "";
  ::setenv(variable, "1", 1);
  Interpolator interp(table);
  if (old != nullptr) {
    ::setenv(variable, saved.c_str(), 1);
  } else {
    ::unsetenv(variable);
  }
  return interp;
}

/// One table on the three kernel sets: the fastest the CPU has (AVX-512 where it exists), AVX2
/// and SSE2. On a CPU without AVX-512F, `fastest` is AVX2 too (compared with itself).
struct KernelSetInterpolators {
  explicit KernelSetInterpolators(const BridgeTable& table)
      : fastest(table),
        avx2(built_with("PENDULAR_TABLES_NO_AVX512", table)),
        sse2(built_with("PENDULAR_TABLES_NO_AVX2", table)) {}
  Interpolator fastest, avx2, sse2;
};

/// The comparisons' grid: 9 × 17 × 11 nodes (small_grid), optionally with deep overlaps.
inline TableGrid kernel_sets_grid(double overlap_factor = 0.0) {
  TableGrid grid = small_grid(9, 17, 11);
  grid.overlap_factor = overlap_factor;
  return grid;
}

}  // namespace tables::test
