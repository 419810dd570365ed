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
  if (fusion_ != MenisciFusion::kNone &&
      !table->fields().contains({tables::Field::kDelta1, tables::Field::kDelta2}))
    throw std::invalid_argument(
        "set_capillarity: a fusion mode needs the filling angles (delta1, delta2) in the table");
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

}  // namespace dem
