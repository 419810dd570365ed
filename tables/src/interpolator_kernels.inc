// The lookup kernels of interpolator.cpp, compiled three times (no include guard):
//   TABLES_KERNELS_AVX2 = 0: namespace kernels_sse2, the x86-64 baseline (plain C++ elsewhere);
//   TABLES_KERNELS_AVX2 = 1: namespace kernels_avx2, inside #pragma GCC target("avx2,fma");
//   TABLES_KERNELS_AVX512 = 1 too: namespace kernels_avx512, target("avx2,fma,avx512f"): the
//     AVX2 kernels with the all-fields contraction, the exps and the batched point lookups
//     (rs_halves, force_rsd_batch, groups of 8 points) on 8 lanes (zmm), the same operations per
//     lane, so the same bits as kernels_avx2.
// Each public lookup of Interpolator is one call into the namespace chosen at
// construction, and everything below is inlined into it: the two logs, the
// Lagrange weights, the d_rupt contraction and exp, the gap mapping, the
// stencil contraction and the exps of the ln-interpolated fields.
//
// The contraction of a 4×4×4 stencil, Σ_i wr_i Σ_j ws_j Σ_k ww_k f_ijk, is done as
//   g_k = (ws_0 f_i0k + ws_1 f_i1k) + (ws_2 f_i2k + ws_3 f_i3k),
//   h_k = (wr_0 g_0k + wr_1 g_1k) + (wr_2 g_2k + wr_3 g_3k),
//   out = (ww_0 h_0 + ww_1 h_1) + (ww_2 h_2 + ww_3 h_3),
// pairwise so that the dependency chains are short (a lookup is latency-bound).
// Every kernel follows exactly this order for each (field, k) lane, so the
// force-only path and the all-fields path give bit-identical forces, and a
// slice the same bits as its table. SSE2 does two lanes per instruction; AVX2
// four, with a*b + c fused. The exps (fast_math.hpp) are lane for lane the
// scalar ones, so the same argument gives the same bits on every path.
//
// The GapCell lookups are the exception: they evaluate a degree-4 fit of the
// interpolated force on the gap's unit u-interval (fit_interval, cell_force), so
// they match force(pair, d) to the fit's error (~2e-11 relative on the paper
// tables, see GapCell), not bit for bit. Their own contract is bit-exact still: the fit
// depends on (pair, interval) alone and the evaluation on (cell, d), with the same
// operations in the scalar and lane forms, so a cell's force is a function of
// (pair, d), the same single or batched, on AVX2 and AVX-512.

#if TABLES_KERNELS_AVX2
constexpr bool kFma = true;
#else
constexpr bool kFma = false;
#endif

struct AxisCoordinate {
  double u;  // position in units of the full table's node spacing
  int base;  // full-table index of the stencil's first node
  double t;  // u - base: the Lagrange coordinate in the stencil, in [0, 3]
};

/// The mapped coordinate of an axis value (the fast log of this kernel set).
TABLES_HOT double mapped(const detail::AxisMap& m, double v) noexcept {
  return m.log ? fast_math::log<kFma>(v + m.offset) : v;
}

/// The stencil [base, base + 3] of a node coordinate u among last + 4 nodes:
/// the cell of u and its neighbours, shifted inwards at the ends.
TABLES_HOT AxisCoordinate stencil_at(double u, int last) noexcept {
  // u >= 0 up to rounding, so truncation is floor (and -tiny truncates to 0).
  const int base = std::clamp(static_cast<int>(u) - 1, 0, last);
#if TABLES_KERNELS_AVX2
  // The same base as a double without the int round trip (u - base comes
  // sooner; the int base feeds the addresses, in parallel).
  double fb = std::floor(u) - 1.0;
  fb = fb < 0.0 ? 0.0 : fb;
  fb = fb > last ? static_cast<double>(last) : fb;
  return {u, base, u - fb};
#else
  return {u, base, u - base};
#endif
}

/// Shared by the constructor (choosing the held nodes) and every lookup, so
/// that both see the same cell for the same value.
TABLES_HOT AxisCoordinate axis_coordinate(const detail::AxisMap& m, double v) noexcept {
  return stencil_at((mapped(m, v) - m.x0) * m.inv_h, m.last_base);
}

/// 4-point Lagrange weights for nodes at 0, 1, 2, 3 evaluated at t:
///   w = (t - {1,0,0,0}) (t - {2,2,1,1}) (t - {3,3,3,2}) {-1/6, 1/2, -1/2, 1/6}.
/// At an integer t one factor is exactly 0 and the others small integers whose
/// products are 0, ±2 or ±6, and 2 · 0.5 = 6 · fl(1/6) = 1 exactly: the weights
/// are exactly 0 or 1 there, so lookups reproduce node values whenever t is
/// exact (e.g. w = 0, the rupture nodes).
///
/// The AVX2 form is one multiply shorter: one factor per lane takes the
/// constant by an FMA, (t - e) c = t c - e c, with e c exact ({2, 3, 3, 2} times
/// {-fl(1/6), 1/2, -1/2, fl(1/6)}: never 3 fl(1/6), which is not a double), so
/// that factor is still exactly 0 at its node and the weights exactly 0 or 1
/// at integers.
TABLES_HOT void lagrange4(double t, double* w) noexcept {
  constexpr double kSixth = 1.0 / 6.0;
#if TABLES_KERNELS_AVX2
  const __m256d tv = _mm256_set1_pd(t);
  const __m256d scaled = _mm256_fmadd_pd(tv, _mm256_setr_pd(-kSixth, 0.5, -0.5, kSixth),
                                         _mm256_setr_pd(2.0 * kSixth, -1.5, 1.5, -2.0 * kSixth));
  const __m256d p = _mm256_mul_pd(_mm256_sub_pd(tv, _mm256_setr_pd(1.0, 0.0, 0.0, 0.0)),
                                  _mm256_sub_pd(tv, _mm256_setr_pd(3.0, 2.0, 1.0, 1.0)));
  _mm256_storeu_pd(w, _mm256_mul_pd(p, scaled));
#else
  const double a = t;
  const double b = t - 1.0;
  const double c = t - 2.0;
  const double e = t - 3.0;
  w[0] = (b * c * e) * -kSixth;
  w[1] = (a * c * e) * 0.5;
  w[2] = (a * b * e) * -0.5;
  w[3] = (a * b * c) * kSixth;
#endif
}

#if TABLES_KERNELS_AVX2
/// lagrange4's AVX2 form for 4 lanes (lane = point): w[j] = weight j of every
/// lane, (t - a_j)(t - b_j) (t c_j + e_j), the same operations per lane.
TABLES_HOT void lagrange4_lanes(__m256d tv, __m256d* w) noexcept {
  constexpr double kSixth = 1.0 / 6.0;
  auto weight = [&](double a, double b, double c, double e) {
    return _mm256_mul_pd(
        _mm256_mul_pd(_mm256_sub_pd(tv, _mm256_set1_pd(a)), _mm256_sub_pd(tv, _mm256_set1_pd(b))),
        _mm256_fmadd_pd(tv, _mm256_set1_pd(c), _mm256_set1_pd(e)));
  };
  w[0] = weight(1.0, 3.0, -kSixth, 2.0 * kSixth);
  w[1] = weight(0.0, 2.0, 0.5, -1.5);
  w[2] = weight(0.0, 1.0, -0.5, 1.5);
  w[3] = weight(0.0, 1.0, kSixth, -2.0 * kSixth);
}

/// The 4×4 transpose: out[l] lane j = in[j] lane l.
TABLES_HOT void transpose4(const __m256d* in, __m256d* out) noexcept {
  const __m256d t0 = _mm256_unpacklo_pd(in[0], in[1]), t1 = _mm256_unpackhi_pd(in[0], in[1]);
  const __m256d t2 = _mm256_unpacklo_pd(in[2], in[3]), t3 = _mm256_unpackhi_pd(in[2], in[3]);
  out[0] = _mm256_permute2f128_pd(t0, t2, 0x20);
  out[1] = _mm256_permute2f128_pd(t1, t3, 0x20);
  out[2] = _mm256_permute2f128_pd(t0, t2, 0x31);
  out[3] = _mm256_permute2f128_pd(t1, t3, 0x31);
}
#endif

#if TABLES_KERNELS_AVX512
/// lagrange4_lanes on 8 lanes (zmm): the same operations per lane.
TABLES_HOT void lagrange4_lanes(__m512d tv, __m512d* w) noexcept {
  constexpr double kSixth = 1.0 / 6.0;
  auto weight = [&](double a, double b, double c, double e) {
    return _mm512_mul_pd(
        _mm512_mul_pd(_mm512_sub_pd(tv, _mm512_set1_pd(a)), _mm512_sub_pd(tv, _mm512_set1_pd(b))),
        _mm512_fmadd_pd(tv, _mm512_set1_pd(c), _mm512_set1_pd(e)));
  };
  w[0] = weight(1.0, 3.0, -kSixth, 2.0 * kSixth);
  w[1] = weight(0.0, 2.0, 0.5, -1.5);
  w[2] = weight(0.0, 1.0, -0.5, 1.5);
  w[3] = weight(0.0, 1.0, kSixth, -2.0 * kSixth);
}

/// transpose4 in both 256-bit halves: out[l] = (in[0..3] lane l, in[0..3] lane l + 4), so
/// 4 vectors of 8 lanes (lane = point) become 8 points' 4-vectors, points l and l + 4 in out[l]
/// (its own inverse: and back).
TABLES_HOT void transpose4_halves(const __m512d* in, __m512d* out) noexcept {
  const __m512d t0 = _mm512_unpacklo_pd(in[0], in[1]), t1 = _mm512_unpackhi_pd(in[0], in[1]);
  const __m512d t2 = _mm512_unpacklo_pd(in[2], in[3]), t3 = _mm512_unpackhi_pd(in[2], in[3]);
  const __m512i even = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13);
  const __m512i odd = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
  out[0] = _mm512_permutex2var_pd(t0, even, t2);
  out[1] = _mm512_permutex2var_pd(t1, even, t3);
  out[2] = _mm512_permutex2var_pd(t0, odd, t2);
  out[3] = _mm512_permutex2var_pd(t1, odd, t3);
}
#endif

#if TABLES_KERNELS_AVX2
TABLES_HOT __m256d fused_pair_sum(__m256d w0, __m256d x0, __m256d w1, __m256d x1, __m256d w2,
                                  __m256d x2, __m256d w3, __m256d x3) noexcept {
  return _mm256_add_pd(_mm256_fmadd_pd(w1, x1, _mm256_mul_pd(w0, x0)),
                       _mm256_fmadd_pd(w3, x3, _mm256_mul_pd(w2, x2)));
}
/// (w0 h0 + w1 h1) + (w2 h2 + w3 h3) over the 4 lanes of h, fused.
TABLES_HOT double fused_dot4(const double* w, __m256d h) noexcept {
  const __m128d lo = _mm256_castpd256_pd128(h);
  const __m128d hi = _mm256_extractf128_pd(h, 1);
  const double h0 = _mm_cvtsd_f64(lo), h1 = _mm_cvtsd_f64(_mm_unpackhi_pd(lo, lo));
  const double h2 = _mm_cvtsd_f64(hi), h3 = _mm_cvtsd_f64(_mm_unpackhi_pd(hi, hi));
  return std::fma(w[1], h1, w[0] * h0) + std::fma(w[3], h3, w[2] * h2);
}
#elif defined(__SSE2__)
TABLES_HOT __m128d pair_sum(__m128d w0, __m128d x0, __m128d w1, __m128d x1, __m128d w2, __m128d x2,
                            __m128d w3, __m128d x3) noexcept {
  return _mm_add_pd(_mm_add_pd(_mm_mul_pd(w0, x0), _mm_mul_pd(w1, x1)),
                    _mm_add_pd(_mm_mul_pd(w2, x2), _mm_mul_pd(w3, x3)));
}
#endif

