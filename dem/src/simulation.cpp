#include "dem/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <istream>
#include <numbers>
#include <ostream>
#include <stdexcept>
#include <string>

#include "dem/contact_lanes.hpp"

namespace dem {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Bytes of pair states above which the particle pass prefetches them (about an L2 cache).
constexpr std::size_t kPrefetchStatesAbove = std::size_t{2} << 20;

// Marks a candidate pair of the neighbour search that is listed only if it holds a bridge
// (particle indices stay below 2^29).
constexpr std::uint32_t kOnlyIfBridged = 0x80000000u;

// Particles per thread below which another thread gains nothing (measured on the dense
// bench packings: 1,000 spheres step as fast on 1 thread as on 2, 5,000 1.4x faster on 2), and
// a thread that waits at every step's barriers only adds the risk of waiting for a core.
constexpr std::size_t kParticlesPerThread = 2500;

}  // namespace

int Simulation::team_size() const {
  if (numerics_.threads > 0) return numerics_.threads;
  const auto useful = std::max<std::size_t>(1, particles_.size() / kParticlesPerThread);
  return static_cast<int>(std::min<std::size_t>(omp_get_max_threads(), useful));
}

void Particles::add(const Vec3& x, double r, double density) {
  const double m = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  position.push_back(x);
  velocity.push_back({});
  angular_velocity.push_back({});
  force.push_back({});
  torque.push_back({});
  radius.push_back(r);
  mass.push_back(m);
  inertia.push_back(0.4 * m * r * r);
}

double critical_time_step(const Particles& particles, const ContactLaw& law) {
  if (particles.size() == 0) return 0.0;
  const double m_min = *std::min_element(particles.mass.begin(), particles.mass.end());
  const double r_max = *std::max_element(particles.radius.begin(), particles.radius.end());
  return std::sqrt(m_min / law.normal_stiffness(2.0 * r_max));
}

Simulation::Simulation(Particles particles, Box box, ContactLaw law, Numerics numerics)
    : particles_(std::move(particles)), box_(box), law_(law), numerics_(numerics) {
  const std::size_t n = particles_.size();
  if (n == 0) throw std::invalid_argument("simulation needs at least one particle");
  if (n >= (1u << 29)) throw std::invalid_argument("too many particles (limit 2^29)");
  if (!(numerics_.time_step > 0.0)) throw std::invalid_argument("time_step must be > 0");
  set_damping(numerics_.damping);  // validates it
  if (!(numerics_.verlet_skin >= 0.0) || !(numerics_.interaction_margin >= 0.0))
    throw std::invalid_argument("verlet_skin and interaction_margin must be >= 0");
  auto sized = [n](const auto& v) { return v.size() == n; };
  if (!sized(particles_.velocity) || !sized(particles_.angular_velocity) ||
      !sized(particles_.force) || !sized(particles_.torque) || !sized(particles_.radius) ||
      !sized(particles_.mass) || !sized(particles_.inertia))
    throw std::invalid_argument("particle arrays differ in length");
  for (int a = 0; a < 3; ++a)
    if (!(box_.length(a) > 0.0)) throw std::invalid_argument("box length must be > 0");
  need_rebuild_ = true;
}

