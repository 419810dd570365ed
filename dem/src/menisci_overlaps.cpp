#include "dem/menisci_overlaps.hpp"

#include <cmath>
#include <numbers>

namespace dem {

namespace {

// One wetted cap on one sphere: the bridge it belongs to, its axis and half-angle.
struct Cap {
  std::uint32_t bridge;
  Vec3 axis;                  // unit, from the sphere's centre towards the partner's
  double half_angle;          // rad, the bridge's filling angle δ on this sphere
  double cos_half, sin_half;  // cos δ, sin δ: cos(δ_a + δ_b) without a cos per pair
};

Cap make_cap(std::uint32_t bridge, const Vec3& axis, double half_angle) {
  return {bridge, axis, half_angle, std::cos(half_angle), std::sin(half_angle)};
}

}  // namespace

MenisciOverlaps find_menisci_overlaps(std::size_t sphere_count,
                                      std::span<const BridgeSample> bridges) {
  MenisciOverlaps out;
  out.per_bridge.assign(bridges.size(), 0);
  // Caps grouped by sphere (counting sort: offsets, then fill).
  std::vector<std::uint32_t> begin(sphere_count + 1, 0);
  for (const BridgeSample& b : bridges) {
    if (!b.ok) continue;
    ++begin[b.first + 1];
    ++begin[b.second + 1];
  }
  for (std::size_t s = 0; s < sphere_count; ++s) begin[s + 1] += begin[s];
  std::vector<Cap> caps(begin[sphere_count]);
  std::vector<std::uint32_t> fill(begin.begin(), begin.end() - 1);
  for (std::size_t k = 0; k < bridges.size(); ++k) {
    const BridgeSample& b = bridges[k];
    if (!b.ok) continue;
    // δ1 belongs to the smaller sphere; with equal radii δ1 = δ2.
    const double delta_first = b.first_is_smaller ? b.q.delta1 : b.q.delta2;
    const double delta_second = b.first_is_smaller ? b.q.delta2 : b.q.delta1;
    const auto index = static_cast<std::uint32_t>(k);
    caps[fill[b.first]++] = make_cap(index, b.direction, delta_first);
    caps[fill[b.second]++] = make_cap(index, -b.direction, delta_second);
  }
  for (std::size_t s = 0; s < sphere_count; ++s) {
    bool any = false;
    for (std::uint32_t a = begin[s]; a < begin[s + 1]; ++a) {
      for (std::uint32_t c = a + 1; c < begin[s + 1]; ++c) {
        const Cap &ca = caps[a], &cc = caps[c];
        // angle(n_a, n_c) < δ_a + δ_c  <=>  n_a · n_c > cos(δ_a + δ_c), cos decreasing on [0, π].
        const double cos_sum = ca.cos_half * cc.cos_half - ca.sin_half * cc.sin_half;
        const bool overlap =
            ca.half_angle + cc.half_angle >= std::numbers::pi || dot(ca.axis, cc.axis) > cos_sum;
        if (!overlap) continue;
        any = true;
        ++out.cap_pairs;
        ++out.per_bridge[ca.bridge];
        ++out.per_bridge[cc.bridge];
      }
    }
    out.spheres += any;
  }
  for (std::uint32_t n : out.per_bridge) out.bridges += n > 0;
  return out;
}

}  // namespace dem
