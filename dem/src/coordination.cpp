#include "dem/coordination.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace dem {

namespace {

/// z_c of Eq. 12 from per-sphere counts: (sum of counts - N_1) / (N - N_0 - N_1).
double eq12(const std::vector<int>& count, long long& rattlers) {
  long long n0 = 0, n1 = 0, sum = 0;
  for (int c : count) {
    n0 += (c == 0);
    n1 += (c == 1);
    sum += c;
  }
  rattlers = n0 + n1;
  const long long active = static_cast<long long>(count.size()) - n0 - n1;
  return active > 0 ? static_cast<double>(sum - n1) / static_cast<double>(active) : 0.0;
}

}  // namespace

double mean_diameter(const Particles& particles) {
  double sum = 0.0;
  for (double r : particles.radius) sum += 2.0 * r;
  return particles.size() ? sum / static_cast<double>(particles.size()) : 0.0;
}

std::vector<DetectionCoordination> coordination_within(const Simulation& sim,
                                                       const std::vector<double>& gaps) {
  for (double g : gaps)
    if (!std::isfinite(g) || g < 0.0)
      throw std::invalid_argument(
          fmt::format("coordination_within: gap = {} m is out of range; allowed [0, inf)", g));
  const Particles& pa = sim.particles();
  const Box& box = sim.box();
  const std::size_t n = pa.size();
  std::vector<DetectionCoordination> out(gaps.size());
  if (n == 0) return out;
  const double g_max = gaps.empty() ? 0.0 : *std::max_element(gaps.begin(), gaps.end());
  const double r_max = *std::max_element(pa.radius.begin(), pa.radius.end());

  // Cells of side >= 2 r_max + g_max over the box (spheres outside it are clamped into the
  // border cells): every pair closer than g_max sits in one cell or two adjacent ones.
  const double side = 2.0 * r_max + g_max;
  std::array<int, 3> cells{};
  std::array<double, 3> lo{};
  for (int a = 0; a < 3; ++a) {
    lo[a] = box.walls[2 * a].position;
    cells[a] = std::clamp(static_cast<int>(box.length(a) / side), 1, 1 << 10);
  }
  auto cell_of = [&](const Vec3& x, int a) {
    const double c = (x[a] - lo[a]) / box.length(a) * cells[a];
    return std::clamp(static_cast<int>(std::floor(c)), 0, cells[a] - 1);
  };
  const std::size_t total = static_cast<std::size_t>(cells[0]) * cells[1] * cells[2];
  std::vector<std::size_t> start(total + 1, 0);
  std::vector<std::size_t> cell(n);
  for (std::size_t p = 0; p < n; ++p) {
    const Vec3& x = pa.position[p];
    cell[p] = (static_cast<std::size_t>(cell_of(x, 2)) * cells[1] + cell_of(x, 1)) * cells[0] +
              cell_of(x, 0);
    ++start[cell[p] + 1];
  }
  for (std::size_t c = 0; c < total; ++c) start[c + 1] += start[c];
  std::vector<std::uint32_t> members(n);
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t p = 0; p < n; ++p) members[fill[cell[p]]++] = static_cast<std::uint32_t>(p);
  }

  // Every pair within g_max once (j > i), with its gap.
  std::vector<std::uint32_t> first, second;
  std::vector<double> pair_gap;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& xi = pa.position[i];
    const int cx = cell_of(xi, 0), cy = cell_of(xi, 1), cz = cell_of(xi, 2);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = cx + dx, y = cy + dy, z = cz + dz;
          if (x < 0 || y < 0 || z < 0 || x >= cells[0] || y >= cells[1] || z >= cells[2]) continue;
          const std::size_t c = (static_cast<std::size_t>(z) * cells[1] + y) * cells[0] + x;
          for (std::size_t k = start[c]; k < start[c + 1]; ++k) {
            const std::uint32_t j = members[k];
            if (j <= i) continue;
            const double gap = norm(pa.position[j] - xi) - pa.radius[i] - pa.radius[j];
            if (gap < g_max) {
              first.push_back(static_cast<std::uint32_t>(i));
              second.push_back(j);
              pair_gap.push_back(gap);
            }
          }
        }
  }

  for (std::size_t k = 0; k < gaps.size(); ++k) {
    const double g = gaps[k];
    DetectionCoordination& d = out[k];
    d.gap = g;
    std::vector<int> count(n, 0);
    for (std::size_t e = 0; e < pair_gap.size(); ++e)
      if (pair_gap[e] < g) {
        ++count[first[e]];
        ++count[second[e]];
        ++d.pairs;
      }
    d.coordination = eq12(count, d.rattlers);
    for (std::size_t p = 0; p < n; ++p)
      for (int a = 0; a < 3; ++a) {
        const double x = pa.position[p][a], r = pa.radius[p];
        const int near =
            (x - r - box.walls[2 * a].position < g) + (box.walls[2 * a + 1].position - x - r < g);
        count[p] += near;
        d.wall_pairs += near;
      }
    long long unused = 0;
    d.coordination_walls = eq12(count, unused);
  }
  return out;
}

DetectionCoordination coordination_with_bridges(const Simulation& sim) {
  const Particles& pa = sim.particles();
  const Interactions& in = sim.interactions();
  DetectionCoordination d;
  d.gap = std::nan("");
  std::vector<int> count(pa.size(), 0);
  for (std::size_t k = 0; k < in.first.size(); ++k)
    if (in.state[k].in_contact() || in.state[k].has_bridge()) {
      ++count[in.first[k]];
      ++count[in.second[k]];
      ++d.pairs;
    }
  d.coordination = eq12(count, d.rattlers);
  for (std::size_t e = 0; e < in.wall_particle.size(); ++e)
    if (in.wall_state[e].in_contact()) {
      ++count[in.wall_particle[e]];
      ++d.wall_pairs;
    }
  long long unused = 0;
  d.coordination_walls = eq12(count, unused);
  return d;
}

}  // namespace dem