/// Σ_j ws_j Σ_i wr_i q[i m_s + j]: an (r, s) field (d_rupt, column scales),
/// the 4 values of a row (fixed i) adjacent, lanes = j.
TABLES_HOT double contract_rs(const double* q, std::size_t m_s, const double* wr,
                              const double* ws) noexcept {
#if TABLES_KERNELS_AVX2
  const __m256d h =
      fused_pair_sum(_mm256_set1_pd(wr[0]), _mm256_loadu_pd(q), _mm256_set1_pd(wr[1]),
                     _mm256_loadu_pd(q + m_s), _mm256_set1_pd(wr[2]), _mm256_loadu_pd(q + 2 * m_s),
                     _mm256_set1_pd(wr[3]), _mm256_loadu_pd(q + 3 * m_s));
  return fused_dot4(ws, h);
#elif defined(__SSE2__)
  const __m128d r0 = _mm_set1_pd(wr[0]), r1 = _mm_set1_pd(wr[1]), r2 = _mm_set1_pd(wr[2]),
                r3 = _mm_set1_pd(wr[3]);
  const __m128d lo = pair_sum(r0, _mm_loadu_pd(q), r1, _mm_loadu_pd(q + m_s), r2,
                              _mm_loadu_pd(q + 2 * m_s), r3, _mm_loadu_pd(q + 3 * m_s));
  const __m128d hi = pair_sum(r0, _mm_loadu_pd(q + 2), r1, _mm_loadu_pd(q + m_s + 2), r2,
                              _mm_loadu_pd(q + 2 * m_s + 2), r3, _mm_loadu_pd(q + 3 * m_s + 2));
  alignas(16) double t[4];
  _mm_store_pd(t, _mm_mul_pd(_mm_loadu_pd(ws), lo));
  _mm_store_pd(t + 2, _mm_mul_pd(_mm_loadu_pd(ws + 2), hi));
  return (t[0] + t[1]) + (t[2] + t[3]);
#else
  double h[4];
  for (std::size_t j = 0; j < 4; ++j) {
    h[j] = (wr[0] * q[j] + wr[1] * q[m_s + j]) + (wr[2] * q[2 * m_s + j] + wr[3] * q[3 * m_s + j]);
  }
  return (ws[0] * h[0] + ws[1] * h[1]) + (ws[2] * h[2] + ws[3] * h[3]);
#endif
}

#if TABLES_KERNELS_AVX2
/// contract_column's AVX2 form, the column in a register.
TABLES_HOT __m256d contract_column4(const double* p, std::size_t stride_r, std::size_t stride_s,
                                    const double* wr, const double* ws) noexcept {
  const __m256d s0 = _mm256_set1_pd(ws[0]), s1 = _mm256_set1_pd(ws[1]), s2 = _mm256_set1_pd(ws[2]),
                s3 = _mm256_set1_pd(ws[3]);
  __m256d g[4];
  for (std::size_t i = 0; i < 4; ++i) {
    const double* q = p + i * stride_r;
    g[i] = fused_pair_sum(s0, _mm256_loadu_pd(q), s1, _mm256_loadu_pd(q + stride_s), s2,
                          _mm256_loadu_pd(q + 2 * stride_s), s3, _mm256_loadu_pd(q + 3 * stride_s));
  }
  return fused_pair_sum(_mm256_set1_pd(wr[0]), g[0], _mm256_set1_pd(wr[1]), g[1],
                        _mm256_set1_pd(wr[2]), g[2], _mm256_set1_pd(wr[3]), g[3]);
}
#endif

/// Force alone, the (r, s) half: h[k] = Σ_i wr_i Σ_j ws_j f_ijk at the 4 gap
/// nodes k of the stencil (adjacent in a row, lanes = k).
TABLES_HOT void contract_column(const double* p, std::size_t stride_r, std::size_t stride_s,
                                const double* wr, const double* ws, double* h) noexcept {
#if TABLES_KERNELS_AVX2
  _mm256_storeu_pd(h, contract_column4(p, stride_r, stride_s, wr, ws));
#elif defined(__SSE2__)
  const __m128d s0 = _mm_set1_pd(ws[0]), s1 = _mm_set1_pd(ws[1]), s2 = _mm_set1_pd(ws[2]),
                s3 = _mm_set1_pd(ws[3]);
  __m128d g_lo[4], g_hi[4];
  for (std::size_t i = 0; i < 4; ++i) {
    const double* q = p + i * stride_r;
    g_lo[i] = pair_sum(s0, _mm_loadu_pd(q), s1, _mm_loadu_pd(q + stride_s), s2,
                       _mm_loadu_pd(q + 2 * stride_s), s3, _mm_loadu_pd(q + 3 * stride_s));
    g_hi[i] = pair_sum(s0, _mm_loadu_pd(q + 2), s1, _mm_loadu_pd(q + stride_s + 2), s2,
                       _mm_loadu_pd(q + 2 * stride_s + 2), s3, _mm_loadu_pd(q + 3 * stride_s + 2));
  }
  const __m128d r0 = _mm_set1_pd(wr[0]), r1 = _mm_set1_pd(wr[1]), r2 = _mm_set1_pd(wr[2]),
                r3 = _mm_set1_pd(wr[3]);
  _mm_storeu_pd(h, pair_sum(r0, g_lo[0], r1, g_lo[1], r2, g_lo[2], r3, g_lo[3]));
  _mm_storeu_pd(h + 2, pair_sum(r0, g_hi[0], r1, g_hi[1], r2, g_hi[2], r3, g_hi[3]));
#else
  for (std::size_t k = 0; k < 4; ++k) {
    double g[4];
    for (std::size_t i = 0; i < 4; ++i) {
      const double* q = p + i * stride_r + k;
      g[i] = (ws[0] * q[0] + ws[1] * q[stride_s]) +
             (ws[2] * q[2 * stride_s] + ws[3] * q[3 * stride_s]);
    }
    h[k] = (wr[0] * g[0] + wr[1] * g[1]) + (wr[2] * g[2] + wr[3] * g[3]);
  }
#endif
}

/// Force alone, the gap half: (ww_0 h_0 + ww_1 h_1) + (ww_2 h_2 + ww_3 h_3).
TABLES_HOT double combine_column(const double* ww, const double* h) noexcept {
#if TABLES_KERNELS_AVX2
  return fused_dot4(ww, _mm256_loadu_pd(h));
#elif defined(__SSE2__)
  alignas(16) double t[4];
  _mm_store_pd(t, _mm_mul_pd(_mm_loadu_pd(ww), _mm_loadu_pd(h)));
  _mm_store_pd(t + 2, _mm_mul_pd(_mm_loadu_pd(ww + 2), _mm_loadu_pd(h + 2)));
  return (t[0] + t[1]) + (t[2] + t[3]);
#else
  return (ww[0] * h[0] + ww[1] * h[1]) + (ww[2] * h[2] + ww[3] * h[3]);
#endif
}

/// Force alone: both halves.
TABLES_HOT double contract_single(const double* p, std::size_t stride_r, std::size_t stride_s,
                                  const double* wr, const double* ws, const double* ww) noexcept {
  alignas(32) double h[4];
  contract_column(p, stride_r, stride_s, wr, ws, h);
  return combine_column(ww, h);
}

/// `Stride` interleaved fields per node (a multiple of the lane count): lanes = fields.
#if TABLES_KERNELS_AVX512
TABLES_HOT __m512d fused_pair_sum(__m512d w0, __m512d x0, __m512d w1, __m512d x1, __m512d w2,
                                  __m512d x2, __m512d w3, __m512d x3) noexcept {
  return _mm512_add_pd(_mm512_fmadd_pd(w1, x1, _mm512_mul_pd(w0, x0)),
                       _mm512_fmadd_pd(w3, x3, _mm512_mul_pd(w2, x2)));
}
#endif

