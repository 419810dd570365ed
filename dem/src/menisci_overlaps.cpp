#include "dem/menisci_overlaps.hpp"

#include "dem/cap_overlaps.hpp"

namespace dem {

MenisciOverlaps find_menisci_overlaps(std::size_t sphere_count,
                                      std::span<const BridgeSample> bridges) {
  std::vector<BridgeCaps> caps(bridges.size());
  for (std::size_t k = 0; k < bridges.size(); ++k) {
    const BridgeSample& b = bridges[k];
    // δ1 belongs to the smaller sphere; with equal radii δ1 = δ2.
    caps[k] = {b.first,
               b.second,
               b.direction,
               b.first_is_smaller ? b.q.delta1 : b.q.delta2,
               b.first_is_smaller ? b.q.delta2 : b.q.delta1,
               b.ok};
  }
  MenisciOverlaps out;
  CapOverlapCounter counter;
  const CapOverlapCounts n = counter.count(sphere_count, caps, out.per_bridge);
  out.cap_pairs = n.cap_pairs;
  out.spheres = n.spheres;
  out.bridges = n.bridges;
  return out;
}

}  // namespace dem