void Simulation::rebuild_neighbours_() {
  const std::size_t n = particles_.size();
  const auto& x = particles_.position;
  const auto& rad = particles_.radius;
  const double skin = numerics_.verlet_skin;
  const double cut = numerics_.interaction_margin + skin;
  const double r_max = *std::max_element(rad.begin(), rad.end());

  Vec3 lo = x[0], hi = x[0];
  for (std::size_t p = 1; p < n; ++p)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], x[p][k]);
      hi[k] = std::max(hi[k], x[p][k]);
    }
  // Cells at least one search diameter wide, so that neighbours lie in the 27 adjacent cells;
  // widen them for sparse clouds so the grid stays O(N).
  double h = 2.0 * r_max + cut;
  std::array<int, 3> nc{};
  std::array<double, 3> inv_cell{};
  for (;;) {
    std::size_t total = 1;
    for (int k = 0; k < 3; ++k) {
      nc[k] = std::max(1, static_cast<int>((hi[k] - lo[k]) / h));
      total *= static_cast<std::size_t>(nc[k]);
    }
    if (total <= 2 * n + 8) break;
    h *= 1.25;
  }
  for (int k = 0; k < 3; ++k) {
    const double extent = hi[k] - lo[k];
    inv_cell[k] = extent > 0.0 ? nc[k] / extent : 0.0;
  }
  const std::size_t n_cells = static_cast<std::size_t>(nc[0]) * nc[1] * nc[2];
  cell_of_.resize(n);
  cell_start_.assign(n_cells + 1, 0);
  cell_particle_.resize(n);
  auto cell_coord = [&](const Vec3& p, int k) {
    return std::min(nc[k] - 1, static_cast<int>((p[k] - lo[k]) * inv_cell[k]));
  };
  for (std::size_t p = 0; p < n; ++p) {
    const std::uint32_t c =
        cell_coord(x[p], 0) + nc[0] * (cell_coord(x[p], 1) + nc[1] * cell_coord(x[p], 2));
    cell_of_[p] = c;
    ++cell_start_[c + 1];
  }
  for (std::size_t c = 0; c < n_cells; ++c) cell_start_[c + 1] += cell_start_[c];
  {
    std::vector<std::uint32_t>& fill = scratch_.pair_offset;  // reused as cursor
    fill.assign(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t p = 0; p < n; ++p) cell_particle_[fill[cell_of_[p]]++] = p;
  }

  const int nt = team_size();
  if (static_cast<int>(thread_pairs_.size()) < nt) thread_pairs_.resize(nt);
