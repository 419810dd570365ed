#pragma once
// Sample generation: a seeded random loose cloud of non-overlapping spheres in a cubic box.

#include <cstdint>
#include <vector>

#include "dem/model.hpp"

namespace dem {

struct CloudSpec {
  std::size_t count = 1000;      ///< number of spheres
  double diameter_min = 21e-6;   ///< m
  double diameter_max = 25e-6;   ///< m; diameters uniform in number in [min, max]
  double density = 20000.0;      ///< kg/m^3
  double solid_fraction = 0.25;  ///< V_s / V of the cloud (-), random placement needs <= 0.35
  std::uint64_t seed = 1;
};

/// Places the spheres at random without overlap (random sequential addition, reproducible for a
/// seed on any platform), then orders them for memory locality (locality_order, cells one
/// maximum diameter wide). The walls of
/// `box` are set to the cube faces, at rest and position controlled.
/// Throws std::runtime_error if the cloud is too dense to place.
Particles generate_cloud(const CloudSpec& spec, Box& box);

/// Thickness of locality_order's slabs, in cells.
inline constexpr int kLocalityTileCells = 16;

/// A memory order of spheres for the force pass: order[new index] = old index. Cells `cell` (m,
/// > 0) wide, counted from the lowest position, are grouped into slabs kLocalityTileCells cells
/// thick along x; the slabs come one after the other, each in (z, y, x) cell order, spheres of
/// one cell in their old order. A sphere is touched as the partner of its neighbours one
/// z-layer below, then as its own: in (z, y, x) order over the whole box the pass streams a
/// whole layer of the box in between, within a slab only the slab's part of it. Throws
/// std::invalid_argument for a bad cell width or position.
std::vector<std::uint32_t> locality_order(const std::vector<Vec3>& position, double cell);
/// locality_order of the spheres' positions with cells one maximum diameter wide (the order a
/// packing renumbered with Simulation::reorder_particles gets).
std::vector<std::uint32_t> locality_order(const Particles& particles);

}  // namespace dem
