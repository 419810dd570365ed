#pragma once
// The capillary side of pair style pendular, kept free of LAMMPS headers (this translation unit
// uses the project's fmt; the ones that include LAMMPS headers see only LAMMPS's bundled fmt):
// reading and checking the bridge table, cutting the slice a packing needs, and its largest
// rupture distance. Errors are std::runtime_error with a message that names the pair_style
// argument at fault; the pair style turns them into LAMMPS errors.

#include <filesystem>
#include <memory>
#include <string>

#include "tables/bridge_table.hpp"
#include "tables/interpolator.hpp"

namespace pendular::lammps {

/// The table of one contact angle, read from a file (every field kept for the output steps).
struct BridgeFile {
  std::filesystem::path path;
  std::shared_ptr<const tables::BridgeTable> table;  ///< the table for the requested θ
};

/// Reads `path` and picks the table of contact angle `theta_deg` (degrees, within 1e-6).
/// Throws std::runtime_error naming the file, or `theta` with the angles the file holds.
BridgeFile read_bridge_file(const std::filesystem::path& path, double theta_deg);

/// What a packing needs from the table: radii in [radius_min, radius_max] (m), suction in
/// [suction_min, suction_max] (Pa), surface tension γ (N/m).
struct PackingRange {
  double radius_min = 0.0;
  double radius_max = 0.0;
  double suction_min = 0.0;
  double suction_max = 0.0;
  double surface_tension = 0.0;
};

/// The (r, s) rectangle of a packing: r in [1, R_max/R_min], s = u_c R1/γ, widened by 1e-9
/// relative so that the kernel's own rounding of r and s stays inside.
tables::SceneRange packing_range(const PackingRange& p);

/// The interpolator of a packing: the slice of `file` covering `p` (all fields), its largest
/// rupture distance and the engine's cached-force accuracy on it.
struct BridgeModel {
  std::shared_ptr<const tables::Interpolator> table;
  tables::SceneRange range;           ///< (r, s) the slice accepts
  double rupture_distance_max = 0.0;  ///< m, largest D_rupt over the packing's pairs and u_c
  double cell_fit_error = 0.0;        ///< GapCell polynomial against the interpolation
};

/// Above this cell_fit_error the table is refused as too coarse in the gap (dem's limit).
inline constexpr double kMaxCellFitError = 1e-6;

/// Builds the model. Throws std::runtime_error naming the file and the uncovered range
/// ("(r, s) outside the table"), or the gap resolution.
BridgeModel make_bridge_model(const BridgeFile& file, const PackingRange& p);

/// Largest rupture distance D_rupt (m) over pairs of radii in [radius_min, radius_max] and
/// suctions in [suction_min, suction_max], sampled densely on the interpolated surface.
double max_rupture_distance(const tables::Interpolator& table, const PackingRange& p);

/// The suction range (Pa) the slice accepts for the packing's radii: s_min γ / R_min to
/// s_max γ / R_max. Used to check a suction variable each step.
void suction_limits(const BridgeModel& model, const PackingRange& p, double& lo, double& hi);

}  // namespace pendular::lammps