#pragma omp parallel num_threads(nt)
  {
    auto& buf = thread_pairs_[omp_get_thread_num()];
    buf.clear();
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t begin = buf.size();
      const int cx = cell_coord(x[i], 0), cy = cell_coord(x[i], 1), cz = cell_coord(x[i], 2);
      for (int z = std::max(0, cz - 1); z <= std::min(nc[2] - 1, cz + 1); ++z)
        for (int y = std::max(0, cy - 1); y <= std::min(nc[1] - 1, cy + 1); ++y)
          for (int xx = std::max(0, cx - 1); xx <= std::min(nc[0] - 1, cx + 1); ++xx) {
            const std::size_t c = xx + nc[0] * (y + static_cast<std::size_t>(nc[1]) * z);
            for (std::uint32_t q = cell_start_[c]; q < cell_start_[c + 1]; ++q) {
              const std::uint32_t j = cell_particle_[q];
              if (j <= i) continue;
              const double reach = rad[i] + rad[j] + cut;
              const double d2 = norm2(x[j] - x[i]);
              if (d2 >= reach * reach) continue;
              const double contact_reach = rad[i] + rad[j] + skin;
              buf.push_back(d2 < contact_reach * contact_reach ? j : j | kOnlyIfBridged);
            }
          }
      std::sort(buf.begin() + begin, buf.end(), [](std::uint32_t a, std::uint32_t b) {
        return (a & ~kOnlyIfBridged) < (b & ~kOnlyIfBridged);
      });
      buf.push_back(0xffffffffu);  // end-of-particle marker
    }
  }
  // Static schedule hands thread t the t-th contiguous block of i, so concatenating the
  // buffers in thread order gives the list sorted by (first, second) for any thread count.
  Interactions& nw = scratch_;
  nw.first.clear();
  nw.second.clear();
  {
    std::uint32_t i = 0;
    for (int t = 0; t < nt; ++t)
      for (const std::uint32_t j : thread_pairs_[t]) {
        if (j == 0xffffffffu) {
          ++i;
          continue;
        }
        nw.first.push_back(i);
        nw.second.push_back(j);  // kOnlyIfBridged kept for the merge below
      }
  }
  // Carry over the history (and bridges) of pairs found again (both lists sorted: linear merge).
  const std::size_t np = nw.first.size();
  const std::size_t np_old = inter_.first.size();
  const bool wet = cap_.on();
  const bool old_points =
      wet && inter_.bridge_point.size() == np_old && inter_.bridge_cell.size() == np_old;
  nw.state.assign(np, PairState{});
  if (wet) {
    nw.bridge_point.assign(np, tables::PairPoint{});
    nw.bridge_cell.assign(np, tables::GapCell{});
  } else {
    nw.bridge_point.clear();
    nw.bridge_cell.clear();
  }
  // A bridge whose pair leaves the list is beyond its rupture gap when the margin covers
  // rupture (it moved out within the last step, before the force loop could delete it): a
  // rupture. Otherwise it is lost, a defect that the counters report.
  std::int64_t lost = 0, ruptured = 0;
  auto drop = [&](std::size_t k) {
    if (!inter_.state[k].has_bridge()) return;
    const std::uint32_t i = inter_.first[k], j = inter_.second[k];
    const double r1 = std::min(rad[i], rad[j]);
    tables::PairPoint point = old_points ? inter_.bridge_point[k] : tables::PairPoint{};
    if (point.status != tables::LookupStatus::kOk)
      point = cap_.table->prepare(std::max(rad[i], rad[j]) / r1,
                                  cap_.suction / cap_.surface_tension * r1);
    double f = 0.0;
    const double gap = (norm(x[j] - x[i]) - rad[i] - rad[j]) / r1;
    if (cap_.table->force(point, gap, f) == tables::LookupStatus::kNoBridge) {
      ++ruptured;
    } else {
      ++lost;
    }
  };
  // Pairs marked kOnlyIfBridged (beyond contact reach before the next rebuild, but within the
  // interaction margin) are kept only if they hold a bridge: without one they cannot interact
  // before the next rebuild (a bridge forms only at contact), and a listed pair that exerts no
  // force changes no result. Kept pairs are compacted to the front (index `kept`).
  std::size_t old_k = 0, kept = 0;
  for (std::size_t a = 0; a < np; ++a) {
    const bool only_if_bridged = (nw.second[a] & kOnlyIfBridged) != 0 && !list_margin_pairs_;
    const std::uint32_t j = nw.second[a] & ~kOnlyIfBridged;
    const std::uint64_t ka = (std::uint64_t{nw.first[a]} << 32) | j;
    while (old_k < np_old &&
           ((std::uint64_t{inter_.first[old_k]} << 32) | inter_.second[old_k]) < ka) {
      if (wet) drop(old_k);
      ++old_k;
    }
    const bool found =
        old_k < np_old && ((std::uint64_t{inter_.first[old_k]} << 32) | inter_.second[old_k]) == ka;
    if (only_if_bridged && !(found && inter_.state[old_k].has_bridge())) {
      if (found) ++old_k;  // its state (no bridge, not in contact) needs no keeping
      continue;
    }
    nw.first[kept] = nw.first[a];
    nw.second[kept] = j;
    if (found) {
      if (old_points) {
        nw.bridge_point[kept] = inter_.bridge_point[old_k];
        nw.bridge_cell[kept] = inter_.bridge_cell[old_k];
      }
      nw.state[kept] = inter_.state[old_k++];
    } else {
      nw.state[kept] = PairState{};
      if (wet) {
        nw.bridge_point[kept] = tables::PairPoint{};
        nw.bridge_cell[kept] = tables::GapCell{};
      }
    }
    ++kept;
  }
  if (wet)
    for (; old_k < np_old; ++old_k) drop(old_k);
  nw.first.resize(kept);
  nw.second.resize(kept);
  nw.state.resize(kept);
  if (wet) {
    nw.bridge_point.resize(kept);
    nw.bridge_cell.resize(kept);
  }
  cap_counters_.lost_on_rebuild += lost;
  cap_counters_.ruptured += ruptured;

  nw.wall_particle.clear();
  nw.wall_index.clear();
  for (std::size_t p = 0; p < n; ++p)
    for (int w = 0; w < 6; ++w) {
      const int a = Box::axis_of(w);
      const double gap = Box::side_of(w) * (box_.walls[w].position - x[p][a]) - rad[p];
      if (gap < skin) {  // bridges join spheres only: walls need the contact reach alone
        nw.wall_particle.push_back(p);
        nw.wall_index.push_back(w);
      }
    }
  const std::size_t nwall = nw.wall_particle.size();
  nw.wall_state.assign(nwall, PairState{});
  for (std::size_t a = 0, b = 0; a < nwall && b < inter_.wall_particle.size();) {
    const std::uint64_t ka = (std::uint64_t{nw.wall_particle[a]} << 3) | nw.wall_index[a];
    const std::uint64_t kb = (std::uint64_t{inter_.wall_particle[b]} << 3) | inter_.wall_index[b];
    if (ka == kb) {
      nw.wall_state[a++] = inter_.wall_state[b++];
    } else if (ka < kb) {
      ++a;
    } else {
      ++b;
    }
  }
  nw.wall_out.assign(nwall, PairForce{});

  std::swap(inter_, scratch_);
  index_interactions_();
  reference_position_ = particles_.position;
  for (int w = 0; w < 6; ++w) reference_wall_[w] = box_.walls[w].position;
  need_rebuild_ = false;
}

