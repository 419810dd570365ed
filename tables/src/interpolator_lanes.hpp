#pragma once
// The SIMD lane types of the lookup kernels: one per instruction set, with the same interface
// (static, always inlined), so that the kernels (interpolator_stencil.hpp and the files that
// build on it) are written once, as templates on a lane type:
//   Sse2:   2 lanes, the x86-64 baseline, no FMA (a*b + c is two roundings);
//   Avx2:   4 lanes, AVX2 + FMA (madd is one rounding);
//   Avx512: 8 lanes, AVX-512F + FMA, with Avx2 as its half;
//   Scalar: 1 lane, plain C++ (targets without SSE2).
// Every operation is an IEEE operation per lane (or a bit operation), so a computation gives
// the same bits whatever the width it runs at, and the FMA lane types the bits of the scalar
// code with std::fma. The kernels choose the lane types per kernel set (KernelSet below).
//
// A kernel translation unit includes this header after its `#pragma GCC target`, having
// defined TABLES_TARGET_AVX2 (target avx2,fma) or TABLES_TARGET_AVX512 (avx2,fma,avx512f),
// which enable the wider types below (GCC's pragma does not define __AVX2__ in C++). Everything
// here has internal linkage (the unnamed namespace): each kernel set compiles its own copy for its
// own target, and the linker must never swap one for another.

#include <bit>
#include <cmath>
#include <cstdint>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

#include "fast_math.hpp"

