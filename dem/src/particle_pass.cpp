// The particle pass (contact forces and the particles' leapfrog), its baseline instantiation and
// the run-time choice of its lane width.

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "dem/contact_lanes.hpp"
#include "dem/simulation.hpp"
#include "particle_pass_range.hpp"

namespace dem {

// The particle pass: contact forces and the leapfrog update in one sweep over the particles.
//
// Every particle sums its interactions in one fixed order (pairs in list order, then walls),
// whatever the thread count, so runs are bit-identical across thread counts. Pairs are listed
// by (first, second), so sweeping the particles upwards and adding each pair's force to both
// of its particles when it is computed produces exactly that order: a particle gets its
// contributions as the second of a pair (from lower particles, already swept) before those as
// the first. Its sum is then complete once its own pairs and walls are done, and no later pair
// reads it, so it is integrated right away, while its data are in cache.
//
// Threads own contiguous particle ranges. A pair whose second particle belongs to a later
// range (a cross pair, a thin layer at each boundary) is computed before the sweep, and its
// contributions are read back in their place in the order.
void Simulation::advance_particles_() {
  const int nt = team_size();
  const auto n = static_cast<std::uint32_t>(particles_.size());
  if (planned_threads_ != nt) plan_threads_(nt);
  if (particles_changed_ || inv_mass_.size() != n) {
    // 1/m and 1/I, the divisions of every step, once (the same values).
    inv_mass_.resize(n);
    inv_inertia_.resize(n);
    for (std::size_t p = 0; p < n; ++p) {
      inv_mass_[p] = 1.0 / particles_.mass[p];
      inv_inertia_[p] = 1.0 / particles_.inertia[p];
    }
    // Radii may have changed too: the bridges' cached lookups (r, s) are prepared again.
    if (cap_.on()) invalidate_bridge_lookups_();
    particles_changed_ = false;
  }
  const std::size_t n_cross = cross_pair_.size();
  const bool wet = cap_.on();
  if (wet && inter_.bridge_cell.size() != inter_.first.size()) invalidate_bridge_lookups_();
  // A fusion mode needs every bridge's fusion number at these positions before its force.
  const bool fused = wet && fusion_ != MenisciFusion::kNone;
  if (fused) {
    count_fusions_();
  } else if (!fusion_number_.empty()) {
    fusion_number_.clear();
  }
  const Pass kind = fused ? Pass::kWetFused : wet ? Pass::kWet : Pass::kDry;
  // (In a build for an AVX CPU the 4-lane pass is the baseline one: advance_range_avx2_
  // forwards to it.)
  const int width = lane_width();
  const auto pass = width == 8   ? &Simulation::advance_range_avx512_
                    : width == 4 ? &Simulation::advance_range_avx2_
                                 : &Simulation::advance_range_baseline_;
  double max_d2 = 0.0;
  std::int64_t created = 0, ruptured = 0, errors = 0, deep = 0;
#pragma omp parallel num_threads(nt) reduction(max : max_d2) \
    reduction(+ : created, ruptured, errors, deep)
  {
    CapillaryCounters events;
    if (omp_get_num_threads() != nt) {
      // Fewer threads than planned (an OpenMP limit): one thread does it all, same results.
      if (omp_get_thread_num() == 0)
        (this->*pass)(kind, PassRange{0, n, 0, 0, 0, 0, 0, 0}, max_d2, events);
    } else {
      const int t = omp_get_thread_num();
      const PassRange range{thread_begin_[t],
                            thread_begin_[t + 1],
                            n_cross,
                            thread_cross_begin_[t],
                            n_cross * t / nt,
                            n_cross * (t + 1) / nt,
                            thread_incoming_begin_[t],
                            thread_incoming_begin_[t + 1]};
      (this->*pass)(kind, range, max_d2, events);
    }
    // Integer event counts: the reduction is exact, so the run stays deterministic.
    created += events.created;
    ruptured += events.ruptured;
    errors += events.lookup_errors;
    deep += events.deep_overlaps;
  }
  cap_counters_.created += created;
  cap_counters_.ruptured += ruptured;
  cap_counters_.lookup_errors += errors;
  cap_counters_.deep_overlaps += deep;
  const double skin = numerics_.verlet_skin;
  if (2.0 * std::sqrt(max_d2) >= skin) need_rebuild_ = true;
  max_displacement_ = std::sqrt(max_d2);
}

void Simulation::advance_range_baseline_(Pass pass, const PassRange& range, double& max_d2,
                                         CapillaryCounters& events) {
  advance_range_lanes_<lanes::Wide>(pass, range, max_d2, events);
}

void Simulation::set_lane_limit(int lanes) {
  if (lanes != 2 && lanes != 4 && lanes != 8)
    throw std::invalid_argument(fmt::format("lane limit must be 2, 4 or 8, got {}", lanes));
  lane_limit_ = lanes;
}

int Simulation::lane_width() const {
  // The widest pass the CPU runs: the baseline's lanes, 4 with AVX2, 8 with AVX-512F.
  static const int widest = [] {
    int w = lanes::kWidth<lanes::Wide>;
#if defined(__x86_64__)
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx2")) w = std::max(w, 4);
    // The AVX-512F pass is compiled for AVX2 too: a (virtual) CPU must report both.
    if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx2")) w = 8;
#endif
    return w;
  }();
  return std::max(std::min(widest, lane_limit_), lanes::kWidth<lanes::Wide>);
}

}  // namespace dem
