#pragma once
// Fast lookups of bridge quantities at (r, s, d) from a BridgeTable.
//
// Scheme: 4-point Lagrange (cubic) interpolation in each of the mapped axis
// coordinates x_r, x_s and w, i.e. a 4×4×4 tensor stencil of the nodes around
// the point; at the first/last cell of an axis the stencil is shifted inwards
// (still cubic, never extrapolating beyond the table). The rupture surface
// d_rupt(r, s) is interpolated with the same 4×4 (r, s) weights, then the gap
// is mapped to w = sqrt((d_rupt - d) / span) (span = gap_span(), bridge_table.hpp)
// with that interpolated d_rupt: rupture happens exactly at the interpolated
// surface, values there are those of the w = 0 nodes, and no value is ever
// blended with "no bridge". The result is continuous; its derivatives jump by
// O(h³) at cell faces. Interpolation error is O(h⁴) in each direction.
//
// Fields whose held nodes all have one strict sign (force, volume, areas, d_rupt,
// most tensor components) are interpolated as ln|v| and exponentiated: bridge
// quantities follow power laws in s and r, which are nearly linear in the
// log-mapped axes once their logarithm is taken, so the cubic error drops by
// orders of magnitude for the cost of one exp per field. A field that changes
// sign (volume - lens at deep overlaps of tiny bridges) but whose rupture
// nodes share one sign is interpolated as v / v(w = 0) times the column scale
// v(w = 0), itself interpolated in ln.
//
// Lookups never allocate, throw or dispatch virtually; each costs one log per
// log-mapped axis, one sqrt, one division and 64 nodes per field. The kernels
// are compiled for SSE2, AVX2+FMA and AVX-512F and chosen once, at construction;
// their exp and log are within 1 ulp of libm.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "tables/bridge_table.hpp"
#include "tables/field_mask.hpp"
#include "tables/fields.hpp"