void Simulation::index_interactions_() {
  const std::size_t n = particles_.size();
  Interactions& in = inter_;
  in.pair_offset.assign(n + 1, 0);
  for (const std::uint32_t i : in.first) ++in.pair_offset[i + 1];
  in.wall_offset.assign(n + 1, 0);
  for (const std::uint32_t p : in.wall_particle) ++in.wall_offset[p + 1];
  for (std::size_t p = 0; p < n; ++p) {
    in.pair_offset[p + 1] += in.pair_offset[p];
    in.wall_offset[p + 1] += in.wall_offset[p];
  }
  planned_threads_ = 0;  // the thread plan depends on the lists
}

void Simulation::reorder_particles(const std::vector<std::uint32_t>& order) {
  const std::size_t n = particles_.size();
  if (order.size() != n)
    throw std::invalid_argument("reorder_particles: order has " + std::to_string(order.size()) +
                                " entries for " + std::to_string(n) + " spheres");
  std::vector<std::uint32_t> rank(n, 0xffffffffu);  // rank[old] = new
  for (std::size_t k = 0; k < n; ++k) {
    if (order[k] >= n || rank[order[k]] != 0xffffffffu)
      throw std::invalid_argument("reorder_particles: order is not a permutation of 0.." +
                                  std::to_string(n - 1));
    rank[order[k]] = static_cast<std::uint32_t>(k);
  }
  Particles& p = particles_;
  if (p.velocity.size() != n || p.angular_velocity.size() != n || p.force.size() != n ||
      p.torque.size() != n || p.radius.size() != n || p.mass.size() != n || p.inertia.size() != n)
    throw std::invalid_argument("reorder_particles: particle arrays differ in length");
  // v[k] = old v[from[k]], for every array indexed like the permutation.
  auto gather = [](auto& v, const std::vector<std::uint32_t>& from) {
    const auto old = v;
    for (std::size_t k = 0; k < from.size(); ++k) v[k] = old[from[k]];
  };
  gather(p.position, order);
  gather(p.velocity, order);
  gather(p.angular_velocity, order);
  gather(p.force, order);
  gather(p.torque, order);
  gather(p.radius, order);
  gather(p.mass, order);
  gather(p.inertia, order);
  // Derived arrays, once made (before the first step they are empty).
  if (reference_position_.size() == n) gather(reference_position_, order);
  if (inv_mass_.size() == n) gather(inv_mass_, order);
  if (inv_inertia_.size() == n) gather(inv_inertia_, order);

  // Pairs keep first < second: a pair whose spheres swap ranks is seen from the other side, its
  // shear force (on the first body) and normal (first -> second) negated, exactly. Then the
  // lists are sorted again, as the force loop and the rebuild merge require.
  auto sorted_by = [](const std::vector<std::uint64_t>& key) {
    std::vector<std::uint32_t> by(key.size());
    for (std::size_t k = 0; k < by.size(); ++k) by[k] = static_cast<std::uint32_t>(k);
    std::sort(by.begin(), by.end(),
              [&](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; });
    return by;
  };
  Interactions& in = inter_;
  std::vector<std::uint64_t> key(in.first.size());
  for (std::size_t k = 0; k < key.size(); ++k) {
    std::uint32_t a = rank[in.first[k]], b = rank[in.second[k]];
    if (a > b) {
      std::swap(a, b);
      in.state[k].shear_force = -in.state[k].shear_force;
      in.state[k].normal = -in.state[k].normal;
    }
    in.first[k] = a;
    in.second[k] = b;
    key[k] = std::uint64_t{a} << 32 | b;
  }
  const std::vector<std::uint32_t> by_pair = sorted_by(key);
  gather(in.first, by_pair);
  gather(in.second, by_pair);
  gather(in.state, by_pair);
  // Wall entries, sorted by (particle, wall) again.
  key.resize(in.wall_particle.size());
  for (std::size_t e = 0; e < key.size(); ++e) {
    in.wall_particle[e] = rank[in.wall_particle[e]];
    key[e] = std::uint64_t{in.wall_particle[e]} << 3 | in.wall_index[e];
  }
  const std::vector<std::uint32_t> by_wall = sorted_by(key);
  gather(in.wall_particle, by_wall);
  gather(in.wall_index, by_wall);
  gather(in.wall_state, by_wall);
  gather(in.wall_out, by_wall);
  // The cached bridge lookups are derived data: prepared again at the next step.
  in.bridge_point.clear();
  in.bridge_cell.clear();
  index_interactions_();
}

