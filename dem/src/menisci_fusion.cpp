// Simulation: the fusion numbers of a fusion mode (menisci_fusion.hpp), counted before every
// force evaluation, as Yade's capillary law counts them every step.

#include <omp.h>

#include <cmath>
#include <stdexcept>

#include "dem/simulation.hpp"

namespace dem {

namespace {

constexpr tables::FieldMask kFillingAngles = {tables::Field::kDelta1, tables::Field::kDelta2};

}  // namespace

void Simulation::set_menisci_fusion(MenisciFusion mode) {
  if (mode != MenisciFusion::kNone && cap_.on() && !cap_.table->fields().contains(kFillingAngles))
    throw std::invalid_argument(
        "set_menisci_fusion: the bridge table holds no filling angles (delta1, delta2)");
  fusion_ = mode;
}

// The bridges of this step are those the force loop will evaluate: the pairs with a bridge, and
// those touching now (a bridge forms at contact), less those the lookup finds beyond rupture
// (deleted by the force loop). Each one's filling angles come from the table at its current gap,
// held at the deepest tabulated gap as its force is; a bridge without them (a failed lookup, no
// force either) wets no cap. The pairs' cached lookups are read, never changed.
void Simulation::count_fusions_() {
  const std::size_t n_pairs = inter_.first.size();
  fusion_caps_.resize(n_pairs);
  const tables::Interpolator& table = *cap_.table;
  const double suction_per_radius = cap_.suction / cap_.surface_tension;
  const Vec3* x = particles_.position.data();
  const double* rad = particles_.radius.data();
  const std::uint32_t* first = inter_.first.data();
  const std::uint32_t* second = inter_.second.data();
  const PairState* st = inter_.state.data();
  const tables::PairPoint* points = inter_.bridge_point.data();
  BridgeCaps* caps = fusion_caps_.data();
  const auto n = static_cast<std::int64_t>(n_pairs);
#pragma omp parallel for num_threads(team_size()) schedule(static)
  for (std::int64_t k = 0; k < n; ++k) {
    BridgeCaps& c = caps[k];
    c.wet = false;
    const std::uint32_t i = first[k], j = second[k];
    const double ri = rad[i], rj = rad[j], rsum = ri + rj;
    const Vec3 d = x[j] - x[i];
    const double dist2 = norm2(d);
    if (!st[k].has_bridge() && dist2 > rsum * rsum) continue;
    const double dist = std::sqrt(dist2);
    double r1;
    const double gap = detail::bridge_gap(dist, rsum, ri, rj, r1);
    // A pair whose lookup the force loop has still to prepare (a new bridge, a new suction).
    tables::PairPoint fresh;
    const tables::PairPoint* point = points + k;
    if (point->status != tables::LookupStatus::kOk) {
      fresh = table.prepare(detail::radius_ratio(ri, rj), suction_per_radius * r1);
      point = &fresh;
    }
    tables::BridgeQuantities q;
    tables::LookupStatus status = table.lookup(*point, gap, kFillingAngles, q);
    if (status == tables::LookupStatus::kGapBelowRange)
      status = table.lookup(*point, deepest_gap(*point), kFillingAngles, q);
    if (status != tables::LookupStatus::kOk) continue;
    // δ1 belongs to the smaller sphere (as in collect_bridges: `first` when ri <= rj).
    const bool first_is_smaller = ri <= rj;
    c.first = i;
    c.second = j;
    c.direction = (1.0 / dist) * d;
    c.delta_first = first_is_smaller ? q.delta1 : q.delta2;
    c.delta_second = first_is_smaller ? q.delta2 : q.delta1;
    c.wet = true;
  }
  fusion_counter_.count(particles_.size(), fusion_caps_, fusion_number_);
}

}  // namespace dem