namespace tables {

/// Result of a lookup. On anything but kOk the requested outputs are set to 0.
enum class LookupStatus : std::uint8_t {
  kOk = 0,          ///< a bridge exists at (r, s, d); outputs are interpolated
  kNoBridge,        ///< d > d_rupt(r, s): beyond rupture, no bridge (not an error)
  kOutOfRange,      ///< r or s outside the range of this interpolator, or NaN
  kGapBelowRange,   ///< d < d_rupt - span (deeper overlap than tabulated), or d is NaN
  kFailedNode,      ///< the stencil touches a node the generator could not solve
  kFieldNotStored,  ///< a requested field is not held by this interpolator
};
std::string_view to_string(LookupStatus status) noexcept;
/// The status as the CLIs and the Python module name it: "ok" and "no_bridge" (bridgegen
/// solve's names, same meaning), "out_of_range", "gap_below_range", "failed_node",
/// "field_not_stored".
std::string_view status_name(LookupStatus status) noexcept;

/// What is interpolated: the stored values, or ln|v| for fields whose held
/// nodes all share one strict sign (see the header comment).
enum class ValueMapping : std::uint8_t {
  kLogWhereSigned,  ///< default: ln|v| for single-signed fields and d_rupt
  kLinear,          ///< the values themselves
};

/// Table attribute (double, 1) of generators whose `volume` includes the
/// overlap lens (fields.hpp lens_volume): the interpolator then works on
/// volume - lens, smooth through contact, and adds the lens back.
inline constexpr const char* kVolumeIncludesLensAttribute = "volume_includes_lens";

/// A rectangle of (r, s) a scene needs: r = R2/R1, s = u_c R1/γ, bounds inclusive.
struct SceneRange {
  double ratio_min = 1.0;
  double ratio_max = 1.0;
  double suction_min = 0.0;
  double suction_max = 0.0;
};

/// The (r, s) half of a lookup, reusable for every gap of one sphere pair at
/// fixed suction (a DEM can keep one per bridge and skip the log and the d_rupt
/// interpolation). Only valid with the Interpolator that made it.
struct PairPoint {
  LookupStatus status = LookupStatus::kOutOfRange;
  // The members below are meaningful only when status is kOk. A default-built
  // PairPoint leaves them uninitialised (every lookup builds one, and filling
  // them is not free); prepare() zeroes them on its failure paths.
  // force(pair, d) needs no division: the span's is in gap_scale.
  std::uint32_t row;   ///< index of the stencil's first (r, s) node in the held grid
  std::uint32_t cell;  ///< index of the (r, s) stencil in the failed-node map
  double rupture_gap;  ///< interpolated d_rupt(r, s) = D_rupt/R1
  double span;         ///< gap_span(d_rupt, gap_min, overlap_factor): d_rupt - deepest gap
  double gap_scale;    ///< (n_w - 1)² / span: w-node coordinate = sqrt((d_rupt - d) gap_scale)
  double ratio;        ///< r, for the lens volume added back to volume
  double weight_r[4];  ///< Lagrange weights of the 4 ratio nodes
  double weight_s[4];  ///< Lagrange weights of the 4 suction nodes
};

/// The gap half of the force lookups of one pair at fixed (r, s), for gaps that drift: the
/// pair's rupture gap and gap scale (copied from the PairPoint) and the interpolated force on
/// one unit interval [k, k + 1) of the w-node coordinate u = sqrt((d_rupt - d) gap_scale)
/// (k = floor(u) in [0, n_w - 2]; the last interval includes u = n_w - 1) as a degree-4
/// polynomial in τ = u - (k + 1/2): F/(γ R1) = Σ_i coef[i] τ^i. On one interval the
/// interpolant is a fixed function of u (its w stencil does not change there: the exp of a
/// cubic, or the cubic itself with ValueMapping::kLinear); the polynomial interpolates it at
/// the 5 Chebyshev nodes of [k, k + 1]. While the gap stays in the interval (a DEM bridge
/// stays in one for many steps) a lookup is one sqrt and 4 FMAs: no weights, no exp, no
/// table read; otherwise the cell is refitted from the pair (the (r, s) contraction at the
/// interval's 4 w nodes, 16 rows, then 5 exps).
///
/// Accuracy contract: the force through a cell is a function of (pair, d) alone, the same bits
/// whatever the cell held before (fresh or reused cell, any trajectory), batched or not, with
/// AVX2 or AVX-512 (SSE2: rounding apart). It is not force(pair, d)'s bits but differs from it
/// by the fit's error, at most max|F⁽⁵⁾| / (5! 2⁹) on the interval (the Chebyshev bound on a
/// unit interval). For F = ±exp(g), g the cubic in u, that is a relative
/// |g'⁵ + 10 g'³ g'' + 15 g' g''² + 10 g'² g''' + 10 g'' g'''| / 61440 (times the interval's
/// max/min of F) plus ~1e-15 of rounding: small on tables with enough w nodes for their
/// columns' curvature, larger on coarse or strongly curved columns. Statuses are
/// force(pair, d)'s: kNoBridge for d > rupture_gap exactly, kGapBelowRange below the deepest
/// gap or for a NaN d, kFailedNode when the interval's stencil touches a failed node (checked
/// at refit). One cache line. Default-built empty; valid only
/// with the Interpolator and the PairPoint it was filled from: reset it (GapCell{}) whenever
/// the PairPoint is prepared again.
struct alignas(64) GapCell {
  double rupture_gap;          ///< PairPoint::rupture_gap (D_rupt/R1)
  double gap_scale;            ///< PairPoint::gap_scale: u² = (rupture_gap - d) gap_scale
  double coef[5];              ///< F/(γ R1) = Σ_i coef[i] τ^i on it, τ = u - (interval + 1/2)
  std::int32_t interval = -1;  ///< k of the fitted interval [k, k + 1); -1: empty (filled at
                               ///< the next lookup)
};
static_assert(sizeof(GapCell) == 64, "GapCell is one cache line");

namespace detail {
struct LookupData;
}  // namespace detail

/// Holds, in a layout made for lookups, the nodes of a BridgeTable in an (r, s)
/// range for a set of fields. Immutable; lookups are const, noexcept and
/// thread-safe. Results inside a slice are bit-identical to those of the full
/// table, because a slice keeps exactly the nodes the full table's stencils use
/// there and locates cells in the full table's coordinates.
class Interpolator {
 public:
  /// The whole table, with the given fields. Throws std::runtime_error if the
  /// table does not validate.
  explicit Interpolator(const BridgeTable& table, FieldMask fields = FieldMask::all(),
                        ValueMapping mapping = ValueMapping::kLogWhereSigned);
  /// A scene slice: only the nodes needed for `range`, only `fields`. Lookups
  /// outside `range` return kOutOfRange. Throws std::runtime_error if the table
  /// does not cover `range` (the message gives both ranges) or is invalid.
  Interpolator(const BridgeTable& table, const SceneRange& range, FieldMask fields,
               ValueMapping mapping = ValueMapping::kLogWhereSigned);

  Interpolator(Interpolator&&) noexcept;
  Interpolator& operator=(Interpolator&&) noexcept;
  ~Interpolator();

  double theta() const { return theta_; }
  double gap_min() const;
  /// Fields available to lookups (rupture_gap always is).
  FieldMask fields() const { return fields_; }
  /// The (r, s) range lookups accept.
  SceneRange range() const;
  /// (r, s) nodes held (a slice holds fewer than its table).
  int ratio_nodes() const;
  int suction_nodes() const;
  int w_nodes() const;
  /// Heap bytes held (node arrays, rupture surface, failure and stencil maps).
  std::size_t memory_bytes() const;
  /// True when lookups use the AVX2+FMA kernels (chosen at construction from
  /// the CPU; PENDULAR_TABLES_NO_AVX2=1 forces SSE2). Results differ from the
  /// SSE2 kernels only by rounding (~1e-16 relative).
  bool uses_avx2() const { return avx2_; }
  /// True when, on top of AVX2, the all-fields lookups use 8-lane AVX-512F
  /// registers (PENDULAR_TABLES_NO_AVX512=1 turns them off). Same bits as AVX2.
  bool uses_avx512() const { return avx512_; }

