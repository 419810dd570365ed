#pragma once
// What the lookup kernels read: an Interpolator's nodes and parameters, in the layout the
// kernels want (internal; interpolator.cpp builds it, the kernel sets read it).

#include <cstddef>
#include <cstdint>
#include <vector>

#include "tables/fields.hpp"

namespace tables::detail {

/// Per axis: where the held nodes sit in the full table's mapped coordinate.
/// Cells are located in full-table coordinates so that a slice picks the same
/// stencil, with the same local coordinate, as the full table.
struct AxisMap {
  double lo = 0, hi = 0;     ///< accepted range of the physical value
  double x0 = 0, inv_h = 0;  ///< full table: first mapped node, 1 / spacing
  double offset = 0;         ///< log mapping offset
  bool log = false;
  int last_base = 0;   ///< full table: n - 4 (last stencil start)
  int first = 0;       ///< full-table index of the first held node
  int local_last = 0;  ///< held nodes - 4
};

inline constexpr int kMaxPackedStride = 16;  ///< 14 interpolated fields, padded to 4 lanes

/// Allocator of the node arrays: 64-byte aligned, and arrays of several MB on
/// transparent huge pages where the system offers them (madvise), so that a
/// random lookup's 16 stencil rows do not each cost a TLB miss.
template <class T>
struct NodeAllocator {
  using value_type = T;
  NodeAllocator() = default;
  template <class U>
  NodeAllocator(const NodeAllocator<U>&) noexcept {}
  T* allocate(std::size_t n);
  void deallocate(T* p, std::size_t n) noexcept;
  bool operator==(const NodeAllocator&) const = default;
};
using NodeVector = std::vector<double, NodeAllocator<double>>;

/// An Interpolator's nodes and parameters; the kernels take it whole.
struct LookupData {
  AxisMap map_r, map_s;
  int m_r = 0, m_s = 0, n_w = 0;  // held nodes per axis
  double inv_h_w = 0;             // n_w - 1 (w is uniform on [0, 1])
  // GapCell lookups take their fast path below this u, (n_w - 1)(1 - 2⁻⁴⁴): a gap whose u is
  // within rounding of the deepest node goes through the exact test against the pair's span.
  double cell_u_max = 0;
  double gap_min = 0;
  double overlap_factor = 0;
  int packed_count = 0;   // fields interpolated from packed (all held but rupture_gap)
  int packed_stride = 0;  // packed_count rounded up to the kernel's lanes (2 or 4)
  std::uint8_t packed_fields[kQuantityCount] = {};  // kQuantities index per packed slot
  int force_slot = -1;                              // slot of force in packed, -1 if not held
  bool has_failures = false;
  // Log mode per packed slot: +1 nodes hold ln v, -1 ln(-v), 0 v itself. Padded
  // to kMaxPackedStride with 0 (the padding lanes hold zeros).
  std::int8_t packed_log[kMaxPackedStride] = {};
  std::int8_t force_log = 0;
  // The same as lane masks for the kernels: all ones where packed_log != 0, and
  // the sign bit where packed_log < 0 (v = -exp, an exact sign flip).
  alignas(32) std::uint64_t log_lanes[kMaxPackedStride] = {};
  alignas(32) std::uint64_t sign_lanes[kMaxPackedStride] = {};
  std::uint64_t force_sign = 0;  // sign bit when force_log < 0
  int scaled_count = 0;          // packed slots with packed_scaled != 0, listed in scaled_slots
  std::uint8_t scaled_slots[kQuantityCount] = {};
  // Scaled mode per packed slot (±1: nodes hold v / v(w = 0), sign of v(w = 0)).
  std::int8_t packed_scaled[kQuantityCount] = {};
  std::uint32_t packed_scale_offset[kQuantityCount] = {};  // first entry in scale
  int volume_slot = -1;  // packed slot of volume (interpolated as volume - lens), -1 if not held
  bool rupture_log = false;

  std::vector<double> rupture;  // m_r × m_s
  NodeVector force;             // m_r × m_s × n_w; force alone, for the fast path
  NodeVector packed;            // m_r × m_s × n_w × packed_stride, fields of a node adjacent
  std::vector<double> scale;    // per scaled slot, m_r × m_s: ln|v(w = 0)|
  // The w stencil start clamp(floor(sqrt(q)) - 1, 0, n_w - 4) by integer q = floor(u²), for
  // n_w <= 64: the stencil rows load without waiting for the sqrt (empty: computed from u).
  std::vector<std::uint8_t> w_base;
  std::vector<std::uint8_t> bad_rs;   // per (r, s) stencil: a column without d_rupt
  std::vector<std::uint8_t> bad_rsw;  // per (r, s, w) stencil: a node not ok
};

}  // namespace tables::detail
