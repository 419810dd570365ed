#pragma once
// GapCell lookups: the force on the gap's unit u-interval as a degree-4 polynomial (the
// accuracy contract is GapCell's, tables/interpolator.hpp). They match force(pair, d) to the
// fit's error, not bit for bit; their own contract is bit-exact still: the fit depends on
// (pair, interval) alone and the evaluation on (cell, d), with the same operations in the
// scalar and lane forms, so a cell's force is a function of (pair, d), the same single or
// batched, on every FMA kernel set.
//
// Measured fit errors (relative, 2·10⁶ random points): 2.5e-11 and 1.7e-11 on the paper
// scenes' 40-w-node tables (|d ln F/du| <= 0.11, |g''| <= 0.003); 7e-7 on the tests' 8-w-node
// synthetic table (|g'| <= 0.39, |g''| <= 0.2) and 6.5e-9 on the benchmarks' 25-w-node one
// (|g'| <= 0.15, |g''| <= 0.03). A DEM bridge crosses an interval every 10²-10⁴ steps.

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "interpolator_halves.hpp"

namespace tables::kernels {
namespace {

// The 5 Chebyshev nodes of a unit u-interval [k, k + 1], as offsets c_j = 1/2 +
// cos((2j + 1)π/10)/2 from k, rounded to multiples of 2⁻⁵⁰ (and symmetric, c_j + c_{4-j} = 1)
// so that the Lagrange coordinate (k - base) + c_j, base <= k <= base + 2, is exact: the fit
// interpolates the interpolant at exactly these points.
constexpr int kFitNodes = 5;
constexpr double kFitNode[kFitNodes] = {0x1.f378709a22a80p-1, 0x1.96791823aad30p-1, 0.5,
                                        0x1.a61b9f7154b40p-3, 0x1.90f1ecbbab000p-6};
// The monomial coefficients in τ = u - (k + 1/2) of the degree-4 polynomial through values F_j
// at τ_j = c_j - 1/2: coef = kFitMatrix · F, kFitMatrix the inverse of the Vandermonde matrix
// V_ji = τ_j^i (computed in 60-digit arithmetic, rounded; |kFitMatrix · V - I| <= 2.3e-15). Row 0
// is e_2 (τ_2 = 0) and the other rows sum to 0, so the kernels apply it to F_j - F_2, the small
// differences, and coef[0] = F_2 exactly.
constexpr double kFitMatrix[kFitNodes][kFitNodes] = {
    {0.0, 0.0, 1.0, 0.0, 0.0},
    {-0.6498393924658132, 2.752763840942347, 0.0, -2.752763840942347, 0.6498393924658132},
    {-1.3665631459994965, 9.366563145999491, -15.999999999999991, 9.366563145999491,
     -1.3665631459994965},
    {7.523651229343657, -12.173523408577964, 0.0, 12.173523408577964, -7.523651229343657},
    {15.82167011199731, -41.42167011199729, 51.19999999999995, -41.42167011199729,
     15.82167011199731},
};

/// Σ_i c[i] τ^i by Horner's rule: 4 FMAs (with FMA; else a product and a sum each), the same
/// operations as the lane form (cell_forces_lanes).
template <class Set>
TABLES_HOT double cell_polynomial(const double* c, double tau) noexcept {
  using fast_math::madd;
  constexpr bool kFma = Set::kFma;
  return madd<kFma>(madd<kFma>(madd<kFma>(madd<kFma>(c[4], tau, c[3]), tau, c[2]), tau, c[1]), tau,
                    c[0]);
}

/// Fills cell.coef and cell.interval for interval k of `pair` (its stencil checked ok): the
/// (r, s) contraction at the 4 w nodes of the stencil the interpolant uses on [k, k + 1), the
/// interpolant there at the 5 Chebyshev nodes (lagrange4, the column's dot and the exp of
/// force(pair, d): its operations at those u), then kFitMatrix. Depends on (pair, k) alone and
/// runs as scalar code on the kernel set's quads, so a refit gives the same bits whether the
/// lookup was single or batched.
template <class Set>
[[gnu::noinline]] void fit_interval(const LookupData& t, const PairPoint& pair, int k,
                                    GapCell& cell) noexcept {
  using Q = typename Set::Quad;
  const int base = std::clamp(k - 1, 0, t.n_w - 4);
  const auto n_w = static_cast<std::size_t>(t.n_w);
  const Quad<Q> column = contract_column<Q>(
      t.force.data() + static_cast<std::size_t>(pair.row) * n_w + static_cast<std::size_t>(base),
      static_cast<std::size_t>(t.m_s) * n_w, n_w, pair.weight_r, pair.weight_s);
  const double offset = k - base;  // 0, 1 or 2: offset + kFitNode[j] is exact
  alignas(64) double x[8] = {};    // padded to the exp lanes
  for (int j = 0; j < kFitNodes; ++j) {
    alignas(32) double w[4];
    lagrange4<Q>(offset + kFitNode[j], w);
    x[j] = dot4(w, column);
  }
  double f[kFitNodes];
  if (t.force_log != 0) {
    alignas(64) double e[8];
    Set::Fields::exp(x, e, 8);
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
/// near the deepest node, beyond rupture or NaN. The statuses of force(pair, d) (locate_gap
/// with the pair's span), then the interval k = floor(u) (the last one for u >= n_w - 1),
/// refitted if it is not the cell's, and its polynomial at u.
template <class Set>
[[gnu::noinline]] LookupStatus cell_force_slow(const LookupData& t, const PairPoint& pair,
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
    fit_interval<Set>(t, pair, k, cell);
  }
  force = cell_polynomial<Set>(cell.coef, u - (static_cast<double>(k) + 0.5));
  return LookupStatus::kOk;
}

/// force(pair, cell, d). The fast path needs the cell alone: d <= rupture_gap and
/// interval <= u < min(interval + 1, cell_u_max). Then floor(u) is the interval (so
/// cell_force_slow would pick it too), and the gap is inside the table (below cell_u_max,
/// num <= span however the gap scale rounded; an empty cell, interval -1, never passes, since
/// u >= 0 or NaN): the force is the cell's polynomial at u, the slow path's bits.
template <class Set>
TABLES_HOT LookupStatus cell_force(const LookupData& t, const PairPoint& pair, GapCell& cell,
                                   double d, double& force) noexcept {
  const double u = std::sqrt((cell.rupture_gap - d) * cell.gap_scale);
  const double lo = static_cast<double>(cell.interval);
  const double hi = lo + 1.0 < t.cell_u_max ? lo + 1.0 : t.cell_u_max;
  if (d <= cell.rupture_gap && u >= lo && u < hi) [[likely]] {
    force = cell_polynomial<Set>(cell.coef, u - (lo + 0.5));
    return LookupStatus::kOk;
  }
  return cell_force_slow<Set>(t, pair, cell, d, force);
}

static_assert(offsetof(GapCell, gap_scale) == 8 && offsetof(GapCell, coef) == 16 &&
                  offsetof(GapCell, interval) == 56,
              "the lane loads read a GapCell as (rupture_gap, gap_scale, coef 0-1), (coef 2-4, "
              "interval)");

/// cell_force's fast path for L::kWidth cells in lanes (lane = cell) when all pass its test:
/// per lane its operations, so its bits. Writes force[0, kWidth) and returns true, or writes
/// nothing and returns false.
template <class Set, class L>
TABLES_HOT bool cell_forces_lanes(const LookupData& t, GapCell* const* cells, const double* d,
                                  double* force) noexcept {
  using V = typename L::V;
  using Q = typename Set::Quad;
  static_assert(Q::kWidth == 4, "a GapCell is read as two quads");
  // Each cell as two quads, then m[i] = member i of every cell (0 rupture_gap, 1 gap_scale,
  // 2-6 coef, 7 interval).
  typename Q::V lo[L::kWidth], hi[L::kWidth];
  for (int l = 0; l < L::kWidth; ++l) {
    lo[l] = Q::load(&cells[l]->rupture_gap);
    hi[l] = Q::load(&cells[l]->coef[2]);
  }
  V m[8];
  L::from_quads(lo, m);
  L::from_quads(hi, m + 4);
  const V dv = L::load(d);
  const V u = L::sqrt(L::mul(L::sub(m[0], dv), m[1]));
  const V k = L::low_int32(m[7]);
  const V u_hi = L::min(L::add(k, L::broadcast(1.0)), L::broadcast(t.cell_u_max));
  if (!L::all(L::both(L::le(dv, m[0]), L::both(L::ge(u, k), L::lt(u, u_hi))))) return false;
  const V tau = L::sub(u, L::add(k, L::broadcast(0.5)));
  V f = L::madd(m[6], tau, m[5]);
  f = L::madd(f, tau, m[4]);
  f = L::madd(f, tau, m[3]);
  L::store(force, L::madd(f, tau, m[2]));
  return true;
}

/// The end of the group [o, o + kW) among n: a constant for one lane (then o < n).
template <int kW>
TABLES_HOT int group_end(int o, int n) noexcept {
  return kW == 1 ? o + 1 : o + kW < n ? o + kW : n;
}

/// cell_force() of the cells [o, min(o + kWidth, n)): in L's lanes when all kWidth take the
/// fast path, else by halves, else one by one.
template <class Set, class L>
TABLES_HOT void cell_group(const LookupData& t, int o, int n, const PairPoint* const* pairs,
                           GapCell* const* cells, const double* d, double* force,
                           LookupStatus* status) noexcept {
  constexpr int kW = L::kWidth;
  if constexpr (kW > 1) {
    if (o + kW <= n && cell_forces_lanes<Set, L>(t, cells + o, d + o, force + o)) {
      for (int j = o; j < o + kW; ++j) status[j] = LookupStatus::kOk;
      return;
    }
    if constexpr (!std::is_void_v<typename L::Half>) {
      cell_group<Set, typename L::Half>(t, o, n, pairs, cells, d, force, status);
      cell_group<Set, typename L::Half>(t, o + kW / 2, n, pairs, cells, d, force, status);
      return;
    }
  }
  const int end = group_end<kW>(o, n);
  for (int j = o; j < end; ++j)
    status[j] = cell_force<Set>(t, *pairs[j], *cells[j], d[j], force[j]);
}

/// cell_force() for n pairs, groups of Points lanes at a time: the single lookups' results.
template <class Set>
TABLES_HOT void cell_forces(const LookupData& t, int n, const PairPoint* const* pairs,
                            GapCell* const* cells, const double* d, double* force,
                            LookupStatus* status) noexcept {
  using P = typename Set::Points;
  for (int o = 0; o < n; o += P::kWidth)
    cell_group<Set, P>(t, o, n, pairs, cells, d, force, status);
}

}  // namespace
}  // namespace tables::kernels
