// Simulation: construction, the step, and the capillary model. The rest of the class lives by
// responsibility in neighbours.cpp (neighbour search, interaction index, renumbering),
// thread_plan.cpp, particle_pass*.cpp (the particle pass, one file per instruction set) and
// walls.cpp (walls, servo, damping).

#include "dem/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <istream>
#include <numbers>
#include <ostream>
#include <stdexcept>
#include <string>

namespace dem {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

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

// ---------------------------------------------------------------------------------------------
// Binary state: magic, version, then each array as (count, raw bytes). Native endianness: the
// file is meant to move between runs of the same build family, not between architectures.

namespace {
constexpr char kMagic[8] = {'D', 'E', 'M', 'S', 'T', 'A', 'T', 'E'};
// Version 2: PairState gained bridge_force (72 bytes). Version 3: the per-pair force outputs
// and the per-particle entry lists, derived data of the force loop, are no longer stored.
// Version 4: the capillary event counters follow, so that the counts of a restarted run are
// those of the uninterrupted one. Version 1 (64-byte PairState, dry runs), 2 and 3 files are
// still read (their counters start at zero).
constexpr std::uint32_t kStateVersion = 4;
static_assert(sizeof(CapillaryCounters) == 6 * sizeof(std::int64_t),
              "CapillaryCounters is saved as a block: no padding");

struct PairStateV1 {
  Vec3 shear_force;
  Vec3 normal;
  double normal_force = 0.0;
  std::uint64_t flags = 0;
};
static_assert(sizeof(PairStateV1) == 64);

template <class T>
void put(std::ostream& os, const T& value) {
  os.write(reinterpret_cast<const char*>(&value), sizeof(T));
}
template <class T>
void put_vec(std::ostream& os, const std::vector<T>& v) {
  put<std::uint64_t>(os, v.size());
  os.write(reinterpret_cast<const char*>(v.data()),
           static_cast<std::streamsize>(v.size() * sizeof(T)));
}
template <class T>
void get(std::istream& is, T& value) {
  is.read(reinterpret_cast<char*>(&value), sizeof(T));
  if (!is) throw std::runtime_error("state file truncated");
}
template <class T>
void get_vec(std::istream& is, std::vector<T>& v) {
  std::uint64_t count = 0;
  get(is, count);
  if (count > (std::uint64_t{1} << 36) / sizeof(T))
    throw std::runtime_error("state file corrupt (array too large)");
  v.resize(count);
  is.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(count * sizeof(T)));
  if (!is) throw std::runtime_error("state file truncated");
}
}  // namespace

void Simulation::save(std::ostream& os) const {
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
  if (!os) throw std::runtime_error("could not write state");
}

Simulation Simulation::load(std::istream& is) {
  char magic[8];
  is.read(magic, sizeof magic);
  if (!is || std::memcmp(magic, kMagic, sizeof magic) != 0)
    throw std::runtime_error("not a dem state file");
  std::uint32_t version = 0, pair_size = 0;
  get(is, version);
  get(is, pair_size);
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
  if (is.peek() != std::char_traits<char>::eof())
    throw std::runtime_error("state file corrupt (data after the end of the state)");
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