  bool covers(const SceneRange& range) const;
  /// Scene-setup check: throws std::runtime_error naming θ, the needed and the
  /// available ranges when `range` is not covered.
  void require_covers(const SceneRange& range) const;

  // --- Lookups. r = R2/R1, s = u_c R1/γ, d = D/R1; outputs dimensionless as
  // in fields.hpp. noexcept, allocation-free. ---

  /// Force F/(γ R1) only (the fast path; kFieldNotStored if force isn't held).
  LookupStatus force(double r, double s, double d, double& force) const noexcept;
  /// force(r[k], s[k], d[k], force[k]) for k < n (n >= 0), statuses in status[k]: the same
  /// bits, with the stages of 8 lookups at a time overlapped and, with AVX2, the (r, s) halves
  /// of 4 in SIMD lanes, with AVX-512 both halves of 8 (throughput rather than latency).
  void force(int n, const double* r, const double* s, const double* d, double* force,
             LookupStatus* status) const noexcept;
  /// Every held field (others in `out` are left untouched).
  LookupStatus lookup(double r, double s, double d, BridgeQuantities& out) const noexcept;
  /// The fields of `mask` (others untouched); kFieldNotStored if one isn't held.
  LookupStatus lookup(double r, double s, double d, FieldMask mask,
                      BridgeQuantities& out) const noexcept;
  /// lookup(r[k], s[k], d[k], mask, out[k]) for k < n (n >= 0), statuses in status[k]: the
  /// same bits, statuses and zeroed outputs (fields outside `mask` untouched). Per block of
  /// 16 points (8 without AVX-512): the (r, s) halves in SIMD lanes as in force(n, r, s, d,
  /// ...), then the gap halves, then the contractions, so that independent lookups overlap
  /// (throughput rather than latency).
  void lookup(int n, const double* r, const double* s, const double* d, FieldMask mask,
              BridgeQuantities* out, LookupStatus* status) const noexcept;
  /// Interpolated rupture gap d_rupt(r, s) = D_rupt/R1: d > it means no bridge.
  LookupStatus rupture_gap(double r, double s, double& rupture_gap) const noexcept;

  /// The (r, s) half of a lookup (status kOutOfRange or kFailedNode if unusable).
  PairPoint prepare(double r, double s) const noexcept;
  /// Same results as the (r, s, d) overloads, bit for bit.
  LookupStatus force(const PairPoint& pair, double d, double& force) const noexcept;
  /// force(pair, d)'s status and, within the fit's error (see GapCell), its force, from the
  /// polynomial in `cell`, refitted when d leaves its interval. The result depends on (pair, d)
  /// alone, never on what the cell held before (a filled cell does not consult pair.status, so it
  /// must come from this `pair`).
  LookupStatus force(const PairPoint& pair, GapCell& cell, double d, double& force) const noexcept;
  /// n >= 0 of those at once (lookup k: *pairs[k] with the cell *cells[k] filled from it, d[k],
  /// into force[k] and status[k]; force 0 where the status is not kOk; distinct cells): the
  /// single calls' bits and statuses, the cells that stay in their intervals 8 (AVX-512) or 4
  /// (AVX2) at a time in SIMD lanes. For a DEM's bridges, a chunk at a time.
  void force(int n, const PairPoint* const* pairs, GapCell* const* cells, const double* d,
             double* force, LookupStatus* status) const noexcept;
  LookupStatus lookup(const PairPoint& pair, double d, FieldMask mask,
                      BridgeQuantities& out) const noexcept;

 private:
  void build_(const BridgeTable& table, const SceneRange& range, FieldMask fields,
              ValueMapping mapping);
  void fill_(detail::LookupData& t, const BridgeTable& table, const SceneRange& range,
             FieldMask fields, ValueMapping mapping);
  const detail::LookupData& lookup_data_() const noexcept;
  detail::LookupData& lookup_data_() noexcept;

  double theta_ = 0;
  FieldMask fields_;
  bool avx2_ = false;    // AVX2+FMA kernels (CPU check at construction)
  bool avx512_ = false;  // and AVX-512F for the all-fields contraction
  // The nodes and parameters the lookups read (detail::LookupData, built in place by the
  // constructors): held inline, so that a lookup reaches them without an indirection.
  static constexpr std::size_t kDataBytes = 1024;
  alignas(64) std::byte data_[kDataBytes];
};

}  // namespace tables
