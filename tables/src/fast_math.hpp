#pragma once
// Inline exp and log for the lookups of interpolator.cpp (internal header).
//
// Why not std::exp / std::log: a lookup at (r, s, d) needs two logs (the
// mapped axes), an exp for d_rupt and one per ln-interpolated field; the libm
// calls, with their errno and special-case branches, were about half of a
// force lookup. These are branch-free on the lookup's range and inline, and
// `exp_lanes` does several exps at once in SIMD registers.
//
// Accuracy (tests/tables/fast_math_test.cpp): exp within 1 ulp of std::exp on
// [-708, 708] (outside, std::exp is called); log within 1 ulp of std::log for
// every positive normal double, log(1) = 0 exactly. Each comes in two flavours,
// with FMA (the AVX2 kernels) and without (SSE2), and the SIMD versions
// (exp_lanes_*, log4_core_avx2, log8_core_avx512) do exactly their flavour's
// scalar operations per lane, so every path of a kernel set gives the same
// bits for the same argument.
//
// Algorithms (the table-driven ones of glibc ≥ 2.28; FMA only where it keeps one rounding):
//  exp: x = (k + j/128) ln 2 + r, |r| <= ln2/256; exp(x) = 2^k 2^(j/128) (1 + p(r)),
//       p the degree-5 Taylor polynomial (truncation 5e-19 relative).
//  log: x = 2^k z, z in [0x1.6p-1, 0x1.6p0), c the centre of z's cell among 128;
//       log x = k ln 2 + log c + log1p(r), r = z/c - 1 (exact to one rounding),
//       log1p(r) to degree 8 (truncation 1e-20).

#include <bit>
#include <cmath>
#include <cstdint>

#if defined(__x86_64__)
#include <immintrin.h>
#elif defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "fast_math_data.hpp"

