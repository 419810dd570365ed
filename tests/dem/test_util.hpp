#pragma once
// Small fixtures shared by the dem tests.

#include <gtest/gtest.h>
#include <unistd.h>
#include <xxhash.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "dem/generate.hpp"
#include "dem/simulation.hpp"

namespace dem::test {

/// A scene text that parse_scene must reject, and a substring of the message it must give;
/// `name` (the test's name) says what is wrong with it.
struct BadScene {
  std::string name;
  std::string text;
  std::string expected;
};
inline void PrintTo(const BadScene& c, std::ostream* os) {
  *os << c.text;
}
inline std::string bad_scene_name(const ::testing::TestParamInfo<BadScene>& info) {
  return info.param.name;
}

/// Whole file as bytes.
inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A fresh, empty directory under the system temp dir, unique per process.
inline std::filesystem::path temp_dir(const std::string& prefix, const std::string& name) {
  const std::filesystem::path d =
      std::filesystem::temp_directory_path() / (prefix + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

/// A loose cloud with random velocities and spins in a fixed box (walls at rest).
inline Simulation random_gas(std::size_t count, double solid_fraction, double friction,
                             double damping, double dt_factor, double skin_fraction,
                             std::uint64_t seed = 7, double speed = 0.5) {
  CloudSpec spec;
  spec.count = count;
  spec.solid_fraction = solid_fraction;
  spec.seed = seed;
  Box box;
  Particles pa = generate_cloud(spec, box);
  std::mt19937_64 rng(seed + 1);
  auto u = [&] { return static_cast<double>(rng() >> 11) * 0x1p-53 * 2.0 - 1.0; };
  for (std::size_t p = 0; p < pa.size(); ++p) {
    pa.velocity[p] = {speed * u(), speed * u(), speed * u()};
    pa.angular_velocity[p] = {speed / pa.radius[p] * u(), speed / pa.radius[p] * u(),
                              speed / pa.radius[p] * u()};
  }
  ContactLaw law;
  law.friction = friction;
  Numerics nu;
  nu.damping = damping;
  nu.time_step = dt_factor * critical_time_step(pa, law);
  nu.verlet_skin = skin_fraction * spec.diameter_min;
  return Simulation(std::move(pa), box, law, nu);
}

inline std::string state_bytes(const Simulation& sim) {
  std::ostringstream os;
  sim.save(os);
  return os.str();
}

/// A sealed file (state or checkpoint) with its last 8 bytes replaced by the XXH3-64 digest of
/// the ones before: edited bytes that pass the checksum, to reach the checks behind it.
inline std::string reseal(std::string bytes) {
  const std::uint64_t d = XXH3_64bits(bytes.data(), bytes.size() - sizeof d);
  std::memcpy(bytes.data() + bytes.size() - sizeof d, &d, sizeof d);
  return bytes;
}

/// Bitwise equality of the dynamic state (positions, velocities, spins).
inline bool same_motion(const Simulation& a, const Simulation& b) {
  const auto& pa = a.particles();
  const auto& pb = b.particles();
  auto eq = [](const auto& x, const auto& y) {
    return x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size() * sizeof(x[0])) == 0;
  };
  return eq(pa.position, pb.position) && eq(pa.velocity, pb.velocity) &&
         eq(pa.angular_velocity, pb.angular_velocity);
}

/// The first difference between `b` and a renumbering of `a` (sphere order[k] of a is sphere k
/// of b), or "" if there is none: spheres, pair states (mirrored where a pair's spheres swapped
/// ranks: shear force and normal negated) and wall entries, all bit for bit, and b's lists in
/// their sorted order with first < second.
inline std::string renumbering_difference(const Simulation& a, const Simulation& b,
                                          const std::vector<std::uint32_t>& order) {
  auto same = [](const auto& x, const auto& y) { return std::memcmp(&x, &y, sizeof x) == 0; };
  const Particles &pa = a.particles(), &pb = b.particles();
  const std::size_t n = pa.size();
  if (pb.size() != n || order.size() != n) return "sphere count";
  std::vector<std::uint32_t> rank(n);
  for (std::size_t k = 0; k < n; ++k) rank[order[k]] = static_cast<std::uint32_t>(k);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t o = order[k];
    if (!same(pa.position[o], pb.position[k]) || !same(pa.velocity[o], pb.velocity[k]) ||
        !same(pa.angular_velocity[o], pb.angular_velocity[k]) || !same(pa.force[o], pb.force[k]) ||
        !same(pa.torque[o], pb.torque[k]) || !same(pa.radius[o], pb.radius[k]) ||
        !same(pa.mass[o], pb.mass[k]) || !same(pa.inertia[o], pb.inertia[k]))
      return "sphere " + std::to_string(k);
  }
  const Interactions &ia = a.interactions(), &ib = b.interactions();
  const std::size_t np = ia.first.size();
  if (ib.first.size() != np || ib.state.size() != np) return "pair count";
  std::vector<std::uint64_t> keys(np);
  for (std::size_t k = 0; k < np; ++k) {
    keys[k] = std::uint64_t{ib.first[k]} << 32 | ib.second[k];
    if (ib.first[k] >= ib.second[k] || (k > 0 && keys[k] <= keys[k - 1]))
      return "pair list order at " + std::to_string(k);
  }
  for (std::size_t k = 0; k < np; ++k) {
    std::uint32_t i = rank[ia.first[k]], j = rank[ia.second[k]];
    PairState expected = ia.state[k];
    if (i > j) {
      std::swap(i, j);
      expected.shear_force = -expected.shear_force;
      expected.normal = -expected.normal;
    }
    const auto at = std::lower_bound(keys.begin(), keys.end(), std::uint64_t{i} << 32 | j);
    if (at == keys.end() || *at != (std::uint64_t{i} << 32 | j))
      return "pair " + std::to_string(k) + " missing";
    if (!same(expected, ib.state[at - keys.begin()])) return "pair state " + std::to_string(k);
  }
  const std::size_t nw = ia.wall_particle.size();
  if (ib.wall_particle.size() != nw) return "wall entry count";
  for (std::size_t e = 0; e < nw; ++e) {
    std::size_t f = 0;
    while (f < nw && !(ib.wall_particle[f] == rank[ia.wall_particle[e]] &&
                       ib.wall_index[f] == ia.wall_index[e]))
      ++f;
    if (f == nw) return "wall entry " + std::to_string(e) + " missing";
    if (!same(ia.wall_state[e], ib.wall_state[f]) || !same(ia.wall_out[e], ib.wall_out[f]))
      return "wall entry " + std::to_string(e);
    if (f > 0 && (std::uint64_t{ib.wall_particle[f - 1]} << 3 | ib.wall_index[f - 1]) >=
                     (std::uint64_t{ib.wall_particle[f]} << 3 | ib.wall_index[f]))
      return "wall entry order at " + std::to_string(f);
  }
  return "";
}

}  // namespace dem::test