template <int Stride>
TABLES_HOT void contract_packed(const double* p, std::size_t stride_r, std::size_t stride_s,
                                const double* wr, const double* ws, const double* ww,
                                double* out) noexcept {
#if TABLES_KERNELS_AVX512
  static_assert(Stride % 4 == 0);
  // 8 fields per zmm (32 registers: the 12 broadcast weights stay in them),
  // the same operations per lane as the AVX2 form below.
  constexpr int kWide = Stride / 8 * 8;
  if constexpr (kWide > 0) {
    const __m512d s0 = _mm512_set1_pd(ws[0]), s1 = _mm512_set1_pd(ws[1]),
                  s2 = _mm512_set1_pd(ws[2]), s3 = _mm512_set1_pd(ws[3]);
    const __m512d r0 = _mm512_set1_pd(wr[0]), r1 = _mm512_set1_pd(wr[1]),
                  r2 = _mm512_set1_pd(wr[2]), r3 = _mm512_set1_pd(wr[3]);
    const __m512d w0 = _mm512_set1_pd(ww[0]), w1 = _mm512_set1_pd(ww[1]),
                  w2 = _mm512_set1_pd(ww[2]), w3 = _mm512_set1_pd(ww[3]);
    for (int f = 0; f < kWide; f += 8) {
      __m512d h[4];
      for (int k = 0; k < 4; ++k) {
        __m512d g[4];
        for (std::size_t i = 0; i < 4; ++i) {
          const double* q = p + i * stride_r + static_cast<std::size_t>(k * Stride + f);
          g[i] = fused_pair_sum(s0, _mm512_loadu_pd(q), s1, _mm512_loadu_pd(q + stride_s), s2,
                                _mm512_loadu_pd(q + 2 * stride_s), s3,
                                _mm512_loadu_pd(q + 3 * stride_s));
        }
        h[k] = fused_pair_sum(r0, g[0], r1, g[1], r2, g[2], r3, g[3]);
      }
      _mm512_storeu_pd(out + f, fused_pair_sum(w0, h[0], w1, h[1], w2, h[2], w3, h[3]));
    }
  }
  constexpr int kFirst = kWide;
#elif TABLES_KERNELS_AVX2
  constexpr int kFirst = 0;
#endif
#if TABLES_KERNELS_AVX2
  static_assert(Stride % 4 == 0);
  const __m256d s0 = _mm256_set1_pd(ws[0]), s1 = _mm256_set1_pd(ws[1]), s2 = _mm256_set1_pd(ws[2]),
                s3 = _mm256_set1_pd(ws[3]);
  const __m256d r0 = _mm256_set1_pd(wr[0]), r1 = _mm256_set1_pd(wr[1]), r2 = _mm256_set1_pd(wr[2]),
                r3 = _mm256_set1_pd(wr[3]);
  const __m256d w0 = _mm256_set1_pd(ww[0]), w1 = _mm256_set1_pd(ww[1]), w2 = _mm256_set1_pd(ww[2]),
                w3 = _mm256_set1_pd(ww[3]);
  for (int f = kFirst; f < Stride; f += 4) {
    __m256d h[4];
    for (int k = 0; k < 4; ++k) {
      __m256d g[4];
      for (std::size_t i = 0; i < 4; ++i) {
        const double* q = p + i * stride_r + static_cast<std::size_t>(k * Stride + f);
        g[i] = fused_pair_sum(s0, _mm256_loadu_pd(q), s1, _mm256_loadu_pd(q + stride_s), s2,
                              _mm256_loadu_pd(q + 2 * stride_s), s3,
                              _mm256_loadu_pd(q + 3 * stride_s));
      }
      h[k] = fused_pair_sum(r0, g[0], r1, g[1], r2, g[2], r3, g[3]);
    }
    _mm256_storeu_pd(out + f, fused_pair_sum(w0, h[0], w1, h[1], w2, h[2], w3, h[3]));
  }
#elif defined(__SSE2__)
  static_assert(Stride % 2 == 0);
  const __m128d s0 = _mm_set1_pd(ws[0]), s1 = _mm_set1_pd(ws[1]), s2 = _mm_set1_pd(ws[2]),
                s3 = _mm_set1_pd(ws[3]);
  const __m128d r0 = _mm_set1_pd(wr[0]), r1 = _mm_set1_pd(wr[1]), r2 = _mm_set1_pd(wr[2]),
                r3 = _mm_set1_pd(wr[3]);
  const __m128d w0 = _mm_set1_pd(ww[0]), w1 = _mm_set1_pd(ww[1]), w2 = _mm_set1_pd(ww[2]),
                w3 = _mm_set1_pd(ww[3]);
  for (int f = 0; f < Stride; f += 2) {
    __m128d h[4];
    for (int k = 0; k < 4; ++k) {
      __m128d g[4];
      for (std::size_t i = 0; i < 4; ++i) {
        const double* q = p + i * stride_r + static_cast<std::size_t>(k * Stride + f);
        g[i] = pair_sum(s0, _mm_loadu_pd(q), s1, _mm_loadu_pd(q + stride_s), s2,
                        _mm_loadu_pd(q + 2 * stride_s), s3, _mm_loadu_pd(q + 3 * stride_s));
      }
      h[k] = pair_sum(r0, g[0], r1, g[1], r2, g[2], r3, g[3]);
    }
    _mm_storeu_pd(out + f, pair_sum(w0, h[0], w1, h[1], w2, h[2], w3, h[3]));
  }
#else
  for (int f = 0; f < Stride; ++f) {
    double h[4];
    for (int k = 0; k < 4; ++k) {
      double g[4];
      for (std::size_t i = 0; i < 4; ++i) {
        const double* q = p + i * stride_r + static_cast<std::size_t>(k * Stride + f);
        g[i] = (ws[0] * q[0] + ws[1] * q[stride_s]) +
               (ws[2] * q[2 * stride_s] + ws[3] * q[3 * stride_s]);
      }
      h[k] = (wr[0] * g[0] + wr[1] * g[1]) + (wr[2] * g[2] + wr[3] * g[3]);
    }
    out[f] = (ww[0] * h[0] + ww[1] * h[1]) + (ww[2] * h[2] + ww[3] * h[3]);
  }
#endif
}

/// exp of n lanes (n a multiple of the lane count), the scalar exp's bits.
TABLES_HOT void exp_lanes(const double* x, double* out, int n) noexcept {
#if TABLES_KERNELS_AVX512
  fast_math::exp_lanes_avx512(x, out, n);
#elif TABLES_KERNELS_AVX2
  fast_math::exp_lanes_avx2(x, out, n);
#elif defined(__SSE2__)
  fast_math::exp_lanes_sse2(x, out, n);
#else
  for (int k = 0; k < n; ++k) out[k] = fast_math::exp<kFma>(x[k]);
#endif
}

/// args = values where `log` is all ones, else 0 (n lanes, a multiple of the lane count).
TABLES_HOT void log_arguments(const double* values, const std::uint64_t* log, double* args,
                              int n) noexcept {
#if TABLES_KERNELS_AVX2
  for (int k = 0; k < n; k += 4) {
    _mm256_storeu_pd(args + k,
                     _mm256_and_pd(_mm256_loadu_pd(values + k),
                                   _mm256_loadu_pd(reinterpret_cast<const double*>(log + k))));
  }
#elif defined(__SSE2__)
  for (int k = 0; k < n; k += 2) {
    _mm_storeu_pd(args + k, _mm_and_pd(_mm_loadu_pd(values + k),
                                       _mm_loadu_pd(reinterpret_cast<const double*>(log + k))));
  }
#else
  for (int k = 0; k < n; ++k) {
    args[k] = std::bit_cast<double>(std::bit_cast<std::uint64_t>(values[k]) & log[k]);
  }
#endif
}

/// result = (exps with `sign` flipped) where `log` is all ones, else values.
TABLES_HOT void merge_lanes(const double* values, const double* exps, const std::uint64_t* log,
                            const std::uint64_t* sign, double* result, int n) noexcept {
#if TABLES_KERNELS_AVX2
  for (int k = 0; k < n; k += 4) {
    const __m256d m = _mm256_loadu_pd(reinterpret_cast<const double*>(log + k));
    const __m256d e = _mm256_xor_pd(_mm256_loadu_pd(exps + k),
                                    _mm256_loadu_pd(reinterpret_cast<const double*>(sign + k)));
    _mm256_storeu_pd(result + k, _mm256_or_pd(_mm256_and_pd(m, e),
                                              _mm256_andnot_pd(m, _mm256_loadu_pd(values + k))));
  }
#elif defined(__SSE2__)
  for (int k = 0; k < n; k += 2) {
    const __m128d m = _mm_loadu_pd(reinterpret_cast<const double*>(log + k));
    const __m128d e =
        _mm_xor_pd(_mm_loadu_pd(exps + k), _mm_loadu_pd(reinterpret_cast<const double*>(sign + k)));
    _mm_storeu_pd(result + k,
                  _mm_or_pd(_mm_and_pd(m, e), _mm_andnot_pd(m, _mm_loadu_pd(values + k))));
  }
#else
  for (int k = 0; k < n; ++k) {
    const std::uint64_t e = std::bit_cast<std::uint64_t>(exps[k]) ^ sign[k];
    result[k] =
        std::bit_cast<double>((e & log[k]) | (std::bit_cast<std::uint64_t>(values[k]) & ~log[k]));
  }
#endif
}

/// The (r, s) half of a lookup up to the interpolated (mapped) d_rupt `x`:
/// false, with p failed, when (r, s) is unusable.
TABLES_HOT bool prepare_rs(const detail::LookupData& t, double r, double s, PairPoint& p,
                           double& x) noexcept {
  // Written so that NaN fails the test.
  if (!(r >= t.map_r.lo && r <= t.map_r.hi && s >= t.map_s.lo && s <= t.map_s.hi)) {
    fail_pair(p, LookupStatus::kOutOfRange);
    return false;
  }
  const AxisCoordinate cr = axis_coordinate(t.map_r, r);
  const AxisCoordinate cs = axis_coordinate(t.map_s, s);
  lagrange4(cr.t, p.weight_r);
  lagrange4(cs.t, p.weight_s);
  // The clamps are no-ops inside the range; they keep memory safe regardless.
  const int br = std::clamp(cr.base - t.map_r.first, 0, t.map_r.local_last);
  const int bs = std::clamp(cs.base - t.map_s.first, 0, t.map_s.local_last);
  p.row = static_cast<std::uint32_t>(br * t.m_s + bs);
  p.cell = static_cast<std::uint32_t>(br * (t.m_s - 3) + bs);
  if (t.has_failures && t.bad_rs[p.cell] != 0) {
    fail_pair(p, LookupStatus::kFailedNode);
    return false;
  }
  x = contract_rs(t.rupture.data() + p.row, static_cast<std::size_t>(t.m_s), p.weight_r,
                  p.weight_s);
  return true;
}

#if TABLES_KERNELS_AVX2
/// axis_coordinate() of 4 values in lanes: the stencil starts (full-table
/// indices, int32 lanes) and the Lagrange coordinates; false when a log-mapped
/// value is outside the fast log's domain (then the scalar path decides).
TABLES_HOT bool axis_coordinate4(const detail::AxisMap& m, __m256d v, __m128i& base,
                                 __m256d& t) noexcept {
  __m256d mv = v;
  if (m.log) {
    const __m256d arg = _mm256_add_pd(v, _mm256_set1_pd(m.offset));
    if (_mm256_movemask_pd(fast_math::log_domain_avx2(arg)) != 0xF) return false;
    mv = fast_math::log4_core_avx2(arg);
  }
  const __m256d u = _mm256_mul_pd(_mm256_sub_pd(mv, _mm256_set1_pd(m.x0)), _mm256_set1_pd(m.inv_h));
  // stencil_at's AVX2 form per lane: base from the truncation, t from floor(u) - 1 clamped.
  const __m128i last = _mm_set1_epi32(m.last_base);
  base = _mm_min_epi32(
      _mm_max_epi32(_mm_sub_epi32(_mm256_cvttpd_epi32(u), _mm_set1_epi32(1)), _mm_setzero_si128()),
      last);
  const __m256d zero = _mm256_setzero_pd(), lastd = _mm256_set1_pd(m.last_base);
  __m256d fb = _mm256_sub_pd(_mm256_floor_pd(u), _mm256_set1_pd(1.0));
  fb = _mm256_blendv_pd(fb, zero, _mm256_cmp_pd(fb, zero, _CMP_LT_OQ));
  fb = _mm256_blendv_pd(fb, lastd, _mm256_cmp_pd(fb, lastd, _CMP_GT_OQ));
  t = _mm256_sub_pd(u, fb);
  return true;
}