namespace tables::lanes {
namespace {

#define TABLES_LANE [[gnu::always_inline]] static inline

/// 1 lane: the reference form of every operation (targets without SSE2).
struct Scalar {
  using V = double;
  using Mask = bool;
  using Half = void;
  static constexpr int kWidth = 1;
  static constexpr bool kFma = false;
  TABLES_LANE V load(const double* p) noexcept { return *p; }
  TABLES_LANE V load_bits(const std::uint64_t* p) noexcept { return std::bit_cast<double>(*p); }
  TABLES_LANE void store(double* p, V v) noexcept { *p = v; }
  TABLES_LANE V broadcast(double x) noexcept { return x; }
  TABLES_LANE V add(V a, V b) noexcept { return a + b; }
  TABLES_LANE V sub(V a, V b) noexcept { return a - b; }
  TABLES_LANE V mul(V a, V b) noexcept { return a * b; }
  TABLES_LANE V madd(V a, V b, V c) noexcept { return a * b + c; }
  TABLES_LANE V bit_and(V a, V b) noexcept {
    return std::bit_cast<double>(std::bit_cast<std::uint64_t>(a) & std::bit_cast<std::uint64_t>(b));
  }
  TABLES_LANE V bit_or(V a, V b) noexcept {
    return std::bit_cast<double>(std::bit_cast<std::uint64_t>(a) | std::bit_cast<std::uint64_t>(b));
  }
  TABLES_LANE V bit_xor(V a, V b) noexcept {
    return std::bit_cast<double>(std::bit_cast<std::uint64_t>(a) ^ std::bit_cast<std::uint64_t>(b));
  }
  /// ~m & v
  TABLES_LANE V and_not(V m, V v) noexcept {
    return std::bit_cast<double>(~std::bit_cast<std::uint64_t>(m) &
                                 std::bit_cast<std::uint64_t>(v));
  }
  TABLES_LANE double lane(V v, int) noexcept { return v; }
  TABLES_LANE void exp(const double* x, double* out, int n) noexcept {
    for (int k = 0; k < n; ++k) out[k] = fast_math::exp<false>(x[k]);
  }
};

#if defined(__SSE2__)
/// 2 lanes, SSE2 (no FMA).
struct Sse2 {
  using V = __m128d;
  using Mask = __m128d;
  using Half = void;
  static constexpr int kWidth = 2;
  static constexpr bool kFma = false;
  TABLES_LANE V load(const double* p) noexcept { return _mm_loadu_pd(p); }
  TABLES_LANE V load_bits(const std::uint64_t* p) noexcept {
    return _mm_loadu_pd(reinterpret_cast<const double*>(p));
  }
  TABLES_LANE void store(double* p, V v) noexcept { _mm_storeu_pd(p, v); }
  TABLES_LANE V broadcast(double x) noexcept { return _mm_set1_pd(x); }
  TABLES_LANE V add(V a, V b) noexcept { return _mm_add_pd(a, b); }
  TABLES_LANE V sub(V a, V b) noexcept { return _mm_sub_pd(a, b); }
  TABLES_LANE V mul(V a, V b) noexcept { return _mm_mul_pd(a, b); }
  TABLES_LANE V madd(V a, V b, V c) noexcept { return _mm_add_pd(_mm_mul_pd(a, b), c); }
  TABLES_LANE V bit_and(V a, V b) noexcept { return _mm_and_pd(a, b); }
  TABLES_LANE V bit_or(V a, V b) noexcept { return _mm_or_pd(a, b); }
  TABLES_LANE V bit_xor(V a, V b) noexcept { return _mm_xor_pd(a, b); }
  TABLES_LANE V and_not(V m, V v) noexcept { return _mm_andnot_pd(m, v); }
  TABLES_LANE double lane(V v, int l) noexcept { return v[l]; }
  TABLES_LANE void exp(const double* x, double* out, int n) noexcept {
    fast_math::exp_lanes_sse2(x, out, n);
  }
};
#endif

#if defined(TABLES_TARGET_AVX2) || defined(TABLES_TARGET_AVX512)
/// 4 lanes, AVX2 + FMA. Also the lanes of one point's 4 stencil nodes (weights, columns).
struct Avx2 {
  using V = __m256d;
  using Mask = __m256d;   // all ones or zeros per lane
  using Index = __m128i;  // 4 int32 lanes: stencil starts, node offsets
  using Half = void;
  static constexpr int kWidth = 4;
  static constexpr bool kFma = true;
  TABLES_LANE V load(const double* p) noexcept { return _mm256_loadu_pd(p); }
  TABLES_LANE V load_bits(const std::uint64_t* p) noexcept {
    return _mm256_loadu_pd(reinterpret_cast<const double*>(p));
  }
  TABLES_LANE void store(double* p, V v) noexcept { _mm256_storeu_pd(p, v); }
  TABLES_LANE V broadcast(double x) noexcept { return _mm256_set1_pd(x); }
  TABLES_LANE V from_ints(const int* i) noexcept { return _mm256_setr_pd(i[0], i[1], i[2], i[3]); }
  TABLES_LANE V add(V a, V b) noexcept { return _mm256_add_pd(a, b); }
  TABLES_LANE V sub(V a, V b) noexcept { return _mm256_sub_pd(a, b); }
  TABLES_LANE V mul(V a, V b) noexcept { return _mm256_mul_pd(a, b); }
  TABLES_LANE V div(V a, V b) noexcept { return _mm256_div_pd(a, b); }
  TABLES_LANE V madd(V a, V b, V c) noexcept { return _mm256_fmadd_pd(a, b, c); }
  TABLES_LANE V sqrt(V a) noexcept { return _mm256_sqrt_pd(a); }
  TABLES_LANE V floor(V a) noexcept { return _mm256_floor_pd(a); }
  TABLES_LANE V min(V a, V b) noexcept { return _mm256_min_pd(a, b); }
  TABLES_LANE V bit_and(V a, V b) noexcept { return _mm256_and_pd(a, b); }
  TABLES_LANE V bit_or(V a, V b) noexcept { return _mm256_or_pd(a, b); }
  TABLES_LANE V bit_xor(V a, V b) noexcept { return _mm256_xor_pd(a, b); }
  TABLES_LANE V and_not(V m, V v) noexcept { return _mm256_andnot_pd(m, v); }
  TABLES_LANE double lane(V v, int l) noexcept { return v[l]; }
  // Ordered comparisons (false with a NaN).
  TABLES_LANE Mask le(V a, V b) noexcept { return _mm256_cmp_pd(a, b, _CMP_LE_OQ); }
  TABLES_LANE Mask lt(V a, V b) noexcept { return _mm256_cmp_pd(a, b, _CMP_LT_OQ); }
  TABLES_LANE Mask ge(V a, V b) noexcept { return _mm256_cmp_pd(a, b, _CMP_GE_OQ); }
  TABLES_LANE Mask gt(V a, V b) noexcept { return _mm256_cmp_pd(a, b, _CMP_GT_OQ); }
  TABLES_LANE Mask eq(V a, V b) noexcept { return _mm256_cmp_pd(a, b, _CMP_EQ_OQ); }
  TABLES_LANE Mask both(Mask a, Mask b) noexcept { return _mm256_and_pd(a, b); }
  TABLES_LANE Mask none() noexcept { return _mm256_setzero_pd(); }
  TABLES_LANE bool all(Mask m) noexcept { return _mm256_movemask_pd(m) == 0xF; }
  /// m ? a : b per lane
  TABLES_LANE V select(Mask m, V a, V b) noexcept { return _mm256_blendv_pd(b, a, m); }
  TABLES_LANE void exp(const double* x, double* out, int n) noexcept {
    fast_math::exp_lanes_avx2(x, out, n);
  }
  /// log_core<true> per lane, and the lanes in its domain (positive normal finite).
  TABLES_LANE V log_core(V x) noexcept { return fast_math::log4_core_avx2(x); }
  TABLES_LANE bool log_domain(V x) noexcept { return all(fast_math::log_domain_avx2(x)); }
  /// The interval of 4 GapCells' last 8 bytes (an int32 and padding) as doubles.
  TABLES_LANE V low_int32(V bits) noexcept {
    const __m256i low = _mm256_permutevar8x32_epi32(_mm256_castpd_si256(bits),
                                                    _mm256_setr_epi32(0, 2, 4, 6, 0, 2, 4, 6));
    return _mm256_cvtepi32_pd(_mm256_castsi256_si128(low));
  }