namespace tables::fast_math {

namespace constants {
inline constexpr double kInvLn2N = 0x1.71547652b82fep0 * 128.0;  // 128 / ln 2
inline constexpr double kShift = 0x1.8p52;  // x + kShift - kShift rounds x to an integer
// ln2/128 = kLn2HiN + kLn2LoN, kLn2HiN with 29 significant bits, so that
// k * kLn2HiN is exact for |k| < 2^24 (|x| <= 708 means |k| < 2^17).
inline constexpr double kLn2HiN = 0x1.62e42ffp-8;
inline constexpr double kLn2LoN = -0x1.718432a1b0e26p-42;
inline constexpr double kExpC2 = 1.0 / 2.0;
inline constexpr double kExpC3 = 1.0 / 6.0;
inline constexpr double kExpC4 = 1.0 / 24.0;
inline constexpr double kExpC5 = 1.0 / 120.0;
inline constexpr double kExpLimit = 708.0;  // |x| <= this: 2^k is a normal double

inline constexpr std::uint64_t kLogOff = 0x3fe6000000000000ULL;
// ln 2 = kLn2Hi + kLn2Lo, kLn2Hi with 42 significant bits (k * kLn2Hi exact for |k| < 2^11).
inline constexpr double kLn2Hi = 0x1.62e42fefa38p-1;
inline constexpr double kLn2Lo = 0x1.ef35793c7673p-45;
inline constexpr double kLogA0 = -1.0 / 2.0;
inline constexpr double kLogA1 = 1.0 / 3.0;
inline constexpr double kLogA2 = -1.0 / 4.0;
inline constexpr double kLogA3 = 1.0 / 5.0;
inline constexpr double kLogA4 = -1.0 / 6.0;
inline constexpr double kLogA5 = 1.0 / 7.0;
inline constexpr double kLogA6 = -1.0 / 8.0;
inline constexpr double kMinNormal = 0x1p-1022;
inline constexpr double kMaxFinite = 0x1.fffffffffffffp1023;
}  // namespace constants

/// Fused a*b + c (one rounding) with FMA, a*b + c (two) without. The FMA
/// flavour is only instantiated inside functions compiled for FMA, where
/// std::fma is one instruction.
template <bool kFma>
[[gnu::always_inline]] inline double madd(double a, double b, double c) noexcept {
  if constexpr (kFma) {
    return std::fma(a, b, c);
  } else {
    return a * b + c;
  }
}

/// z rounded to the nearest integer, ties to even. Clang 14 (which clang-tidy parses with) has
/// no __builtin_roundeven; rint gives the same value in the default rounding mode.
[[gnu::always_inline]] inline double round_to_even(double z) noexcept {
#if defined(__clang__) && !__has_builtin(__builtin_roundeven)
  return __builtin_rint(z);
#else
  return __builtin_roundeven(z);
#endif
}

/// exp(x) for |x| <= kExpLimit (no range check): the core shared by every path.
template <bool kFma>
[[gnu::always_inline]] inline double exp_core(double x) noexcept {
  using namespace constants;
  const double z = x * kInvLn2N;
  // kd = z rounded to the nearest integer (even on ties), ki = its low bits.
  // With FMA (so SSE4.1 too) roundsd gives kd 3 cycles sooner; same value.
  const double shifted = z + kShift;
  const std::uint64_t ki = std::bit_cast<std::uint64_t>(shifted);
  const double kd = kFma ? round_to_even(z) : shifted - kShift;
  // kd * kLn2HiN is exact and x - kd * kLn2HiN too (Sterbenz): r has one rounding.
  const double r = kFma ? madd<kFma>(kd, -kLn2LoN, madd<kFma>(kd, -kLn2HiN, x))
                        : (x - kd * kLn2HiN) - kd * kLn2LoN;
  const data::ExpEntry& e = data::kExp[ki % 128];
  const double scale = std::bit_cast<double>(e.shifted_bits + (ki << 45));
  const double r2 = r * r;
  const double tmp = madd<kFma>(r2 * r2, madd<kFma>(r, kExpC5, kExpC4),
                                madd<kFma>(r2, madd<kFma>(r, kExpC3, kExpC2), e.tail + r));
  return madd<kFma>(scale, tmp, scale);
}

/// exp(x): exp_core on [-708, 708], std::exp outside (and for NaN).
template <bool kFma>
[[gnu::always_inline]] inline double exp(double x) noexcept {
  if (!(std::abs(x) <= constants::kExpLimit)) [[unlikely]] {
    return std::exp(x);
  }
  return exp_core<kFma>(x);
}

/// log(x) for positive normal finite x (no range check).
template <bool kFma>
[[gnu::always_inline]] inline double log_core(double x) noexcept {
  using namespace constants;
  const std::uint64_t ix = std::bit_cast<std::uint64_t>(x);
  const std::uint64_t tmp = ix - kLogOff;
  const std::uint64_t i = (tmp >> 45) % 128;
  const auto k = static_cast<std::int64_t>(tmp) >> 52;  // arithmetic shift
  const double z = std::bit_cast<double>(ix - (tmp & (0xfffULL << 52)));
  const data::LogEntry& e = data::kLog[i];
  // r = z invc - 1 with one rounding: by FMA, or as (z - 1/invc) invc with
  // z - chi exact (Sterbenz) and 1/invc = chi + clo.
  const double r = kFma ? madd<kFma>(z, e.invc, -1.0) : ((z - e.chi) - e.clo) * e.invc;
  const auto kd = static_cast<double>(k);
  const double w = madd<kFma>(kd, kLn2Hi, e.logc);  // kd * kLn2Hi is exact
  const double hi = w + r;
  const double lo = madd<kFma>(kd, kLn2Lo, (w - hi) + r);  // hi's rounding error, ln2's tail
  const double r2 = r * r;
  const double p =
      r2 * madd<kFma>(r2 * r2, madd<kFma>(r2, kLogA6, madd<kFma>(r, kLogA5, kLogA4)),
                      madd<kFma>(r2, madd<kFma>(r, kLogA3, kLogA2), madd<kFma>(r, kLogA1, kLogA0)));
  return (lo + p) + hi;
}

/// log(x): log_core for positive normal x, std::log otherwise (0, subnormal, inf, NaN, < 0).
template <bool kFma>
[[gnu::always_inline]] inline double log(double x) noexcept {
  if (!(x >= constants::kMinNormal && x <= constants::kMaxFinite)) [[unlikely]] {
    return std::log(x);
  }
  return log_core<kFma>(x);
}

// --- Several exps (and logs) at once: lane for lane the operations of
// exp<kFma> (log_core<true>), so the same bits. `n` is a multiple of the lane
// count (4 AVX2, 2 SSE2). ---

#if defined(__x86_64__)
/// exp of x[0..n) into out[0..n), AVX2 + FMA (callers compiled for them).
[[gnu::target("avx2,fma"), gnu::always_inline]] inline void exp_lanes_avx2(const double* x,
                                                                           double* out,
                                                                           int n) noexcept {
  using namespace constants;
  const __m256d limit = _mm256_set1_pd(kExpLimit);
  const __m256d abs_mask = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7fffffffffffffffLL));
  const __m256d shift = _mm256_set1_pd(kShift);
  const auto* table = reinterpret_cast<const long long*>(data::kExp);
  for (int i = 0; i < n; i += 4) {
    const __m256d xv = _mm256_loadu_pd(x + i);
    const __m256d in_range = _mm256_cmp_pd(_mm256_and_pd(xv, abs_mask), limit, _CMP_LE_OQ);
    if (_mm256_movemask_pd(in_range) != 0xf) [[unlikely]] {
      for (int k = i; k < i + 4; ++k) out[k] = exp<true>(x[k]);
      continue;
    }
    const __m256d z = _mm256_mul_pd(xv, _mm256_set1_pd(kInvLn2N));
    const __m256i ki = _mm256_castpd_si256(_mm256_add_pd(z, shift));
    const __m256d kd = _mm256_round_pd(z, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
    const __m256d r = _mm256_fmadd_pd(kd, _mm256_set1_pd(-kLn2LoN),
                                      _mm256_fmadd_pd(kd, _mm256_set1_pd(-kLn2HiN), xv));
    // Entry j = ki % 128 is {shifted_bits, tail}: 2 j and 2 j + 1 in 64-bit words.
    const __m256i j2 = _mm256_slli_epi64(_mm256_and_si256(ki, _mm256_set1_epi64x(127)), 1);
    const __m256i bits = _mm256_i64gather_epi64(table, j2, 8);
    const __m256d tail = _mm256_i64gather_pd(reinterpret_cast<const double*>(table) + 1, j2, 8);
    const __m256d scale = _mm256_castsi256_pd(_mm256_add_epi64(bits, _mm256_slli_epi64(ki, 45)));
    const __m256d r2 = _mm256_mul_pd(r, r);
    const __m256d tmp = _mm256_fmadd_pd(
        _mm256_mul_pd(r2, r2), _mm256_fmadd_pd(r, _mm256_set1_pd(kExpC5), _mm256_set1_pd(kExpC4)),
        _mm256_fmadd_pd(r2, _mm256_fmadd_pd(r, _mm256_set1_pd(kExpC3), _mm256_set1_pd(kExpC2)),
                        _mm256_add_pd(tail, r)));
    _mm256_storeu_pd(out + i, _mm256_fmadd_pd(scale, tmp, scale));
  }
}
#endif

