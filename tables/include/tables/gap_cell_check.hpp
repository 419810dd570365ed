#pragma once
// How far a GapCell's polynomial force departs from the interpolator's force(pair, d) over a
// range: the check an engine makes before it trusts the cached path (interpolator.hpp, GapCell).

#include "tables/interpolator.hpp"

namespace tables {

/// The largest relative difference between the GapCell force and force(pair, d) at 4096 points
/// of `range` (fixed seed: the same number every time), d uniform between the deepest
/// tabulated gap and rupture.
double gap_cell_fit_error(const Interpolator& table, const SceneRange& range);

}  // namespace tables
