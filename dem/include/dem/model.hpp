#pragma once
// Model data: particles, the six-wall box, per-pair interaction state, and the contact law
// (paper Eqs. 8-10). The kernels are inline so that the force loop has no calls or dispatch.

#include <array>
#include <cstdint>
#include <vector>

#include "dem/vec3.hpp"

namespace dem {

/// Linear elastic-frictional contact law (paper Table 1, Eqs. 8-10).
struct ContactLaw {
  double normal_stiffness_per_diameter = 10e6;  ///< k_n / D̄, N/m per m (= Pa)
  double stiffness_ratio = 0.5;                 ///< k_t / k_n (-)
  double friction = 0.5;                        ///< sphere-sphere Coulomb coefficient μ (-)
  double wall_friction = 0.0;                   ///< sphere-wall Coulomb coefficient (-)

  /// Normal stiffness k_n (N/m) for a mean diameter D̄ (m).
  double normal_stiffness(double mean_diameter) const {
    return normal_stiffness_per_diameter * mean_diameter;
  }

  // The ranges every front end (scenes, the LAMMPS pair style) accepts: they keep the time
  // step, the forces and the energies representable (a stiffness ratio of 1e305 overflows the
  // tangential spring to NaN).
  static constexpr double kMinNormalStiffnessPerDiameter = 1.0;   ///< Pa
  static constexpr double kMaxNormalStiffnessPerDiameter = 1e15;  ///< Pa
  static constexpr double kMaxStiffnessRatio = 100.0;
};

/// Spheres as structure of arrays. Velocities are leapfrog half-step values v(t - dt/2).
struct Particles {
  std::vector<Vec3> position;          ///< m
  std::vector<Vec3> velocity;          ///< m/s
  std::vector<Vec3> angular_velocity;  ///< rad/s
  std::vector<Vec3> force;             ///< N, resultant of the last force evaluation (undamped)
  std::vector<Vec3> torque;            ///< N m
  std::vector<double> radius;          ///< m
  std::vector<double> mass;            ///< kg
  std::vector<double> inertia;         ///< kg m^2 (solid sphere 2/5 m r^2)

  std::size_t size() const { return position.size(); }
  /// Appends a sphere at rest.
  void add(const Vec3& x, double r, double density);
};

enum class WallMode : std::uint8_t {
  kVelocity = 0,  ///< position controlled: moves with the prescribed velocity
  kStress = 1,    ///< servo controlled towards target_stress
};

/// One rigid planar wall. Wall w has axis w / 2 and faces the sample from the min side (w even,
/// outward normal -e_axis) or the max side (w odd, outward normal +e_axis).
struct Wall {
  double position = 0.0;  ///< m, coordinate of the plane along its axis
  double velocity = 0.0;  ///< m/s along the axis (prescribed, or set by the servo)
  WallMode mode = WallMode::kVelocity;
  double target_stress = 0.0;  ///< Pa, compression positive (stress mode)
  double max_speed = 0.0;      ///< m/s, servo speed limit (stress mode)
  double force = 0.0;          ///< N, normal force the spheres exert on the wall (>= 0)
  double stiffness = 0.0;      ///< N/m, sum of the normal stiffnesses of its contacts
};

/// The box of six walls.
struct Box {
  std::array<Wall, 6> walls{};

  static constexpr int axis_of(int wall) { return wall / 2; }
  /// +1 for a max-side wall, -1 for a min-side wall.
  static constexpr double side_of(int wall) { return (wall % 2) ? 1.0 : -1.0; }
  double length(int axis) const {
    return walls[2 * axis + 1].position - walls[2 * axis].position;
  }                                                                    ///< m
  double volume() const { return length(0) * length(1) * length(2); }  ///< m^3
  double face_area(int axis) const {
    return length((axis + 1) % 3) * length((axis + 2) % 3);
  }  ///< m^2
  /// Wall stress Σ_aa (Pa, compression positive): mean of the two opposite wall forces / area.
  double wall_stress(int axis) const {
    return 0.5 * (walls[2 * axis].force + walls[2 * axis + 1].force) / face_area(axis);
  }
};

/// Persistent state of one interaction (sphere pair or sphere-wall pair). It lives in the
/// interaction list as long as the pair is within the search distance, in contact or not, and
/// is carried over when the list is rebuilt; everything in this struct is transferred and saved
/// as a block. A capillary bridge (sphere pairs only) is part of this state, so it survives list
/// rebuilds, save/restore and checkpoints.
struct PairState {
  Vec3 shear_force;           ///< N, tangential force on the first body, in the contact plane
  Vec3 normal;                ///< unit normal first -> second at the last contact evaluation
  double normal_force = 0.0;  ///< N, contact normal force, >= 0
  std::uint64_t flags = 0;    ///< kInContact, kBridge, kBridgeError
  double bridge_force = 0.0;  ///< N, attractive capillary force of the bridge (>= 0; 0 if none)

