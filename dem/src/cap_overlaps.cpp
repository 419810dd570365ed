#include "dem/cap_overlaps.hpp"

#include <cmath>
#include <numbers>

namespace dem {

CapOverlapCounts CapOverlapCounter::count(std::size_t sphere_count,
                                          std::span<const BridgeCaps> bridges,
                                          std::vector<std::uint32_t>& per_bridge) {
  CapOverlapCounts out;
  per_bridge.assign(bridges.size(), 0);
  // Caps grouped by sphere (counting sort: offsets, then fill).
  begin_.assign(sphere_count + 1, 0);
  for (const BridgeCaps& b : bridges) {
    if (!b.wet) continue;
    ++begin_[b.first + 1];
    ++begin_[b.second + 1];
  }
  for (std::size_t s = 0; s < sphere_count; ++s) begin_[s + 1] += begin_[s];
  caps_.resize(begin_[sphere_count]);
  fill_.assign(begin_.begin(), begin_.end() - 1);
  auto cap = [](std::uint32_t bridge, const Vec3& axis, double half_angle) {
    return Cap{bridge, axis, half_angle, std::cos(half_angle), std::sin(half_angle)};
  };
  for (std::size_t k = 0; k < bridges.size(); ++k) {
    const BridgeCaps& b = bridges[k];
    if (!b.wet) continue;
    const auto index = static_cast<std::uint32_t>(k);
    caps_[fill_[b.first]++] = cap(index, b.direction, b.delta_first);
    caps_[fill_[b.second]++] = cap(index, -b.direction, b.delta_second);
  }
  for (std::size_t s = 0; s < sphere_count; ++s) {
    bool any = false;
    for (std::uint32_t a = begin_[s]; a < begin_[s + 1]; ++a) {
      for (std::uint32_t c = a + 1; c < begin_[s + 1]; ++c) {
        const Cap &ca = caps_[a], &cc = caps_[c];
        // angle(n_a, n_c) < δ_a + δ_c  <=>  n_a · n_c > cos(δ_a + δ_c), cos decreasing on [0, π].
        const double cos_sum = ca.cos_half * cc.cos_half - ca.sin_half * cc.sin_half;
        const bool overlap =
            ca.half_angle + cc.half_angle >= std::numbers::pi || dot(ca.axis, cc.axis) > cos_sum;
        if (!overlap) continue;
        any = true;
        ++out.cap_pairs;
        ++per_bridge[ca.bridge];
        ++per_bridge[cc.bridge];
      }
    }
    out.spheres += any;
  }
  for (std::uint32_t n : per_bridge) out.bridges += n > 0;
  return out;
}

}  // namespace dem