/// prepare_rs() of 4 points at once when all four are the common case (in
/// range, in the fast log's domain, no failed (r, s) stencil): the logs,
/// stencils and weights in lanes, the same operations per lane, so the same
/// bits. Fills p[0..3]'s stencils and weights (the rest is prepare_finish's)
/// and x[0..3], and returns true, or returns false having decided nothing.
TABLES_HOT bool prepare_rs4(const detail::LookupData& t, const double* r, const double* s,
                            PairPoint* p, double* x) noexcept {
  const __m256d rv = _mm256_loadu_pd(r), sv = _mm256_loadu_pd(s);
  const __m256d in_range =
      _mm256_and_pd(_mm256_and_pd(_mm256_cmp_pd(rv, _mm256_set1_pd(t.map_r.lo), _CMP_GE_OQ),
                                  _mm256_cmp_pd(rv, _mm256_set1_pd(t.map_r.hi), _CMP_LE_OQ)),
                    _mm256_and_pd(_mm256_cmp_pd(sv, _mm256_set1_pd(t.map_s.lo), _CMP_GE_OQ),
                                  _mm256_cmp_pd(sv, _mm256_set1_pd(t.map_s.hi), _CMP_LE_OQ)));
  if (_mm256_movemask_pd(in_range) != 0xF) return false;
  __m128i base_r, base_s;
  __m256d tr, ts;
  if (!axis_coordinate4(t.map_r, rv, base_r, tr) || !axis_coordinate4(t.map_s, sv, base_s, ts))
    return false;
  const __m128i zero = _mm_setzero_si128();
  const __m128i br =
      _mm_min_epi32(_mm_max_epi32(_mm_sub_epi32(base_r, _mm_set1_epi32(t.map_r.first)), zero),
                    _mm_set1_epi32(t.map_r.local_last));
  const __m128i bs =
      _mm_min_epi32(_mm_max_epi32(_mm_sub_epi32(base_s, _mm_set1_epi32(t.map_s.first)), zero),
                    _mm_set1_epi32(t.map_s.local_last));
  alignas(16) std::uint32_t row[4], cell[4];
  _mm_store_si128(reinterpret_cast<__m128i*>(row),
                  _mm_add_epi32(_mm_mullo_epi32(br, _mm_set1_epi32(t.m_s)), bs));
  _mm_store_si128(reinterpret_cast<__m128i*>(cell),
                  _mm_add_epi32(_mm_mullo_epi32(br, _mm_set1_epi32(t.m_s - 3)), bs));
  if (t.has_failures) {
    for (int l = 0; l < 4; ++l)
      if (t.bad_rs[cell[l]] != 0) return false;
  }
  __m256d w[4], wr[4], ws[4];
  lagrange4_lanes(tr, w);
  transpose4(w, wr);
  lagrange4_lanes(ts, w);
  transpose4(w, ws);
  for (int l = 0; l < 4; ++l) {
    p[l].row = row[l];
    p[l].cell = cell[l];
    _mm256_storeu_pd(p[l].weight_r, wr[l]);
    _mm256_storeu_pd(p[l].weight_s, ws[l]);
    x[l] = contract_rs(t.rupture.data() + row[l], static_cast<std::size_t>(t.m_s), p[l].weight_r,
                       p[l].weight_s);
  }
  return true;
}
#endif

#if TABLES_KERNELS_AVX512
/// axis_coordinate4() on 8 lanes (zmm; int32 stencil starts in a ymm).
TABLES_HOT bool axis_coordinate8(const detail::AxisMap& m, __m512d v, __m256i& base,
                                 __m512d& t) noexcept {
  __m512d mv = v;
  if (m.log) {
    const __m512d arg = _mm512_add_pd(v, _mm512_set1_pd(m.offset));
    if (fast_math::log_domain_avx512(arg) != 0xFF) return false;
    mv = fast_math::log8_core_avx512(arg);
  }
  const __m512d u = _mm512_mul_pd(_mm512_sub_pd(mv, _mm512_set1_pd(m.x0)), _mm512_set1_pd(m.inv_h));
  base = _mm256_min_epi32(
      _mm256_max_epi32(_mm256_sub_epi32(_mm512_cvttpd_epi32(u), _mm256_set1_epi32(1)),
                       _mm256_setzero_si256()),
      _mm256_set1_epi32(m.last_base));
  const __m512d zero = _mm512_setzero_pd(), lastd = _mm512_set1_pd(m.last_base);
  __m512d fb = _mm512_sub_pd(_mm512_roundscale_pd(u, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC),
                             _mm512_set1_pd(1.0));
  fb = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(fb, zero, _CMP_LT_OQ), fb, zero);
  fb = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(fb, lastd, _CMP_GT_OQ), fb, lastd);
  t = _mm512_sub_pd(u, fb);
  return true;
}

/// contract_rs's row stage for points a (low half) and b (high half): rows i of both
/// stencils side by side, times each point's wr_i (broadcast in its half of `wr`).
TABLES_HOT __m512d contract_rs_rows2(const double* qa, const double* qb, std::size_t m_s,
                                     __m512d wr) noexcept {
  auto rows = [&](std::size_t i) {
    return _mm512_insertf64x4(_mm512_castpd256_pd512(_mm256_loadu_pd(qa + i * m_s)),
                              _mm256_loadu_pd(qb + i * m_s), 1);
  };
  return fused_pair_sum(_mm512_permutex_pd(wr, 0x00), rows(0), _mm512_permutex_pd(wr, 0x55),
                        rows(1), _mm512_permutex_pd(wr, 0xAA), rows(2),
                        _mm512_permutex_pd(wr, 0xFF), rows(3));
}

/// prepare_rs4() of 8 points in zmm lanes, the same operations per lane (so the same bits):
/// the logs, stencils and weights, and the d_rupt contraction too (contract_rs's, with each
/// stage in lanes), so that x[0..7] is one store that the exps load.
TABLES_HOT bool prepare_rs8(const detail::LookupData& t, const double* r, const double* s,
                            PairPoint* p, double* x) noexcept {
  const __m512d rv = _mm512_loadu_pd(r), sv = _mm512_loadu_pd(s);
  __mmask8 in_range = _mm512_cmp_pd_mask(rv, _mm512_set1_pd(t.map_r.lo), _CMP_GE_OQ);
  in_range = _mm512_mask_cmp_pd_mask(in_range, rv, _mm512_set1_pd(t.map_r.hi), _CMP_LE_OQ);
  in_range = _mm512_mask_cmp_pd_mask(in_range, sv, _mm512_set1_pd(t.map_s.lo), _CMP_GE_OQ);
  in_range = _mm512_mask_cmp_pd_mask(in_range, sv, _mm512_set1_pd(t.map_s.hi), _CMP_LE_OQ);
  if (in_range != 0xFF) return false;
  __m256i base_r, base_s;
  __m512d tr, ts;
  if (!axis_coordinate8(t.map_r, rv, base_r, tr) || !axis_coordinate8(t.map_s, sv, base_s, ts))
    return false;
  const __m256i zero = _mm256_setzero_si256();
  const __m256i br = _mm256_min_epi32(
      _mm256_max_epi32(_mm256_sub_epi32(base_r, _mm256_set1_epi32(t.map_r.first)), zero),
      _mm256_set1_epi32(t.map_r.local_last));
  const __m256i bs = _mm256_min_epi32(
      _mm256_max_epi32(_mm256_sub_epi32(base_s, _mm256_set1_epi32(t.map_s.first)), zero),
      _mm256_set1_epi32(t.map_s.local_last));
  alignas(32) std::uint32_t row[8], cell[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(row),
                     _mm256_add_epi32(_mm256_mullo_epi32(br, _mm256_set1_epi32(t.m_s)), bs));
  _mm256_store_si256(reinterpret_cast<__m256i*>(cell),
                     _mm256_add_epi32(_mm256_mullo_epi32(br, _mm256_set1_epi32(t.m_s - 3)), bs));
  if (t.has_failures) {
    for (int l = 0; l < 8; ++l)
      if (t.bad_rs[cell[l]] != 0) return false;
  }
  // Lanes = points (w*_lanes), and each point's 4 weights (points l and l + 4 in w*[l]).
  __m512d wr_lanes[4], ws_lanes[4], wr[4], ws[4];
  lagrange4_lanes(tr, wr_lanes);
  transpose4_halves(wr_lanes, wr);
  lagrange4_lanes(ts, ws_lanes);
  transpose4_halves(ws_lanes, ws);
  // h[l] = points l and l + 4's Σ_i wr_i q[i m_s + j] (lanes j), then lanes = points again.
  const double* q = t.rupture.data();
  const auto m_s = static_cast<std::size_t>(t.m_s);
  __m512d h[4];
  for (int l = 0; l < 4; ++l) {
    p[l].row = row[l];
    p[l].cell = cell[l];
    p[l + 4].row = row[l + 4];
    p[l + 4].cell = cell[l + 4];
    _mm256_storeu_pd(p[l].weight_r, _mm512_castpd512_pd256(wr[l]));
    _mm256_storeu_pd(p[l + 4].weight_r, _mm512_extractf64x4_pd(wr[l], 1));
    _mm256_storeu_pd(p[l].weight_s, _mm512_castpd512_pd256(ws[l]));
    _mm256_storeu_pd(p[l + 4].weight_s, _mm512_extractf64x4_pd(ws[l], 1));
    h[l] = contract_rs_rows2(q + row[l], q + row[l + 4], m_s, wr[l]);
  }
  __m512d hj[4];
  transpose4_halves(h, hj);
  // fused_dot4(ws, h) of every point.
  _mm512_storeu_pd(x, fused_pair_sum(ws_lanes[0], hj[0], ws_lanes[1], hj[1], ws_lanes[2], hj[2],
                                     ws_lanes[3], hj[3]));
  return true;
}
#endif

/// The rest of the (r, s) half, from the interpolated d_rupt.
TABLES_HOT void prepare_finish(const detail::LookupData& t, double r, double d_rupt,
                               PairPoint& p) noexcept {
  p.rupture_gap = d_rupt;
  p.span = gap_span(d_rupt, t.gap_min, t.overlap_factor);
  // (n_w - 1)² / span with span = b / a (gap_span: a = g + k d_rupt,
  // b = d_rupt a + g k d_rupt; a = 1 and b = span without overlap_factor):
  // one division, not two in a row.
  const double kd = t.overlap_factor * d_rupt;
  const double g_depth = -t.gap_min;
  const bool smooth = t.overlap_factor > 0.0 && kd > 0.0;
  const double a = smooth ? g_depth + kd : 1.0;
  const double b = smooth ? d_rupt * a + g_depth * kd : d_rupt + g_depth;
  p.gap_scale = (t.inv_h_w * t.inv_h_w * a) / b;
  p.ratio = r;
  p.status = LookupStatus::kOk;
}

/// The (r, s) half of a lookup.
TABLES_HOT void prepare(const detail::LookupData& t, double r, double s, PairPoint& p) noexcept {
  double x;
  if (!prepare_rs(t, r, s, p, x)) return;
  prepare_finish(t, r, t.rupture_log ? fast_math::exp<kFma>(x) : x, p);
}

// The w half of a stencil.
struct GapStencil {
  int base;
  double weight[4];
};

/// The w stencil start of q = u² (u the w-node coordinate) from the w_base table (not empty).
TABLES_HOT int w_stencil_base(const detail::LookupData& t, double q) noexcept {
  const auto qi = static_cast<std::int64_t>(q);
  const auto last = static_cast<std::int64_t>(t.w_base.size()) - 1;
  return t.w_base[static_cast<std::size_t>(qi < last ? qi : last)];
}

#if TABLES_KERNELS_AVX2
/// locate_gap() of 4 lanes (lane = pair) when all four gaps are inside their columns (not
/// beyond rupture, not below the deepest gap, not NaN) and w_base exists: the same operations
/// per lane. Gives the stencil starts and the Lagrange coordinates u - base, or returns false
/// having decided nothing.
TABLES_HOT bool locate_gap4(const detail::LookupData& t, __m256d rupture_gap, __m256d span,
                            __m256d gap_scale, const double* d, int* base, __m256d& tv) noexcept {
  const __m256d dv = _mm256_loadu_pd(d);
  const __m256d num = _mm256_sub_pd(rupture_gap, dv);
  const __m256d inside = _mm256_and_pd(_mm256_cmp_pd(dv, rupture_gap, _CMP_LE_OQ),
                                       _mm256_cmp_pd(num, span, _CMP_LE_OQ));
  if (_mm256_movemask_pd(inside) != 0xF) return false;
  const __m256d q =
      _mm256_blendv_pd(_mm256_mul_pd(num, gap_scale), _mm256_set1_pd(t.inv_h_w * t.inv_h_w),
                       _mm256_cmp_pd(num, span, _CMP_EQ_OQ));
  alignas(32) double qa[4];
  _mm256_store_pd(qa, q);
  for (int l = 0; l < 4; ++l) base[l] = w_stencil_base(t, qa[l]);
  tv = _mm256_sub_pd(_mm256_sqrt_pd(q), _mm256_setr_pd(base[0], base[1], base[2], base[3]));
  return true;
}
#endif

