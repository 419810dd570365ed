// Neighbour search (cell grid + Verlet list), the interaction lists' per-particle index, and the
// renumbering of the spheres.

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <utility>
#include <vector>

#include "dem/simulation.hpp"

namespace dem {

namespace {

// Marks a candidate pair of the neighbour search that is listed only if it holds a bridge
// (particle indices stay below 2^29).
constexpr std::uint32_t kOnlyIfBridged = 0x80000000u;

}  // namespace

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
      std::sort(buf.begin() + static_cast<std::ptrdiff_t>(begin), buf.end(),
                [](std::uint32_t a, std::uint32_t b) {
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
    throw std::invalid_argument(
        fmt::format("reorder_particles: order has {} entries for {} spheres", order.size(), n));
  std::vector<std::uint32_t> rank(n, 0xffffffffu);  // rank[old] = new
  for (std::size_t k = 0; k < n; ++k) {
    if (order[k] >= n || rank[order[k]] != 0xffffffffu)
      throw std::invalid_argument(
          fmt::format("reorder_particles: order is not a permutation of 0..{}", n - 1));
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

}  // namespace dem
