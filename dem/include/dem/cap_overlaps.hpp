#pragma once
// The wetted caps of capillary bridges and the test of their overlap: the one implementation
// behind the output-step detection (menisci_overlaps.hpp) and the per-step fusion numbers of
// Yade's convention (menisci_fusion.hpp, Simulation::fusion_numbers).
//
// A bridge between spheres i and j wets, on sphere i, the spherical cap of half-angle δ_i (its
// filling angle there) around the unit direction from i's centre to j's. Two caps of
// half-angles δ_a, δ_b around the unit directions n_a, n_b on one sphere overlap when the angle
// between n_a and n_b is less than δ_a + δ_b (always when δ_a + δ_b >= π).
//
// O(bridges + Σ_spheres k²), k the bridges of a sphere.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "dem/vec3.hpp"

namespace dem {

/// The two wetted caps of one bridge.
struct BridgeCaps {
  std::uint32_t first = 0, second = 0;  ///< its spheres
  Vec3 direction;                       ///< unit, from the centre of `first` to that of `second`
  double delta_first = 0.0;             ///< rad, filling angle on `first` (cap around direction)
  double delta_second = 0.0;            ///< rad, filling angle on `second` (around -direction)
  bool wet = false;                     ///< false: no caps (no bridge, or no filling angles)
};

struct CapOverlapCounts {
  long long cap_pairs = 0;  ///< pairs of bridges whose caps overlap on a shared sphere
  long long spheres = 0;    ///< spheres carrying at least one such pair
  long long bridges = 0;    ///< bridges in at least one such pair
};

/// Counts overlapping caps with buffers kept between calls: allocation-free once they have grown
/// to the largest input.
class CapOverlapCounter {
 public:
  /// The overlaps of the wet entries of `bridges` on spheres 0 … sphere_count - 1. `per_bridge`
  /// is resized to bridges.size(): per entry, the number of other bridges whose cap overlaps its
  /// own, on either of its spheres (Yade's fusion number; 0 for entries that are not wet).
  CapOverlapCounts count(std::size_t sphere_count, std::span<const BridgeCaps> bridges,
                         std::vector<std::uint32_t>& per_bridge);

 private:
  // One cap on one sphere: the bridge it belongs to, its axis and half-angle.
  struct Cap {
    std::uint32_t bridge;
    Vec3 axis;                  // unit, from the sphere's centre towards the partner's
    double half_angle;          // rad
    double cos_half, sin_half;  // cos δ, sin δ: cos(δ_a + δ_b) without a cos per pair
  };
  std::vector<std::uint32_t> begin_, fill_;  // caps of sphere s: [begin_[s], begin_[s + 1])
  std::vector<Cap> caps_;
};

}  // namespace dem