void Simulation::plan_threads_(int threads) {
  const std::size_t n = particles_.size();
  const std::uint32_t* po = inter_.pair_offset.data();
  const std::uint32_t* second = inter_.second.data();
  // Contiguous particle ranges of about equal work, a particle costing about two pairs. The
  // cross pairs are computed before the barrier, shared evenly by the threads: so the work to
  // balance is each thread's sweep without them. Two passes: the ranges by total work,
  // then by work minus the cross pairs those ranges gave.
  std::vector<double> weight(n);
  for (std::size_t p = 0; p < n; ++p) weight[p] = static_cast<double>(po[p + 1] - po[p]) + 2.0;
  auto split = [&] {
    double total = 0.0;
    for (const double wp : weight) total += wp;
    thread_begin_.assign(threads + 1, static_cast<std::uint32_t>(n));
    thread_begin_[0] = 0;
    double sum = 0.0;
    std::size_t p = 0;
    for (int t = 1; t < threads; ++t) {
      const double target = total * t / threads;
      while (p < n && sum + weight[p] <= target) sum += weight[p++];
      thread_begin_[t] = static_cast<std::uint32_t>(p);
    }
  };
  auto find_cross = [&] {
    cross_pair_.clear();
    thread_cross_begin_.assign(threads + 1, 0);
    for (int t = 0; t < threads; ++t) {
      thread_cross_begin_[t] = cross_pair_.size();
      const std::uint32_t end = thread_begin_[t + 1];
      for (std::uint32_t k = po[thread_begin_[t]]; k < po[end]; ++k)
        if (second[k] >= end) cross_pair_.push_back(k);
    }
    thread_cross_begin_[threads] = cross_pair_.size();
  };
  split();
  if (threads > 1) {
    find_cross();
    for (const std::uint32_t k : cross_pair_) weight[inter_.first[k]] -= 1.0;
    split();
  }
  find_cross();
  cross_out_.resize(cross_pair_.size());
  planned_threads_ = threads;
}

