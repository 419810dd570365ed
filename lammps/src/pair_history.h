#pragma once
// The per-pair history of pair style pendular in FixNeighHistory's pages (pair_pendular.h): its
// layout in doubles, and dem's PairState copied in and out. Internal to the module; it includes
// no LAMMPS header and no fmt.

#include <cstddef>
#include <cstring>

#include "dem/model.hpp"
#include "dem/vec3.hpp"
#include "tables/interpolator.hpp"

namespace pendular::lammps::history {

using dem::PairState;
using dem::Vec3;

// Per-pair history, in doubles. The PairState comes first, byte for byte as dem holds it; a wet
// style adds the cache of the bridge's table lookup (its GapCell and PairPoint, valid for the
// suction and interpolator they were made with: the two keys). The point comes last: a lookup
// whose cell holds the gap reads the first 19 doubles only.
inline constexpr int kStateSize = sizeof(PairState) / sizeof(double);  // 9
inline constexpr int kKeySuction = kStateSize;     // u_c of the cached lookup (Pa)
inline constexpr int kKeyEpoch = kKeySuction + 1;  // interpolator generation
inline constexpr int kCell = kKeyEpoch + 1;
inline constexpr int kCellSize = sizeof(tables::GapCell) / sizeof(double);  // 8
inline constexpr int kPoint = kCell + kCellSize;
inline constexpr int kPointSize = sizeof(tables::PairPoint) / sizeof(double);  // 14
inline constexpr int kWetHistorySize = kPoint + kPointSize;                    // 33
static_assert(sizeof(tables::PairPoint) % sizeof(double) == 0);
static_assert(alignof(tables::PairPoint) <= alignof(double));
static_assert(sizeof(PairState) == 9 * sizeof(double));

// PairState offsets (dem/model.hpp): shear_force 0-2, normal 3-5, normal_force 6, flags 7.
inline constexpr int kShear = 0, kNormal = 3, kFlags = 7;
static_assert(offsetof(PairState, flags) == kFlags * sizeof(double));

inline Vec3 vec(const double* a) {
  return {a[0], a[1], a[2]};
}

inline void load_state(const double* h, PairState& s) {
  std::memcpy(static_cast<void*>(&s), h, sizeof s);
}
inline void store_state(double* h, const PairState& s) {
  std::memcpy(h, &s, sizeof s);
}

}  // namespace pendular::lammps::history
