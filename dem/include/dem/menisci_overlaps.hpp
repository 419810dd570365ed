#pragma once
// Validity of the pendular regime: menisci that meet on a grain.
//
// A bridge wets a spherical cap of half-angle δ (its filling angle on that sphere) around the
// direction from the sphere's centre to its partner's. The model holds while no two caps on one
// sphere meet; where they do, the liquid forms a merged cluster whose forces, volumes and μ
// tensors are not those of isolated bridges. Two caps of half-angles δ_a, δ_b around the unit
// directions n_a, n_b overlap when the angle between n_a and n_b is less than δ_a + δ_b (the
// test of cap_overlaps.hpp, which also gives the per-step fusion numbers of menisci_fusion.hpp).
//
// Output steps only: O(bridges + Σ_spheres k²), k the bridges of a sphere (about 10).

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "dem/capillary_measure.hpp"

namespace dem {

struct MenisciOverlaps {
  long long cap_pairs = 0;  ///< pairs of bridges whose caps overlap on a shared sphere
  long long spheres = 0;    ///< spheres carrying at least one such pair
  long long bridges = 0;    ///< bridges in at least one such pair
  /// Per bridge sample (same order): the number of other bridges whose cap overlaps its own,
  /// on either of its spheres. Zero for samples that are not ok (no filling angles).
  std::vector<std::uint32_t> per_bridge;
};

/// The overlapping caps of `bridges` (evaluated samples: δ1 on the smaller sphere, δ2 on the
/// larger) on spheres 0 … sphere_count - 1. Samples that are not ok are skipped.
MenisciOverlaps find_menisci_overlaps(std::size_t sphere_count,
                                      std::span<const BridgeSample> bridges);

}  // namespace dem