void Simulation::step() {
  if (need_rebuild_) {
    const auto t0 = Clock::now();
    rebuild_neighbours_();
    timings_.neighbour_search += seconds_since(t0);
    ++timings_.rebuilds;
  }
  auto t0 = Clock::now();
  advance_particles_();
  timings_.forces += seconds_since(t0);
  t0 = Clock::now();
  advance_walls_();
  timings_.integration += seconds_since(t0);
  ++step_;
  time_ += numerics_.time_step;
}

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
        (this->*pass)(wet, PassRange{0, n, 0, 0, 0, 0}, max_d2, events);
    } else {
      const int t = omp_get_thread_num();
      const PassRange range{thread_begin_[t],       thread_begin_[t + 1], n_cross,
                            thread_cross_begin_[t], n_cross * t / nt,     n_cross * (t + 1) / nt};
      (this->*pass)(wet, range, max_d2, events);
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
template <bool kWet, class L>
[[gnu::always_inline]] inline void Simulation::advance_range_(const PassRange& range,
                                                              double& max_d2,
                                                              CapillaryCounters& events) {
  const auto [p_begin, p_end, n_cross, cross_begin, compute_begin, compute_end] = range;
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
    // share: computed by their owners alone, they kept the last thread idle for 12 % of a
    // 2-thread step at 20k spheres. Only the states at the edge of two shares can share a cache
    // line. Nobody integrates a particle before the barrier.
    if constexpr (kWet) {
      for (std::size_t c = compute_begin; c < compute_end; ++c) {
        const std::uint32_t k = cross[c], i = first[k], j = second[k];
        count(sphere_sphere_wet(x[i], x[j], v[i], v[j], w[i], w[j], rad[i], rad[j], law, dt, *table,
                                suction_per_radius, gamma, st[k], points[k], cells[k],
                                cross_out[c]));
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
  for (std::size_t c = 0; c < cross_begin; ++c) {
    const std::uint32_t j = second[cross[c]];
    if (j < p_begin || j >= p_end) continue;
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
    // Component by component: a whole-Vec3 store was built on the stack from three scalar
    // stores and one 16-byte load in the wet pass, a store-forwarding stall per sphere.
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
  // requested stalled the wet pass: 17 % of its time at 20k spheres).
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
[[gnu::always_inline]] inline void Simulation::advance_range_lanes_(bool wet,
                                                                    const PassRange& range,
                                                                    double& max_d2,
                                                                    CapillaryCounters& events) {
  if (wet) {
    advance_range_<true, L>(range, max_d2, events);
  } else {
    advance_range_<false, L>(range, max_d2, events);
  }
}

void Simulation::advance_range_baseline_(bool wet, const PassRange& range, double& max_d2,
                                         CapillaryCounters& events) {
  advance_range_lanes_<lanes::Wide>(wet, range, max_d2, events);
}

// The same pass compiled for AVX2 (4 contacts per instruction) and for AVX-512F (8), every
// Lane4 and Lane8 operation inlined (always_inline, contact_lanes.hpp). Plain functions, not
// templates, because the instantiations of the pass need different targets. No FMA (the engine
// is built with -ffp-contract=off, and the kernels use none): the bits of the baseline pass
// (tested).
#if defined(__x86_64__) && !defined(__AVX__)
#pragma GCC push_options
#pragma GCC target("avx2")
void Simulation::advance_range_avx2_(bool wet, const PassRange& range, double& max_d2,
                                     CapillaryCounters& events) {
  advance_range_lanes_<lanes::Lane4>(wet, range, max_d2, events);
}
#pragma GCC pop_options
#else
// Built for AVX already (or not x86-64): the baseline pass has 4 lanes (2 without x86-64's
// AVX), the widest below AVX-512F.
void Simulation::advance_range_avx2_(bool wet, const PassRange& range, double& max_d2,
                                     CapillaryCounters& events) {
  advance_range_baseline_(wet, range, max_d2, events);
}
#endif

#if defined(__x86_64__)
#if !defined(__AVX512F__)
#pragma GCC push_options
#pragma GCC target("avx512f,avx2")
#endif
void Simulation::advance_range_avx512_(bool wet, const PassRange& range, double& max_d2,
                                       CapillaryCounters& events) {
  advance_range_lanes_<lanes::Lane8>(wet, range, max_d2, events);
}
#if !defined(__AVX512F__)
#pragma GCC pop_options
#endif
#else
void Simulation::advance_range_avx512_(bool wet, const PassRange& range, double& max_d2,
                                       CapillaryCounters& events) {
  advance_range_baseline_(wet, range, max_d2, events);
}
#endif

void Simulation::set_lane_limit(int lanes) {
  if (lanes != 2 && lanes != 4 && lanes != 8)
    throw std::invalid_argument("lane limit must be 2, 4 or 8, got " + std::to_string(lanes));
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

// Wall forces (sums over the wall entries in list order), servo, wall motion, list check.
void Simulation::advance_walls_() {
  for (auto& wl : box_.walls) {
    wl.force = 0.0;
    wl.stiffness = 0.0;
  }
  const std::size_t nwall = inter_.wall_particle.size();
  for (std::size_t e = 0; e < nwall; ++e) {
    const PairState& s = inter_.wall_state[e];
    if (!s.in_contact()) continue;
    Wall& wl = box_.walls[inter_.wall_index[e]];
    wl.force += s.normal_force;
    wl.stiffness += law_.normal_stiffness(2.0 * particles_.radius[inter_.wall_particle[e]]);
  }
  servo_walls_();
  const double dt = numerics_.time_step;
  double max_wall = 0.0;
  for (int k = 0; k < 6; ++k) {
    Wall& wl = box_.walls[k];
    wl.position += dt * wl.velocity;
    max_wall = std::max(max_wall, std::abs(wl.position - reference_wall_[k]));
  }
  if (max_displacement_ + max_wall >= numerics_.verlet_skin) need_rebuild_ = true;
}

void Simulation::set_damping(double damping) {
  if (!(damping >= 0.0 && damping < 1.0)) throw std::invalid_argument("damping must be in [0, 1)");
  numerics_.damping = damping;
}

void Simulation::invalidate_bridge_lookups_() {
  // Status kOutOfRange (the value-initialised PairPoint) makes the kernel prepare it again.
  inter_.bridge_point.assign(inter_.first.size(), tables::PairPoint{});
  inter_.bridge_cell.assign(inter_.first.size(), tables::GapCell{});
}

void Simulation::set_capillarity(std::shared_ptr<const tables::Interpolator> table,
                                 double surface_tension, double suction) {
  if (!table) throw std::invalid_argument("set_capillarity: no bridge table");
  if (!(surface_tension > 0.0) || !std::isfinite(surface_tension))
    throw std::invalid_argument("set_capillarity: surface tension must be > 0");
  if (!(suction >= 0.0) || !std::isfinite(suction))
    throw std::invalid_argument("set_capillarity: suction must be >= 0");
  cap_.table = std::move(table);
  cap_.surface_tension = surface_tension;
  cap_.suction = suction;
  invalidate_bridge_lookups_();
}

void Simulation::set_suction(double suction) {
  if (!(suction >= 0.0) || !std::isfinite(suction))
    throw std::invalid_argument("set_suction: suction must be >= 0");
  if (suction == cap_.suction) return;
  cap_.suction = suction;
  invalidate_bridge_lookups_();
}

void Simulation::clear_capillarity() {
  cap_ = Capillarity{};
  inter_.bridge_point.clear();
  inter_.bridge_cell.clear();
  for (PairState& s : inter_.state) {
    s.flags &= ~(PairState::kBridge | PairState::kBridgeError);
    s.bridge_force = 0.0;
  }
}

std::int64_t Simulation::create_bridges_within_rupture() {
  if (!cap_.on()) throw std::logic_error("create_bridges_within_rupture: capillarity is off");
  // The list must hold every pair within the (possibly just enlarged) interaction margin, also
  // those without a bridge, which rebuilds normally leave out.
  {
    const auto t0 = Clock::now();
    list_margin_pairs_ = true;
    rebuild_neighbours_();
    list_margin_pairs_ = false;
    timings_.neighbour_search += seconds_since(t0);
    ++timings_.rebuilds;
  }
  if (inter_.bridge_cell.size() != inter_.first.size()) invalidate_bridge_lookups_();
  const tables::Interpolator& table = *cap_.table;
  const auto& x = particles_.position;
  const auto& rad = particles_.radius;
  std::int64_t created = 0;
  for (std::size_t k = 0; k < inter_.first.size(); ++k) {
    PairState& s = inter_.state[k];
    if (s.has_bridge()) continue;
    const std::uint32_t i = inter_.first[k], j = inter_.second[k];
    const double r1 = std::min(rad[i], rad[j]);
    tables::PairPoint& point = inter_.bridge_point[k];
    if (point.status != tables::LookupStatus::kOk) {
      point =
          table.prepare(std::max(rad[i], rad[j]) / r1, cap_.suction / cap_.surface_tension * r1);
      inter_.bridge_cell[k] = tables::GapCell{};
    }
    if (point.status != tables::LookupStatus::kOk) continue;
    // The persistence test of the force loop, so a bridge formed here survives its first step.
    const double gap = (norm(x[j] - x[i]) - rad[i] - rad[j]) / r1;
    double f = 0.0;
    const tables::LookupStatus st = table.force(point, std::max(gap, deepest_gap(point)), f);
    if (st == tables::LookupStatus::kOk) {
      s.flags |= PairState::kBridge;
      ++created;
    }
  }
  cap_counters_.created_at_start += created;
  return created;
}

void Simulation::servo_walls_() {
  const double dt = numerics_.time_step;
  for (int w = 0; w < 6; ++w) {
    Wall& wl = box_.walls[w];
    if (wl.mode != WallMode::kStress) continue;
    const double target = wl.target_stress * box_.face_area(Box::axis_of(w));
    double outward;  // m/s, positive when the wall moves away from the sample
    if (wl.stiffness > 0.0) {
      outward = numerics_.servo_gain * (wl.force - target) / (wl.stiffness * dt);
    } else {
      outward = target > 0.0 ? -wl.max_speed : 0.0;
    }
    outward = std::clamp(outward, -wl.max_speed, wl.max_speed);
    wl.velocity = Box::side_of(w) * outward;
  }
}

}  // namespace dem
