#pragma once
// The stencil of a lookup, written once on the lane types (interpolator_lanes.hpp): where a
// value sits on an axis, the 4-point Lagrange weights, and the contractions of the 4×4 (r, s)
// and 4×4×4 (r, s, w) stencils. Included by the kernel translation units after their target
// pragma (see interpolator_kernels.hpp); internal linkage, like the lane types.
//
// The contraction of a 4×4×4 stencil, Σ_i wr_i Σ_j ws_j Σ_k ww_k f_ijk, is done as
//   g_k = (ws_0 f_i0k + ws_1 f_i1k) + (ws_2 f_i2k + ws_3 f_i3k),
//   h_k = (wr_0 g_0k + wr_1 g_1k) + (wr_2 g_2k + wr_3 g_3k),
//   out = (ww_0 h_0 + ww_1 h_1) + (ww_2 h_2 + ww_3 h_3),
// pairwise so that the dependency chains are short (a lookup is latency-bound), with the
// second product of each pair fused into its sum on FMA lane types (pair_sum). Every path
// follows exactly this order for each (field, k) lane, whatever the lanes hold (the 4 w nodes
// of one point, 8 fields of a node, 8 points), so the force-only path and the all-fields path
// give bit-identical forces, a batch the bits of single lookups, and a slice the bits of its
// table. The exps (fast_math.hpp) are lane for lane the scalar ones.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <type_traits>

#include "interpolator_data.hpp"
#include "interpolator_lanes.hpp"

