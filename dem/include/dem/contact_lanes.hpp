#pragma once
// The sphere-sphere contact kernel, and the leapfrog update, for several pairs (components) at
// once, one per SIMD lane: 2 lanes with SSE2, the x86-64 baseline, 4 with AVX, 8 with AVX-512F:
// in functions compiled for AVX2 or AVX-512F (the engine's particle pass has such versions,
// chosen at run time) or in a build for a CPU that has it (PENDULAR_DEM_NATIVE). A contact is a
// long chain of dependent operations (a sqrt, three divisions) with little else to overlap it;
// lanes run two, four or eight chains in the instructions of one (`dem_interleaved lanes`
// compares the widths).
//
// Each lane performs exactly the IEEE operations of the scalar kernels (model.hpp) in the same
// order, and SIMD sqrt and division are correctly rounded like the scalar ones, so the results
// are bit-identical (tested). Branches become selects: both sides are computed and each lane
// keeps its own.
//
// Built on GCC/Clang vector extensions (element-wise operators, scalars broadcast); sqrt and
// the lane mask test use intrinsics, with per-lane fallbacks on other targets.

#include <cmath>
#include <cstdint>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

#include "dem/model.hpp"
#include "dem/vec3.hpp"

namespace dem::lanes {

using Lane2 = double __attribute__((vector_size(16)));
using Lane4 = double __attribute__((vector_size(32)));  ///< only in AVX code (see below)
using Lane8 = double __attribute__((vector_size(64)));  ///< only in AVX-512F code
#if defined(__AVX__)
using Wide = Lane4;  ///< the widest lane type the build's baseline code can use
#else
using Wide = Lane2;
#endif
// Lane4 and Lane8 kernels also run in AVX2- and AVX-512F-target functions of a baseline build
// (the engine's wide passes). Every Lane4 and Lane8 operation is therefore always_inline, at
// every optimisation level: an out-of-line copy would be baseline code, called with the AVX
// calling convention.

template <class L>
inline constexpr int kWidth = sizeof(L) / sizeof(double);

[[gnu::always_inline]] inline Lane2 sqrt(Lane2 a) {
#if defined(__SSE2__)
  return _mm_sqrt_pd(a);
#else
  return Lane2{std::sqrt(a[0]), std::sqrt(a[1])};
#endif
}
#if defined(__AVX__)
[[gnu::always_inline]] inline Lane4 sqrt(Lane4 a) {
  return _mm256_sqrt_pd(a);
}
#else
// For AVX2-target functions of a baseline build: plain code (an intrinsic here would be
// baseline code); the compiler makes it one vsqrtpd there. Correctly rounded either way.
[[gnu::always_inline]] inline Lane4 sqrt(Lane4 a) {
  return Lane4{std::sqrt(a[0]), std::sqrt(a[1]), std::sqrt(a[2]), std::sqrt(a[3])};
}
#endif
// Plain code for the same reason (one vsqrtpd on zmm in AVX-512F functions).
[[gnu::always_inline]] inline Lane8 sqrt(Lane8 a) {
  return Lane8{std::sqrt(a[0]), std::sqrt(a[1]), std::sqrt(a[2]), std::sqrt(a[3]),
               std::sqrt(a[4]), std::sqrt(a[5]), std::sqrt(a[6]), std::sqrt(a[7])};
}

/// A 3-vector per lane.
template <class L>
struct Vec3L {
  L x, y, z;
};

template <class L>
[[gnu::always_inline]] inline Vec3L<L> operator+(const Vec3L<L>& a, const Vec3L<L>& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class L>
[[gnu::always_inline]] inline Vec3L<L> operator-(const Vec3L<L>& a, const Vec3L<L>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class L>
[[gnu::always_inline]] inline Vec3L<L> operator*(L s, const Vec3L<L>& a) {
  return {s * a.x, s * a.y, s * a.z};
}
template <class L>
[[gnu::always_inline]] inline L dot(const Vec3L<L>& a, const Vec3L<L>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class L>
[[gnu::always_inline]] inline Vec3L<L> cross(const Vec3L<L>& a, const Vec3L<L>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class L>
[[gnu::always_inline]] inline L norm2(const Vec3L<L>& a) {
  return dot(a, a);
}
/// Lane-wise m ? a : b (m from a lane comparison: all ones or all zeros per lane).
template <class M, class L>
[[gnu::always_inline]] inline Vec3L<L> select(M m, const Vec3L<L>& a, const Vec3L<L>& b) {
  return {m ? a.x : b.x, m ? a.y : b.y, m ? a.z : b.z};
}

/// True if any lane of a comparison result is set.
template <class M>
[[gnu::always_inline]] inline bool any(M m) {
#if defined(__AVX__)
  if constexpr (sizeof(M) == 32) return _mm256_movemask_pd(reinterpret_cast<__m256d>(m)) != 0;
#endif
#if defined(__SSE2__)
  if constexpr (sizeof(M) == 16) return _mm_movemask_pd(reinterpret_cast<__m128d>(m)) != 0;
#endif
  bool r = false;
  for (int l = 0; l < static_cast<int>(sizeof(M) / sizeof(m[0])); ++l) r = r || m[l] != 0;
  return r;
}

/// Lane l gets value(l).
template <class L, class F>
[[gnu::always_inline]] inline L gather(F value) {
  if constexpr (kWidth<L> == 2) {
    return L{value(0), value(1)};
  } else if constexpr (kWidth<L> == 4) {
    return L{value(0), value(1), value(2), value(3)};
  } else {
    return L{value(0), value(1), value(2), value(3), value(4), value(5), value(6), value(7)};
  }
}
template <class L, class F>
[[gnu::always_inline]] inline Vec3L<L> gather3(F vec) {
  return {gather<L>([&](int l) { return vec(l).x; }), gather<L>([&](int l) { return vec(l).y; }),
          gather<L>([&](int l) { return vec(l).z; })};
}
template <class L>
[[gnu::always_inline]] inline Vec3 lane(const Vec3L<L>& v, int l) {
  return {v.x[l], v.y[l], v.z[l]};
}

/// Where touching_contacts() puts a group's forces when the caller has no list-order sum to
/// interleave them with: straight into the spheres' sums, lanes [0, count) in order.
struct SphereSums {
  Vec3* force;   ///< N, per sphere
  Vec3* torque;  ///< N m, per sphere
  int count;     ///< lanes to add (the others repeat a pair)

  /// Lane l, the pair (i, j): its force on i (N) and the torques on i and j (N m).
  [[gnu::always_inline]] void operator()(int l, std::uint32_t i, std::uint32_t j, const Vec3& f,
                                         const Vec3& torque_i, const Vec3& torque_j) const {
    if (l >= count) return;
    force[i] += f;
    torque[i] += torque_i;
    force[j] -= f;
    torque[j] += torque_j;
  }
};

/// touching_contact() for kWidth<L> sphere pairs: lane l is the pair (i[l], j[l]), first i,
/// with state *s[l], touching (|x_j - x_i| < r_i + r_j). With kBridges, each pair also has a
/// capillary bridge whose force bridge_force[l] (N, attractive, from detail::bridge_settle) is
/// added along the normal, as detail::bridge_update adds it. The pair's PairForce goes to *o[l]
/// or, with `sums`, is added to both spheres' force and torque (the engine's list-order sum:
/// f_i += F, t_i += (r_i - h) M, f_j -= F, t_j += (r_j - h) M). Lanes may repeat a pair (its
/// results are then written twice, equal; SphereSums adds only the first `count` lanes). Sums:
/// SphereSums, or any type with its call operator (a test records the lane order).
template <class L, bool kBridges = false, class Sums = const SphereSums>
[[gnu::always_inline]] inline void touching_contacts(const Vec3* x, const Vec3* v, const Vec3* w,
                                                     const double* rad, const std::uint32_t* i,
                                                     const std::uint32_t* j, PairState* const* s,
                                                     PairForce* const* o, const ContactLaw& law,
                                                     double dt, const double* bridge_force,
                                                     Sums* sums = nullptr) {
  constexpr int kW = kWidth<L>;
  const Vec3L<L> xi = gather3<L>([&](int l) { return x[i[l]]; });
  const Vec3L<L> xj = gather3<L>([&](int l) { return x[j[l]]; });
  const Vec3L<L> vi = gather3<L>([&](int l) { return v[i[l]]; });
  const Vec3L<L> vj = gather3<L>([&](int l) { return v[j[l]]; });
  const Vec3L<L> wi = gather3<L>([&](int l) { return w[i[l]]; });
  const Vec3L<L> wj = gather3<L>([&](int l) { return w[j[l]]; });
  const L ri = gather<L>([&](int l) { return rad[i[l]]; });
  const L rj = gather<L>([&](int l) { return rad[j[l]]; });
  Vec3L<L> fs = gather3<L>([&](int l) { return s[l]->shear_force; });
  const Vec3L<L> n_old = gather3<L>([&](int l) { return s[l]->normal; });
  // All ones in the lanes whose pair was in contact at the last step (a lane comparison gives
  // the mask type, whatever the compiler calls it).
  const L was_in_contact = gather<L>([&](int l) { return s[l]->in_contact() ? 1.0 : 0.0; });
  const auto kept = was_in_contact != L{};

  // sphere_sphere_contact: the normal.
  const Vec3L<L> d = xj - xi;
  const L dist = sqrt(norm2(d));
  const Vec3L<L> n = (1.0 / dist) * d;
  // touching_contact.
  const L rsum = ri + rj;
  const L overlap = rsum - dist;
  const L kn = law.normal_stiffness_per_diameter * rsum;  // law.normal_stiffness(rsum)
  const L fn = kn * overlap;
  const L h = 0.5 * overlap;
  const L ai = ri - h, aj = rj - h;
  const Vec3L<L> v_rel = vj - vi - cross(ai * wi + aj * wj, n);
  const L kt = law.stiffness_ratio * kn;
  const L coulomb = law.friction * fn;
  const L spin_n = 0.5 * dot(wi + wj, n);
  // update_shear.
  const Vec3L<L> carried = detail::twist(detail::rotate_between(fs, n_old, n), n, spin_n * dt);
  fs = select(kept, carried, Vec3L<L>{});
  const Vec3L<L> vt = v_rel - dot(v_rel, n) * n;
  fs = fs + (kt * dt) * vt;
  fs = fs - dot(fs, n) * n;
  const L f2 = norm2(fs);
  const auto slides = f2 > coulomb * coulomb;
  // The Coulomb scale costs a sqrt and a division: only when some lane slides (few do).
  if (any(slides)) fs = select(slides, (coulomb / sqrt(f2)) * fs, fs);
  // Outputs.
  Vec3L<L> force = fs - fn * n;
  if constexpr (kBridges) force = force + gather<L>([&](int l) { return bridge_force[l]; }) * n;
  const Vec3L<L> moment = cross(n, fs);
  for (int l = 0; l < kW; ++l) {
    PairState& sl = *s[l];
    sl.shear_force = lane(fs, l);
    sl.normal = lane(n, l);
    sl.normal_force = fn[l];
    sl.flags |= PairState::kInContact;
  }
  if (sums) {
    const Vec3L<L> torque_i = ai * moment, torque_j = aj * moment;
    for (int l = 0; l < kW; ++l)
      (*sums)(l, i[l], j[l], lane(force, l), lane(torque_i, l), lane(torque_j, l));
    return;
  }
  for (int l = 0; l < kW; ++l) {
    PairForce& ol = *o[l];
    ol.force = lane(force, l);
    ol.moment = lane(moment, l);
    ol.arm_reduction = h[l];
  }
}

/// damped_velocity() (model.hpp) on kWidth<L> components at once, lane by lane the same
/// operations (the sign as a select instead of an integer conversion: the same -1, 0 or 1).
template <class L>
[[gnu::always_inline]] inline L damped_velocity(L v, L f, L inv_m, double damping, double dt) {
  const L s = f * (v + 0.5 * dt * f * inv_m);
  const L one = L{} + 1.0, zero = L{};
  const L sign = (s > 0.0 ? one : zero) - (s < 0.0 ? one : zero);  // branch-free
  return v + dt * inv_m * f * (1.0 - damping * sign);
}

}  // namespace dem::lanes