#if defined(__x86_64__)
/// log_core<true> of 4 lanes (positive normal finite x; the caller checks), lane for lane the
/// same operations, so the same bits (AVX2 + FMA; callers compiled for them).
[[gnu::target("avx2,fma"), gnu::always_inline]] inline __m256d log4_core_avx2(__m256d x) noexcept {
  using namespace constants;
  const __m256i ix = _mm256_castpd_si256(x);
  const __m256i tmp = _mm256_sub_epi64(ix, _mm256_set1_epi64x(static_cast<long long>(kLogOff)));
  // Entry i = (tmp >> 45) % 128, 4 doubles each.
  const __m256i i4 =
      _mm256_slli_epi64(_mm256_and_si256(_mm256_srli_epi64(tmp, 45), _mm256_set1_epi64x(127)), 2);
  // k = tmp >> 52, arithmetic: each lane's high dword shifted by 20, the four packed low.
  const __m256i k32 = _mm256_permutevar8x32_epi32(_mm256_srai_epi32(tmp, 20),
                                                  _mm256_setr_epi32(1, 3, 5, 7, 1, 3, 5, 7));
  const __m256d kd = _mm256_cvtepi32_pd(_mm256_castsi256_si128(k32));
  const __m256d z = _mm256_castsi256_pd(_mm256_sub_epi64(
      ix, _mm256_and_si256(tmp, _mm256_set1_epi64x(static_cast<long long>(0xfffULL << 52)))));
  const __m256d invc = _mm256_i64gather_pd(&data::kLog[0].invc, i4, 8);
  const __m256d logc = _mm256_i64gather_pd(&data::kLog[0].logc, i4, 8);
  const __m256d r = _mm256_fmadd_pd(z, invc, _mm256_set1_pd(-1.0));
  const __m256d w = _mm256_fmadd_pd(kd, _mm256_set1_pd(kLn2Hi), logc);
  const __m256d hi = _mm256_add_pd(w, r);
  const __m256d lo =
      _mm256_fmadd_pd(kd, _mm256_set1_pd(kLn2Lo), _mm256_add_pd(_mm256_sub_pd(w, hi), r));
  const __m256d r2 = _mm256_mul_pd(r, r);
  const __m256d a45 = _mm256_fmadd_pd(r, _mm256_set1_pd(kLogA5), _mm256_set1_pd(kLogA4));
  const __m256d a23 = _mm256_fmadd_pd(r, _mm256_set1_pd(kLogA3), _mm256_set1_pd(kLogA2));
  const __m256d a01 = _mm256_fmadd_pd(r, _mm256_set1_pd(kLogA1), _mm256_set1_pd(kLogA0));
  const __m256d p = _mm256_mul_pd(
      r2, _mm256_fmadd_pd(_mm256_mul_pd(r2, r2), _mm256_fmadd_pd(r2, _mm256_set1_pd(kLogA6), a45),
                          _mm256_fmadd_pd(r2, a23, a01)));
  return _mm256_add_pd(_mm256_add_pd(lo, p), hi);
}