/// The w stencil of gap d given the pair's rupture gap, span and gap scale
/// (PairPoint's, or a GapCell's copies); no failed-node check.
TABLES_HOT LookupStatus locate_gap(const detail::LookupData& t, double rupture_gap, double span,
                                   double gap_scale, double d, GapStencil& g) noexcept {
  if (d > rupture_gap) return LookupStatus::kNoBridge;
  const double num = rupture_gap - d;
  if (!(num <= span)) return LookupStatus::kGapBelowRange;  // NaN too
  // The gap is mapped with the interpolated d_rupt: w = 0 exactly at the
  // interpolated rupture surface, and the deepest gap is exactly the last node
  // (u = sqrt(num gap_scale) would be an ulp off there).
  // q = u², in [0, (n_w - 1)²] up to rounding; exactly (n_w - 1)² at the
  // deepest gap, so that it is exactly the last node (a select without a branch).
  const std::uint64_t deepest = 0 - static_cast<std::uint64_t>(num == span);
  const double q =
      std::bit_cast<double>((std::bit_cast<std::uint64_t>(num * gap_scale) & ~deepest) |
                            (std::bit_cast<std::uint64_t>(t.inv_h_w * t.inv_h_w) & deepest));
  const double u = std::sqrt(q);
  if (!t.w_base.empty()) {
    // The stencil start from floor(q), while the sqrt runs. It is the one from
    // u except when u rounds up to an integer k with q < k²: then the two
    // stencils meet at node k and both give its value exactly (t = 2 or 1).
    g.base = w_stencil_base(t, q);
    lagrange4(u - g.base, g.weight);
  } else {
    const AxisCoordinate c = stencil_at(u, t.n_w - 4);
    g.base = c.base;
    lagrange4(c.t, g.weight);
  }
  return LookupStatus::kOk;
}

/// True when the (r, s, w) stencil of `pair` starting at w node `base` touches a failed node.
TABLES_HOT bool stencil_failed(const detail::LookupData& t, const PairPoint& pair,
                               int base) noexcept {
  return t.has_failures &&
         t.bad_rsw[static_cast<std::size_t>(pair.cell) * static_cast<std::size_t>(t.n_w - 3) +
                   static_cast<std::size_t>(base)] != 0;
}

TABLES_HOT LookupStatus locate_gap(const detail::LookupData& t, const PairPoint& pair, double d,
                                   GapStencil& g) noexcept {
  const LookupStatus status = locate_gap(t, pair.rupture_gap, pair.span, pair.gap_scale, d, g);
  if (status != LookupStatus::kOk) return status;
  return stencil_failed(t, pair, g.base) ? LookupStatus::kFailedNode : LookupStatus::kOk;
}

/// v = ±exp(x): the sign as a bit flip (exactly the product by ±1).
TABLES_HOT double signed_exp(double x, std::uint64_t sign) noexcept {
  return std::bit_cast<double>(std::bit_cast<std::uint64_t>(fast_math::exp<kFma>(x)) ^ sign);
}

/// force_at() up to the interpolated (mapped) force `x` (0 unless kOk).
TABLES_HOT LookupStatus force_argument(const detail::LookupData& t, const PairPoint& pair, double d,
                                       double& x) noexcept {
  x = 0.0;
  if (t.force_slot < 0) return LookupStatus::kFieldNotStored;
  if (pair.status != LookupStatus::kOk) return pair.status;
  GapStencil g;
  const LookupStatus status = locate_gap(t, pair, d, g);
  if (status != LookupStatus::kOk) return status;
  const auto n_w = static_cast<std::size_t>(t.n_w);
  const double* p =
      t.force.data() + static_cast<std::size_t>(pair.row) * n_w + static_cast<std::size_t>(g.base);
  x = contract_single(p, static_cast<std::size_t>(t.m_s) * n_w, n_w, pair.weight_r, pair.weight_s,
                      g.weight);
  return LookupStatus::kOk;
}

TABLES_HOT LookupStatus force_at(const detail::LookupData& t, const PairPoint& pair, double d,
                                 double& force) noexcept {
  double x;
  const LookupStatus status = force_argument(t, pair, d, x);
  force = status != LookupStatus::kOk ? 0.0 : t.force_log != 0 ? signed_exp(x, t.force_sign) : x;
  return status;
}

/// force[l] = ±exp(x[l]) (or x[l] for linear forces) where status[l] is kOk,
/// else 0, for l < m <= kBlock; the exps in SIMD lanes (x padded with 0).
template <int kBlock>
TABLES_HOT void forces_from_arguments(const detail::LookupData& t, int m, double* x,
                                      const LookupStatus* status, double* force) noexcept {
  if (t.force_log == 0) {
    for (int l = 0; l < m; ++l) force[l] = status[l] == LookupStatus::kOk ? x[l] : 0.0;
    return;
  }
  alignas(64) double e[kBlock];
  for (int l = m; l < kBlock; ++l) x[l] = 0.0;
  exp_lanes(x, e, kBlock);
  for (int l = 0; l < m; ++l)
    force[l] = status[l] == LookupStatus::kOk
                   ? std::bit_cast<double>(std::bit_cast<std::uint64_t>(e[l]) ^ t.force_sign)
                   : 0.0;
}

#if TABLES_KERNELS_AVX2
/// What prepare_finish() stores, for n points whose spans and gap scales were computed in lanes.
TABLES_HOT void finish_pairs(const double* r, const double* d_rupt, const double* span,
                             const double* scale, int n, PairPoint* p) noexcept {
  for (int l = 0; l < n; ++l) {
    p[l].rupture_gap = d_rupt[l];
    p[l].span = span[l];
    p[l].gap_scale = scale[l];
    p[l].ratio = r[l];
    p[l].status = LookupStatus::kOk;
  }
}

/// prepare_finish() of 4 points in lanes (the same operations per lane, the
/// divisions of both branches, then the lane's branch).
TABLES_HOT void prepare_finish4(const detail::LookupData& t, const double* r, const double* d_rupt,
                                PairPoint* p) noexcept {
  const __m256d dr = _mm256_loadu_pd(d_rupt);
  const __m256d g = _mm256_set1_pd(-t.gap_min);
  const __m256d kd = _mm256_mul_pd(_mm256_set1_pd(t.overlap_factor), dr);
  // gap_span and the smooth branch: overlap_factor > 0 and kd > 0 (NaN: not smooth).
  const __m256d smooth = t.overlap_factor > 0.0 ? _mm256_cmp_pd(kd, _mm256_setzero_pd(), _CMP_GT_OQ)
                                                : _mm256_setzero_pd();
  const __m256d g_kd = _mm256_add_pd(g, kd);
  const __m256d plain = _mm256_add_pd(dr, g);
  const __m256d span =
      _mm256_blendv_pd(plain, _mm256_add_pd(dr, _mm256_div_pd(_mm256_mul_pd(g, kd), g_kd)), smooth);
  const __m256d a = _mm256_blendv_pd(_mm256_set1_pd(1.0), g_kd, smooth);
  const __m256d b =
      _mm256_blendv_pd(plain, _mm256_add_pd(_mm256_mul_pd(dr, a), _mm256_mul_pd(g, kd)), smooth);
  const __m256d scale = _mm256_div_pd(_mm256_mul_pd(_mm256_set1_pd(t.inv_h_w * t.inv_h_w), a), b);
  alignas(32) double span_l[4], scale_l[4];
  _mm256_store_pd(span_l, span);
  _mm256_store_pd(scale_l, scale);
  finish_pairs(r, d_rupt, span_l, scale_l, 4, p);
}

/// force_argument() of 4 prepared points when all four are the common case (a
/// gap inside the table, no failed node in the stencil, a w_base table): the
/// gap halves in lanes, the same operations per lane, then each lane's
/// contraction. Writes x[0..3] and returns true, or returns false having
/// written nothing.
TABLES_HOT bool force_argument4(const detail::LookupData& t, const PairPoint* p, const double* d,
                                double* x) noexcept {
  if (t.force_slot < 0 || t.w_base.empty()) return false;
  const __m256d rg =
      _mm256_setr_pd(p[0].rupture_gap, p[1].rupture_gap, p[2].rupture_gap, p[3].rupture_gap);
  const __m256d span = _mm256_setr_pd(p[0].span, p[1].span, p[2].span, p[3].span);
  const __m256d gs = _mm256_setr_pd(p[0].gap_scale, p[1].gap_scale, p[2].gap_scale, p[3].gap_scale);
  int base[4];
  __m256d tv;
  if (!locate_gap4(t, rg, span, gs, d, base, tv)) return false;
  for (int l = 0; l < 4; ++l)
    if (stencil_failed(t, p[l], base[l])) return false;
  __m256d w[4], ww[4];
  lagrange4_lanes(tv, w);
  transpose4(w, ww);
  const auto n_w = static_cast<std::size_t>(t.n_w);
  for (int l = 0; l < 4; ++l) {
    alignas(32) double gw[4];
    _mm256_store_pd(gw, ww[l]);
    const double* node = t.force.data() + static_cast<std::size_t>(p[l].row) * n_w +
                         static_cast<std::size_t>(base[l]);
    x[l] = contract_single(node, static_cast<std::size_t>(t.m_s) * n_w, n_w, p[l].weight_r,
                           p[l].weight_s, gw);
  }
  return true;
}
#endif

#if TABLES_KERNELS_AVX512
/// prepare_finish4()'s spans and gap scales of 8 points in zmm lanes, from their d_rupt.
TABLES_HOT void gap_spans8(const detail::LookupData& t, __m512d dr, __m512d& span,
                           __m512d& scale) noexcept {
  const __m512d g = _mm512_set1_pd(-t.gap_min);
  const __m512d kd = _mm512_mul_pd(_mm512_set1_pd(t.overlap_factor), dr);
  const __mmask8 smooth =
      t.overlap_factor > 0.0 ? _mm512_cmp_pd_mask(kd, _mm512_setzero_pd(), _CMP_GT_OQ) : 0;
  const __m512d g_kd = _mm512_add_pd(g, kd);
  const __m512d plain = _mm512_add_pd(dr, g);
  span = _mm512_mask_blend_pd(smooth, plain,
                              _mm512_add_pd(dr, _mm512_div_pd(_mm512_mul_pd(g, kd), g_kd)));
  const __m512d a = _mm512_mask_blend_pd(smooth, _mm512_set1_pd(1.0), g_kd);
  const __m512d b = _mm512_mask_blend_pd(smooth, plain,
                                         _mm512_add_pd(_mm512_mul_pd(dr, a), _mm512_mul_pd(g, kd)));
  scale = _mm512_div_pd(_mm512_mul_pd(_mm512_set1_pd(t.inv_h_w * t.inv_h_w), a), b);
}