  // int32 index lanes.
  TABLES_LANE Index truncate(V u) noexcept { return _mm256_cvttpd_epi32(u); }
  TABLES_LANE Index index_add(Index a, int b) noexcept {
    return _mm_add_epi32(a, _mm_set1_epi32(b));
  }
  /// clamp(a, lo, hi) as max then min
  TABLES_LANE Index index_clamp(Index a, int lo, int hi) noexcept {
    return _mm_min_epi32(_mm_max_epi32(a, _mm_set1_epi32(lo)), _mm_set1_epi32(hi));
  }
  /// a m + b
  TABLES_LANE Index index_madd(Index a, int m, Index b) noexcept {
    return _mm_add_epi32(_mm_mullo_epi32(a, _mm_set1_epi32(m)), b);
  }
  TABLES_LANE void store_index(std::uint32_t* p, Index i) noexcept {
    _mm_storeu_si128(reinterpret_cast<__m128i*>(p), i);
  }

  /// The 4×4 transpose: out[l] lane j = in[j] lane l.
  TABLES_LANE void transpose(const V* in, V* out) noexcept {
    const V t0 = _mm256_unpacklo_pd(in[0], in[1]), t1 = _mm256_unpackhi_pd(in[0], in[1]);
    const V t2 = _mm256_unpacklo_pd(in[2], in[3]), t3 = _mm256_unpackhi_pd(in[2], in[3]);
    out[0] = _mm256_permute2f128_pd(t0, t2, 0x20);
    out[1] = _mm256_permute2f128_pd(t1, t3, 0x20);
    out[2] = _mm256_permute2f128_pd(t0, t2, 0x31);
    out[3] = _mm256_permute2f128_pd(t1, t3, 0x31);
  }
  /// Lanes = points from one 4-vector per point: out[j] lane l = quad[l] lane j.
  TABLES_LANE void from_quads(const __m256d* quad, V* out) noexcept { transpose(quad, out); }
  /// The inverse: dest[l][j] = in[j] lane l, for each point l.
  TABLES_LANE void store_quads(const V* in, double* const* dest) noexcept {
    V q[4];
    transpose(in, q);
    for (int l = 0; l < 4; ++l) _mm256_storeu_pd(dest[l], q[l]);
  }
};
#endif

#if defined(TABLES_TARGET_AVX512)
/// 8 lanes, AVX-512F + FMA; groups that do not fill 8 lanes go to its Half, Avx2.
struct Avx512 {
  using V = __m512d;
  using Mask = __mmask8;
  using Index = __m256i;  // 8 int32 lanes
  using Half = Avx2;
  static constexpr int kWidth = 8;
  static constexpr bool kFma = true;
  TABLES_LANE V load(const double* p) noexcept { return _mm512_loadu_pd(p); }
  TABLES_LANE V load_bits(const std::uint64_t* p) noexcept {
    return _mm512_loadu_pd(reinterpret_cast<const double*>(p));
  }
  TABLES_LANE void store(double* p, V v) noexcept { _mm512_storeu_pd(p, v); }
  TABLES_LANE V broadcast(double x) noexcept { return _mm512_set1_pd(x); }
  TABLES_LANE V from_ints(const int* i) noexcept {
    return _mm512_cvtepi32_pd(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(i)));
  }
  TABLES_LANE V add(V a, V b) noexcept { return _mm512_add_pd(a, b); }
  TABLES_LANE V sub(V a, V b) noexcept { return _mm512_sub_pd(a, b); }
  TABLES_LANE V mul(V a, V b) noexcept { return _mm512_mul_pd(a, b); }
  TABLES_LANE V div(V a, V b) noexcept { return _mm512_div_pd(a, b); }
  TABLES_LANE V madd(V a, V b, V c) noexcept { return _mm512_fmadd_pd(a, b, c); }
  TABLES_LANE V sqrt(V a) noexcept { return _mm512_sqrt_pd(a); }
  TABLES_LANE V floor(V a) noexcept {
    return _mm512_roundscale_pd(a, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
  }
  TABLES_LANE V min(V a, V b) noexcept { return _mm512_min_pd(a, b); }
  TABLES_LANE V bit_and(V a, V b) noexcept {
    return _mm512_castsi512_pd(_mm512_and_si512(_mm512_castpd_si512(a), _mm512_castpd_si512(b)));
  }
  TABLES_LANE V bit_or(V a, V b) noexcept {
    return _mm512_castsi512_pd(_mm512_or_si512(_mm512_castpd_si512(a), _mm512_castpd_si512(b)));
  }
  TABLES_LANE V bit_xor(V a, V b) noexcept {
    return _mm512_castsi512_pd(_mm512_xor_si512(_mm512_castpd_si512(a), _mm512_castpd_si512(b)));
  }
  TABLES_LANE V and_not(V m, V v) noexcept {
    return _mm512_castsi512_pd(_mm512_andnot_si512(_mm512_castpd_si512(m), _mm512_castpd_si512(v)));
  }
  TABLES_LANE double lane(V v, int l) noexcept { return v[l]; }
  TABLES_LANE Mask le(V a, V b) noexcept { return _mm512_cmp_pd_mask(a, b, _CMP_LE_OQ); }
  TABLES_LANE Mask lt(V a, V b) noexcept { return _mm512_cmp_pd_mask(a, b, _CMP_LT_OQ); }
  TABLES_LANE Mask ge(V a, V b) noexcept { return _mm512_cmp_pd_mask(a, b, _CMP_GE_OQ); }
  TABLES_LANE Mask gt(V a, V b) noexcept { return _mm512_cmp_pd_mask(a, b, _CMP_GT_OQ); }
  TABLES_LANE Mask eq(V a, V b) noexcept { return _mm512_cmp_pd_mask(a, b, _CMP_EQ_OQ); }
  TABLES_LANE Mask both(Mask a, Mask b) noexcept { return a & b; }
  TABLES_LANE Mask none() noexcept { return 0; }
  TABLES_LANE bool all(Mask m) noexcept { return m == 0xFF; }
  TABLES_LANE V select(Mask m, V a, V b) noexcept { return _mm512_mask_blend_pd(m, b, a); }
  TABLES_LANE void exp(const double* x, double* out, int n) noexcept {
    fast_math::exp_lanes_avx512(x, out, n);
  }
  TABLES_LANE V log_core(V x) noexcept { return fast_math::log8_core_avx512(x); }
  TABLES_LANE bool log_domain(V x) noexcept { return all(fast_math::log_domain_avx512(x)); }
  TABLES_LANE V low_int32(V bits) noexcept {
    return _mm512_cvtepi32_pd(_mm512_cvtepi64_epi32(_mm512_castpd_si512(bits)));
  }

  TABLES_LANE Index truncate(V u) noexcept { return _mm512_cvttpd_epi32(u); }
  TABLES_LANE Index index_add(Index a, int b) noexcept {
    return _mm256_add_epi32(a, _mm256_set1_epi32(b));
  }
  TABLES_LANE Index index_clamp(Index a, int lo, int hi) noexcept {
    return _mm256_min_epi32(_mm256_max_epi32(a, _mm256_set1_epi32(lo)), _mm256_set1_epi32(hi));
  }
  TABLES_LANE Index index_madd(Index a, int m, Index b) noexcept {
    return _mm256_add_epi32(_mm256_mullo_epi32(a, _mm256_set1_epi32(m)), b);
  }
  TABLES_LANE void store_index(std::uint32_t* p, Index i) noexcept {
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), i);
  }

