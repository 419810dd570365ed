// Two-sphere and sphere-wall contact law against analytical values (paper Eqs. 8-10).

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "dem/contact_lanes.hpp"
#include "dem/model.hpp"

namespace dem {
namespace {

ContactLaw paper_law() {
  return ContactLaw{10e6, 0.5, 0.5, 0.0};
}

struct NormalCase {
  double r1, r2;   // m
  double overlap;  // m
};

class NormalStiffness : public ::testing::TestWithParam<NormalCase> {};

TEST_P(NormalStiffness, ForceIsMeanDiameterStiffnessTimesOverlap) {
  const auto c = GetParam();
  const ContactLaw law = paper_law();
  const Vec3 xi{1e-4, 2e-4, 3e-4};
  // Oblique line of centres so that every component is exercised.
  const Vec3 dir = (1.0 / std::sqrt(14.0)) * Vec3{1.0, -2.0, 3.0};
  const Vec3 xj = xi + (c.r1 + c.r2 - c.overlap) * dir;
  PairState s;
  PairForce out;
  sphere_sphere_contact(xi, xj, {}, {}, {}, {}, c.r1, c.r2, law, 1e-7, s, out);
  // k_n = (k_n/D̄) D̄ with D̄ = (D1 + D2)/2 = r1 + r2.
  const double kn = 10e6 * (c.r1 + c.r2);
  const double expected = kn * c.overlap;
  // The overlap is a difference of coordinates: its round-off is a few ulp of the pair size,
  // not of the overlap itself (1e-13 of r1 + r2 is ~500 ulp).
  const double tol = kn * 1e-13 * (c.r1 + c.r2);
  ASSERT_TRUE(s.in_contact());
  EXPECT_NEAR(s.normal_force, expected, tol);
  // Repulsive: the force on the first sphere points away from the second.
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(out.force[k], -expected * dir[k], tol);
  EXPECT_NEAR(norm(out.moment), 0.0, 1e-30);
}

INSTANTIATE_TEST_SUITE_P(PaperSizes, NormalStiffness,
                         ::testing::Values(NormalCase{10.5e-6, 10.5e-6, 1e-8},
                                           NormalCase{10.5e-6, 12.5e-6, 2.3e-8},
                                           NormalCase{12.5e-6, 12.5e-6, 1e-10},
                                           NormalCase{1.0, 3.0, 0.01}));

TEST(ContactLaw, NoTensionWhenSeparated) {
  const ContactLaw law = paper_law();
  PairState s;
  PairForce out;
  const double r = 11e-6;
  // In contact first (with a tangential history), then separated by a tiny gap.
  sphere_sphere_contact({}, {2 * r - 1e-8, 0, 0}, {}, {0, 1e-3, 0}, {}, {}, r, r, law, 1e-7, s,
                        out);
  ASSERT_TRUE(s.in_contact());
  ASSERT_GT(norm(s.shear_force), 0.0);
  sphere_sphere_contact({}, {2 * r + 1e-12, 0, 0}, {}, {}, {}, {}, r, r, law, 1e-7, s, out);
  EXPECT_FALSE(s.in_contact());
  EXPECT_EQ(norm(out.force), 0.0);
  EXPECT_EQ(norm(s.shear_force), 0.0);  // dry contact history is lost on separation
  // Pulling apart while still overlapping never gives an attractive normal force.
  sphere_sphere_contact({}, {2 * r - 1e-9, 0, 0}, {}, {1.0, 0, 0}, {}, {}, r, r, law, 1e-7, s, out);
  EXPECT_LT(out.force.x, 0.0);
}

TEST(ContactLaw, TangentialSpringThenCoulombThreshold) {
  const ContactLaw law = paper_law();
  const double r = 11e-6, overlap = 2e-8, dt = 1e-7;
  const double kn = 10e6 * 2 * r, kt = 0.5 * kn, fn = kn * overlap;
  PairState s;
  PairForce out;
  const Vec3 xj{2 * r - overlap, 0, 0};
  // Sphere j slides along +y at constant speed: elastic branch f_t = k_t u, then μ f_n.
  const double speed = 1e-3;  // threshold after 200 steps
  for (int k = 1; k <= 400; ++k) {
    sphere_sphere_contact({}, xj, {}, {0, speed, 0}, {}, {}, r, r, law, dt, s, out);
    const double elastic = kt * speed * dt * k;
    const double expected = std::min(elastic, law.friction * fn);
    ASSERT_NEAR(s.shear_force.y, expected, 1e-12 * fn) << "step " << k;
    // The shear force on i drags it along with j; torque arm is r - overlap/2 about z.
    ASSERT_NEAR(out.force.y, expected, 1e-12 * fn);
  }
  EXPECT_NEAR(norm(s.shear_force), law.friction * fn, 1e-12 * fn);  // threshold reached
  // Torque on i: (a_i n) x f_t with n = +x and f_t = +y: +z.
  const double arm = r - 0.5 * overlap;
  EXPECT_NEAR(arm * out.moment.z, arm * law.friction * fn, 1e-12 * fn * r);
  // Reversal unloads elastically from the threshold (incremental spring, not a total one).
  sphere_sphere_contact({}, xj, {}, {0, -speed, 0}, {}, {}, r, r, law, dt, s, out);
  EXPECT_NEAR(s.shear_force.y, law.friction * fn - kt * speed * dt, 1e-12 * fn);
}

TEST(ContactLaw, WallUsesSphereDiameterAndPushesInward) {
  const ContactLaw law = paper_law();
  const double r = 12e-6, overlap = 3e-8;
  for (int w = 0; w < 6; ++w) {
    Wall wall;
    const int axis = Box::axis_of(w);
    Vec3 x{5e-5, 5e-5, 5e-5};
    wall.position = x[axis] + Box::side_of(w) * (r - overlap);
    PairState s;
    PairForce out;
    sphere_wall_contact(x, {}, {}, r, w, wall, law, 1e-7, s, out);
    const double expected = 10e6 * 2 * r * overlap;
    EXPECT_NEAR(s.normal_force, expected, 1e-9 * expected) << "wall " << w;
    EXPECT_NEAR(out.force[axis], -Box::side_of(w) * expected, 1e-9 * expected);
  }
}

// Rigid rotation of a loaded pair: the shear spring must turn with the contact (no increment
// from rigid motion), keep its magnitude and stay in the contact plane.
TEST(ShearSpring, RotatesWithRigidBodyRotationOfThePair) {
  ContactLaw law = paper_law();
  law.friction = 1e9;  // keep the spring elastic
  const double r = 11e-6, overlap = 2e-8, dt = 1e-7;
  const double d = 2 * r - overlap;
  PairState s;
  PairForce out;
  // Load the spring along +y with one tangential increment.
  sphere_sphere_contact({}, {d, 0, 0}, {}, {0, 0.1, 0}, {}, {}, r, r, law, dt, s, out);
  const double f0 = s.shear_force.y;
  ASSERT_GT(f0, 0.0);
  // Rotate about z through the pair's centre at spin Ω; positions exact, velocities Ω x r.
  const double omega = 2e4;  // rad/s
  const int steps = 2000;
  const Vec3 spin{0, 0, omega};
  const Vec3 c{0.5 * d, 0, 0};
  for (int k = 1; k <= steps; ++k) {
    const double a = omega * dt * k;
    const Vec3 e{std::cos(a), std::sin(a), 0};
    const Vec3 xi = c - 0.5 * d * e, xj = c + 0.5 * d * e;
    sphere_sphere_contact(xi, xj, cross(spin, xi - c), cross(spin, xj - c), spin, spin, r, r, law,
                          dt, s, out);
  }
  const double angle = omega * dt * steps;  // 4 rad: more than a quarter turn
  const Vec3 expected = f0 * Vec3{-std::sin(angle), std::cos(angle), 0};
  EXPECT_NEAR(norm(s.shear_force - expected), 0.0, 1e-9 * f0);
  EXPECT_NEAR(dot(s.shear_force, s.normal), 0.0, 1e-12 * f0);
}

TEST(ShearSpring, TwistsWithTheMeanSpinAboutTheNormal) {
  ContactLaw law = paper_law();
  law.friction = 1e9;
  const double r = 11e-6, overlap = 2e-8, dt = 1e-7;
  const Vec3 xj{2 * r - overlap, 0, 0};
  PairState s;
  PairForce out;
  sphere_sphere_contact({}, xj, {}, {0, 0.1, 0}, {}, {}, r, r, law, dt, s, out);
  const double f0 = s.shear_force.y;
  // Both spheres spin about the normal: no relative sliding, the spring turns about x.
  const double omega = 1e4;
  const int steps = 1000;
  for (int k = 0; k < steps; ++k)
    sphere_sphere_contact({}, xj, {}, {}, {omega, 0, 0}, {omega, 0, 0}, r, r, law, dt, s, out);
  const double angle = omega * dt * steps;
  // Cayley rotation: angle error (ω dt)^3 / 12 per step, 8.3e-8 rad in total here.
  EXPECT_NEAR(s.shear_force.y, f0 * std::cos(angle), 2e-7 * f0);
  EXPECT_NEAR(s.shear_force.z, f0 * std::sin(angle), 2e-7 * f0);
  EXPECT_NEAR(norm(s.shear_force), f0, 1e-12 * f0);
}

// The engine computes touching pairs with the lane kernels (contact_lanes.hpp); they must give
// the scalar kernel's results bit for bit, in every branch: new and continuing contacts,
// sticking and sliding springs, μ = 0, 0.5 and ∞.
/// The lane kernels on arrays, L-wide: baseline code for Lane2 (and for Lane4 in an AVX build),
/// AVX2-target functions for Lane4 in a baseline build, as the engine's AVX2 pass runs them.
/// The engine's SphereSums, recording the order of the lanes it is given (the kernel must add
/// them in list order, lane 0 first).
struct RecordedSums {
  lanes::SphereSums spheres;
  std::vector<int>* order;
  void operator()(int l, std::uint32_t i, std::uint32_t j, const Vec3& f, const Vec3& torque_i,
                  const Vec3& torque_j) const {
    order->push_back(l);
    spheres(l, i, j, f, torque_i, torque_j);
  }
};

/// bridge_force: null for the dry kernel; sums: null to write the PairForces.
template <class L>
void lane_contacts(const Vec3* x, const Vec3* v, const Vec3* w, const double* rad,
                   const std::uint32_t* i, const std::uint32_t* j, PairState* const* s,
                   PairForce* const* o, const ContactLaw& law, double dt,
                   const double* bridge_force, const RecordedSums* sums) {
  if (bridge_force) {
    lanes::touching_contacts<L, true>(x, v, w, rad, i, j, s, o, law, dt, bridge_force, sums);
  } else {
    lanes::touching_contacts<L>(x, v, w, rad, i, j, s, o, law, dt, nullptr, sums);
  }
}
#if defined(__x86_64__) && !defined(__AVX__)
#pragma GCC push_options
#pragma GCC target("avx2")
[[gnu::flatten]] void lane4_contacts_avx2(const Vec3* x, const Vec3* v, const Vec3* w,
                                          const double* rad, const std::uint32_t* i,
                                          const std::uint32_t* j, PairState* const* s,
                                          PairForce* const* o, const ContactLaw& law, double dt,
                                          const double* bridge_force, const RecordedSums* sums) {
  if (bridge_force) {
    lanes::touching_contacts<lanes::Lane4, true>(x, v, w, rad, i, j, s, o, law, dt, bridge_force,
                                                 sums);
  } else {
    lanes::touching_contacts<lanes::Lane4>(x, v, w, rad, i, j, s, o, law, dt, nullptr, sums);
  }
}
#pragma GCC pop_options
template <>
void lane_contacts<lanes::Lane4>(const Vec3* x, const Vec3* v, const Vec3* w, const double* rad,
                                 const std::uint32_t* i, const std::uint32_t* j,
                                 PairState* const* s, PairForce* const* o, const ContactLaw& law,
                                 double dt, const double* bridge_force, const RecordedSums* sums) {
  lane4_contacts_avx2(x, v, w, rad, i, j, s, o, law, dt, bridge_force, sums);
}
#endif

template <class L>
void expect_lanes_match_scalar_kernel() {
  constexpr int kW = lanes::kWidth<L>;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto vec = [&](double scale) { return Vec3{scale * u(rng), scale * u(rng), scale * u(rng)}; };
  const double dt = 1e-7;
  int kept = 0, fresh = 0, sliding = 0;
  for (double friction : {0.0, 0.5, std::numeric_limits<double>::infinity()}) {
    ContactLaw law = paper_law();
    law.friction = friction;
    for (int trial = 0; trial < 200; ++trial) {
      std::vector<Vec3> x(2 * kW), v(2 * kW), w(2 * kW);
      std::vector<double> rad(2 * kW);
      std::uint32_t li[kW], lj[kW];
      PairState s[kW], s_ref[kW];
      PairForce o[kW], o_ref[kW];
      PairState* ps[kW];
      PairForce* po[kW];
      for (int l = 0; l < kW; ++l) {
        li[l] = 2 * l;
        lj[l] = 2 * l + 1;
        rad[li[l]] = 11e-6 + 1e-6 * u(rng);
        rad[lj[l]] = 11e-6 + 1e-6 * u(rng);
        x[li[l]] = vec(1e-4);
        const Vec3 dir = (1.0 / norm(vec(1.0))) * vec(1.0);
        const Vec3 n = (1.0 / norm(dir)) * dir;
        x[lj[l]] = x[li[l]] + (rad[li[l]] + rad[lj[l]]) * (1.0 - 1e-3 * (0.5 + 0.5 * u(rng))) * n;
        v[li[l]] = vec(0.1);
        v[lj[l]] = vec(0.1);
        w[li[l]] = vec(1e4);
        w[lj[l]] = vec(1e4);
        if (trial % 4 != 0) {  // a continuing contact: old normal nearby, spring in its plane
          const Vec3 n_old = (1.0 / norm(n + vec(1e-3))) * (n + vec(1e-3));
          Vec3 fs = vec(trial % 3 == 0 ? 1.0 : 1e-4);  // large springs slide
          fs -= dot(fs, n_old) * n_old;
          s[l].shear_force = fs;
          s[l].normal = n_old;
          s[l].flags = PairState::kInContact;
        }
        s_ref[l] = s[l];
        ps[l] = s + l;
        po[l] = o + l;
      }
      // Every other trial with capillary bridges (forces of either sign exercise the sum).
      const bool wet = trial % 2 == 1;
      double bridge_force[kW];
      for (int l = 0; l < kW; ++l) bridge_force[l] = 1e-6 * u(rng);
      // Every third trial adds the forces straight to the spheres: lanes in order, the first
      // 1..kW of them (the others stand for the repeats that pad the engine's last group).
      const bool summed = trial % 3 == 2;
      std::vector<Vec3> f(2 * kW), tq(2 * kW), f_ref(2 * kW), tq_ref(2 * kW);
      std::vector<int> order;
      const RecordedSums sums{{f.data(), tq.data(), 1 + trial % kW}, &order};  // 1..kW lanes
      lane_contacts<L>(x.data(), v.data(), w.data(), rad.data(), li, lj, ps, po, law, dt,
                       wet ? bridge_force : nullptr, summed ? &sums : nullptr);
      for (int l = 0; l < kW; ++l) {
        const int i = li[l], j = lj[l];
        (s_ref[l].in_contact() ? kept : fresh) += 1;
        sphere_sphere_contact(x[i], x[j], v[i], v[j], w[i], w[j], rad[i], rad[j], law, dt, s_ref[l],
                              o_ref[l]);
        const double dist_ref = std::sqrt(norm2(x[j] - x[i]));
        const Vec3 n_ref = (1.0 / dist_ref) * (x[j] - x[i]);
        if (wet) o_ref[l].force += bridge_force[l] * n_ref;  // detail::bridge_update
        // A capped spring sits on the Coulomb limit (to rounding).
        const double limit = law.friction * s_ref[l].normal_force;
        sliding += friction == 0.5 && norm(s_ref[l].shear_force) >= (1.0 - 1e-9) * limit;
        ASSERT_TRUE(s_ref[l].in_contact());
        EXPECT_EQ(std::memcmp(&s[l], &s_ref[l], sizeof(PairState)), 0) << "state, lane " << l;
        if (summed) {
          if (l < sums.spheres.count) {  // the engine's list-order sum
            f_ref[i] += o_ref[l].force;
            tq_ref[i] += (rad[i] - o_ref[l].arm_reduction) * o_ref[l].moment;
            f_ref[j] -= o_ref[l].force;
            tq_ref[j] += (rad[j] - o_ref[l].arm_reduction) * o_ref[l].moment;
          }
        } else {
          EXPECT_EQ(std::memcmp(&o[l], &o_ref[l], sizeof(PairForce)), 0) << "force, lane " << l;
        }
      }
      if (summed) {
        std::vector<int> lanes_in_order(kW);
        for (int l = 0; l < kW; ++l) lanes_in_order[l] = l;
        EXPECT_EQ(order, lanes_in_order);
        EXPECT_EQ(std::memcmp(f.data(), f_ref.data(), f.size() * sizeof(Vec3)), 0) << "sums";
        EXPECT_EQ(std::memcmp(tq.data(), tq_ref.data(), tq.size() * sizeof(Vec3)), 0) << "sums";
      }
    }
  }
  EXPECT_GT(kept, 100);
  EXPECT_GT(fresh, 100);
  EXPECT_GT(sliding, 20);
}

TEST(Lanes, TwoLaneContactKernelMatchesTheScalarKernelBitForBit) {
  expect_lanes_match_scalar_kernel<lanes::Lane2>();
}
TEST(Lanes, FourLaneContactKernelMatchesTheScalarKernelBitForBit) {
#if defined(__x86_64__)
  if (!__builtin_cpu_supports("avx2")) GTEST_SKIP() << "no AVX2 on this CPU";
  expect_lanes_match_scalar_kernel<lanes::Lane4>();
#else
  GTEST_SKIP() << "x86-64 only";
#endif
}

TEST(Lanes, DampedVelocityMatchesTheScalarFormBitForBit) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double damping : {0.0, 0.05, 0.7})
    for (int trial = 0; trial < 1000; ++trial) {
      // Every sign of s = f (v + dt f / 2m), zero included.
      const double v0 = trial % 5 == 0 ? 0.0 : u(rng), v1 = u(rng);
      const double f0 = trial % 7 == 0 ? 0.0 : 1e-6 * u(rng), f1 = 1e-6 * u(rng);
      const double im0 = 1e9 * (1.5 + u(rng)), im1 = 1e9 * (1.5 + u(rng)), dt = 1e-7;
      const lanes::Lane2 r = lanes::damped_velocity(lanes::Lane2{v0, v1}, lanes::Lane2{f0, f1},
                                                    lanes::Lane2{im0, im1}, damping, dt);
      const double e0 = damped_velocity(v0, f0, im0, damping, dt);
      const double e1 = damped_velocity(v1, f1, im1, damping, dt);
      EXPECT_EQ(std::memcmp(&r[0], &e0, sizeof(double)), 0) << v0 << " " << f0;
      EXPECT_EQ(std::memcmp(&r[1], &e1, sizeof(double)), 0) << v1 << " " << f1;
    }
}

}  // namespace
}  // namespace dem
