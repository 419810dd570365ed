#pragma once
// The lookups of Interpolator, on the halves (interpolator_halves.hpp): the force alone, every
// field, one point or a batch. A batch goes a block of kPointBlock points at a time, stage by
// stage (the (r, s) halves, the gap halves, the contractions and exps), groups of Points lanes
// in lanes where every point of the group is common, so that independent lookups overlap in
// the core where one lookup is a chain of dependent steps; the same bits, statuses and zeroed
// outputs as single lookups.

#include <bit>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "interpolator_gap_cell.hpp"
#include "interpolator_halves.hpp"
#include "tables/field_mask.hpp"

namespace tables::kernels {
namespace {

inline void zero(FieldMask mask, BridgeQuantities& out) noexcept {
  for (std::size_t i = 0; i < kQuantityCount; ++i) {
    if (mask.contains(field_at(i))) out.*kQuantities[i].member = 0.0;
  }
}

/// Points per block of a batch: two groups of lanes where they are 8 wide.
template <class Set>
inline constexpr int kPointBlock = Set::Points::kWidth >= 8 ? 2 * Set::Points::kWidth : 8;

// --- Force alone. ---

template <class Set>
TABLES_HOT LookupStatus force_at(const LookupData& t, const PairPoint& pair, double d,
                                 double& force) noexcept {
  double x;
  const LookupStatus status = force_argument<Set>(t, pair, d, x);
  force = status != LookupStatus::kOk ? 0.0
          : t.force_log != 0          ? signed_exp<Set>(x, t.force_sign)
                                      : x;
  return status;
}

/// force[l] = ±exp(x[l]) (or x[l] for linear forces) where status[l] is kOk,
/// else 0, for l < m <= kBlock; the exps in SIMD lanes (x padded with 0).
template <class Set, int kBlock>
TABLES_HOT void forces_from_arguments(const LookupData& t, int m, double* x,
                                      const LookupStatus* status, double* force) noexcept {
  if (t.force_log == 0) {
    for (int l = 0; l < m; ++l) force[l] = status[l] == LookupStatus::kOk ? x[l] : 0.0;
    return;
  }
  alignas(64) double e[kBlock];
  for (int l = m; l < kBlock; ++l) x[l] = 0.0;
  Set::Fields::exp(x, e, kBlock);
  for (int l = 0; l < m; ++l)
    force[l] = status[l] == LookupStatus::kOk
                   ? std::bit_cast<double>(std::bit_cast<std::uint64_t>(e[l]) ^ t.force_sign)
                   : 0.0;
}

/// One block of a batch: its points' inputs, their PairPoints and the stages' values.
template <int kBlock>
struct Block {
  int m;  // points in the block, <= kBlock
  const double* r;
  const double* s;
  const double* d;
  PairPoint pair[kBlock];
  bool usable[kBlock];           // the point's (r, s) half succeeded; else pair is failed
  alignas(64) double x[kBlock];  // mapped d_rupt, then mapped force
  alignas(64) double e[kBlock];  // d_rupt
};

/// The (r, s) halves of points [o, o + kWidth) of a block up to their mapped d_rupt x (0 where
/// unusable): in L's lanes, else by halves, else one by one.
template <class Set, class L, class B>
TABLES_HOT void rs_group(const LookupData& t, int o, B& b) noexcept {
  constexpr int kW = L::kWidth;
  if constexpr (kW > 1) {
    if (o + kW <= b.m && prepare_rs_lanes<Set, L>(t, b.r + o, b.s + o, b.pair + o, b.x + o)) {
      for (int j = o; j < o + kW; ++j) b.usable[j] = true;
      return;
    }
    if constexpr (!std::is_void_v<typename L::Half>) {
      rs_group<Set, typename L::Half>(t, o, b);
      rs_group<Set, typename L::Half>(t, o + kW / 2, b);
      return;
    }
  }
  for (int j = o; j < o + kW; ++j) {
    b.x[j] = 0.0;
    b.usable[j] = j < b.m && prepare_rs<Set>(t, b.r[j], b.s[j], b.pair[j], b.x[j]);
  }
}

/// The (r, s) halves of a block, then d_rupt's exps in lanes.
template <class Set, class B>
TABLES_HOT void rs_halves(const LookupData& t, B& b) noexcept {
  constexpr int kBlock = kPointBlock<Set>;
  for (int o = 0; o < kBlock; o += Set::Points::kWidth)
    rs_group<Set, typename Set::Points>(t, o, b);
  if (t.rupture_log) {
    Set::Fields::exp(b.x, b.e, kBlock);
  } else {
    for (int j = 0; j < kBlock; ++j) b.e[j] = b.x[j];
  }
}

/// True when points [o, o + kWidth) are in the block and their (r, s) halves succeeded.
template <class L, class B>
TABLES_HOT bool group_usable(int o, const B& b) noexcept {
  if (o + L::kWidth > b.m) return false;
  for (int j = o; j < o + L::kWidth; ++j)
    if (!b.usable[j]) return false;
  return true;
}

/// The gap halves of finished points [o, o + kWidth): in lanes, else one by one.
template <class Set, class L, class B>
TABLES_HOT void finished_gap_group(const LookupData& t, int o, B& b,
                                   LookupStatus* status) noexcept {
  if constexpr (L::kWidth > 1) {
    if (force_argument_lanes<Set, L>(t, b.pair + o, b.d + o, b.x + o)) {
      for (int j = o; j < o + L::kWidth; ++j) status[j] = LookupStatus::kOk;
      return;
    }
  }
  for (int j = o; j < o + L::kWidth; ++j)
    status[j] = force_argument<Set>(t, b.pair[j], b.d[j], b.x[j]);
}

/// The rest of the (r, s) halves and the gap halves of points [o, o + kWidth) up to their
/// mapped force x: in L's lanes when the whole group is usable, else by halves, else one by one.
template <class Set, class L, class B>
TABLES_HOT void gap_group(const LookupData& t, int o, B& b, LookupStatus* status) noexcept {
  constexpr int kW = L::kWidth;
  using Half = typename L::Half;
  if constexpr (kW > 1) {
    if (group_usable<L>(o, b)) {
      const typename L::V rg = L::load(b.e + o);
      typename L::V span, scale;
      gap_spans<L>(t, rg, span, scale);
      if (force_argument_lanes<Set, L>(t, b.pair + o, rg, span, scale, b.d + o, b.x + o)) {
        for (int j = o; j < o + kW; ++j) status[j] = LookupStatus::kOk;
        return;
      }
      finish_pairs<L>(b.r + o, b.e + o, span, scale, b.pair + o);
      if constexpr (!std::is_void_v<Half>) {
        finished_gap_group<Set, Half>(t, o, b, status);
        finished_gap_group<Set, Half>(t, o + kW / 2, b, status);
      } else {
        for (int j = o; j < o + kW; ++j)
          status[j] = force_argument<Set>(t, b.pair[j], b.d[j], b.x[j]);
      }
      return;
    }
    if constexpr (!std::is_void_v<Half>) {
      gap_group<Set, Half>(t, o, b, status);
      gap_group<Set, Half>(t, o + kW / 2, b, status);
      return;
    }
  }
  const int end = group_end<kW>(o, b.m);
  for (int j = o; j < end; ++j) {
    if (b.usable[j]) prepare_finish<Set>(t, b.r[j], b.e[j], b.pair[j]);
    status[j] = force_argument<Set>(t, b.pair[j], b.d[j], b.x[j]);
  }
}

/// force(r, s, d) for n points: same bits as n single lookups.
template <class Set>
TABLES_HOT void force_rsd_batch(const LookupData& t, int n, const double* r, const double* s,
                                const double* d, double* force, LookupStatus* status) noexcept {
  constexpr int kBlock = kPointBlock<Set>;
  using P = typename Set::Points;
  Block<kBlock> b;
  for (int k0 = 0; k0 < n; k0 += kBlock) {
    b.m = n - k0 < kBlock ? n - k0 : kBlock;
    b.r = r + k0;
    b.s = s + k0;
    b.d = d + k0;
    rs_halves<Set>(t, b);
    for (int o = 0; o < b.m; o += P::kWidth) gap_group<Set, P>(t, o, b, status + k0);
    forces_from_arguments<Set, kBlock>(t, b.m, b.x, status + k0, force + k0);
  }
}

// --- Every field. ---

/// contract_fields of the whole stride, when the kernel set pads to a divisor of it.
template <class Set, int Stride>
TABLES_HOT void contract_stride(const double* p, std::size_t stride_r, std::size_t stride_s,
                                const double* wr, const double* ws, const double* ww,
                                double* out) noexcept {
  if constexpr (Stride % Set::Quad::kWidth == 0) {
    contract_fields<Stride, typename Set::Fields>(p, stride_r, stride_s, wr, ws, ww, 0, out);
  }
}

/// The packed fields (packed_count > 0) at the located stencil g of pair into
/// values[0, packed_stride), still mapped (ln|v|, v / v(w = 0)).
template <class Set>
TABLES_HOT void evaluate(const LookupData& t, const PairPoint& pair, const GapStencil& g,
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
  // One instantiation per stride (a multiple of the kernel set's padding), fully unrolled.
  switch (t.packed_stride) {
    case 1:
      values[0] = contract_single<typename Set::Quad>(p, stride_r, stride_s, wr, ws, g.weight);
      break;
    case 2:
      contract_stride<Set, 2>(p, stride_r, stride_s, wr, ws, g.weight, values);
      break;
    case 4:
      contract_stride<Set, 4>(p, stride_r, stride_s, wr, ws, g.weight, values);
      break;
    case 6:
      contract_stride<Set, 6>(p, stride_r, stride_s, wr, ws, g.weight, values);
      break;
    case 8:
      contract_stride<Set, 8>(p, stride_r, stride_s, wr, ws, g.weight, values);
      break;
    case 10:
      contract_stride<Set, 10>(p, stride_r, stride_s, wr, ws, g.weight, values);
      break;
    case 12:
      contract_stride<Set, 12>(p, stride_r, stride_s, wr, ws, g.weight, values);
      break;
    case 14:
      contract_stride<Set, 14>(p, stride_r, stride_s, wr, ws, g.weight, values);
      break;
    default:
      contract_stride<Set, detail::kMaxPackedStride>(p, stride_r, stride_s, wr, ws, g.weight,
                                                     values);
      break;
  }
}

/// The located stencil of (pair, d) into g: the pair's status, else locate_gap()'s.
template <class Set>
TABLES_HOT LookupStatus locate(const LookupData& t, const PairPoint& pair, double d,
                               GapStencil& g) noexcept {
  return pair.status != LookupStatus::kOk ? pair.status : locate_gap<Set>(t, pair, d, g);
}

/// From the contracted values (packed_count > 0 lanes, still mapped) on: the exps and the
/// outputs of `mask`.
template <class Set>
TABLES_HOT void store_fields(const LookupData& t, FieldMask held, const PairPoint& pair, double d,
                             FieldMask mask, const double* values, BridgeQuantities& out) noexcept {
  using Q = typename Set::Quad;
  // ln|v| back to ±v, every lane at once: exp of the log lanes (0 elsewhere),
  // the sign as a bit flip, the other lanes as they are. The ln of the column
  // scales of scaled fields, interpolated in (r, s) like d_rupt, ride in the
  // padding lanes when there is room.
  double result[detail::kMaxPackedStride];
  double exps[detail::kMaxPackedStride];
  bool scales_in_lanes = false;
  const auto m_s = static_cast<std::size_t>(t.m_s);
  if (t.packed_stride == 1) {
    result[0] = t.packed_log[0] != 0 ? signed_exp<Set>(values[0], t.sign_lanes[0]) : values[0];
  } else {
    double args[detail::kMaxPackedStride];
    log_arguments<Q>(values, t.log_lanes, args, t.packed_stride);
    scales_in_lanes = t.scaled_count <= t.packed_stride - t.packed_count;
    if (scales_in_lanes) {
      for (int q = 0; q < t.scaled_count; ++q) {
        args[t.packed_count + q] =
            contract_rs<Q>(t.scale.data() + t.packed_scale_offset[t.scaled_slots[q]] + pair.row,
                           m_s, pair.weight_r, pair.weight_s);
      }
    }
    Set::Fields::exp(args, exps, t.packed_stride);
    merge_lanes<Q>(values, exps, t.log_lanes, t.sign_lanes, result, t.packed_stride);
  }
  for (int q = 0; q < t.scaled_count; ++q) {
    const int k = t.scaled_slots[q];
    const double scale = scales_in_lanes ? exps[t.packed_count + q]
                                         : fast_math::exp<Set::kFma>(contract_rs<Q>(
                                               t.scale.data() + t.packed_scale_offset[k] + pair.row,
                                               m_s, pair.weight_r, pair.weight_s));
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
template <class Set>
TABLES_HOT LookupStatus lookup_located(const LookupData& t, FieldMask held, const PairPoint& pair,
                                       double d, const GapStencil& g, LookupStatus status,
                                       FieldMask mask, BridgeQuantities& out) noexcept {
  if (status != LookupStatus::kOk) {
    zero(mask, out);
    return status;
  }
  if (t.packed_count > 0) {
    double values[detail::kMaxPackedStride];
    evaluate<Set>(t, pair, g, values);
    store_fields<Set>(t, held, pair, d, mask, values, out);
  } else if (mask.contains(Field::kRuptureGap)) {  // d_rupt alone
    out.rupture_gap = pair.rupture_gap;
  }
  return LookupStatus::kOk;
}

template <class Set>
TABLES_HOT LookupStatus lookup_at(const LookupData& t, FieldMask held, const PairPoint& pair,
                                  double d, FieldMask mask, BridgeQuantities& out) noexcept {
  if (!held.contains(mask)) {
    zero(mask, out);
    return LookupStatus::kFieldNotStored;
  }
  GapStencil g;
  const LookupStatus status = locate<Set>(t, pair, d, g);
  return lookup_located<Set>(t, held, pair, d, g, status, mask, out);
}

/// The rest of prepare() for the points [o, o + kWidth) of a block, as prepare() makes them
/// (the spans and gap scales in lanes where the whole group is usable).
template <class Set, class L, class B>
TABLES_HOT void finish_group(const LookupData& t, int o, B& b) noexcept {
  constexpr int kW = L::kWidth;
  if constexpr (kW > 1) {
    if (group_usable<L>(o, b)) {
      typename L::V span, scale;
      gap_spans<L>(t, L::load(b.e + o), span, scale);
      finish_pairs<L>(b.r + o, b.e + o, span, scale, b.pair + o);
      return;
    }
    if constexpr (!std::is_void_v<typename L::Half>) {
      finish_group<Set, typename L::Half>(t, o, b);
      finish_group<Set, typename L::Half>(t, o + kW / 2, b);
      return;
    }
  }
  const int end = group_end<kW>(o, b.m);
  for (int j = o; j < end; ++j)
    if (b.usable[j]) prepare_finish<Set>(t, b.r[j], b.e[j], b.pair[j]);
}

/// lookup(r, s, d, mask) for n points, a block at a time: the (r, s) halves in lanes, the gap
/// halves, then the contractions. Same bits, statuses and zeroed outputs as single lookups.
template <class Set>
TABLES_HOT void lookup_rsd_batch(const LookupData& t, FieldMask held, int n, const double* r,
                                 const double* s, const double* d, FieldMask mask,
                                 BridgeQuantities* out, LookupStatus* status) noexcept {
  if (!held.contains(mask)) {
    for (int k = 0; k < n; ++k) {
      zero(mask, out[k]);
      status[k] = LookupStatus::kFieldNotStored;
    }
    return;
  }
  constexpr int kBlock = kPointBlock<Set>;
  using P = typename Set::Points;
  Block<kBlock> b;
  GapStencil g[kBlock];
  for (int k0 = 0; k0 < n; k0 += kBlock) {
    b.m = n - k0 < kBlock ? n - k0 : kBlock;
    b.r = r + k0;
    b.s = s + k0;
    b.d = d + k0;
    rs_halves<Set>(t, b);
    for (int o = 0; o < b.m; o += P::kWidth) finish_group<Set, P>(t, o, b);
    // All gap halves first (their sqrt chains overlap), then the contractions.
    for (int l = 0; l < b.m; ++l) status[k0 + l] = locate<Set>(t, b.pair[l], b.d[l], g[l]);
    for (int l = 0; l < b.m; ++l)
      lookup_located<Set>(t, held, b.pair[l], b.d[l], g[l], status[k0 + l], mask, out[k0 + l]);
  }
}

}  // namespace
}  // namespace tables::kernels