namespace tables::kernels {
namespace {

#define TABLES_HOT [[gnu::always_inline]] inline

using detail::AxisMap;
using detail::LookupData;

/// A lane type's 4 consecutive values (one point's 4 stencil nodes) in 4 / kWidth registers.
template <class L>
struct Quad {
  static constexpr int kParts = 4 / L::kWidth;
  typename L::V part[kParts];
};

template <class L>
TABLES_HOT Quad<L> load_quad(const double* p) noexcept {
  Quad<L> q;
  for (int i = 0; i < Quad<L>::kParts; ++i) q.part[i] = L::load(p + i * L::kWidth);
  return q;
}

template <class L>
TABLES_HOT void store_quad(double* p, const Quad<L>& q) noexcept {
  for (int i = 0; i < Quad<L>::kParts; ++i) L::store(p + i * L::kWidth, q.part[i]);
}

template <class L>
TABLES_HOT double quad_lane(const Quad<L>& q, int j) noexcept {
  return L::lane(q.part[j / L::kWidth], j % L::kWidth);
}

/// (w0 x0 + w1 x1) + (w2 x2 + w3 x3) per lane, w1 x1 and w3 x3 fused into the sums with FMA.
template <class L, class V>
TABLES_HOT V pair_sum(V w0, V x0, V w1, V x1, V w2, V x2, V w3, V x3) noexcept {
  return L::add(L::madd(w1, x1, L::mul(w0, x0)), L::madd(w3, x3, L::mul(w2, x2)));
}

/// pair_sum of four quads with scalar weights.
template <class L>
TABLES_HOT Quad<L> pair_sum(const double* w, const Quad<L>* x) noexcept {
  const auto w0 = L::broadcast(w[0]), w1 = L::broadcast(w[1]), w2 = L::broadcast(w[2]),
             w3 = L::broadcast(w[3]);
  Quad<L> out;
  for (int i = 0; i < Quad<L>::kParts; ++i) {
    out.part[i] =
        pair_sum<L>(w0, x[0].part[i], w1, x[1].part[i], w2, x[2].part[i], w3, x[3].part[i]);
  }
  return out;
}

/// (w0 h0 + w1 h1) + (w2 h2 + w3 h3) over a quad's 4 values, as pair_sum does per lane: with
/// FMA the scalar fused form, without it the products in lanes, then the sums.
template <class L>
TABLES_HOT double dot4(const double* w, const Quad<L>& h) noexcept {
  if constexpr (L::kFma) {
    const double h0 = quad_lane(h, 0), h1 = quad_lane(h, 1), h2 = quad_lane(h, 2),
                 h3 = quad_lane(h, 3);
    return std::fma(w[1], h1, w[0] * h0) + std::fma(w[3], h3, w[2] * h2);
  } else {
    Quad<L> p;
    for (int i = 0; i < Quad<L>::kParts; ++i)
      p.part[i] = L::mul(L::load(w + i * L::kWidth), h.part[i]);
    return (quad_lane(p, 0) + quad_lane(p, 1)) + (quad_lane(p, 2) + quad_lane(p, 3));
  }
}

// --- Axis coordinates. ---

struct AxisCoordinate {
  double u;  // position in units of the full table's node spacing
  int base;  // full-table index of the stencil's first node
  double t;  // u - base: the Lagrange coordinate in the stencil, in [0, 3]
};

/// The mapped coordinate of an axis value (the fast log of this kernel set).
template <class Set>
TABLES_HOT double mapped(const AxisMap& m, double v) noexcept {
  return m.log ? fast_math::log<Set::kFma>(v + m.offset) : v;
}

/// The stencil [base, base + 3] of a node coordinate u among last + 4 nodes:
/// the cell of u and its neighbours, shifted inwards at the ends.
template <class Set>
TABLES_HOT AxisCoordinate stencil_at(double u, int last) noexcept {
  // u >= 0 up to rounding, so truncation is floor (and -tiny truncates to 0).
  const int base = std::clamp(static_cast<int>(u) - 1, 0, last);
  if constexpr (Set::kFma) {
    // With FMA (so SSE4.1's floor): the same base as a double without the int round trip
    // (u - base comes sooner; the int base feeds the addresses, in parallel).
    double fb = std::floor(u) - 1.0;
    fb = fb < 0.0 ? 0.0 : fb;
    fb = fb > last ? static_cast<double>(last) : fb;
    return {u, base, u - fb};
  } else {
    return {u, base, u - base};
  }
}

/// Shared by the constructor (choosing the held nodes) and every lookup, so
/// that both see the same cell for the same value.
template <class Set>
TABLES_HOT AxisCoordinate axis_coordinate(const AxisMap& m, double v) noexcept {
  return stencil_at<Set>((mapped<Set>(m, v) - m.x0) * m.inv_h, m.last_base);
}

/// axis_coordinate() of kWidth values in lanes: the stencil starts (full-table indices) and
/// the Lagrange coordinates, stencil_at's FMA form per lane; false when a log-mapped value is
/// outside the fast log's domain (then the scalar path decides).
template <class L>
TABLES_HOT bool axis_coordinates(const AxisMap& m, typename L::V v, typename L::Index& base,
                                 typename L::V& t) noexcept {
  using V = typename L::V;
  V mv = v;
  if (m.log) {
    const V arg = L::add(v, L::broadcast(m.offset));
    if (!L::log_domain(arg)) return false;
    mv = L::log_core(arg);
  }
  const V u = L::mul(L::sub(mv, L::broadcast(m.x0)), L::broadcast(m.inv_h));
  base = L::index_clamp(L::index_add(L::truncate(u), -1), 0, m.last_base);
  const V zero = L::broadcast(0.0), last = L::broadcast(m.last_base);
  V fb = L::sub(L::floor(u), L::broadcast(1.0));
  fb = L::select(L::lt(fb, zero), zero, fb);
  fb = L::select(L::gt(fb, last), last, fb);
  t = L::sub(u, fb);
  return true;
}

// --- Weights. ---

/// One 4-point Lagrange weight per lane in lagrange4's FMA form: (t - a)(t - b) (t c + e).
template <class L, class V>
TABLES_HOT V lagrange_weight(V t, V a, V b, V c, V e) noexcept {
  static_assert(L::kFma);
  return L::mul(L::mul(L::sub(t, a), L::sub(t, b)), L::madd(t, c, e));
}

constexpr double kSixth = 1.0 / 6.0;
// Weight j's factors in the FMA form: (t - a_j)(t - b_j)(t c_j + e_j).
constexpr double kWeightA[4] = {1.0, 0.0, 0.0, 0.0};
constexpr double kWeightB[4] = {3.0, 2.0, 1.0, 1.0};
constexpr double kWeightC[4] = {-kSixth, 0.5, -0.5, kSixth};
constexpr double kWeightE[4] = {2.0 * kSixth, -1.5, 1.5, -2.0 * kSixth};

/// 4-point Lagrange weights for nodes at 0, 1, 2, 3 evaluated at t, into w[0, 4):
///   w = (t - {1,0,0,0}) (t - {2,2,1,1}) (t - {3,3,3,2}) {-1/6, 1/2, -1/2, 1/6}.
/// At an integer t one factor is exactly 0 and the others small integers whose
/// products are 0, ±2 or ±6, and 2 · 0.5 = 6 · fl(1/6) = 1 exactly: the weights
/// are exactly 0 or 1 there, so lookups reproduce node values whenever t is
/// exact (e.g. w = 0, the rupture nodes).
///
/// The FMA form (in lanes, lane j = weight j) is one multiply shorter: one factor per lane takes
/// the constant by an FMA, (t - e) c = t c - e c, with e c exact ({2, 3, 3, 2} times {-fl(1/6),
/// 1/2, -1/2, fl(1/6)}: never 3 fl(1/6), which is not a double), so that factor is still exactly 0
/// at its node and the weights exactly 0 or 1 at integers.
template <class L>
TABLES_HOT void lagrange4(double t, double* w) noexcept {
  if constexpr (L::kFma) {
    const auto tv = L::broadcast(t);
    for (int i = 0; i < 4; i += L::kWidth) {
      L::store(w + i, lagrange_weight<L>(tv, L::load(kWeightA + i), L::load(kWeightB + i),
                                         L::load(kWeightC + i), L::load(kWeightE + i)));
    }
  } else {
    const double a = t, b = t - 1.0, c = t - 2.0, e = t - 3.0;
    w[0] = (b * c * e) * -kSixth;
    w[1] = (a * c * e) * 0.5;
    w[2] = (a * b * e) * -0.5;
    w[3] = (a * b * c) * kSixth;
  }
}

/// lagrange4 of kWidth points in lanes (lane = point): w[j] = weight j of every lane.
template <class L>
TABLES_HOT void lagrange4_lanes(typename L::V t, typename L::V* w) noexcept {
  for (int j = 0; j < 4; ++j) {
    w[j] = lagrange_weight<L>(t, L::broadcast(kWeightA[j]), L::broadcast(kWeightB[j]),
                              L::broadcast(kWeightC[j]), L::broadcast(kWeightE[j]));
  }
}

// --- Contractions. ---

/// The row stage of an (r, s) field: Σ_i wr_i q[i m_s + j] in lane j.
template <class L>
TABLES_HOT Quad<L> contract_rows(const double* q, std::size_t m_s, const double* wr) noexcept {
  const Quad<L> rows[4] = {load_quad<L>(q), load_quad<L>(q + m_s), load_quad<L>(q + 2 * m_s),
                           load_quad<L>(q + 3 * m_s)};
  return pair_sum<L>(wr, rows);
}

/// Σ_j ws_j Σ_i wr_i q[i m_s + j]: an (r, s) field (d_rupt, column scales),
/// the 4 values of a row (fixed i) adjacent.
template <class L>
TABLES_HOT double contract_rs(const double* q, std::size_t m_s, const double* wr,
                              const double* ws) noexcept {
  return dot4(ws, contract_rows<L>(q, m_s, wr));
}

/// Force alone, the (r, s) half: h[k] = Σ_i wr_i Σ_j ws_j f_ijk at the 4 gap nodes k of the
/// stencil (adjacent in a row, lanes = k).
template <class L>
TABLES_HOT Quad<L> contract_column(const double* p, std::size_t stride_r, std::size_t stride_s,
                                   const double* wr, const double* ws) noexcept {
  Quad<L> g[4];
  for (std::size_t i = 0; i < 4; ++i) {
    const double* q = p + i * stride_r;
    const Quad<L> x[4] = {load_quad<L>(q), load_quad<L>(q + stride_s),
                          load_quad<L>(q + 2 * stride_s), load_quad<L>(q + 3 * stride_s)};
    g[i] = pair_sum<L>(ws, x);
  }
  return pair_sum<L>(wr, g);
}

/// Force alone: both halves.
template <class L>
TABLES_HOT double contract_single(const double* p, std::size_t stride_r, std::size_t stride_s,
                                  const double* wr, const double* ws, const double* ww) noexcept {
  return dot4(ww, contract_column<L>(p, stride_r, stride_s, wr, ws));
}

/// All fields: `Stride` interleaved fields per node, lanes = fields; fields [first, Stride)
/// by kWidth, the rest (fewer than kWidth) on the lane type's Half.
template <int Stride, class L>
TABLES_HOT void contract_fields(const double* p, std::size_t stride_r, std::size_t stride_s,
                                const double* wr, const double* ws, const double* ww, int first,
                                double* out) noexcept {
  using V = typename L::V;
  const V s0 = L::broadcast(ws[0]), s1 = L::broadcast(ws[1]), s2 = L::broadcast(ws[2]),
          s3 = L::broadcast(ws[3]);
  const V r0 = L::broadcast(wr[0]), r1 = L::broadcast(wr[1]), r2 = L::broadcast(wr[2]),
          r3 = L::broadcast(wr[3]);
  const V w0 = L::broadcast(ww[0]), w1 = L::broadcast(ww[1]), w2 = L::broadcast(ww[2]),
          w3 = L::broadcast(ww[3]);
  int f = first;
  for (; f + L::kWidth <= Stride; f += L::kWidth) {
    V h[4];
    for (int k = 0; k < 4; ++k) {
      V g[4];
      for (std::size_t i = 0; i < 4; ++i) {
        const double* q = p + i * stride_r + static_cast<std::size_t>(k * Stride + f);
        g[i] = pair_sum<L>(s0, L::load(q), s1, L::load(q + stride_s), s2, L::load(q + 2 * stride_s),
                           s3, L::load(q + 3 * stride_s));
      }
      h[k] = pair_sum<L>(r0, g[0], r1, g[1], r2, g[2], r3, g[3]);
    }
    L::store(out + f, pair_sum<L>(w0, h[0], w1, h[1], w2, h[2], w3, h[3]));
  }
  if constexpr (!std::is_void_v<typename L::Half>) {
    if (f < Stride)
      contract_fields<Stride, typename L::Half>(p, stride_r, stride_s, wr, ws, ww, f, out);
  }
}

// --- The mapped values back to values. ---

/// args = values where `log` is all ones, else 0 (n lanes, a multiple of kWidth).
template <class L>
TABLES_HOT void log_arguments(const double* values, const std::uint64_t* log, double* args,
                              int n) noexcept {
  for (int k = 0; k < n; k += L::kWidth) {
    L::store(args + k, L::bit_and(L::load(values + k), L::load_bits(log + k)));
  }
}

/// result = (exps with `sign` flipped) where `log` is all ones, else values.
template <class L>
TABLES_HOT void merge_lanes(const double* values, const double* exps, const std::uint64_t* log,
                            const std::uint64_t* sign, double* result, int n) noexcept {
  for (int k = 0; k < n; k += L::kWidth) {
    const auto m = L::load_bits(log + k);
    const auto e = L::bit_xor(L::load(exps + k), L::load_bits(sign + k));
    L::store(result + k, L::bit_or(L::bit_and(m, e), L::and_not(m, L::load(values + k))));
  }
}

/// v = ±exp(x): the sign as a bit flip (exactly the product by ±1).
template <class Set>
TABLES_HOT double signed_exp(double x, std::uint64_t sign) noexcept {
  return std::bit_cast<double>(std::bit_cast<std::uint64_t>(fast_math::exp<Set::kFma>(x)) ^ sign);
}

}  // namespace
}  // namespace tables::kernels
