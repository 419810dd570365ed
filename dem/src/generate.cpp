#include "dem/generate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace dem {

namespace {
// std::mt19937_64's sequence is fixed by the standard; the distributions are not, so the
// mapping to [0, 1) is done here.
double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1p-53;
}
}  // namespace

Particles generate_cloud(const CloudSpec& spec, Box& box) {
  if (spec.count == 0) throw std::invalid_argument("cloud needs at least one sphere");
  if (!(spec.diameter_min > 0.0) || spec.diameter_max < spec.diameter_min)
    throw std::invalid_argument("need 0 < diameter_min <= diameter_max");
  if (!(spec.solid_fraction > 0.0 && spec.solid_fraction <= 0.35))
    throw std::invalid_argument("cloud solid fraction must be in (0, 0.35]");
  std::mt19937_64 rng(spec.seed);
  std::vector<double> radius(spec.count);
  double solid = 0.0;
  for (double& r : radius) {
    r = 0.5 * (spec.diameter_min + (spec.diameter_max - spec.diameter_min) * uniform01(rng));
    solid += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  }
  const double side = std::cbrt(solid / spec.solid_fraction);
  const double r_max = 0.5 * spec.diameter_max;

  // Overlap checks on a grid of cells one maximum diameter wide.
  const int nc = std::max(1, static_cast<int>(side / (2.0 * r_max)));
  const double cell = side / nc;
  std::vector<std::vector<std::uint32_t>> grid(static_cast<std::size_t>(nc) * nc * nc);
  auto coord = [&](double v) { return std::clamp(static_cast<int>(v / cell), 0, nc - 1); };
  std::vector<Vec3> pos(spec.count);
  constexpr int kMaxAttempts = 100000;
  for (std::size_t p = 0; p < spec.count; ++p) {
    const double r = radius[p];
    bool placed = false;
    for (int attempt = 0; attempt < kMaxAttempts && !placed; ++attempt) {
      const Vec3 x{r + (side - 2 * r) * uniform01(rng), r + (side - 2 * r) * uniform01(rng),
                   r + (side - 2 * r) * uniform01(rng)};
      const int cx = coord(x.x), cy = coord(x.y), cz = coord(x.z);
      bool free = true;
      for (int z = std::max(0, cz - 1); z <= std::min(nc - 1, cz + 1) && free; ++z)
        for (int y = std::max(0, cy - 1); y <= std::min(nc - 1, cy + 1) && free; ++y)
          for (int xx = std::max(0, cx - 1); xx <= std::min(nc - 1, cx + 1) && free; ++xx)
            for (const std::uint32_t q : grid[xx + nc * (y + static_cast<std::size_t>(nc) * z)]) {
              const double reach = r + radius[q];
              if (norm2(pos[q] - x) < reach * reach) {
                free = false;
                break;
              }
            }
      if (free) {
        pos[p] = x;
        grid[cx + nc * (cy + static_cast<std::size_t>(nc) * cz)].push_back(p);
        placed = true;
      }
    }
    if (!placed)
      throw std::runtime_error(
          fmt::format("could not place sphere {} of {} in the cloud: lower "
                      "sample.cloud_solid_fraction",
                      p, spec.count));
  }
  Particles particles;
  for (const std::uint32_t p : locality_order(pos, cell))
    particles.add(pos[p], radius[p], spec.density);
  for (int w = 0; w < 6; ++w) {
    box.walls[w] = Wall{};
    box.walls[w].position = (w % 2) ? side : 0.0;
  }
  return particles;
}

std::vector<std::uint32_t> locality_order(const std::vector<Vec3>& position, double cell) {
  if (!(cell > 0.0) || !std::isfinite(cell))
    throw std::invalid_argument("locality_order: cell width must be finite and > 0");
  const std::size_t n = position.size();
  if (n >= (std::size_t{1} << 32)) throw std::invalid_argument("locality_order: too many spheres");
  Vec3 lo{0.0, 0.0, 0.0};
  if (n > 0) lo = position[0];
  for (const Vec3& x : position)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], x[k]);
  struct Key {
    std::uint64_t major, minor;  // (slab, z), (y, x)
    std::uint32_t index;
  };
  std::vector<Key> keys(n);
  for (std::size_t p = 0; p < n; ++p) {
    std::uint64_t c[3];
    for (int k = 0; k < 3; ++k) {
      const double u = (position[p][k] - lo[k]) / cell;
      if (!(u < 0x1p31))
        throw std::invalid_argument(
            "locality_order: position not finite, or 2^31 cells or more from the lowest (is "
            "the cell width in metres?)");
      c[k] = static_cast<std::uint64_t>(u);
    }
    keys[p] = {(c[0] / kLocalityTileCells) << 32 | c[2], c[1] << 32 | c[0] % kLocalityTileCells,
               static_cast<std::uint32_t>(p)};
  }
  std::stable_sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) {
    return a.major != b.major ? a.major < b.major : a.minor < b.minor;
  });
  std::vector<std::uint32_t> order(n);
  for (std::size_t p = 0; p < n; ++p) order[p] = keys[p].index;
  return order;
}

std::vector<std::uint32_t> locality_order(const Particles& particles) {
  const auto& r = particles.radius;
  if (r.empty()) return {};
  return locality_order(particles.position, 2.0 * *std::max_element(r.begin(), r.end()));
}

}  // namespace dem
