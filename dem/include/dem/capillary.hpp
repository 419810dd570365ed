#pragma once
// Capillary bridges between spheres (pendular regime, paper §3.1; physics.md §1-2): the model
// settings held by the engine and the per-pair kernel of the force loop. The bridge quantities
// come from an interpolated table (tables/), dimensionless with the smaller radius R1 and γ:
// r = R2/R1 >= 1, s = u_c R1/γ, d = D/R1, F = F*·γ R1.

#include <cstdint>
#include <memory>
#include <numbers>

#include "dem/menisci_fusion.hpp"
#include "dem/model.hpp"
#include "dem/vec3.hpp"
#include "tables/interpolator.hpp"

namespace dem {

/// The capillary model of a simulation: on when `table` is set. Uniform suction u_c = u_n - u_w
/// with u_n = 0 (gauge pressures), uniform contact angle (the table's θ).
struct Capillarity {
  std::shared_ptr<const tables::Interpolator> table;  ///< bridge table slice; null: dry
  double suction = 0.0;                               ///< u_c, Pa (>= 0)
  double surface_tension = 0.0;                       ///< γ_nw, N/m (> 0)

  bool on() const { return table != nullptr; }

  // The largest γ every front end (scenes, the LAMMPS pair style) accepts, in (0, max]: water
  // is 0.073 N/m, molten metals 1 to 2 N/m; above this a value is taken for a unit mistake.
  static constexpr double kMaxSurfaceTension = 10.0;  ///< N/m
};

/// Bridge life-cycle events since the capillary model was switched on (or the last reset).
struct CapillaryCounters {
  std::int64_t created = 0;           ///< bridges formed at a new contact (D <= 0)
  std::int64_t created_at_start = 0;  ///< bridges formed by create_bridges_within_rupture()
  std::int64_t ruptured = 0;          ///< bridges deleted because D > D_rupt
  std::int64_t lost_on_rebuild = 0;   ///< bridges whose pair left the neighbour list (a defect:
                                      ///< the interaction margin must cover the rupture gap)
  std::int64_t lookup_errors = 0;     ///< bridge-steps without a force (failed node, r or s
                                      ///< outside the table): the table does not fit the scene
  std::int64_t deep_overlaps = 0;     ///< bridge-steps with an overlap deeper than tabulated
                                      ///< (force held at the deepest tabulated gap)
};

/// Volume of the lens shared by two overlapping spheres of radii 1 and `ratio` at the
/// dimensionless gap `gap` = D/R1 < 0 (0 when gap >= 0), in units of R1³. The table volume
/// includes it (the true liquid volume); the μUNSAT identity pairs whole caps with V - lens.
inline double lens_volume(double ratio, double gap) {
  const double overlap = -gap;
  if (overlap <= 0.0) return 0.0;
  const double l = 1.0 + ratio + gap;
  return std::numbers::pi * overlap * overlap *
         (l * l + 2.0 * l * (1.0 + ratio) - 3.0 * (ratio - 1.0) * (ratio - 1.0)) / (12.0 * l);
}

/// Deepest gap d = D/R1 the table holds for the pair of `point` (status kOk): d_rupt - span,
/// nudged inwards by a relative 1e-12 so that rounding keeps it inside.
inline double deepest_gap(const tables::PairPoint& point) {
  return point.rupture_gap - point.span * (1.0 - 1e-12);
}

/// Outcome of one bridge evaluation (bit flags), counted by the force loop.
namespace bridge_event {
inline constexpr unsigned kCreated = 1u;      ///< formed at this contact
inline constexpr unsigned kRuptured = 2u;     ///< deleted: beyond the rupture gap
inline constexpr unsigned kError = 4u;        ///< no force: the lookup failed
inline constexpr unsigned kDeepOverlap = 8u;  ///< overlap deeper than tabulated (value held)
}  // namespace bridge_event

namespace detail {
/// The table's radius ratio r = R2/R1 >= 1 of a pair of radii.
inline double radius_ratio(double ri, double rj) {
  return ri < rj ? rj / ri : ri / rj;
}

/// The bridge half of sphere_sphere_wet(), for a pair that has a bridge (set by the caller), in
/// two parts around the table lookup, so that the engine looks up a chunk's bridges at once.
/// bridge_gap: the smaller radius r1 (m) and the gap d = D/R1 of centre distance `dist` (m)
/// and radius sum `rsum` = ri + rj.
[[gnu::always_inline]] inline double bridge_gap(double dist, double rsum, double ri, double rj,
                                                double& r1) {
  r1 = ri < rj ? ri : rj;
  return (dist - rsum) / r1;
}

/// bridge_settle: given the lookup's status `st` and dimensionless force `f` at gap `gap`,
/// deletes the bridge beyond rupture, or sets the state's bridge force and returns it in `fc`
/// (N, attractive along the branch; 0 when the bridge exerts none). A pair whose lookup is not
/// prepared (its GapCell is empty and its PairPoint's status is not kOk) is prepared here, at
/// the radius ratio r = ratio() >= 1, and looked up again: the first step of every bridge,
/// after invalidate_bridge_lookups() (suction or radius change), and, every step, a pair whose
/// preparation fails (out of the table's range, failed nodes: a counted lookup error).
/// (`ratio` is called only then: the common path reads no radius.)
template <class Ratio>
[[gnu::always_inline]] inline unsigned bridge_settle(
    tables::LookupStatus st, double f, double gap, Ratio ratio, double r1,
    const tables::Interpolator& table, double suction_per_radius, double surface_tension,
    PairState& s, tables::PairPoint& point, tables::GapCell& cell, double& fc) {
  // A filled cell implies a prepared point: the point's line is read only when it is empty.
  if (st != tables::LookupStatus::kOk && cell.interval < 0 &&
      point.status != tables::LookupStatus::kOk) [[unlikely]] {
    point = table.prepare(ratio(), suction_per_radius * r1);
    cell = tables::GapCell{};
    st = table.force(point, cell, gap, f);
  }
  if (st == tables::LookupStatus::kOk) [[likely]] {
    if (s.flags & PairState::kBridgeError) [[unlikely]]
      s.flags &= ~PairState::kBridgeError;
    fc = f * surface_tension * r1;
    s.bridge_force = fc;
    return 0;
  }
  fc = 0.0;
  unsigned event = 0;
  if (st == tables::LookupStatus::kNoBridge) {
    s.flags &= ~(PairState::kBridge | PairState::kBridgeError);
    s.bridge_force = 0.0;
    return bridge_event::kRuptured;
  }
  // Deeper overlap than tabulated (the table's gap_min, a few % of R1, is too shallow for
  // the scene's stress): hold the force of the deepest tabulated gap rather than drop the
  // bridge; counted, and warned about at the end of the stage.
  if (st == tables::LookupStatus::kGapBelowRange) [[unlikely]] {
    st = table.force(point, cell, deepest_gap(point), f);
    event |= bridge_event::kDeepOverlap;
  }
  if (st != tables::LookupStatus::kOk) [[unlikely]] {
    s.flags |= PairState::kBridgeError;
    s.bridge_force = 0.0;
    return event | bridge_event::kError;
  }
  s.flags &= ~PairState::kBridgeError;
  fc = f * surface_tension * r1;
  s.bridge_force = fc;
  return event;
}

/// Both parts with a single lookup, the bridge force (fused_value() of the bridge's fusion
/// number under `fusion`) added along the unit normal n (i -> j) to `out`, which holds the
/// contact part.
[[gnu::always_inline]] inline unsigned bridge_update(
    double dist, const Vec3& n, double rsum, double ri, double rj,
    const tables::Interpolator& table, double suction_per_radius, double surface_tension,
    PairState& s, tables::PairPoint& point, tables::GapCell& cell, PairForce& out,
    MenisciFusion fusion, std::uint32_t fusion_number) {
  double r1;
  const double gap = bridge_gap(dist, rsum, ri, rj, r1);
  double f = 0.0, fc;
  const tables::LookupStatus st = table.force(point, cell, gap, f);
  const unsigned event = bridge_settle(
      st, f, gap, [&] { return radius_ratio(ri, rj); }, r1, table, suction_per_radius,
      surface_tension, s, point, cell, fc);
  if (fusion != MenisciFusion::kNone) {
    fc = fused_value(fusion, fusion_number, fc);
    s.bridge_force = fc;
  }
  out.force += fc * n;  // on i, towards j: attractive
  return event;
}
}  // namespace detail

/// A sphere pair (i first, j second) of a wet run: the contact of sphere_sphere_contact (same
/// results bit for bit) plus its capillary bridge. A bridge forms when the spheres touch
/// (D <= 0), is deleted beyond the interpolated rupture gap, and otherwise adds the table force
/// F (attractive, along the branch) to `out`. `point` and `cell` cache the two halves of the table
/// lookup for this pair (tables::GapCell); the point is prepared when its status is not kOk (first
/// bridge of the pair, suction or radius changed). `suction_per_radius` = u_c/γ (1/m), so that s =
/// suction_per_radius · R1; γ in N/m. Never throws or allocates. (The engine runs the same
/// operations for several pairs at once: the contacts, with their bridge forces, in SIMD lanes
/// (contact_lanes.hpp), the bridges' lookups in one batched call.) With a `fusion` mode the
/// bridge force is fused_value() of the bridge's `fusion_number` (menisci_fusion.hpp).
[[gnu::always_inline]] inline unsigned sphere_sphere_wet(
    const Vec3& xi, const Vec3& xj, const Vec3& vi, const Vec3& vj, const Vec3& wi, const Vec3& wj,
    double ri, double rj, const ContactLaw& law, double dt, const tables::Interpolator& table,
    double suction_per_radius, double surface_tension, PairState& s, tables::PairPoint& point,
    tables::GapCell& cell, PairForce& out, MenisciFusion fusion = MenisciFusion::kNone,
    std::uint32_t fusion_number = 0) {
  const Vec3 d = xj - xi;
  const double rsum = ri + rj;
  const double dist2 = norm2(d);
  unsigned event = 0;
  if (!(s.flags & PairState::kBridge)) {
    if (dist2 > rsum * rsum) {  // D > 0 and no bridge: a bridge only forms at contact
      detail::separate(s, out);
      return event;
    }
    s.flags |= PairState::kBridge;
    event = bridge_event::kCreated;
  }
  // One square root and one normal for the contact and the bridge.
  const double dist = std::sqrt(dist2);
  const Vec3 n = (1.0 / dist) * d;
  if (dist2 < rsum * rsum) {
    detail::touching_contact(n, dist, vi, vj, wi, wj, ri, rj, law, dt, s, out);
  } else {
    detail::separate(s, out);
  }
  return event | detail::bridge_update(dist, n, rsum, ri, rj, table, suction_per_radius,
                                       surface_tension, s, point, cell, out, fusion, fusion_number);
}

}  // namespace dem