/// finish_pairs() from gap_spans8's lanes (for the gap halves that fall back).
TABLES_HOT void finish_pairs8(const double* r, const double* d_rupt, __m512d span, __m512d scale,
                              PairPoint* p) noexcept {
  alignas(64) double span_l[8], scale_l[8];
  _mm512_store_pd(span_l, span);
  _mm512_store_pd(scale_l, scale);
  finish_pairs(r, d_rupt, span_l, scale_l, 8, p);
}

/// locate_gap4() on 8 lanes (zmm).
TABLES_HOT bool locate_gap8(const detail::LookupData& t, __m512d rupture_gap, __m512d span,
                            __m512d gap_scale, const double* d, int* base, __m512d& tv) noexcept {
  const __m512d dv = _mm512_loadu_pd(d);
  const __m512d num = _mm512_sub_pd(rupture_gap, dv);
  __mmask8 inside = _mm512_cmp_pd_mask(dv, rupture_gap, _CMP_LE_OQ);
  inside = _mm512_mask_cmp_pd_mask(inside, num, span, _CMP_LE_OQ);
  if (inside != 0xFF) return false;
  const __m512d q =
      _mm512_mask_blend_pd(_mm512_cmp_pd_mask(num, span, _CMP_EQ_OQ), _mm512_mul_pd(num, gap_scale),
                           _mm512_set1_pd(t.inv_h_w * t.inv_h_w));
  alignas(64) double qa[8];
  _mm512_store_pd(qa, q);
  for (int l = 0; l < 8; ++l) base[l] = w_stencil_base(t, qa[l]);
  tv = _mm512_sub_pd(_mm512_sqrt_pd(q),
                     _mm512_cvtepi32_pd(_mm256_setr_epi32(base[0], base[1], base[2], base[3],
                                                          base[4], base[5], base[6], base[7])));
  return true;
}

/// force_argument4() of 8 points whose spans and gap scales are in lanes: the gap halves in
/// lanes, each point's column (contract_column4), then the columns' combination in lanes
/// (fused_dot4's operations), so that x[0..7] is one store that the exps load.
TABLES_HOT bool force_argument8(const detail::LookupData& t, const PairPoint* p, __m512d rg,
                                __m512d span, __m512d gs, const double* d, double* x) noexcept {
  if (t.force_slot < 0 || t.w_base.empty()) return false;
  int base[8];
  __m512d tv;
  if (!locate_gap8(t, rg, span, gs, d, base, tv)) return false;
  for (int l = 0; l < 8; ++l)
    if (stencil_failed(t, p[l], base[l])) return false;
  __m512d ww[4];
  lagrange4_lanes(tv, ww);
  const auto n_w = static_cast<std::size_t>(t.n_w);
  const auto stride_r = static_cast<std::size_t>(t.m_s) * n_w;
  auto column = [&](int l) {
    const double* node = t.force.data() + static_cast<std::size_t>(p[l].row) * n_w +
                         static_cast<std::size_t>(base[l]);
    return contract_column4(node, stride_r, n_w, p[l].weight_r, p[l].weight_s);
  };
  // Columns of points l and l + 4 side by side, then lanes = points.
  __m512d h[4], hk[4];
  for (int l = 0; l < 4; ++l)
    h[l] = _mm512_insertf64x4(_mm512_castpd256_pd512(column(l)), column(l + 4), 1);
  transpose4_halves(h, hk);
  _mm512_storeu_pd(x, fused_pair_sum(ww[0], hk[0], ww[1], hk[1], ww[2], hk[2], ww[3], hk[3]));
  return true;
}
#endif

#if TABLES_KERNELS_AVX512
constexpr int kPointBlock = 16;  // two groups of 8 in zmm lanes: more independent work per stage
#else
constexpr int kPointBlock = 8;
#endif

/// The first stage of the batched point lookups: the (r, s) halves of m <= kPointBlock points
/// up to their mapped d_rupt x and its exp e (x = 0 where unusable), by 8 in zmm lanes
/// (AVX-512, whole groups: wide[b]), else by 4 in lanes (AVX2); a group with an uncommon point
/// goes one by one. usable[l]: point l's (r, s) half succeeded; else pair[l] is failed.
TABLES_HOT void rs_halves(const detail::LookupData& t, int m, const double* r, const double* s,
                          PairPoint* pair, bool* usable, [[maybe_unused]] bool* wide, double* x,
                          double* e) noexcept {
  auto rs_half = [&](int l) {
    x[l] = 0.0;
    usable[l] = l < m && prepare_rs(t, r[l], s[l], pair[l], x[l]);
  };
  int l = 0;
#if TABLES_KERNELS_AVX512
  for (int b = 0; b < kPointBlock / 8; ++b) {
    wide[b] = 8 * b + 8 <= m && prepare_rs8(t, r + 8 * b, s + 8 * b, pair + 8 * b, x + 8 * b);
    for (int j = 8 * b; j < 8 * b + 8; ++j) usable[j] = wide[b];
  }
#endif
#if TABLES_KERNELS_AVX2
  for (; l + 4 <= m; l += 4) {
    if (wide[l / 8]) continue;
    if (prepare_rs4(t, r + l, s + l, pair + l, x + l)) {
      for (int j = l; j < l + 4; ++j) usable[j] = true;
    } else {
      for (int j = l; j < l + 4; ++j) rs_half(j);
    }
  }
#endif
  for (; l < kPointBlock; ++l) rs_half(l);
  if (t.rupture_log) {
    exp_lanes(x, e, kPointBlock);
  } else {
    for (int j = 0; j < kPointBlock; ++j) e[j] = x[j];
  }
}

/// force(r, s, d) for n points, stage by stage over blocks of kPointBlock (rs_halves, the gap
/// halves, the force exps in lanes): the stages of independent lookups overlap in the core
/// where one lookup is a chain of dependent steps. Same bits as n single lookups.
TABLES_HOT void force_rsd_batch(const detail::LookupData& t, int n, const double* r,
                                const double* s, const double* d, double* force,
                                LookupStatus* status) noexcept {
  constexpr int kBlock = kPointBlock;
  PairPoint pair[kBlock];
  bool usable[kBlock];
  bool wide[kBlock / 8] = {};  // the groups of 8 done in zmm lanes (AVX-512 only)
  alignas(64) double x[kBlock];
  alignas(64) double e[kBlock];
  for (int k0 = 0; k0 < n; k0 += kBlock) {
    const int m = n - k0 < kBlock ? n - k0 : kBlock;
    rs_halves(t, m, r + k0, s + k0, pair, usable, wide, x, e);
    // One point's gap half, once d_rupt's exp is known.
    auto gap_half = [&](int l) {
      if (usable[l]) prepare_finish(t, r[k0 + l], e[l], pair[l]);
      status[k0 + l] = force_argument(t, pair[l], d[k0 + l], x[l]);
    };
    int l = 0;
#if TABLES_KERNELS_AVX2
    // The gap halves of 4 points finished in lanes: in lanes too, else one by one.
    auto finished_gap_halves4 = [&](int g) {
      if (force_argument4(t, pair + g, d + k0 + g, x + g)) {
        for (int j = g; j < g + 4; ++j) status[k0 + j] = LookupStatus::kOk;
        return;
      }
      for (int j = g; j < g + 4; ++j) status[k0 + j] = force_argument(t, pair[j], d[k0 + j], x[j]);
    };
#endif
#if TABLES_KERNELS_AVX512
    // A group of 8 whose (r, s) halves were in zmm lanes: its gap halves too, else by 4.
    for (int b = 0; b < kBlock / 8; ++b) {
      if (!wide[b]) continue;
      const int o = 8 * b;
      const __m512d rg = _mm512_load_pd(e + o);
      __m512d span, scale;
      gap_spans8(t, rg, span, scale);
      if (force_argument8(t, pair + o, rg, span, scale, d + k0 + o, x + o)) {
        for (int j = o; j < o + 8; ++j) status[k0 + j] = LookupStatus::kOk;
      } else {
        finish_pairs8(r + k0 + o, e + o, span, scale, pair + o);
        finished_gap_halves4(o);
        finished_gap_halves4(o + 4);
      }
    }
#endif
#if TABLES_KERNELS_AVX2
    for (; l + 4 <= m; l += 4) {
      if (wide[l / 8]) continue;
      if (usable[l] && usable[l + 1] && usable[l + 2] && usable[l + 3]) {
        prepare_finish4(t, r + k0 + l, e + l, pair + l);
        finished_gap_halves4(l);
      } else {
        for (int j = l; j < l + 4; ++j) gap_half(j);
      }
    }
#endif
    for (; l < m; ++l) gap_half(l);
    forces_from_arguments<kBlock>(t, m, x, status + k0, force + k0);
  }
}

// --- GapCells: the force on the gap's unit u-interval as a polynomial (see GapCell). ---

/// Σ_i c[i] τ^i by Horner's rule: 4 FMAs (with FMA; else a product and a sum each), the same
/// operations as the lane forms below.
TABLES_HOT double cell_polynomial(const double* c, double tau) noexcept {
  if constexpr (kFma) {
    return std::fma(std::fma(std::fma(std::fma(c[4], tau, c[3]), tau, c[2]), tau, c[1]), tau, c[0]);
  } else {
    return (((c[4] * tau + c[3]) * tau + c[2]) * tau + c[1]) * tau + c[0];
  }
}

/// Fills cell.coef and cell.interval for interval k of `pair` (its stencil checked ok): the
/// (r, s) contraction at the 4 w nodes of the stencil the interpolant uses on [k, k + 1), the
/// interpolant there at the 5 Chebyshev nodes (lagrange4, combine_column and the exp of
/// force_at: force(pair, d)'s operations at those u), then kFitMatrix. Depends on (pair, k)
/// alone and runs as scalar code (the AVX2 forms of the contraction and the weights in both
/// AVX2 and AVX-512 kernels), so a refit gives the same bits on every path.
[[gnu::noinline]] void fit_interval(const detail::LookupData& t, const PairPoint& pair, int k,
                                    GapCell& cell) noexcept {
  const int base = std::clamp(k - 1, 0, t.n_w - 4);
  const auto n_w = static_cast<std::size_t>(t.n_w);
  alignas(32) double column[4];
  contract_column(
      t.force.data() + static_cast<std::size_t>(pair.row) * n_w + static_cast<std::size_t>(base),
      static_cast<std::size_t>(t.m_s) * n_w, n_w, pair.weight_r, pair.weight_s, column);
  const double offset = k - base;  // 0, 1 or 2: offset + kFitNode[j] is exact
  alignas(64) double x[8] = {};    // padded to the exp lanes
  for (int j = 0; j < kFitNodes; ++j) {
    alignas(32) double w[4];
    lagrange4(offset + kFitNode[j], w);
    x[j] = combine_column(w, column);
  }
  double f[kFitNodes];
  if (t.force_log != 0) {
    alignas(64) double e[8];
    exp_lanes(x, e, 8);
    for (int j = 0; j < kFitNodes; ++j)
      f[j] = std::bit_cast<double>(std::bit_cast<std::uint64_t>(e[j]) ^ t.force_sign);
  } else {
    for (int j = 0; j < kFitNodes; ++j) f[j] = x[j];
  }
  // coef = kFitMatrix · f, as kFitMatrix · (f - f_2) + f_2 e_0 (the same in exact arithmetic:
  // row 0 is e_2, the others sum to 0): the differences are small and exact where close.
  const double mid = f[2];
  double diff[kFitNodes];
  for (int j = 0; j < kFitNodes; ++j) diff[j] = f[j] - mid;
  for (int i = 0; i < kFitNodes; ++i) {
    double c = kFitMatrix[i][0] * diff[0];
    for (int j = 1; j < kFitNodes; ++j) c = c + kFitMatrix[i][j] * diff[j];
    cell.coef[i] = c;
  }
  cell.coef[0] = cell.coef[0] + mid;
  cell.interval = k;
}