/// All-ones lanes where x is in log_core's domain (positive normal finite; NaN is not).
[[gnu::target("avx2,fma"), gnu::always_inline]] inline __m256d log_domain_avx2(__m256d x) noexcept {
  return _mm256_and_pd(_mm256_cmp_pd(x, _mm256_set1_pd(constants::kMinNormal), _CMP_GE_OQ),
                       _mm256_cmp_pd(x, _mm256_set1_pd(constants::kMaxFinite), _CMP_LE_OQ));
}
#endif

#if defined(__x86_64__)
/// exp of x[0..8) into out[0..8), AVX-512F: the AVX2 operations on 8 lanes.
[[gnu::target("avx2,fma,avx512f"), gnu::always_inline]] inline void exp8_avx512(
    const double* x, double* out) noexcept {
  using namespace constants;
  const __m512d xv = _mm512_loadu_pd(x);
  const __mmask8 in_range =
      _mm512_cmp_pd_mask(_mm512_abs_pd(xv), _mm512_set1_pd(kExpLimit), _CMP_LE_OQ);
  if (in_range != 0xff) [[unlikely]] {
    for (int k = 0; k < 8; ++k) out[k] = exp<true>(x[k]);
    return;
  }
  const __m512d z = _mm512_mul_pd(xv, _mm512_set1_pd(kInvLn2N));
  const __m512i ki = _mm512_castpd_si512(_mm512_add_pd(z, _mm512_set1_pd(kShift)));
  const __m512d kd = _mm512_roundscale_pd(z, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
  const __m512d r = _mm512_fmadd_pd(kd, _mm512_set1_pd(-kLn2LoN),
                                    _mm512_fmadd_pd(kd, _mm512_set1_pd(-kLn2HiN), xv));
  const __m512i j2 = _mm512_slli_epi64(_mm512_and_si512(ki, _mm512_set1_epi64(127)), 1);
  const auto* table = reinterpret_cast<const long long*>(data::kExp);
  const __m512i bits = _mm512_i64gather_epi64(j2, table, 8);
  const __m512d tail = _mm512_i64gather_pd(j2, reinterpret_cast<const double*>(table) + 1, 8);
  const __m512d scale = _mm512_castsi512_pd(_mm512_add_epi64(bits, _mm512_slli_epi64(ki, 45)));
  const __m512d r2 = _mm512_mul_pd(r, r);
  const __m512d tmp = _mm512_fmadd_pd(
      _mm512_mul_pd(r2, r2), _mm512_fmadd_pd(r, _mm512_set1_pd(kExpC5), _mm512_set1_pd(kExpC4)),
      _mm512_fmadd_pd(r2, _mm512_fmadd_pd(r, _mm512_set1_pd(kExpC3), _mm512_set1_pd(kExpC2)),
                      _mm512_add_pd(tail, r)));
  _mm512_storeu_pd(out, _mm512_fmadd_pd(scale, tmp, scale));
}

/// exp of x[0..n) into out[0..n), n a multiple of 4: 8 lanes at a time, then 4.
[[gnu::target("avx2,fma,avx512f"), gnu::always_inline]] inline void exp_lanes_avx512(
    const double* x, double* out, int n) noexcept {
  int i = 0;
  for (; i + 8 <= n; i += 8) exp8_avx512(x + i, out + i);
  if (i < n) exp_lanes_avx2(x + i, out + i, n - i);
}

/// log4_core_avx2 on 8 lanes (zmm), lane for lane the same operations, so log_core<true>'s
/// bits (positive normal finite x; the caller checks with log_domain_avx512).
[[gnu::target("avx2,fma,avx512f"), gnu::always_inline]] inline __m512d log8_core_avx512(
    __m512d x) noexcept {
  using namespace constants;
  const __m512i ix = _mm512_castpd_si512(x);
  const __m512i tmp = _mm512_sub_epi64(ix, _mm512_set1_epi64(static_cast<long long>(kLogOff)));
  const __m512i i4 =
      _mm512_slli_epi64(_mm512_and_si512(_mm512_srli_epi64(tmp, 45), _mm512_set1_epi64(127)), 2);
  // k = tmp >> 52: AVX-512F has the 64-bit arithmetic shift; |k| < 2^11 fits the int32 lanes.
  const __m512d kd = _mm512_cvtepi32_pd(_mm512_cvtepi64_epi32(_mm512_srai_epi64(tmp, 52)));
  const __m512d z = _mm512_castsi512_pd(_mm512_sub_epi64(
      ix, _mm512_and_si512(tmp, _mm512_set1_epi64(static_cast<long long>(0xfffULL << 52)))));
  const __m512d invc = _mm512_i64gather_pd(i4, &data::kLog[0].invc, 8);
  const __m512d logc = _mm512_i64gather_pd(i4, &data::kLog[0].logc, 8);
  const __m512d r = _mm512_fmadd_pd(z, invc, _mm512_set1_pd(-1.0));
  const __m512d w = _mm512_fmadd_pd(kd, _mm512_set1_pd(kLn2Hi), logc);
  const __m512d hi = _mm512_add_pd(w, r);
  const __m512d lo =
      _mm512_fmadd_pd(kd, _mm512_set1_pd(kLn2Lo), _mm512_add_pd(_mm512_sub_pd(w, hi), r));
  const __m512d r2 = _mm512_mul_pd(r, r);
  const __m512d a45 = _mm512_fmadd_pd(r, _mm512_set1_pd(kLogA5), _mm512_set1_pd(kLogA4));
  const __m512d a23 = _mm512_fmadd_pd(r, _mm512_set1_pd(kLogA3), _mm512_set1_pd(kLogA2));
  const __m512d a01 = _mm512_fmadd_pd(r, _mm512_set1_pd(kLogA1), _mm512_set1_pd(kLogA0));
  const __m512d p = _mm512_mul_pd(
      r2, _mm512_fmadd_pd(_mm512_mul_pd(r2, r2), _mm512_fmadd_pd(r2, _mm512_set1_pd(kLogA6), a45),
                          _mm512_fmadd_pd(r2, a23, a01)));
  return _mm512_add_pd(_mm512_add_pd(lo, p), hi);
}

/// The lanes where x is in log_core's domain (positive normal finite; NaN is not).
[[gnu::target("avx2,fma,avx512f"), gnu::always_inline]] inline __mmask8 log_domain_avx512(
    __m512d x) noexcept {
  const __mmask8 above = _mm512_cmp_pd_mask(x, _mm512_set1_pd(constants::kMinNormal), _CMP_GE_OQ);
  return _mm512_mask_cmp_pd_mask(above, x, _mm512_set1_pd(constants::kMaxFinite), _CMP_LE_OQ);
}
#endif

#if defined(__SSE2__)
/// exp of x[0..n) into out[0..n), SSE2 (no FMA).
[[gnu::always_inline]] inline void exp_lanes_sse2(const double* x, double* out, int n) noexcept {
  using namespace constants;
  const __m128d limit = _mm_set1_pd(kExpLimit);
  const __m128d abs_mask = _mm_castsi128_pd(_mm_set1_epi64x(0x7fffffffffffffffLL));
  const __m128d shift = _mm_set1_pd(kShift);
  for (int i = 0; i < n; i += 2) {
    const __m128d xv = _mm_loadu_pd(x + i);
    if (_mm_movemask_pd(_mm_cmple_pd(_mm_and_pd(xv, abs_mask), limit)) != 0x3) [[unlikely]] {
      for (int k = i; k < i + 2; ++k) out[k] = exp<false>(x[k]);
      continue;
    }
    const __m128d z = _mm_mul_pd(xv, _mm_set1_pd(kInvLn2N));
    __m128d kd = _mm_add_pd(z, shift);
    const __m128i ki = _mm_castpd_si128(kd);
    kd = _mm_sub_pd(kd, shift);
    const __m128d r = _mm_sub_pd(_mm_sub_pd(xv, _mm_mul_pd(kd, _mm_set1_pd(kLn2HiN))),
                                 _mm_mul_pd(kd, _mm_set1_pd(kLn2LoN)));
    const auto j0 = static_cast<std::uint64_t>(_mm_cvtsi128_si64(ki)) % 128;
    const auto j1 = static_cast<std::uint64_t>(_mm_cvtsi128_si64(_mm_unpackhi_epi64(ki, ki))) % 128;
    const __m128i bits = _mm_set_epi64x(static_cast<long long>(data::kExp[j1].shifted_bits),
                                        static_cast<long long>(data::kExp[j0].shifted_bits));
    const __m128d tail = _mm_set_pd(data::kExp[j1].tail, data::kExp[j0].tail);
    const __m128d scale = _mm_castsi128_pd(_mm_add_epi64(bits, _mm_slli_epi64(ki, 45)));
    const __m128d r2 = _mm_mul_pd(r, r);
    const __m128d c23 = _mm_add_pd(_mm_mul_pd(r, _mm_set1_pd(kExpC3)), _mm_set1_pd(kExpC2));
    const __m128d c45 = _mm_add_pd(_mm_mul_pd(r, _mm_set1_pd(kExpC5)), _mm_set1_pd(kExpC4));
    const __m128d tmp = _mm_add_pd(_mm_mul_pd(_mm_mul_pd(r2, r2), c45),
                                   _mm_add_pd(_mm_mul_pd(r2, c23), _mm_add_pd(tail, r)));
    _mm_storeu_pd(out + i, _mm_add_pd(_mm_mul_pd(scale, tmp), scale));
  }
}
#endif

/// What this CPU runs (no environment overrides): the AVX2+FMA kernels and exps,
/// and AVX-512F on top of them.
inline bool cpu_has_avx2_fma() noexcept {
#if defined(__x86_64__)
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
  return false;
#endif
}
inline bool cpu_has_avx512f() noexcept {
#if defined(__x86_64__)
  __builtin_cpu_init();
  return cpu_has_avx2_fma() && __builtin_cpu_supports("avx512f");
#else
  return false;
#endif
}

}  // namespace tables::fast_math
