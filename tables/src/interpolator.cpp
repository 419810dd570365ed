#include "tables/interpolator.hpp"

#include <sys/mman.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <new>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "fast_math.hpp"
#include "interpolator_data.hpp"
#include "interpolator_kernels.hpp"
#include "text.hpp"

namespace tables {

using detail::concat;

std::string_view to_string(LookupStatus status) noexcept {
  switch (status) {
    case LookupStatus::kOk:
      return "ok";
    case LookupStatus::kNoBridge:
      return "no bridge (gap beyond rupture)";
    case LookupStatus::kOutOfRange:
      return "r or s out of the table range";
    case LookupStatus::kGapBelowRange:
      return "gap below the tabulated minimum";
    case LookupStatus::kFailedNode:
      return "stencil touches a failed node";
    case LookupStatus::kFieldNotStored:
      return "field not held by this interpolator";
  }
  return "unknown";
}

namespace {

bool env_set(const char* name) {
  const char* value = std::getenv(name);
  return value != nullptr && *value != '\0' && *value != '0';
}

bool cpu_has_avx2_fma() {
  return !env_set("PENDULAR_TABLES_NO_AVX2") && fast_math::cpu_has_avx2_fma();
}

bool cpu_has_avx512f() {
  return !env_set("PENDULAR_TABLES_NO_AVX512") && fast_math::cpu_has_avx512f();
}

// Calls `function` of the kernel set chosen at construction.
#if defined(__x86_64__)
#define TABLES_DISPATCH_ON(avx2, avx512, function, ...)                          \
  ((avx512) ? detail::Kernels<detail::KernelSet::kAvx512>::function(__VA_ARGS__) \
   : (avx2) ? detail::Kernels<detail::KernelSet::kAvx2>::function(__VA_ARGS__)   \
            : detail::Kernels<detail::KernelSet::kSse2>::function(__VA_ARGS__))
#else
#define TABLES_DISPATCH_ON(avx2, avx512, function, ...) \
  detail::Kernels<detail::KernelSet::kSse2>::function(__VA_ARGS__)
#endif
#define TABLES_DISPATCH(function, ...) TABLES_DISPATCH_ON(avx2_, avx512_, function, __VA_ARGS__)

}  // namespace

namespace detail {

namespace {
constexpr std::size_t kHugePage = std::size_t{2} << 20;
constexpr std::size_t kHugeFrom = 2 * kHugePage;  // smaller arrays: plain 64-byte alignment
}  // namespace

template <class T>
T* NodeAllocator<T>::allocate(std::size_t n) {
  const std::size_t bytes = n * sizeof(T);
  const std::size_t align = bytes >= kHugeFrom ? kHugePage : 64;
  const std::size_t rounded = (bytes + align - 1) / align * align;
  void* p = std::aligned_alloc(align, rounded);
  if (p == nullptr) throw std::bad_alloc();
#if defined(MADV_HUGEPAGE)
  if (align == kHugePage) madvise(p, rounded, MADV_HUGEPAGE);  // a hint: failure is harmless
#endif
  return static_cast<T*>(p);
}

template <class T>
void NodeAllocator<T>::deallocate(T* p, std::size_t) noexcept {
  std::free(p);
}

template struct NodeAllocator<double>;

}  // namespace detail

const detail::LookupData& Interpolator::lookup_data_() const noexcept {
  return *std::launder(reinterpret_cast<const detail::LookupData*>(data_));
}

detail::LookupData& Interpolator::lookup_data_() noexcept {
  return *std::launder(reinterpret_cast<detail::LookupData*>(data_));
}

Interpolator::Interpolator(const BridgeTable& table, FieldMask fields, ValueMapping mapping) {
  build_(table,
         {table.ratio_axis().min(), table.ratio_axis().max(), table.suction_axis().min(),
          table.suction_axis().max()},
         fields, mapping);
}

Interpolator::Interpolator(const BridgeTable& table, const SceneRange& range, FieldMask fields,
                           ValueMapping mapping) {
  build_(table, range, fields, mapping);
}

Interpolator::Interpolator(Interpolator&& other) noexcept
    : theta_(other.theta_), fields_(other.fields_), avx2_(other.avx2_), avx512_(other.avx512_) {
  new (data_) detail::LookupData(std::move(other.lookup_data_()));
}

Interpolator& Interpolator::operator=(Interpolator&& other) noexcept {
  theta_ = other.theta_;
  fields_ = other.fields_;
  avx2_ = other.avx2_;
  avx512_ = other.avx512_;
  lookup_data_() = std::move(other.lookup_data_());
  return *this;
}

Interpolator::~Interpolator() {
  lookup_data_().~LookupData();
}

namespace {
/// The axis map of the held nodes of `axis` for values in [lo, hi]: first and count the held
/// nodes (full-table index of the first). The nodes are chosen with the lookups' own log and
/// stencils (those of the kernel set `avx2`/`avx512` choose).
detail::AxisMap make_axis_map(const Axis& axis, double lo, double hi, bool avx2, bool avx512,
                              int& first, int& count) {
  detail::AxisMap m;
  m.lo = lo;
  m.hi = hi;
  m.offset = axis.offset();
  m.log = axis.mapping() == AxisMapping::kLog;
  // The end points mapped with the lookups' own log, so that a value at the
  // first node maps exactly to it.
  auto map = [&](double v) { return TABLES_DISPATCH_ON(avx2, avx512, mapped_value, m, v); };
  m.x0 = map(axis.min());
  m.inv_h = (axis.size() - 1) / (map(axis.max()) - m.x0);
  m.last_base = axis.size() - 4;
  // Hold exactly the nodes of the stencils of values in [lo, hi].
  auto base = [&](double v) { return TABLES_DISPATCH_ON(avx2, avx512, stencil_base, m, v); };
  first = base(lo);
  const int last = base(hi) + 3;
  count = last - first + 1;
  m.first = first;
  m.local_last = count - 4;
  return m;
}
}  // namespace

namespace {
// Tables of real bridges say so: their volume includes the overlap lens.
bool table_volume_includes_lens(const BridgeTable& table) {
  const auto it = table.attributes().find(kVolumeIncludesLensAttribute);
  return it != table.attributes().end() && std::holds_alternative<double>(it->second) &&
         std::get<double>(it->second) != 0.0;
}
}  // namespace

void Interpolator::build_(const BridgeTable& table, const SceneRange& range, FieldMask fields,
                          ValueMapping mapping) {
  static_assert(sizeof(detail::LookupData) <= kDataBytes &&
                alignof(detail::LookupData) <= alignof(Interpolator));
  detail::LookupData& t = *new (data_) detail::LookupData();
  try {
    fill_(t, table, range, fields, mapping);
  } catch (...) {
    t.~LookupData();
    throw;
  }
}

void Interpolator::fill_(detail::LookupData& t, const BridgeTable& table, const SceneRange& range,
                         FieldMask fields, ValueMapping mapping) {
  table.validate();
  avx2_ = cpu_has_avx2_fma();
  avx512_ = avx2_ && cpu_has_avx512f();
  theta_ = table.theta();
  t.gap_min = table.gap_min();
  t.overlap_factor = table.overlap_factor();
  const Axis& ratio = table.ratio_axis();
  const Axis& suction = table.suction_axis();
  const bool ordered = range.ratio_min <= range.ratio_max && range.suction_min <= range.suction_max;
  if (!ordered || !ratio.contains(range.ratio_min) || !ratio.contains(range.ratio_max) ||
      !suction.contains(range.suction_min) || !suction.contains(range.suction_max)) {
    throw std::runtime_error(
        concat("the bridge table for theta = ", theta_ * 180 / std::numbers::pi,
               " deg covers r in [", ratio.min(), ", ", ratio.max(), "] and s in [", suction.min(),
               ", ", suction.max(), "], but the scene needs r in [", range.ratio_min, ", ",
               range.ratio_max, "] and s in [", range.suction_min, ", ", range.suction_max, "]"));
  }
  int first_r = 0;
  int first_s = 0;
  t.map_r = make_axis_map(ratio, range.ratio_min, range.ratio_max, avx2_, avx512_, first_r, t.m_r);
  t.map_s =
      make_axis_map(suction, range.suction_min, range.suction_max, avx2_, avx512_, first_s, t.m_s);
  t.n_w = table.w_size();
  t.inv_h_w = table.w_axis().inv_spacing();
  t.cell_u_max = (t.n_w - 1) * (1.0 - 0x1p-44);
  t.w_base.clear();
  if (t.n_w <= 64) {
    const int last = t.n_w - 1;
    t.w_base.resize(static_cast<std::size_t>(last) * static_cast<std::size_t>(last) + 1);
    int root = 0;  // floor(sqrt(q))
    for (int q = 0; q <= last * last; ++q) {
      while ((root + 1) * (root + 1) <= q) ++root;
      t.w_base[static_cast<std::size_t>(q)] =
          static_cast<std::uint8_t>(std::clamp(root - 1, 0, t.n_w - 4));
    }
  }

  fields_ = fields.with(Field::kRuptureGap);
  t.packed_count = 0;
  t.force_slot = -1;
  t.volume_slot = -1;
  for (std::size_t i = 0; i < kQuantityCount; ++i) {
    const Field f = field_at(i);
    if (f == Field::kRuptureGap || !fields_.contains(f)) continue;
    if (f == Field::kForce) t.force_slot = t.packed_count;
    if (f == Field::kVolume && table_volume_includes_lens(table)) t.volume_slot = t.packed_count;
    t.packed_fields[t.packed_count++] = static_cast<std::uint8_t>(i);
  }
  // Pad to the kernel's lane count (the padding slots hold zeros).
  const int lanes = avx2_ ? 4 : 2;
  t.packed_stride =
      t.packed_count <= 1 ? t.packed_count : (t.packed_count + lanes - 1) / lanes * lanes;

  const auto m_r = static_cast<std::size_t>(t.m_r);
  const auto m_s = static_cast<std::size_t>(t.m_s);
  const auto n_w = static_cast<std::size_t>(t.n_w);
  const auto stride = static_cast<std::size_t>(t.packed_stride);
  const bool force_alone = t.packed_count == 1 && t.force_slot == 0;  // then t.packed is t.force
  t.rupture.assign(m_r * m_s, 0.0);
  t.force.assign(t.force_slot >= 0 ? m_r * m_s * n_w : 0, 0.0);
  t.packed.assign(force_alone ? 0 : m_r * m_s * n_w * stride, 0.0);
  std::vector<std::uint8_t> node_bad(m_r * m_s * n_w, 0);
  std::vector<std::uint8_t> column_bad(m_r * m_s, 0);
  t.has_failures = false;
  for (std::size_t lr = 0; lr < m_r; ++lr) {
    for (std::size_t ls = 0; ls < m_s; ++ls) {
      const int gr = first_r + static_cast<int>(lr);
      const int gs = first_s + static_cast<int>(ls);
      const std::size_t column = lr * m_s + ls;
      const double d_rupt = table.rupture_gap(gr, gs);
      t.rupture[column] = std::isfinite(d_rupt) ? d_rupt : 0.0;
      column_bad[column] = !std::isfinite(d_rupt);
      for (std::size_t iw = 0; iw < n_w; ++iw) {
        const std::size_t node = column * n_w + iw;
        const int i_w = static_cast<int>(iw);
        if (table.node_status(gr, gs, i_w) != NodeStatus::kOk) {
          node_bad[node] = 1;  // values stay 0: never used, the failure map guards them
          t.has_failures = true;
          continue;
        }
        const BridgeQuantities& q = table.node_quantities(gr, gs, i_w);
        if (t.force_slot >= 0) t.force[node] = q.force;
        if (force_alone) continue;
        for (int k = 0; k < t.packed_count; ++k) {
          t.packed[node * stride + static_cast<std::size_t>(k)] =
              q.*kQuantities[t.packed_fields[k]].member;
        }
        if (t.volume_slot >= 0) {
          t.packed[node * stride + static_cast<std::size_t>(t.volume_slot)] -=
              lens_volume(table.ratio_axis().value(gr), table.gap_at(gr, gs, i_w));
        }
      }
    }
  }
  // Log mode: a field goes to ln|v| when every ok node of the table (not only
  // the held ones, so that a slice maps values as its table does) has the
  // same strict sign.
  auto sign_of_field = [&](std::size_t field) -> std::int8_t {
    if (mapping == ValueMapping::kLinear) return 0;
    const bool lens = field == field_index(Field::kVolume) && t.volume_slot >= 0;
    bool positive = true;
    bool negative = true;
    for (int i_r = 0; i_r < table.ratio_size(); ++i_r) {
      for (int i_s = 0; i_s < table.suction_size(); ++i_s) {
        for (int i_w = 0; i_w < table.w_size(); ++i_w) {
          if (table.node_status(i_r, i_s, i_w) != NodeStatus::kOk) continue;
          double v = table.node_quantities(i_r, i_s, i_w).*kQuantities[field].member;
          if (lens) v -= lens_volume(table.ratio_axis().value(i_r), table.gap_at(i_r, i_s, i_w));
          positive &= v > 0.0;
          negative &= v < 0.0;
        }
      }
    }
    return static_cast<std::int8_t>(positive ? 1 : negative ? -1 : 0);
  };
  auto to_log = [](double v, std::int8_t sign) { return std::log(sign * v); };
  if (t.force_slot >= 0) {
    t.force_log = sign_of_field(field_index(Field::kForce));
    if (t.force_log != 0) {
      for (std::size_t node = 0; node < t.force.size(); ++node) {
        if (node_bad[node] == 0) t.force[node] = to_log(t.force[node], t.force_log);
      }
    }
  }
  // A signed field (volume - lens, mu_gamma_transverse) whose rupture nodes
  // (w = 0) share one sign is scaled instead: v / v(r, s, w = 0) is O(1) and
  // smooth, the column scale carries the power law and goes through ln.
  auto rupture_sign_of_field = [&](std::size_t field) -> std::int8_t {
    if (mapping == ValueMapping::kLinear) return 0;
    bool positive = true;
    bool negative = true;
    for (int i_r = 0; i_r < table.ratio_size(); ++i_r) {
      for (int i_s = 0; i_s < table.suction_size(); ++i_s) {
        if (!std::isfinite(table.rupture_gap(i_r, i_s))) continue;
        if (table.node_status(i_r, i_s, 0) != NodeStatus::kOk) return 0;
        const double v = table.node_quantities(i_r, i_s, 0).*kQuantities[field].member;
        positive &= v > 0.0;
        negative &= v < 0.0;
      }
    }
    return static_cast<std::int8_t>(positive ? 1 : negative ? -1 : 0);
  };
  const std::size_t columns = m_r * m_s;
  t.scale.clear();
  if (!force_alone) {
    for (int k = 0; k < t.packed_count; ++k) {
      const auto slot = static_cast<std::size_t>(k);
      t.packed_log[k] = sign_of_field(t.packed_fields[k]);
      t.packed_scaled[k] =
          t.packed_log[k] == 0 ? rupture_sign_of_field(t.packed_fields[k]) : std::int8_t{0};
      if (t.packed_scaled[k] != 0) {
        t.packed_scale_offset[k] = static_cast<std::uint32_t>(t.scale.size());
        t.scale.resize(t.scale.size() + columns, 0.0);
        for (std::size_t column = 0; column < columns; ++column) {
          if (column_bad[column] != 0) continue;
          const double v0 = t.packed[column * n_w * stride + slot];
          t.scale[t.packed_scale_offset[k] + column] = std::log(t.packed_scaled[k] * v0);
          for (std::size_t iw = 0; iw < n_w; ++iw) {
            const std::size_t node = column * n_w + iw;
            if (node_bad[node] == 0) t.packed[node * stride + slot] /= v0;
          }
        }
      }
      if (t.packed_log[k] == 0) continue;
      for (std::size_t node = 0; node < node_bad.size(); ++node) {
        if (node_bad[node] == 0) {
          t.packed[node * stride + slot] = to_log(t.packed[node * stride + slot], t.packed_log[k]);
        }
      }
    }
  } else {
    t.packed_log[0] = t.force_log;
  }
  constexpr std::uint64_t kSignBit = 0x8000000000000000ULL;
  t.force_sign = t.force_log < 0 ? kSignBit : 0;
  t.scaled_count = 0;
  for (int k = 0; k < detail::kMaxPackedStride; ++k) {
    t.log_lanes[k] = t.packed_log[k] != 0 ? ~0ULL : 0;
    t.sign_lanes[k] = t.packed_log[k] < 0 ? kSignBit : 0;
    if (k < t.packed_count && t.packed_scaled[k] != 0) {
      t.scaled_slots[t.scaled_count++] = static_cast<std::uint8_t>(k);
    }
  }
  t.rupture_log = mapping == ValueMapping::kLogWhereSigned;
  for (double d_rupt : table.rupture_surface()) t.rupture_log &= !(d_rupt <= 0.0);  // NaN: failed
  if (t.rupture_log) {
    for (std::size_t c = 0; c < t.rupture.size(); ++c) {
      if (column_bad[c] == 0) t.rupture[c] = std::log(t.rupture[c]);
    }
  }
  // Failure maps per stencil start: one byte read tells whether a lookup's
  // 4×4 (r, s) or 4×4×4 stencil touches a column without d_rupt or a failed node.
  const std::size_t c_r = m_r - 3;
  const std::size_t c_s = m_s - 3;
  const std::size_t c_w = n_w - 3;
  t.bad_rs.assign(t.has_failures ? c_r * c_s : 0, 0);
  t.bad_rsw.assign(t.has_failures ? c_r * c_s * c_w : 0, 0);
  if (!t.has_failures) return;
  for (std::size_t br = 0; br < c_r; ++br) {
    for (std::size_t bs = 0; bs < c_s; ++bs) {
      const std::size_t cell = br * c_s + bs;
      for (std::size_t i = 0; i < 4; ++i) {
        for (std::size_t j = 0; j < 4; ++j) {
          const std::size_t column = (br + i) * m_s + bs + j;
          t.bad_rs[cell] |= column_bad[column];
          for (std::size_t bw = 0; bw < c_w; ++bw) {
            for (std::size_t k = 0; k < 4; ++k) {
              t.bad_rsw[cell * c_w + bw] |= node_bad[column * n_w + bw + k];
            }
          }
        }
      }
    }
  }
}

double Interpolator::gap_min() const {
  return lookup_data_().gap_min;
}
int Interpolator::ratio_nodes() const {
  return lookup_data_().m_r;
}
int Interpolator::suction_nodes() const {
  return lookup_data_().m_s;
}
int Interpolator::w_nodes() const {
  return lookup_data_().n_w;
}

SceneRange Interpolator::range() const {
  const detail::LookupData& t = lookup_data_();
  return {t.map_r.lo, t.map_r.hi, t.map_s.lo, t.map_s.hi};
}

std::size_t Interpolator::memory_bytes() const {
  const detail::LookupData& t = lookup_data_();
  return (t.rupture.size() + t.force.size() + t.packed.size() + t.scale.size()) * sizeof(double) +
         t.w_base.size() + t.bad_rs.size() + t.bad_rsw.size();
}

bool Interpolator::covers(const SceneRange& r) const {
  const detail::LookupData& t = lookup_data_();
  return r.ratio_min <= r.ratio_max && r.suction_min <= r.suction_max &&
         r.ratio_min >= t.map_r.lo && r.ratio_max <= t.map_r.hi && r.suction_min >= t.map_s.lo &&
         r.suction_max <= t.map_s.hi;
}

void Interpolator::require_covers(const SceneRange& r) const {
  if (covers(r)) return;
  const detail::LookupData& t = lookup_data_();
  throw std::runtime_error(concat("the bridge table for theta = ", theta_ * 180 / std::numbers::pi,
                                  " deg covers r in [", t.map_r.lo, ", ", t.map_r.hi,
                                  "] and s in [", t.map_s.lo, ", ", t.map_s.hi,
                                  "], but the scene needs r in [", r.ratio_min, ", ", r.ratio_max,
                                  "] and s in [", r.suction_min, ", ", r.suction_max, "]"));
}

// --- Lookups: one branch on the kernel set, then one call. ---

PairPoint Interpolator::prepare(double r, double s) const noexcept {
  PairPoint p;
  TABLES_DISPATCH(prepare_pair, lookup_data_(), r, s, p);
  return p;
}

LookupStatus Interpolator::force(const PairPoint& pair, double d, double& force) const noexcept {
  return TABLES_DISPATCH(force_pair, lookup_data_(), pair, d, force);
}

LookupStatus Interpolator::force(const PairPoint& pair, GapCell& cell, double d,
                                 double& force) const noexcept {
  return TABLES_DISPATCH(force_cell, lookup_data_(), pair, cell, d, force);
}

void Interpolator::force(int n, const PairPoint* const* pairs, GapCell* const* cells,
                         const double* d, double* force, LookupStatus* status) const noexcept {
  TABLES_DISPATCH(force_cells, lookup_data_(), n, pairs, cells, d, force, status);
}

void Interpolator::force(int n, const double* r, const double* s, const double* d, double* force,
                         LookupStatus* status) const noexcept {
  TABLES_DISPATCH(force_points, lookup_data_(), n, r, s, d, force, status);
}

LookupStatus Interpolator::force(double r, double s, double d, double& force) const noexcept {
  return TABLES_DISPATCH(force_rsd, lookup_data_(), r, s, d, force);
}

LookupStatus Interpolator::lookup(const PairPoint& pair, double d, FieldMask mask,
                                  BridgeQuantities& out) const noexcept {
  return TABLES_DISPATCH(lookup_pair, lookup_data_(), fields_, pair, d, mask, out);
}

LookupStatus Interpolator::lookup(double r, double s, double d, FieldMask mask,
                                  BridgeQuantities& out) const noexcept {
  return TABLES_DISPATCH(lookup_rsd, lookup_data_(), fields_, r, s, d, mask, out);
}

void Interpolator::lookup(int n, const double* r, const double* s, const double* d, FieldMask mask,
                          BridgeQuantities* out, LookupStatus* status) const noexcept {
  TABLES_DISPATCH(lookup_points, lookup_data_(), fields_, n, r, s, d, mask, out, status);
}

LookupStatus Interpolator::lookup(double r, double s, double d,
                                  BridgeQuantities& out) const noexcept {
  return lookup(r, s, d, fields_, out);
}

LookupStatus Interpolator::rupture_gap(double r, double s, double& rupture_gap) const noexcept {
  const PairPoint p = prepare(r, s);
  rupture_gap = p.status == LookupStatus::kOk ? p.rupture_gap : 0.0;
  return p.status;
}

}  // namespace tables
