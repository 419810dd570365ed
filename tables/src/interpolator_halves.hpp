#pragma once
// The two halves of a lookup, for one point and for a group of points in lanes: the (r, s)
// half (axis coordinates, weights, the interpolated d_rupt; a PairPoint) and the gap half (the
// w stencil of a gap, and the force's contraction at it). A group's lanes do per lane the
// operations of the single form, so a group gives the single lookups' bits; it returns false
// having decided nothing when one of its points is uncommon (outside the range, a failed
// stencil, ...), and the caller takes the points one by one.

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

#include "interpolator_stencil.hpp"
#include "tables/interpolator.hpp"

namespace tables::kernels {
namespace {

/// A PairPoint that fails, with every member defined (off the fast path).
inline void fail_pair(PairPoint& p, LookupStatus status) noexcept {
  p = PairPoint{status, 0, 0, 0.0, 0.0, 0.0, 0.0, {0, 0, 0, 0}, {0, 0, 0, 0}};
}

// --- The (r, s) half. ---

/// The (r, s) half of a lookup up to the interpolated (mapped) d_rupt `x`:
/// false, with p failed, when (r, s) is unusable.
template <class Set>
TABLES_HOT bool prepare_rs(const LookupData& t, double r, double s, PairPoint& p,
                           double& x) noexcept {
  using Q = typename Set::Quad;
  // Written so that NaN fails the test.
  if (!(r >= t.map_r.lo && r <= t.map_r.hi && s >= t.map_s.lo && s <= t.map_s.hi)) {
    fail_pair(p, LookupStatus::kOutOfRange);
    return false;
  }
  const AxisCoordinate cr = axis_coordinate<Set>(t.map_r, r);
  const AxisCoordinate cs = axis_coordinate<Set>(t.map_s, s);
  lagrange4<Q>(cr.t, p.weight_r);
  lagrange4<Q>(cs.t, p.weight_s);
  // The clamps are no-ops inside the range; they keep memory safe regardless.
  const int br = std::clamp(cr.base - t.map_r.first, 0, t.map_r.local_last);
  const int bs = std::clamp(cs.base - t.map_s.first, 0, t.map_s.local_last);
  p.row = static_cast<std::uint32_t>(br * t.m_s + bs);
  p.cell = static_cast<std::uint32_t>(br * (t.m_s - 3) + bs);
  if (t.has_failures && t.bad_rs[p.cell] != 0) {
    fail_pair(p, LookupStatus::kFailedNode);
    return false;
  }
  x = contract_rs<Q>(t.rupture.data() + p.row, static_cast<std::size_t>(t.m_s), p.weight_r,
                     p.weight_s);
  return true;
}

/// prepare_rs() of L::kWidth points at once when all are the common case (in range, in the
/// fast log's domain, no failed (r, s) stencil): the logs, stencils and weights in lanes, each
/// point's row stage of d_rupt as a quad, then their dot with the s weights in lanes. Fills
/// p[0, kWidth)'s stencils and weights (the rest is prepare_finish's) and x[0, kWidth), and
/// returns true, or returns false having decided nothing.
template <class Set, class L>
TABLES_HOT bool prepare_rs_lanes(const LookupData& t, const double* r, const double* s,
                                 PairPoint* p, double* x) noexcept {
  using V = typename L::V;
  using Q = typename Set::Quad;
  static_assert(Q::kWidth == 4, "a point's quads in one register each");
  constexpr int kW = L::kWidth;
  const V rv = L::load(r), sv = L::load(s);
  const auto in_range =
      L::both(L::both(L::ge(rv, L::broadcast(t.map_r.lo)), L::le(rv, L::broadcast(t.map_r.hi))),
              L::both(L::ge(sv, L::broadcast(t.map_s.lo)), L::le(sv, L::broadcast(t.map_s.hi))));
  if (!L::all(in_range)) return false;
  typename L::Index base_r, base_s;
  V tr, ts;
  if (!axis_coordinates<L>(t.map_r, rv, base_r, tr) ||
      !axis_coordinates<L>(t.map_s, sv, base_s, ts))
    return false;
  const auto br = L::index_clamp(L::index_add(base_r, -t.map_r.first), 0, t.map_r.local_last);
  const auto bs = L::index_clamp(L::index_add(base_s, -t.map_s.first), 0, t.map_s.local_last);
  alignas(64) std::uint32_t row[kW], cell[kW];
  L::store_index(row, L::index_madd(br, t.m_s, bs));
  L::store_index(cell, L::index_madd(br, t.m_s - 3, bs));
  if (t.has_failures) {
    for (int l = 0; l < kW; ++l)
      if (t.bad_rs[cell[l]] != 0) return false;
  }
  V wr[4], ws[4];
  lagrange4_lanes<L>(tr, wr);
  lagrange4_lanes<L>(ts, ws);
  double* dest_r[kW];
  double* dest_s[kW];
  for (int l = 0; l < kW; ++l) {
    p[l].row = row[l];
    p[l].cell = cell[l];
    dest_r[l] = p[l].weight_r;
    dest_s[l] = p[l].weight_s;
  }
  L::store_quads(wr, dest_r);
  L::store_quads(ws, dest_s);
  // contract_rs of every point: the row stages, then lanes = points for the dot with ws.
  const auto m_s = static_cast<std::size_t>(t.m_s);
  typename Q::V rows[kW];
  for (int l = 0; l < kW; ++l)
    rows[l] = contract_rows<Q>(t.rupture.data() + row[l], m_s, p[l].weight_r).part[0];
  V h[4];
  L::from_quads(rows, h);
  L::store(x, pair_sum<L>(ws[0], h[0], ws[1], h[1], ws[2], h[2], ws[3], h[3]));
  return true;
}

/// The rest of the (r, s) half, from the interpolated d_rupt.
template <class Set>
TABLES_HOT void prepare_finish(const LookupData& t, double r, double d_rupt,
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

/// prepare_finish()'s spans and gap scales of kWidth points in lanes, from their d_rupt (the
/// divisions of both branches, then the lane's branch).
template <class L>
TABLES_HOT void gap_spans(const LookupData& t, typename L::V dr, typename L::V& span,
                          typename L::V& scale) noexcept {
  using V = typename L::V;
  const V g = L::broadcast(-t.gap_min);
  const V kd = L::mul(L::broadcast(t.overlap_factor), dr);
  // gap_span and the smooth branch: overlap_factor > 0 and kd > 0 (NaN: not smooth).
  const auto smooth = t.overlap_factor > 0.0 ? L::gt(kd, L::broadcast(0.0)) : L::none();
  const V g_kd = L::add(g, kd);
  const V plain = L::add(dr, g);
  span = L::select(smooth, L::add(dr, L::div(L::mul(g, kd), g_kd)), plain);
  const V a = L::select(smooth, g_kd, L::broadcast(1.0));
  const V b = L::select(smooth, L::add(L::mul(dr, a), L::mul(g, kd)), plain);
  scale = L::div(L::mul(L::broadcast(t.inv_h_w * t.inv_h_w), a), b);
}

/// What prepare_finish() stores, for points whose spans and gap scales are in lanes.
template <class L>
TABLES_HOT void finish_pairs(const double* r, const double* d_rupt, typename L::V span,
                             typename L::V scale, PairPoint* p) noexcept {
  alignas(64) double span_l[L::kWidth], scale_l[L::kWidth];
  L::store(span_l, span);
  L::store(scale_l, scale);
  for (int l = 0; l < L::kWidth; ++l) {
    p[l].rupture_gap = d_rupt[l];
    p[l].span = span_l[l];
    p[l].gap_scale = scale_l[l];
    p[l].ratio = r[l];
    p[l].status = LookupStatus::kOk;
  }
}

/// The (r, s) half of a lookup.
template <class Set>
TABLES_HOT void prepare(const LookupData& t, double r, double s, PairPoint& p) noexcept {
  double x;
  if (!prepare_rs<Set>(t, r, s, p, x)) return;
  prepare_finish<Set>(t, r, t.rupture_log ? fast_math::exp<Set::kFma>(x) : x, p);
}

// --- The gap half. ---

// The w half of a stencil.
struct GapStencil {
  int base;
  double weight[4];
};

/// The w stencil start of q = u² (u the w-node coordinate) from the w_base table (not empty).
TABLES_HOT int w_stencil_base(const LookupData& t, double q) noexcept {
  const auto qi = static_cast<std::int64_t>(q);
  const auto last = static_cast<std::int64_t>(t.w_base.size()) - 1;
  return t.w_base[static_cast<std::size_t>(qi < last ? qi : last)];
}

/// The w stencil of gap d given the pair's rupture gap, span and gap scale
/// (PairPoint's, or a GapCell's copies); no failed-node check.
template <class Set>
TABLES_HOT LookupStatus locate_gap(const LookupData& t, double rupture_gap, double span,
                                   double gap_scale, double d, GapStencil& g) noexcept {
  using Q = typename Set::Quad;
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
    lagrange4<Q>(u - g.base, g.weight);
  } else {
    const AxisCoordinate c = stencil_at<Set>(u, t.n_w - 4);
    g.base = c.base;
    lagrange4<Q>(c.t, g.weight);
  }
  return LookupStatus::kOk;
}

/// locate_gap() of kWidth lanes (lane = pair) when all gaps are inside their columns (not
/// beyond rupture, not below the deepest gap, not NaN) and w_base exists: the stencil starts
/// and the Lagrange coordinates u - base, or false having decided nothing.
template <class L>
TABLES_HOT bool locate_gap_lanes(const LookupData& t, typename L::V rupture_gap, typename L::V span,
                                 typename L::V gap_scale, const double* d, int* base,
                                 typename L::V& tv) noexcept {
  using V = typename L::V;
  const V dv = L::load(d);
  const V num = L::sub(rupture_gap, dv);
  if (!L::all(L::both(L::le(dv, rupture_gap), L::le(num, span)))) return false;
  const V q =
      L::select(L::eq(num, span), L::broadcast(t.inv_h_w * t.inv_h_w), L::mul(num, gap_scale));
  alignas(64) double qa[L::kWidth];
  L::store(qa, q);
  for (int l = 0; l < L::kWidth; ++l) base[l] = w_stencil_base(t, qa[l]);
  tv = L::sub(L::sqrt(q), L::from_ints(base));
  return true;
}

/// True when the (r, s, w) stencil of `pair` starting at w node `base` touches a failed node.
TABLES_HOT bool stencil_failed(const LookupData& t, const PairPoint& pair, int base) noexcept {
  return t.has_failures &&
         t.bad_rsw[static_cast<std::size_t>(pair.cell) * static_cast<std::size_t>(t.n_w - 3) +
                   static_cast<std::size_t>(base)] != 0;
}

template <class Set>
TABLES_HOT LookupStatus locate_gap(const LookupData& t, const PairPoint& pair, double d,
                                   GapStencil& g) noexcept {
  const LookupStatus status = locate_gap<Set>(t, pair.rupture_gap, pair.span, pair.gap_scale, d, g);
  if (status != LookupStatus::kOk) return status;
  return stencil_failed(t, pair, g.base) ? LookupStatus::kFailedNode : LookupStatus::kOk;
}

/// The force lookup up to the interpolated (mapped) force `x` (0 unless kOk).
template <class Set>
TABLES_HOT LookupStatus force_argument(const LookupData& t, const PairPoint& pair, double d,
                                       double& x) noexcept {
  x = 0.0;
  if (t.force_slot < 0) return LookupStatus::kFieldNotStored;
  if (pair.status != LookupStatus::kOk) return pair.status;
  GapStencil g;
  const LookupStatus status = locate_gap<Set>(t, pair, d, g);
  if (status != LookupStatus::kOk) return status;
  const auto n_w = static_cast<std::size_t>(t.n_w);
  const double* p =
      t.force.data() + static_cast<std::size_t>(pair.row) * n_w + static_cast<std::size_t>(g.base);
  x = contract_single<typename Set::Quad>(p, static_cast<std::size_t>(t.m_s) * n_w, n_w,
                                          pair.weight_r, pair.weight_s, g.weight);
  return LookupStatus::kOk;
}

/// force_argument() of kWidth prepared points whose rupture gaps, spans and gap scales are in
/// lanes, when all are the common case (a gap inside the table, no failed node in the stencil,
/// a w_base table): the gap halves in lanes, each point's column as a quad, then the columns'
/// combination in lanes. Writes x[0, kWidth) and returns true, or returns false having written
/// nothing.
template <class Set, class L>
TABLES_HOT bool force_argument_lanes(const LookupData& t, const PairPoint* p, typename L::V rg,
                                     typename L::V span, typename L::V gs, const double* d,
                                     double* x) noexcept {
  using V = typename L::V;
  using Q = typename Set::Quad;
  static_assert(Q::kWidth == 4, "a point's quads in one register each");
  constexpr int kW = L::kWidth;
  if (t.force_slot < 0 || t.w_base.empty()) return false;
  int base[kW];
  V tv;
  if (!locate_gap_lanes<L>(t, rg, span, gs, d, base, tv)) return false;
  for (int l = 0; l < kW; ++l)
    if (stencil_failed(t, p[l], base[l])) return false;
  V ww[4];
  lagrange4_lanes<L>(tv, ww);
  const auto n_w = static_cast<std::size_t>(t.n_w);
  const auto stride_r = static_cast<std::size_t>(t.m_s) * n_w;
  typename Q::V columns[kW];
  for (int l = 0; l < kW; ++l) {
    const double* node = t.force.data() + static_cast<std::size_t>(p[l].row) * n_w +
                         static_cast<std::size_t>(base[l]);
    columns[l] = contract_column<Q>(node, stride_r, n_w, p[l].weight_r, p[l].weight_s).part[0];
  }
  V h[4];
  L::from_quads(columns, h);
  L::store(x, pair_sum<L>(ww[0], h[0], ww[1], h[1], ww[2], h[2], ww[3], h[3]));
  return true;
}

/// force_argument_lanes() of points whose spans and gap scales are in their PairPoints.
template <class Set, class L>
TABLES_HOT bool force_argument_lanes(const LookupData& t, const PairPoint* p, const double* d,
                                     double* x) noexcept {
  alignas(64) double rg[L::kWidth], span[L::kWidth], gs[L::kWidth];
  for (int l = 0; l < L::kWidth; ++l) {
    rg[l] = p[l].rupture_gap;
    span[l] = p[l].span;
    gs[l] = p[l].gap_scale;
  }
  return force_argument_lanes<Set, L>(t, p, L::load(rg), L::load(span), L::load(gs), d, x);
}

}  // namespace
}  // namespace tables::kernels
