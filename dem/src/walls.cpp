// The walls: their forces, the stress servo and their motion; the damping setting.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>

#include "dem/simulation.hpp"

namespace dem {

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