/// cell_force() when its fast test fails: an empty cell, a gap outside the cell's interval,
/// near the deepest node, beyond rupture or NaN. The statuses of force_at(pair, d) (locate_gap
/// with the pair's span), then the interval k = floor(u) (the last one for u >= n_w - 1),
/// refitted if it is not the cell's, and its polynomial at u.
[[gnu::noinline]] LookupStatus cell_force_slow(const detail::LookupData& t, const PairPoint& pair,
                                               GapCell& cell, double d, double& force) noexcept {
  force = 0.0;
  if (cell.interval < 0) {
    if (t.force_slot < 0) return LookupStatus::kFieldNotStored;
    if (pair.status != LookupStatus::kOk) return pair.status;
    cell.rupture_gap = pair.rupture_gap;
    cell.gap_scale = pair.gap_scale;
  }
  if (d > cell.rupture_gap) return LookupStatus::kNoBridge;
  const double num = cell.rupture_gap - d;
  if (!(num <= pair.span)) return LookupStatus::kGapBelowRange;  // NaN too
  // u as locate_gap() has it: exactly the last node at the deepest gap.
  const double q = num == pair.span ? t.inv_h_w * t.inv_h_w : num * cell.gap_scale;
  const double u = std::sqrt(q);
  const int k = std::min(static_cast<int>(u), t.n_w - 2);  // u >= 0: truncation is floor
  if (k != cell.interval) {
    if (stencil_failed(t, pair, std::clamp(k - 1, 0, t.n_w - 4))) return LookupStatus::kFailedNode;
    fit_interval(t, pair, k, cell);
  }
  force = cell_polynomial(cell.coef, u - (static_cast<double>(k) + 0.5));
  return LookupStatus::kOk;
}

/// force(pair, cell, d). The fast path needs the cell alone: d <= rupture_gap and
/// interval <= u < min(interval + 1, cell_u_max). Then floor(u) is the interval (so
/// cell_force_slow would pick it too), and the gap is inside the table (below cell_u_max,
/// num <= span however the gap scale rounded; an empty cell, interval -1, never passes, since
/// u >= 0 or NaN): the force is the cell's polynomial at u, the slow path's bits.
TABLES_HOT LookupStatus cell_force(const detail::LookupData& t, const PairPoint& pair,
                                   GapCell& cell, double d, double& force) noexcept {
  const double u = std::sqrt((cell.rupture_gap - d) * cell.gap_scale);
  const double lo = static_cast<double>(cell.interval);
  const double hi = lo + 1.0 < t.cell_u_max ? lo + 1.0 : t.cell_u_max;
  if (d <= cell.rupture_gap && u >= lo && u < hi) [[likely]] {
    force = cell_polynomial(cell.coef, u - (lo + 0.5));
    return LookupStatus::kOk;
  }
  return cell_force_slow(t, pair, cell, d, force);
}

TABLES_HOT LookupStatus force_at(const detail::LookupData& t, const PairPoint& pair, GapCell& cell,
                                 double d, double& force) noexcept {
  return cell_force(t, pair, cell, d, force);
}

#if TABLES_KERNELS_AVX2
static_assert(offsetof(GapCell, gap_scale) == 8 && offsetof(GapCell, coef) == 16 &&
                  offsetof(GapCell, interval) == 56,
              "the lane loads read a GapCell as (rupture_gap, gap_scale, coef 0-1), (coef 2-4, "
              "interval)");

/// The interval of 4 cells' last 8 bytes (interval, padding) as doubles.
TABLES_HOT __m256d interval_lanes(__m256d bits) noexcept {
  const __m256i low = _mm256_permutevar8x32_epi32(_mm256_castpd_si256(bits),
                                                  _mm256_setr_epi32(0, 2, 4, 6, 0, 2, 4, 6));
  return _mm256_cvtepi32_pd(_mm256_castsi256_si128(low));
}

/// cell_force's fast path for 4 cells in lanes (lane = cell) when all four pass its test: per
/// lane its operations, so its bits. Writes force[0..3] and returns true, or writes nothing
/// and returns false.
TABLES_HOT bool cell_forces4(const detail::LookupData& t, GapCell* const* cells, const double* d,
                             double* force) noexcept {
  // Each cell as two halves, transposed: m[i] = member i of every cell (0 rupture_gap,
  // 1 gap_scale, 2-6 coef, 7 interval).
  __m256d lo[4], hi[4], m[8];
  for (int l = 0; l < 4; ++l) {
    lo[l] = _mm256_load_pd(&cells[l]->rupture_gap);
    hi[l] = _mm256_load_pd(&cells[l]->coef[2]);
  }
  transpose4(lo, m);
  transpose4(hi, m + 4);
  const __m256d dv = _mm256_loadu_pd(d);
  const __m256d u = _mm256_sqrt_pd(_mm256_mul_pd(_mm256_sub_pd(m[0], dv), m[1]));
  const __m256d k = interval_lanes(m[7]);
  const __m256d u_hi =
      _mm256_min_pd(_mm256_add_pd(k, _mm256_set1_pd(1.0)), _mm256_set1_pd(t.cell_u_max));
  const __m256d ok = _mm256_and_pd(
      _mm256_cmp_pd(dv, m[0], _CMP_LE_OQ),
      _mm256_and_pd(_mm256_cmp_pd(u, k, _CMP_GE_OQ), _mm256_cmp_pd(u, u_hi, _CMP_LT_OQ)));
  if (_mm256_movemask_pd(ok) != 0xF) return false;
  const __m256d tau = _mm256_sub_pd(u, _mm256_add_pd(k, _mm256_set1_pd(0.5)));
  __m256d f = _mm256_fmadd_pd(m[6], tau, m[5]);
  f = _mm256_fmadd_pd(f, tau, m[4]);
  f = _mm256_fmadd_pd(f, tau, m[3]);
  _mm256_storeu_pd(force, _mm256_fmadd_pd(f, tau, m[2]));
  return true;
}
#endif

#if TABLES_KERNELS_AVX512
/// cell_forces4 for 8 cells in zmm lanes: per lane the same operations, so the same bits.
TABLES_HOT bool cell_forces8(const detail::LookupData& t, GapCell* const* cells, const double* d,
                             double* force) noexcept {
  // Halves of cells l and l + 4 side by side, then m[i] = member i of cells 0-7.
  __m512d lo[4], hi[4], m[8];
  for (int l = 0; l < 4; ++l) {
    lo[l] = _mm512_insertf64x4(_mm512_castpd256_pd512(_mm256_load_pd(&cells[l]->rupture_gap)),
                               _mm256_load_pd(&cells[l + 4]->rupture_gap), 1);
    hi[l] = _mm512_insertf64x4(_mm512_castpd256_pd512(_mm256_load_pd(&cells[l]->coef[2])),
                               _mm256_load_pd(&cells[l + 4]->coef[2]), 1);
  }
  transpose4_halves(lo, m);
  transpose4_halves(hi, m + 4);
  const __m512d dv = _mm512_loadu_pd(d);
  const __m512d u = _mm512_sqrt_pd(_mm512_mul_pd(_mm512_sub_pd(m[0], dv), m[1]));
  // The low 32 bits of each lane: the interval.
  const __m512d k = _mm512_cvtepi32_pd(_mm512_cvtepi64_epi32(_mm512_castpd_si512(m[7])));
  const __m512d u_hi =
      _mm512_min_pd(_mm512_add_pd(k, _mm512_set1_pd(1.0)), _mm512_set1_pd(t.cell_u_max));
  __mmask8 ok = _mm512_cmp_pd_mask(dv, m[0], _CMP_LE_OQ);
  ok = _mm512_mask_cmp_pd_mask(ok, u, k, _CMP_GE_OQ);
  ok = _mm512_mask_cmp_pd_mask(ok, u, u_hi, _CMP_LT_OQ);
  if (ok != 0xFF) return false;
  const __m512d tau = _mm512_sub_pd(u, _mm512_add_pd(k, _mm512_set1_pd(0.5)));
  __m512d f = _mm512_fmadd_pd(m[6], tau, m[5]);
  f = _mm512_fmadd_pd(f, tau, m[4]);
  f = _mm512_fmadd_pd(f, tau, m[3]);
  _mm512_storeu_pd(force, _mm512_fmadd_pd(f, tau, m[2]));
  return true;
}
#endif

/// force_at(pair, cell) for n pairs: groups of 8 (AVX-512) or 4 (AVX2) cells that all take the
/// fast path in lanes, the others one by one (a group of 8 that does not goes by 4). Same
/// results as n single lookups.
TABLES_HOT void force_batch(const detail::LookupData& t, int n, const PairPoint* const* pairs,
                            GapCell* const* cells, const double* d, double* force,
                            LookupStatus* status) noexcept {
#if TABLES_KERNELS_AVX2
  int scalar_end = 0;  // lanes below it go one by one (their group of 4 was not common)
#endif
#if TABLES_KERNELS_AVX512
  int narrow_end = 0;  // lanes below it go by 4 (their group of 8 was not common)
#endif
  for (int l = 0; l < n; ++l) {
#if TABLES_KERNELS_AVX512
    if (l >= narrow_end && l + 8 <= n) {
      if (cell_forces8(t, cells + l, d + l, force + l)) {
        for (int j = 0; j < 8; ++j) status[l + j] = LookupStatus::kOk;
        l += 7;
        continue;
      }
      narrow_end = l + 8;
    }
#endif
#if TABLES_KERNELS_AVX2
    if (l >= scalar_end && l + 4 <= n) {
      if (cell_forces4(t, cells + l, d + l, force + l)) {
        for (int j = 0; j < 4; ++j) status[l + j] = LookupStatus::kOk;
        l += 3;
        continue;
      }
      scalar_end = l + 4;
    }
#endif
    status[l] = cell_force(t, *pairs[l], *cells[l], d[l], force[l]);
  }
}

