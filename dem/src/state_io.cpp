// The state file format: Simulation::save and Simulation::load, and the load-time checks.

#include <algorithm>
#include <cmath>
#include <cstring>
#include <istream>
#include <numbers>
#include <ostream>
#include <stdexcept>
#include <string>

#include "binary_io.hpp"
#include "dem/simulation.hpp"

namespace dem {

using binary::get;
using binary::get_vec;
using binary::put;
using binary::put_vec;

// Binary state: magic, version, then each array as (count, raw bytes) (binary_io.hpp), and
// from version 5 the XXH3-64 digest of all the bytes before it.

namespace {
constexpr char kMagic[8] = {'D', 'E', 'M', 'S', 'T', 'A', 'T', 'E'};
// Version 1 holds a 64-byte PairState (dry runs); versions 2 and later a 72-byte PairState
// with bridge_force. Versions 1 and 2 also hold the per-pair force outputs and the per-particle
// entry lists, derived data of the force loop, which load skips. Version 4 adds the capillary
// event counters, so that the counts of a restarted run are those of the uninterrupted one
// (versions 1-3 load with the counters at zero). Version 5 adds, at the end, the XXH3-64 digest
// of all the bytes before it, checked before anything is parsed; versions 1-4 are read with the
// value checks only.
constexpr std::uint32_t kStateVersion = 5;
constexpr std::uint32_t kFirstSealedVersion = 5;
constexpr std::uint64_t kHeaderBytes = sizeof kMagic + 2 * sizeof(std::uint32_t);
static_assert(sizeof(CapillaryCounters) == 6 * sizeof(std::int64_t),
              "CapillaryCounters is saved as a block: no padding");

struct PairStateV1 {
  Vec3 shear_force;
  Vec3 normal;
  double normal_force = 0.0;
  std::uint64_t flags = 0;
};
static_assert(sizeof(PairStateV1) == 64);

}  // namespace

void Simulation::save(std::ostream& target) const {
  binary::SealingStream sealed(target);
  std::ostream& os = sealed.stream();
  os.write(kMagic, sizeof kMagic);
  put(os, kStateVersion);
  put<std::uint32_t>(os, sizeof(PairState));
  const Particles& p = particles_;
  put_vec(os, p.position);
  put_vec(os, p.velocity);
  put_vec(os, p.angular_velocity);
  put_vec(os, p.force);
  put_vec(os, p.torque);
  put_vec(os, p.radius);
  put_vec(os, p.mass);
  put_vec(os, p.inertia);
  for (const Wall& wl : box_.walls) {
    put(os, wl.position);
    put(os, wl.velocity);
    put<std::uint8_t>(os, static_cast<std::uint8_t>(wl.mode));
    put(os, wl.target_stress);
    put(os, wl.max_speed);
    put(os, wl.force);
    put(os, wl.stiffness);
  }
  put(os, law_);
  put(os, numerics_.time_step);
  put(os, numerics_.damping);
  put(os, numerics_.verlet_skin);
  put(os, numerics_.interaction_margin);
  put(os, numerics_.servo_gain);
  put<std::int32_t>(os, numerics_.threads);
  put_vec(os, inter_.first);
  put_vec(os, inter_.second);
  put_vec(os, inter_.state);
  put_vec(os, inter_.wall_particle);
  put_vec(os, inter_.wall_index);
  put_vec(os, inter_.wall_state);
  put_vec(os, inter_.wall_out);
  put(os, step_);
  put(os, time_);
  put_vec(os, reference_position_);
  put(os, reference_wall_);
  put<std::uint8_t>(os, need_rebuild_ ? 1 : 0);
  put(os, cap_counters_);
  sealed.seal();
  // The output file (output_file.hpp) names itself and the OS error; a bare stream cannot.
  if (!target) throw std::runtime_error("could not write the state: the output stream failed");
}

Simulation Simulation::load(std::istream& is) {
  return load(is, binary::remaining_bytes(is));
}

std::uint64_t Simulation::peek_sphere_count(std::istream& is) {
  const std::istream::pos_type start = is.tellg();
  char magic[8];
  is.read(magic, sizeof magic);
  if (!is || std::memcmp(magic, kMagic, sizeof magic) != 0)
    throw std::runtime_error("not a dem state file");
  is.seekg(start + static_cast<std::streamoff>(kHeaderBytes));
  std::uint64_t count = 0;  // of the first array, the positions (every version)
  get(is, count);
  is.seekg(start);
  return count;
}

Simulation Simulation::load(std::istream& is, std::uint64_t size) {
  const std::istream::pos_type start = is.tellg();
  char magic[8];
  is.read(magic, sizeof magic);
  if (!is || std::memcmp(magic, kMagic, sizeof magic) != 0)
    throw std::runtime_error("not a dem state file");
  std::uint32_t version = 0, pair_size = 0;
  get(is, version);
  get(is, pair_size);
  const bool sealed = version >= kFirstSealedVersion;
  if (sealed && version <= kStateVersion) {
    is.seekg(start);
    binary::verify_seal(is, size);
    is.seekg(start + static_cast<std::streamoff>(kHeaderBytes));
  }
  const bool v1 = version == 1 && pair_size == sizeof(PairStateV1);
  if (!v1 && (version < 2 || version > kStateVersion || pair_size != sizeof(PairState)))
    throw std::runtime_error("state file version " + std::to_string(version) +
                             " not supported (expected 1 to " + std::to_string(kStateVersion) +
                             ")");
  const bool derived_lists = version < 3;  // pair outputs and entry lists, skipped
  std::vector<PairForce> skipped_out;
  std::vector<std::uint32_t> skipped_offset, skipped_entries;
  auto get_states = [&is, v1](std::vector<PairState>& states) {
    if (!v1) {
      get_vec(is, states);
      return;
    }
    std::vector<PairStateV1> old;
    get_vec(is, old);
    states.resize(old.size());
    for (std::size_t k = 0; k < old.size(); ++k) {
      states[k] = PairState{};
      states[k].shear_force = old[k].shear_force;
      states[k].normal = old[k].normal;
      states[k].normal_force = old[k].normal_force;
      states[k].flags = old[k].flags & PairState::kInContact;
    }
  };
  Simulation s;
  Particles& p = s.particles_;
  get_vec(is, p.position);
  get_vec(is, p.velocity);
  get_vec(is, p.angular_velocity);
  get_vec(is, p.force);
  get_vec(is, p.torque);
  get_vec(is, p.radius);
  get_vec(is, p.mass);
  get_vec(is, p.inertia);
  for (Wall& wl : s.box_.walls) {
    get(is, wl.position);
    get(is, wl.velocity);
    std::uint8_t mode = 0;
    get(is, mode);
    if (mode > 1) throw std::runtime_error("state file corrupt (wall mode)");
    wl.mode = static_cast<WallMode>(mode);
    get(is, wl.target_stress);
    get(is, wl.max_speed);
    get(is, wl.force);
    get(is, wl.stiffness);
  }
  get(is, s.law_);
  get(is, s.numerics_.time_step);
  get(is, s.numerics_.damping);
  get(is, s.numerics_.verlet_skin);
  get(is, s.numerics_.interaction_margin);
  get(is, s.numerics_.servo_gain);
  std::int32_t threads = 0;
  get(is, threads);
  s.numerics_.threads = threads;
  get_vec(is, s.inter_.first);
  get_vec(is, s.inter_.second);
  get_states(s.inter_.state);
  if (derived_lists) get_vec(is, skipped_out);
  get_vec(is, s.inter_.wall_particle);
  get_vec(is, s.inter_.wall_index);
  get_states(s.inter_.wall_state);
  get_vec(is, s.inter_.wall_out);
  if (derived_lists) {
    get_vec(is, skipped_offset);
    get_vec(is, skipped_entries);
  }
  get(is, s.step_);
  get(is, s.time_);
  get_vec(is, s.reference_position_);
  get(is, s.reference_wall_);
  std::uint8_t rebuild = 0;
  get(is, rebuild);
  s.need_rebuild_ = rebuild != 0;
  if (version >= 4) get(is, s.cap_counters_);
  const std::uint64_t parsed = static_cast<std::uint64_t>(is.tellg() - start);
  if (parsed + (sealed ? sizeof(std::uint64_t) : 0) != size)
    throw std::runtime_error("state file corrupt (data after the end of the state)");
  if (sealed) is.seekg(start + static_cast<std::streamoff>(size));
  const std::size_t n = p.position.size();
  // A state saved before its first step has no lists yet (they are built on the first step).
  const Interactions& in = s.inter_;
  const bool unlisted = s.need_rebuild_ && s.reference_position_.empty() && in.first.empty() &&
                        in.wall_particle.empty();
  if (n == 0 || p.radius.size() != n || p.mass.size() != n || p.velocity.size() != n ||
      p.angular_velocity.size() != n || p.force.size() != n || p.torque.size() != n ||
      p.inertia.size() != n || (!unlisted && s.reference_position_.size() != n) ||
      in.second.size() != in.first.size() || in.state.size() != in.first.size() ||
      in.wall_index.size() != in.wall_particle.size() ||
      in.wall_state.size() != in.wall_particle.size() ||
      in.wall_out.size() != in.wall_particle.size())
    throw std::runtime_error("state file inconsistent");
  // The force loop relies on the list order: pairs by (first, second), first < second, walls
  // by (particle, wall).
  for (std::size_t k = 0; k < in.first.size(); ++k) {
    const bool ordered = k == 0 || in.first[k - 1] < in.first[k] ||
                         (in.first[k - 1] == in.first[k] && in.second[k - 1] < in.second[k]);
    if (!ordered || in.first[k] >= in.second[k] || in.second[k] >= n)
      throw std::runtime_error("state file corrupt (pair list)");
  }
  for (std::size_t e = 0; e < in.wall_particle.size(); ++e) {
    const bool ordered =
        e == 0 || in.wall_particle[e - 1] < in.wall_particle[e] ||
        (in.wall_particle[e - 1] == in.wall_particle[e] && in.wall_index[e - 1] < in.wall_index[e]);
    if (!ordered || in.wall_particle[e] >= n || in.wall_index[e] >= 6)
      throw std::runtime_error("state file corrupt (wall list)");
  }
  s.validate_loaded_values_();
  s.index_interactions_();
  return s;
}

namespace {
bool finite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
}  // namespace

void Simulation::validate_loaded_values_() const {
  // A flipped bit or a file from a broken run must not reach the force loop (NaN positions
  // or non-positive radii break the cell grid and the time step).
  auto corrupt = [](const std::string& what) {
    throw std::runtime_error("state file corrupt (" + what + ")");
  };
  const CapillaryCounters& k = cap_counters_;
  if (std::min({k.created, k.created_at_start, k.ruptured, k.lost_on_rebuild, k.lookup_errors,
                k.deep_overlaps}) < 0)
    corrupt("negative capillary event counts");
  const Particles& p = particles_;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::string sphere = "sphere " + std::to_string(i);
    if (!finite(p.position[i]) || !finite(p.velocity[i]) || !finite(p.angular_velocity[i]) ||
        !finite(p.force[i]) || !finite(p.torque[i]))
      corrupt(sphere + ": a non-finite position, velocity, force or torque");
    if (!(p.radius[i] > 0.0) || !std::isfinite(p.radius[i])) corrupt(sphere + ": radius not > 0");
    if (!(p.mass[i] > 0.0) || !std::isfinite(p.mass[i]) || !(p.inertia[i] > 0.0) ||
        !std::isfinite(p.inertia[i]))
      corrupt(sphere + ": mass or inertia not > 0");
  }
  double solid = 0.0;
  for (double r : p.radius) solid += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  for (int a = 0; a < 3; ++a) {
    const Wall& lo = box_.walls[2 * static_cast<std::size_t>(a)];
    const Wall& hi = box_.walls[2 * static_cast<std::size_t>(a) + 1];
    for (const Wall* w : {&lo, &hi})
      if (!std::isfinite(w->position) || !std::isfinite(w->velocity) ||
          !std::isfinite(w->target_stress) || !std::isfinite(w->max_speed) ||
          !std::isfinite(w->force) || !std::isfinite(w->stiffness))
        corrupt("a non-finite wall value");
    if (!(hi.position > lo.position)) corrupt("walls of axis " + std::to_string(a) + " crossed");
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double x = a == 0 ? p.position[i].x : a == 1 ? p.position[i].y : p.position[i].z;
      if (x < lo.position || x > hi.position)
        corrupt("sphere " + std::to_string(i) + " outside the box");
    }
  }
  if (!(solid < box_.volume())) corrupt("the spheres' volume exceeds the box volume");
  if (!(numerics_.time_step > 0.0) || !std::isfinite(numerics_.time_step))
    corrupt("time step not > 0");
  if (!(law_.normal_stiffness_per_diameter > 0.0) ||
      !std::isfinite(law_.normal_stiffness_per_diameter) || !(law_.stiffness_ratio >= 0.0) ||
      !std::isfinite(law_.stiffness_ratio) || !(law_.friction >= 0.0) ||
      !std::isfinite(law_.friction) || !(law_.wall_friction >= 0.0) ||
      !std::isfinite(law_.wall_friction))
    corrupt("contact law");
  if (!std::isfinite(time_) || step_ < 0) corrupt("step or time");
  for (const auto* states : {&inter_.state, &inter_.wall_state})
    for (const PairState& st : *states)
      if (!finite(st.shear_force) || !finite(st.normal) || !std::isfinite(st.normal_force) ||
          !std::isfinite(st.bridge_force))
        corrupt("a non-finite contact force");
}

}  // namespace dem
