#pragma once
// One thread's part of the particle pass, a template over the lane type: included by the
// translation units that instantiate it for the baseline, AVX2 and AVX-512F targets
// (particle_pass.cpp, particle_pass_avx2.cpp, particle_pass_avx512.cpp).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "dem/contact_lanes.hpp"
#include "dem/simulation.hpp"

namespace dem {

// One thread's part of the particle pass; with several threads it is entered by the whole
// team (each thread computes its even share [compute_begin, compute_end) of the n_cross cross
// pairs, then all meet at a barrier, then each sweeps its range, reading back the results of
// its own cross pairs, from cross_begin on, in their place).
//
// The sweep goes through the range's pairs in chunks: classify them (touching, bridge, cross,
// nothing), look the bridges up (their forces first: a touching pair's joins its contact force
// in the lane kernel), run the touching ones through the lane kernel (contact_lanes.hpp), then
// add every chunk's forces to its particles in list order (the lane kernel adds them itself
// when its pairs are the chunk's only forces) and integrate the particles whose pairs are all
// done.
//
// Fused (a fusion mode): every bridge force, once settled, becomes fused_value() of the pair's
// fusion number, counted for these positions by count_fusions_().
template <Simulation::Pass kPass, class L>
[[gnu::always_inline]] inline void Simulation::advance_range_(const PassRange& range,
                                                              double& max_d2,
                                                              CapillaryCounters& events) {
  constexpr bool kWet = kPass != Pass::kDry;
  constexpr bool kFused = kPass == Pass::kWetFused;
  const auto [p_begin, p_end, n_cross, cross_begin, compute_begin, compute_end, incoming_begin,
              incoming_end] = range;
  constexpr int kW = lanes::kWidth<L>;
  constexpr std::uint32_t kChunk = 64;  // pairs; the chunk's buffers stay in L1

  Vec3* x = particles_.position.data();
  Vec3* v = particles_.velocity.data();
  Vec3* w = particles_.angular_velocity.data();
  const double* rad = particles_.radius.data();
  const double* inv_mass = inv_mass_.data();
  const double* inv_inertia = inv_inertia_.data();
  Vec3* f = particles_.force.data();
  Vec3* tq = particles_.torque.data();
  const std::uint32_t* first = inter_.first.data();
  const std::uint32_t* second = inter_.second.data();
  const std::uint32_t* pair_offset = inter_.pair_offset.data();
  const std::uint32_t* wall_offset = inter_.wall_offset.data();
  PairState* st = inter_.state.data();
  const std::uint8_t* wall_index = inter_.wall_index.data();
  PairState* wst = inter_.wall_state.data();
  PairForce* wout = inter_.wall_out.data();
  const Vec3* ref = reference_position_.data();
  const std::uint32_t* cross = cross_pair_.data();
  PairForce* cross_out = cross_out_.data();
  const ContactLaw law = law_;
  const double dt = numerics_.time_step;
  const double damping = numerics_.damping;
  const Box& box = box_;
  const tables::Interpolator* table = cap_.table.get();
  tables::PairPoint* points = inter_.bridge_point.data();
  tables::GapCell* cells = inter_.bridge_cell.data();
  const double suction_per_radius = kWet ? cap_.suction / cap_.surface_tension : 0.0;
  const double gamma = cap_.surface_tension;
  const MenisciFusion fusion = fusion_;
  const std::uint32_t* fusion_number = fusion_number_.data();

  // Chunk buffers, indexed by slot = k - k0, or by position in the touching list.
  PairForce out[kChunk];
  bool adds[kChunk];                    // the pair exerts a force (else its contribution is zero)
  std::uint32_t touching[kChunk + kW];  // pairs in contact, padded to whole lane groups
  // Wet: every touching pair has a bridge (it forms at contact); a bridge may also join spheres
  // apart.
  std::uint32_t bridged[kChunk];    // slots of the pairs with a bridge, and per bridge:
  std::uint32_t separated[kChunk];  // the bridges whose spheres do not touch, and their
  Vec3 separated_n[kChunk];         // unit normals i -> j
  double bridge_d[kChunk];          // gap D/R1 (first the squared centre distance, m²)
  double bridge_rsum[kChunk];       // radius sum, m
  double bridge_r1[kChunk];         // R1, m
  double bridge_f[kChunk];          // table force F/(γ R1)
  tables::LookupStatus bridge_status[kChunk];
  const tables::PairPoint* bridge_pair[kChunk];
  tables::GapCell* bridge_cell[kChunk];
  double slot_bridge_force[kChunk];  // per slot (bridged pairs): N, attractive

  // Bridge events, counted in locals (registers) and added to `events` at the end.
  std::int64_t created = 0, ruptured = 0, errors = 0, deep = 0;
  auto count = [&](unsigned e) {
    if (e == 0) return;  // the common case: nothing happened
    created += (e & bridge_event::kCreated) != 0;
    ruptured += (e & bridge_event::kRuptured) != 0;
    errors += (e & bridge_event::kError) != 0;
    deep += (e & bridge_event::kDeepOverlap) != 0;
  };

  if (n_cross > 0) {
    // Cross pairs first, shared evenly by the threads (the same results whoever computes them;
    // wet ones with the scalar kernel, few pairs). The whole team waits at the barrier for the last
    // share: computed by their owners alone, they would keep the last thread idle for about 12 %
    // of a 2-thread step at 20k spheres. Only the states at the edge of two shares can share a
    // cache line. Nobody integrates a particle before the barrier.
    if constexpr (kWet) {
      for (std::size_t c = compute_begin; c < compute_end; ++c) {
        const std::uint32_t k = cross[c], i = first[k], j = second[k];
        if constexpr (kFused) {
          count(sphere_sphere_wet(x[i], x[j], v[i], v[j], w[i], w[j], rad[i], rad[j], law, dt,
                                  *table, suction_per_radius, gamma, st[k], points[k], cells[k],
                                  cross_out[c], fusion, fusion_number[k]));
        } else {
          count(sphere_sphere_wet(x[i], x[j], v[i], v[j], w[i], w[j], rad[i], rad[j], law, dt,
                                  *table, suction_per_radius, gamma, st[k], points[k], cells[k],
                                  cross_out[c]));
        }
      }
    } else {
      // Dry: sphere_sphere_contact, with the touching pairs kW at a time in the lane kernel (a
      // third of the scalar kernel's time; the last group repeats its last pair).
      std::size_t group[kW];
      int n_group = 0;
      auto contacts = [&]() __attribute__((always_inline)) {
        std::uint32_t li[kW], lj[kW];
        PairState* ls[kW];
        PairForce* lo[kW];
        for (int l = 0; l < kW; ++l) {
          const std::size_t g = group[l < n_group ? l : n_group - 1];
          li[l] = first[cross[g]];
          lj[l] = second[cross[g]];
          ls[l] = st + cross[g];
          lo[l] = cross_out + g;
        }
        lanes::touching_contacts<L>(x, v, w, rad, li, lj, ls, lo, law, dt, nullptr);
        n_group = 0;
      };
      for (std::size_t c = compute_begin; c < compute_end; ++c) {
        const std::uint32_t k = cross[c], i = first[k], j = second[k];
        const double rsum = rad[i] + rad[j];
        if (norm2(x[j] - x[i]) >= rsum * rsum) {
          // detail::separate(), storing the state only when it changes (as the sweep does).
          if (st[k].in_contact()) {
            detail::separate(st[k], cross_out[c]);
          } else {
            cross_out[c] = PairForce{};
          }
          continue;
        }
        group[n_group++] = c;
        if (n_group == kW) contacts();
      }
      if (n_group > 0) contacts();
    }
#pragma omp barrier
  }
  for (std::uint32_t p = p_begin; p < p_end; ++p) {
    f[p] = Vec3{};
    tq[p] = Vec3{};
  }
  // Contributions of lower ranges' cross pairs come first in their second particle's order.
  const std::uint32_t* incoming = incoming_cross_.data();
  for (std::size_t q = incoming_begin; q < incoming_end; ++q) {
    const std::size_t c = incoming[q];
    const std::uint32_t j = second[cross[c]];
    const PairForce& o = cross_out[c];
    f[j] -= o.force;
    tq[j] += (rad[j] - o.arm_reduction) * o.moment;
  }

  // Walls, then the leapfrog with Cundall damping, of a particle whose pair sums are complete.
  auto finish = [&](std::uint32_t p) __attribute__((always_inline)) {
    Vec3 fp = f[p], tp = tq[p];
    const double r = rad[p];
    for (std::uint32_t e = wall_offset[p]; e < wall_offset[p + 1]; ++e) {
      PairForce& o = wout[e];
      sphere_wall_contact(x[p], v[p], w[p], r, wall_index[e], box.walls[wall_index[e]], law, dt,
                          wst[e], o);
      fp += o.force;
      tp += (r - o.arm_reduction) * o.moment;
    }
    f[p] = fp;
    tq[p] = tp;
    // The six velocity components two at a time: (vx, vy), (vz, wx), (wy, wz).
    using lanes::Lane2;
    const double im = inv_mass[p], ii = inv_inertia[p];
    const Lane2 a = lanes::damped_velocity(Lane2{v[p].x, v[p].y}, Lane2{fp.x, fp.y}, Lane2{im, im},
                                           damping, dt);
    const Lane2 b = lanes::damped_velocity(Lane2{v[p].z, w[p].x}, Lane2{fp.z, tp.x}, Lane2{im, ii},
                                           damping, dt);
    const Lane2 c = lanes::damped_velocity(Lane2{w[p].y, w[p].z}, Lane2{tp.y, tp.z}, Lane2{ii, ii},
                                           damping, dt);
    const Vec3 vp{a[0], a[1], b[0]};
    v[p] = vp;
    w[p] = Vec3{b[1], c[0], c[1]};
    const Vec3 xp = x[p] + dt * vp;
    // Component by component: GCC builds a whole-Vec3 store of the wet pass on the stack from
    // three scalar stores and one 16-byte load, a store-forwarding stall per sphere.
    x[p].x = xp.x;
    x[p].y = xp.y;
    x[p].z = xp.z;
    max_d2 = std::max(max_d2, norm2(xp - ref[p]));
  };

  std::size_t c = cross_begin;
  std::uint32_t done = p_begin;  // particles below it are integrated
  const std::uint32_t k_end = pair_offset[p_end];
  // Pair states beyond the L2 cache come from memory: the hardware prefetcher loses their
  // stream among the many others of this loop (measured: 3-9 % at 20k spheres; a small cost
  // where they fit in cache). They are fetched two chunks ahead, and the bridges' GapCells one
  // chunk ahead, chosen by states that have arrived (reading the flags of states just
  // requested would stall the wet pass, about 17 % of its time at 20k spheres).
  constexpr std::size_t kPrefetchStatesAbove = std::size_t{2} << 20;  // bytes, about an L2 cache
  const bool prefetch_states = inter_.state.size() * sizeof(PairState) > kPrefetchStatesAbove;
  for (std::uint32_t k0 = pair_offset[p_begin]; k0 < k_end; k0 += kChunk) {
    const std::uint32_t k1 = std::min(k0 + kChunk, k_end);
    if (prefetch_states) {
      const std::uint32_t k2 = std::min(k1 + kChunk, k_end);
      const char* next = reinterpret_cast<const char*>(st + k2);
      const std::size_t bytes = (std::min(k2 + kChunk, k_end) - k2) * sizeof(PairState);
      for (std::size_t b = 0; b < bytes; b += 64) __builtin_prefetch(next + b, 1);
      if constexpr (kWet)
        for (std::uint32_t k = k1; k < k2; ++k)
          if (st[k].has_bridge()) __builtin_prefetch(cells + k, 1);
    }

    // Classify.
    std::uint32_t n_touch = 0, n_bridged = 0, n_separated = 0;
    bool has_cross = false;
    for (std::uint32_t k = k0; k < k1; ++k) {
      const std::uint32_t slot = k - k0, i = first[k], j = second[k];
      if (j >= p_end) {  // a cross pair, computed before the sweep
        out[slot] = cross_out[c++];
        adds[slot] = true;
        has_cross = true;
        continue;
      }
      const double rsum = rad[i] + rad[j];
      const Vec3 d = x[j] - x[i];
      const double dist2 = norm2(d);
      const bool touch = dist2 < rsum * rsum;
      bool bridge = false;
      if constexpr (kWet) {
        // sphere_sphere_wet: a bridge forms at D <= 0 and persists until rupture.
        bridge = st[k].has_bridge() || dist2 <= rsum * rsum;
        if (bridge && !st[k].has_bridge()) {
          st[k].flags |= PairState::kBridge;
          ++created;
        }
        if (bridge) {
          // The gap (a sqrt and a division) follows for all the chunk's bridges in SIMD lanes.
          bridge_d[n_bridged] = dist2;
          bridge_rsum[n_bridged] = rsum;
          bridge_r1[n_bridged] = rad[i] < rad[j] ? rad[i] : rad[j];  // as detail::bridge_gap
          if (!touch) {  // the normal of sphere_sphere_wet, for the bridge's force alone
            separated[n_separated] = n_bridged;
            separated_n[n_separated++] = d;  // normalised below
          }
          bridge_pair[n_bridged] = points + k;
          bridge_cell[n_bridged] = cells + k;
          bridged[n_bridged++] = slot;
        }
      }
      adds[slot] = touch || bridge;
      if (touch) {
        touching[n_touch++] = k;
      } else {
        // detail::separate(), storing only what changes (most listed pairs stay apart).
        if (st[k].in_contact()) {
          st[k].flags &= ~PairState::kInContact;
          st[k].shear_force = Vec3{};
          st[k].normal_force = 0.0;
        }
        if (bridge) out[slot] = PairForce{};
      }
    }
    // Bridges (distances from the classification): the chunk's lookups in one call (overlapped, in
    // SIMD lanes), then their states and forces (detail::bridge_update in parts).
    if constexpr (kWet) {
      if (n_bridged > 0) {
        // detail::bridge_gap() and the normal of sphere_sphere_wet (the same operations).
        for (std::uint32_t b = 0; b < n_bridged; ++b)
          bridge_d[b] = (std::sqrt(bridge_d[b]) - bridge_rsum[b]) / bridge_r1[b];
        for (std::uint32_t q = 0; q < n_separated; ++q)
          separated_n[q] = (1.0 / std::sqrt(norm2(separated_n[q]))) * separated_n[q];
        table->force(static_cast<int>(n_bridged), bridge_pair, bridge_cell, bridge_d, bridge_f,
                     bridge_status);
        for (std::uint32_t b = 0; b < n_bridged; ++b) {
          const std::uint32_t slot = bridged[b], k = k0 + slot;
          auto ratio = [&] { return detail::radius_ratio(rad[first[k]], rad[second[k]]); };
          count(detail::bridge_settle(bridge_status[b], bridge_f[b], bridge_d[b], ratio,
                                      bridge_r1[b], *table, suction_per_radius, gamma, st[k],
                                      points[k], cells[k], slot_bridge_force[slot]));
          if constexpr (kFused) {
            const double fc = fused_value(fusion, fusion_number[k], slot_bridge_force[slot]);
            slot_bridge_force[slot] = fc;
            st[k].bridge_force = fc;
          }
        }
        // Apart, the bridge's force alone.
        for (std::uint32_t q = 0; q < n_separated; ++q) {
          const std::uint32_t slot = bridged[separated[q]];
          out[slot].force += slot_bridge_force[slot] * separated_n[q];
        }
      }
    }
    // Contacts, kW at a time; the last group is padded with repeats of its last pair. When the
    // touching pairs are the chunk's only forces (no cross pair, no bridge apart), the lane
    // kernel adds them to the spheres itself, in list order: the sums below, without the
    // round trip through `out`.
    const bool direct = !has_cross && n_separated == 0;
    if (n_touch > 0) {
      for (std::uint32_t t = n_touch; t % kW != 0; ++t) touching[t] = touching[n_touch - 1];
      for (std::uint32_t t = 0; t < n_touch; t += kW) {
        std::uint32_t li[kW], lj[kW];
        PairState* ls[kW];
        PairForce* lo[kW];
        double lf[kW];
        for (int l = 0; l < kW; ++l) {
          const std::uint32_t k = touching[t + l];
          li[l] = first[k];
          lj[l] = second[k];
          ls[l] = st + k;
          lo[l] = out + (k - k0);
          if constexpr (kWet) lf[l] = slot_bridge_force[k - k0];
        }
        const lanes::SphereSums sums{f, tq,
                                     static_cast<int>(std::min<std::uint32_t>(kW, n_touch - t))};
        lanes::touching_contacts<L, kWet>(x, v, w, rad, li, lj, ls, lo, law, dt, lf,
                                          direct ? &sums : nullptr);
      }
    }
    // Sums in list order.
    for (std::uint32_t k = k0; !direct && k < k1; ++k) {
      const std::uint32_t slot = k - k0;
      if (!adds[slot]) continue;
      const std::uint32_t i = first[k], j = second[k];
      const PairForce& o = out[slot];
      f[i] += o.force;
      tq[i] += (rad[i] - o.arm_reduction) * o.moment;
      if (j < p_end) {
        f[j] -= o.force;
        tq[j] += (rad[j] - o.arm_reduction) * o.moment;
      }
    }
    while (done < p_end && pair_offset[done + 1] <= k1) finish(done++);
  }
  while (done < p_end) finish(done++);
  events.created += created;
  events.ruptured += ruptured;
  events.lookup_errors += errors;
  events.deep_overlaps += deep;
}

template <class L>
[[gnu::always_inline]] inline void Simulation::advance_range_lanes_(Pass pass,
                                                                    const PassRange& range,
                                                                    double& max_d2,
                                                                    CapillaryCounters& events) {
  switch (pass) {
    case Pass::kDry:
      advance_range_<Pass::kDry, L>(range, max_d2, events);
      break;
    case Pass::kWet:
      advance_range_<Pass::kWet, L>(range, max_d2, events);
      break;
    case Pass::kWetFused:
      advance_range_<Pass::kWetFused, L>(range, max_d2, events);
      break;
  }
}

}  // namespace dem