  /// Avx2::transpose in both 256-bit halves: out[l] = (in[0..3] lane l, in[0..3] lane l + 4)
  /// (its own inverse).
  TABLES_LANE void transpose_halves(const V* in, V* out) noexcept {
    const V t0 = _mm512_unpacklo_pd(in[0], in[1]), t1 = _mm512_unpackhi_pd(in[0], in[1]);
    const V t2 = _mm512_unpacklo_pd(in[2], in[3]), t3 = _mm512_unpackhi_pd(in[2], in[3]);
    const __m512i even = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13);
    const __m512i odd = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
    out[0] = _mm512_permutex2var_pd(t0, even, t2);
    out[1] = _mm512_permutex2var_pd(t1, even, t3);
    out[2] = _mm512_permutex2var_pd(t0, odd, t2);
    out[3] = _mm512_permutex2var_pd(t1, odd, t3);
  }
  /// Points l and l + 4 side by side in one register.
  TABLES_LANE V join(__m256d lo, __m256d hi) noexcept {
    return _mm512_insertf64x4(_mm512_castpd256_pd512(lo), hi, 1);
  }
  TABLES_LANE void from_quads(const __m256d* quad, V* out) noexcept {
    V pairs[4];
    for (int l = 0; l < 4; ++l) pairs[l] = join(quad[l], quad[l + 4]);
    transpose_halves(pairs, out);
  }
  TABLES_LANE void store_quads(const V* in, double* const* dest) noexcept {
    V q[4];
    transpose_halves(in, q);
    for (int l = 0; l < 4; ++l) {
      _mm256_storeu_pd(dest[l], _mm512_castpd512_pd256(q[l]));
      _mm256_storeu_pd(dest[l + 4], _mm512_extractf64x4_pd(q[l], 1));
    }
  }
};
#endif

#undef TABLES_LANE

/// The lane types of one kernel set: Quad holds one point's 4 stencil nodes (the weights, the
/// (r, s) contraction of a column; Quad::kWidth <= 4), Fields the interpolated fields of a node
/// (the all-fields contraction, the exps), Points several points of a batch (a lane type with
/// log_core, or Scalar: one point at a time).
template <class QuadLanes, class FieldLanes, class PointLanes>
struct LaneSet {
  using Quad = QuadLanes;
  using Fields = FieldLanes;
  using Points = PointLanes;
  static constexpr bool kFma = QuadLanes::kFma;  // the scalar code's FMA too
};

}  // namespace
}  // namespace tables::lanes