/// The packed fields (packed_count > 0) at the located stencil g of pair into
/// values[0, packed_stride), still mapped
/// (ln|v|, v / v(w = 0)).
TABLES_HOT void evaluate(const detail::LookupData& t, const PairPoint& pair, const GapStencil& g,
                         double* values) noexcept {
  const auto n_w = static_cast<std::size_t>(t.n_w);
  const auto stride = static_cast<std::size_t>(t.packed_stride);
  const double* base = t.packed.empty() ? t.force.data() : t.packed.data();
  const double* p =
      base + (static_cast<std::size_t>(pair.row) * n_w + static_cast<std::size_t>(g.base)) * stride;
  const std::size_t stride_s = n_w * stride;
  const std::size_t stride_r = static_cast<std::size_t>(t.m_s) * stride_s;
  const double* wr = pair.weight_r;
  const double* ws = pair.weight_s;
  // One instantiation per stride, so that each is fully unrolled.
  switch (t.packed_stride) {
    case 1:
      values[0] = contract_single(p, stride_r, stride_s, wr, ws, g.weight);
      break;
#if !TABLES_KERNELS_AVX2
    case 2:
      contract_packed<2>(p, stride_r, stride_s, wr, ws, g.weight, values);
      break;
    case 6:
      contract_packed<6>(p, stride_r, stride_s, wr, ws, g.weight, values);
      break;
    case 10:
      contract_packed<10>(p, stride_r, stride_s, wr, ws, g.weight, values);
      break;
    case 14:
      contract_packed<14>(p, stride_r, stride_s, wr, ws, g.weight, values);
      break;
#endif
    case 4:
      contract_packed<4>(p, stride_r, stride_s, wr, ws, g.weight, values);
      break;
    case 8:
      contract_packed<8>(p, stride_r, stride_s, wr, ws, g.weight, values);
      break;
    case 12:
      contract_packed<12>(p, stride_r, stride_s, wr, ws, g.weight, values);
      break;
    default:
      contract_packed<detail::kMaxPackedStride>(p, stride_r, stride_s, wr, ws, g.weight, values);
      break;
  }
}

/// The located stencil of (pair, d) into g: the pair's status, else locate_gap()'s.
TABLES_HOT LookupStatus locate(const detail::LookupData& t, const PairPoint& pair, double d,
                               GapStencil& g) noexcept {
  return pair.status != LookupStatus::kOk ? pair.status : locate_gap(t, pair, d, g);
}

/// lookup_at() from the contracted values (packed_count > 0 lanes, still mapped) on: the
/// exps and the outputs of `mask`.
TABLES_HOT void store_fields(const detail::LookupData& t, FieldMask held, const PairPoint& pair,
                             double d, FieldMask mask, const double* values,
                             BridgeQuantities& out) noexcept {
  // ln|v| back to ±v, every lane at once: exp of the log lanes (0 elsewhere),
  // the sign as a bit flip, the other lanes as they are. The ln of the column
  // scales of scaled fields, interpolated in (r, s) like d_rupt, ride in the
  // padding lanes when there is room.
  double result[detail::kMaxPackedStride];
  double exps[detail::kMaxPackedStride];
  bool scales_in_lanes = false;
  if (t.packed_stride == 1) {
    result[0] = t.packed_log[0] != 0 ? signed_exp(values[0], t.sign_lanes[0]) : values[0];
  } else {
    double args[detail::kMaxPackedStride];
    log_arguments(values, t.log_lanes, args, t.packed_stride);
    scales_in_lanes = t.scaled_count <= t.packed_stride - t.packed_count;
    if (scales_in_lanes) {
      for (int q = 0; q < t.scaled_count; ++q) {
        args[t.packed_count + q] =
            contract_rs(t.scale.data() + t.packed_scale_offset[t.scaled_slots[q]] + pair.row,
                        static_cast<std::size_t>(t.m_s), pair.weight_r, pair.weight_s);
      }
    }
    exp_lanes(args, exps, t.packed_stride);
    merge_lanes(values, exps, t.log_lanes, t.sign_lanes, result, t.packed_stride);
  }
  for (int q = 0; q < t.scaled_count; ++q) {
    const int k = t.scaled_slots[q];
    const double scale = scales_in_lanes
                             ? exps[t.packed_count + q]
                             : fast_math::exp<kFma>(contract_rs(
                                   t.scale.data() + t.packed_scale_offset[k] + pair.row,
                                   static_cast<std::size_t>(t.m_s), pair.weight_r, pair.weight_s));
    result[k] *= t.packed_scaled[k] * scale;
  }
  if (mask == held) {
    for (int k = 0; k < t.packed_count; ++k) {
      out.*kQuantities[t.packed_fields[k]].member = result[k];
    }
  } else {
    for (int k = 0; k < t.packed_count; ++k) {
      const std::size_t i = t.packed_fields[k];
      if (mask.contains(field_at(i))) out.*kQuantities[i].member = result[k];
    }
  }
  if (t.volume_slot >= 0 && mask.contains(Field::kVolume)) out.volume += lens_volume(pair.ratio, d);
  if (mask.contains(Field::kRuptureGap)) out.rupture_gap = pair.rupture_gap;
}

/// lookup_at() once (pair, d) is located: `status` is locate()'s, g the stencil when kOk.
TABLES_HOT LookupStatus lookup_located(const detail::LookupData& t, FieldMask held,
                                       const PairPoint& pair, double d, const GapStencil& g,
                                       LookupStatus status, FieldMask mask,
                                       BridgeQuantities& out) noexcept {
  if (status != LookupStatus::kOk) {
    zero(mask, out);
    return status;
  }
  if (t.packed_count > 0) {
    double values[detail::kMaxPackedStride];
    evaluate(t, pair, g, values);
    store_fields(t, held, pair, d, mask, values, out);
  } else if (mask.contains(Field::kRuptureGap)) {  // d_rupt alone
    out.rupture_gap = pair.rupture_gap;
  }
  return LookupStatus::kOk;
}

TABLES_HOT LookupStatus lookup_at(const detail::LookupData& t, FieldMask held,
                                  const PairPoint& pair, double d, FieldMask mask,
                                  BridgeQuantities& out) noexcept {
  if (!held.contains(mask)) {
    zero(mask, out);
    return LookupStatus::kFieldNotStored;
  }
  GapStencil g;
  const LookupStatus status = locate(t, pair, d, g);
  return lookup_located(t, held, pair, d, g, status, mask, out);
}

/// The rest of prepare() for rs_halves' points: pair[0, m) as prepare() makes them, bit for
/// bit (the spans and gap scales of whole groups in lanes).
TABLES_HOT void finish_halves(const detail::LookupData& t, int m, const double* r, PairPoint* pair,
                              const bool* usable, [[maybe_unused]] const bool* wide,
                              const double* e) noexcept {
  int l = 0;
#if TABLES_KERNELS_AVX512
  for (int b = 0; b < kPointBlock / 8; ++b) {
    if (!wide[b]) continue;
    __m512d span, scale;
    gap_spans8(t, _mm512_load_pd(e + 8 * b), span, scale);
    finish_pairs8(r + 8 * b, e + 8 * b, span, scale, pair + 8 * b);
  }
#endif
#if TABLES_KERNELS_AVX2
  for (; l + 4 <= m; l += 4) {
    if (wide[l / 8]) continue;
    if (usable[l] && usable[l + 1] && usable[l + 2] && usable[l + 3]) {
      prepare_finish4(t, r + l, e + l, pair + l);
    } else {
      for (int j = l; j < l + 4; ++j)
        if (usable[j]) prepare_finish(t, r[j], e[j], pair[j]);
    }
  }
#endif
  for (; l < m; ++l)
    if (usable[l]) prepare_finish(t, r[l], e[l], pair[l]);
}

/// lookup(r, s, d, mask) for n points, a block of kPointBlock at a time: the (r, s) halves in
/// lanes (rs_halves, finish_halves), the gap halves, then the contractions, independent chains
/// that overlap in the core where single lookups wait on one another's steps. Same bits,
/// statuses and zeroed outputs as n single lookups.
TABLES_HOT void lookup_rsd_batch(const detail::LookupData& t, FieldMask held, int n,
                                 const double* r, const double* s, const double* d, FieldMask mask,
                                 BridgeQuantities* out, LookupStatus* status) noexcept {
  if (!held.contains(mask)) {
    for (int k = 0; k < n; ++k) {
      zero(mask, out[k]);
      status[k] = LookupStatus::kFieldNotStored;
    }
    return;
  }
  PairPoint pair[kPointBlock];
  GapStencil g[kPointBlock];
  bool usable[kPointBlock];
  bool wide[kPointBlock / 8] = {};
  alignas(64) double x[kPointBlock];
  alignas(64) double e[kPointBlock];
  for (int k0 = 0; k0 < n; k0 += kPointBlock) {
    const int m = n - k0 < kPointBlock ? n - k0 : kPointBlock;
    rs_halves(t, m, r + k0, s + k0, pair, usable, wide, x, e);
    finish_halves(t, m, r + k0, pair, usable, wide, e);
    // All gap halves first (their sqrt chains overlap), then the contractions.
    for (int l = 0; l < m; ++l) status[k0 + l] = locate(t, pair[l], d[k0 + l], g[l]);
    for (int l = 0; l < m; ++l)
      lookup_located(t, held, pair[l], d[k0 + l], g[l], status[k0 + l], mask, out[k0 + l]);
  }
}

// --- Entry points: one call per public lookup. ---

[[gnu::noinline]] void prepare_pair(const detail::LookupData& t, double r, double s,
                                    PairPoint& p) noexcept {
  prepare(t, r, s, p);
}

[[gnu::noinline]] LookupStatus force_rsd(const detail::LookupData& t, double r, double s, double d,
                                         double& f) noexcept {
  PairPoint pair;
  prepare(t, r, s, pair);
  return force_at(t, pair, d, f);
}

[[gnu::noinline]] LookupStatus force_pair(const detail::LookupData& t, const PairPoint& pair,
                                          double d, double& f) noexcept {
  return force_at(t, pair, d, f);
}

[[gnu::noinline]] LookupStatus force_cell(const detail::LookupData& t, const PairPoint& pair,
                                          GapCell& cell, double d, double& f) noexcept {
  return force_at(t, pair, cell, d, f);
}

[[gnu::noinline]] void force_cells(const detail::LookupData& t, int n,
                                   const PairPoint* const* pairs, GapCell* const* cells,
                                   const double* d, double* f, LookupStatus* status) noexcept {
  force_batch(t, n, pairs, cells, d, f, status);
}

[[gnu::noinline]] void force_points(const detail::LookupData& t, int n, const double* r,
                                    const double* s, const double* d, double* f,
                                    LookupStatus* status) noexcept {
  force_rsd_batch(t, n, r, s, d, f, status);
}

[[gnu::noinline]] LookupStatus lookup_rsd(const detail::LookupData& t, FieldMask held, double r,
                                          double s, double d, FieldMask mask,
                                          BridgeQuantities& out) noexcept {
  PairPoint pair;
  prepare(t, r, s, pair);
  return lookup_at(t, held, pair, d, mask, out);
}

[[gnu::noinline]] void lookup_points(const detail::LookupData& t, FieldMask held, int n,
                                     const double* r, const double* s, const double* d,
                                     FieldMask mask, BridgeQuantities* out,
                                     LookupStatus* status) noexcept {
  lookup_rsd_batch(t, held, n, r, s, d, mask, out, status);
}

[[gnu::noinline]] LookupStatus lookup_pair(const detail::LookupData& t, FieldMask held,
                                           const PairPoint& pair, double d, FieldMask mask,
                                           BridgeQuantities& out) noexcept {
  return lookup_at(t, held, pair, d, mask, out);
}

/// mapped() and axis_coordinate() for the constructor (this kernel set's log).
double mapped_value(const detail::AxisMap& m, double v) noexcept {
  return mapped(m, v);
}
int stencil_base(const detail::AxisMap& m, double v) noexcept {
  return axis_coordinate(m, v).base;
}
