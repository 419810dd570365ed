#pragma once
// Coordination numbers counted within a detection distance: the pairs whose surfaces are closer
// than a gap g count as contacts, as in a code that detects interactions at a distance (Yade's
// interaction detection factor). g = 0 counts the overlapping pairs, the contacts of measure().

#include <vector>

#include "dem/simulation.hpp"

namespace dem {

struct DetectionCoordination {
  double gap = 0.0;                 ///< m, a pair counts when its surface gap is below this
  long long pairs = 0;              ///< sphere pairs with |x_i - x_j| - r_i - r_j < gap
  long long wall_pairs = 0;         ///< sphere-wall pairs with a gap below `gap`
  long long rattlers = 0;           ///< spheres with fewer than two such sphere neighbours
  double coordination = 0.0;        ///< z_c of Eq. 12 over these pairs (rattlers excluded)
  double coordination_walls = 0.0;  ///< same with the wall pairs in each sphere's count
                                    ///< (Yade's avgNumInteractions, as measure() counts it)
};

/// z_c (both conventions of measure()) for each detection gap in `gaps` (m, each >= 0), from the
/// positions alone: a cell search of its own, independent of the interaction list (whose reach
/// is the Verlet skin). Throws std::invalid_argument for a negative or non-finite gap.
std::vector<DetectionCoordination> coordination_within(const Simulation& sim,
                                                       const std::vector<double>& gaps);

/// z_c counting the sphere pairs in contact or joined by a capillary bridge (the pair states'
/// flags: a bridge lasts from contact to its rupture gap), and the sphere-wall contacts for
/// coordination_walls; `gap` is NaN. In a dry state, the contacts of measure().
DetectionCoordination coordination_with_bridges(const Simulation& sim);

/// Mean sphere diameter (m), the unit of the gaps in reports (ε D_mean).
double mean_diameter(const Particles& particles);

}  // namespace dem