  // 64-bit flags keep the struct free of padding: states are saved byte for byte, so any
  // field added here must also leave no padding (bit-identical state files).
  static constexpr std::uint64_t kInContact = 1u;
  /// A capillary bridge joins the pair (created at contact, kept until rupture, paper §3.1).
  static constexpr std::uint64_t kBridge = 2u;
  /// The table could not give this bridge a force at its last evaluation (failed node or
  /// out-of-range pair): the bridge exerts no force until the lookup succeeds again.
  static constexpr std::uint64_t kBridgeError = 4u;
  bool in_contact() const { return flags & kInContact; }
  bool has_bridge() const { return flags & kBridge; }
  /// Force of the contact alone on the first body (N): the expression of the contact kernels,
  /// so that it equals their output bit for bit (a pair's PairForce also holds its bridge).
  Vec3 contact_force() const { return shear_force - normal_force * normal; }
};
static_assert(sizeof(PairState) == 9 * sizeof(double), "PairState must have no padding");

/// Per-evaluation output of one interaction, reduced per particle in a fixed order.
struct PairForce {
  Vec3 force;                  ///< N, total force on the first body (on the second: -force)
  Vec3 moment;                 ///< N, n x f_t; torque on body p is (r_p - arm_reduction) * moment
  double arm_reduction = 0.0;  ///< m, overlap share subtracted from each radius to get the arm
};

namespace detail {
// rotate_between and twist are templates over the vector type so that the lane kernels
// (contact_lanes.hpp, V = several contacts per instruction) share their exact expressions.
// Always inlined: their 4- and 8-lane forms run in AVX2 and AVX-512F code (see
// contact_lanes.hpp).

/// Rotates v (assumed orthogonal to a) by the minimal rotation taking unit a onto unit b.
template <class V>
[[gnu::always_inline]] inline V rotate_between(const V& v, const V& a, const V& b) {
  const V k = cross(a, b);
  const auto c = dot(a, b);
  // Rodrigues with sin/cos eliminated: exact rotation for c > -1 (a contact never flips).
  return c * v + cross(k, v) + (dot(k, v) / (1.0 + c)) * k;
}
/// Rotates v (orthogonal to unit n) about n by about angle theta, exactly norm preserving
/// (Cayley form, angle error theta^3/12), cheaper than sin/cos.
template <class V, class T>
[[gnu::always_inline]] inline V twist(const V& v, const V& n, const T& theta) {
  const T t = 0.5 * theta;
  const T inv = 1.0 / (1.0 + t * t);
  return ((1.0 - t * t) * inv) * v + (2.0 * t * inv) * cross(n, v);
}
inline void update_shear(PairState& s, const Vec3& n, const Vec3& v_rel, double kt, double coulomb,
                         double spin_n, double dt) {
  Vec3 fs = s.shear_force;
  if (s.in_contact()) {
    // Keep the spring in the contact plane as the contact rotates (roll and twist).
    fs = rotate_between(fs, s.normal, n);
    fs = twist(fs, n, spin_n * dt);
  } else {
    fs = Vec3{};
  }
  const Vec3 vt = v_rel - dot(v_rel, n) * n;
  fs += (kt * dt) * vt;
  fs -= dot(fs, n) * n;
  const double f2 = norm2(fs);
  if (f2 > coulomb * coulomb) fs *= coulomb / std::sqrt(f2);
  s.shear_force = fs;
}
}  // namespace detail

namespace detail {
/// No tension: a separated pair carries no contact force and loses its dry history.
[[gnu::always_inline]] inline void separate(PairState& s, PairForce& out) {
  s.flags &= ~PairState::kInContact;
  s.shear_force = Vec3{};
  s.normal_force = 0.0;
  out = PairForce{};
}
/// The contact response of a touching pair (distance dist < ri + rj, unit normal n, i -> j).
[[gnu::always_inline]] inline void touching_contact(const Vec3& n, double dist, const Vec3& vi,
                                                    const Vec3& vj, const Vec3& wi, const Vec3& wj,
                                                    double ri, double rj, const ContactLaw& law,
                                                    double dt, PairState& s, PairForce& out) {
  const double rsum = ri + rj;
  const double overlap = rsum - dist;
  const double kn = law.normal_stiffness(rsum);  // D̄ = (2 ri + 2 rj) / 2
  const double fn = kn * overlap;
  // Contact point at mid-overlap: arms sum to dist, which conserves angular momentum.
  const double h = 0.5 * overlap;
  const double ai = ri - h, aj = rj - h;
  const Vec3 v_rel = vj - vi - cross(ai * wi + aj * wj, n);
  detail::update_shear(s, n, v_rel, law.stiffness_ratio * kn, law.friction * fn,
                       0.5 * dot(wi + wj, n), dt);
  s.normal = n;
  s.normal_force = fn;
  s.flags |= PairState::kInContact;
  out.force = s.shear_force - fn * n;
  out.moment = cross(n, s.shear_force);
  out.arm_reduction = h;
}
}  // namespace detail

/// One leapfrog update of a velocity component v (m/s, or rad/s) under the force f (N, or N m)
/// with Cundall local damping (Yade's NewtonIntegrator form: the force is reduced by
/// damping * |f| against the sign of the mid-step velocity); inv_m = 1/m (or 1/I), dt in s.
inline double damped_velocity(double v, double f, double inv_m, double damping, double dt) {
  const double s = f * (v + 0.5 * dt * f * inv_m);
  const double sign = static_cast<double>((s > 0.0) - (s < 0.0));  // branch-free
  return v + dt * inv_m * f * (1.0 - damping * sign);
}

/// Sphere-sphere contact (i first, j second). Updates the pair state and writes the force on i.
/// Positions x(t) and half-step velocities; dt in s. Never throws or allocates.
[[gnu::always_inline]] inline void sphere_sphere_contact(const Vec3& xi, const Vec3& xj,
                                                         const Vec3& vi, const Vec3& vj,
                                                         const Vec3& wi, const Vec3& wj, double ri,
                                                         double rj, const ContactLaw& law,
                                                         double dt, PairState& s, PairForce& out) {
  const Vec3 d = xj - xi;
  const double rsum = ri + rj;
  const double dist2 = norm2(d);
  if (dist2 >= rsum * rsum) {
    detail::separate(s, out);
    return;
  }
  const double dist = std::sqrt(dist2);
  const Vec3 n = (1.0 / dist) * d;
  detail::touching_contact(n, dist, vi, vj, wi, wj, ri, rj, law, dt, s, out);
}

/// Sphere-wall contact (the sphere is the first body). The wall is rigid with velocity
/// wall_velocity (m/s) along its axis; k_n uses the sphere diameter.
[[gnu::always_inline]] inline void sphere_wall_contact(const Vec3& x, const Vec3& v, const Vec3& w,
                                                       double r, int wall, const Wall& wl,
                                                       const ContactLaw& law, double dt,
                                                       PairState& s, PairForce& out) {
  const int axis = Box::axis_of(wall);
  const double side = Box::side_of(wall);
  const double overlap = side * (x[axis] - wl.position) + r;
  if (overlap <= 0.0) {
    s.flags &= ~PairState::kInContact;
    s.shear_force = Vec3{};
    s.normal_force = 0.0;
    out = PairForce{};
    return;
  }
  Vec3 n{};
  n[axis] = side;
  const double kn = law.normal_stiffness(2.0 * r);
  const double fn = kn * overlap;
  if (law.wall_friction > 0.0) {
    // Contact point on the wall plane.
    Vec3 vw{};
    vw[axis] = wl.velocity;
    const Vec3 v_rel = vw - v - cross((r - overlap) * w, n);
    detail::update_shear(s, n, v_rel, law.stiffness_ratio * kn, law.wall_friction * fn,
                         0.5 * dot(w, n), dt);
  } else {
    s.shear_force = Vec3{};
  }
  s.normal = n;
  s.normal_force = fn;
  s.flags |= PairState::kInContact;
  out.force = s.shear_force - fn * n;
  out.moment = cross(n, s.shear_force);
  out.arm_reduction = overlap;
}

}  // namespace dem
