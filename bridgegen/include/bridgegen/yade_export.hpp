#pragma once
// Capillary files for Yade's Law2_ScGeom_CapillaryPhys_Capillarity, from the exact solver.
//
// Yade's files are dimensionless with the *larger* radius R2 (not R1 as the rest of this
// project): distance D/R2, capillary pressure u_c R2/γ, volume V/R2³, force F/(2π γ R2)
// (> 0 attractive), filling angles δ1 (smaller sphere) and δ2 (larger sphere) in degrees, and
// nn11 = ∫ n1 n1 dS / R2², nn33 = ∫ n3 n3 dS / R2² over the liquid-gas interface (3: the
// bridge axis). One file per radius ratio r = R2/R1, named "M(r=<r>)<suffix>":
//
//     r
//     <number of distance blocks>
//     <rows of block 1> 0 0 0 0 0 0 0      one block per distance, increasing
//     D P V F delta1 delta2 nn11 nn33      one row per pressure, increasing
//     ...
//
// The grid is the historical one of Yade's generator (examples/capillaryLaplaceYoung,
// writesCapFile.m): distances uniform in [0, D_max], D_max the rupture distance at zero
// pressure; pressures 0, then geometric from 0.002 up to the pressure at which the contact
// bridge has a mean filling angle of 0.7°; a block holds the pressures with a bridge at its
// distance.

#include <array>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "bridgegen/batch.hpp"
#include "bridgegen/bridge_solver.hpp"
#include "tables/fields.hpp"

namespace bridge {

/// The radius ratios of Yade's distributed set, the ten files its capillary law loads.
inline constexpr std::array<double, 10> kYadeRatios{1.0, 1.1, 1.25, 1.5, 1.75,
                                                    2.0, 3.0, 4.0,  5.0, 10.0};

/// What `export_yade` writes and how densely.
struct YadeExportOptions {
  double theta_deg = 0.0;  ///< contact angle [degrees], [0, 80]
  std::vector<double> ratios{kYadeRatios.begin(), kYadeRatios.end()};  ///< R2/R1, increasing
  int distances = 80;             ///< distance blocks per file (nValDist), [2, 100000]
  int pressures = 350;            ///< pressures per distance at most (nValUc), [3, 100000]
  double first_pressure = 0.002;  ///< second pressure of the geometric sequence, u_c R2/γ
  /// Largest pressure: the first of the generator's sequence (its initial guess, then ×1.2,
  /// rounded down) whose contact bridge has a mean filling angle at most this [degrees].
  double contact_filling_angle = 0.7;
  std::string suffix;  ///< appended to each file name (Yade's suffCapFiles)
  SolverOptions solver;
  int threads = 0;  ///< 0: all cores

  /// Throws std::invalid_argument naming the option and its allowed range.
  void validate() const;
};

/// One line of a capillary file, in Yade's units (see the header comment).
struct YadeRow {
  double distance = 0;  ///< D/R2
  double pressure = 0;  ///< u_c R2/γ
  double volume = 0;    ///< V/R2³
  double force = 0;     ///< F/(2π γ R2)
  double delta1 = 0;    ///< filling angle on the smaller sphere [degrees]
  double delta2 = 0;    ///< filling angle on the larger sphere [degrees]
  double nn11 = 0;      ///< ∫ n1 n1 dS / R2² (transverse)
  double nn33 = 0;      ///< ∫ n3 n3 dS / R2² (axial)
};

/// The solver's quantities (R1 units, radians) at gap D/R2 = `distance` and pressure
/// u_c R2/γ = `pressure`, in Yade's units.
YadeRow to_yade_row(const tables::BridgeQuantities& quantities, double ratio, double distance,
                    double pressure);

/// The axes of one file.
struct YadeGrid {
  double ratio = 1.0;
  double rupture_distance = 0;       ///< D_max: rupture at zero pressure, /R2
  double max_pressure = 0;           ///< last pressure, u_c R2/γ
  double contact_filling_angle = 0;  ///< mean filling angle of the contact bridge there [deg]
  std::vector<double> distances;     ///< D/R2, uniform in [0, D_max]
  std::vector<double> pressures;     ///< u_c R2/γ: 0, first_pressure, ..., max_pressure
};

/// The grid of ratio `ratio` (one rupture search and a few contact solves).
YadeGrid yade_grid(double ratio, const YadeExportOptions& options, BridgeSolver& solver);

/// One capillary file and how it was obtained.
struct YadeFile {
  YadeGrid grid;
  std::vector<std::vector<YadeRow>> blocks;  ///< per distance, rows by increasing pressure
  long rows = 0;
  long failed = 0;    ///< points inside the rupture distance the solver could not solve
  long profiles = 0;  ///< profile integrations
};

/// Solves every file's grid, in parallel over (ratio, pressure) families. `progress` counts
/// families. Throws std::invalid_argument on bad options, std::runtime_error if a grid cannot
/// be built (no rupture at zero pressure, or no contact bridge at the first pressure).
std::vector<YadeFile> export_yade(const YadeExportOptions& options,
                                  const ProgressCallback& progress = {});

/// "M(r=1.25)" + suffix: the ratio in its shortest decimal form, as Yade's law names them.
std::string yade_file_name(double ratio, const std::string& suffix);

/// Writes one file in Yade's layout (full double precision, tab separated).
void write_yade_file(const YadeFile& file, std::ostream& out);

/// Writes every file into `directory` (created if missing), each atomically (written to a
/// temporary name in the directory, then renamed). Returns the paths written.
std::vector<std::filesystem::path> write_yade_files(const std::vector<YadeFile>& files,
                                                    const std::filesystem::path& directory,
                                                    const std::string& suffix);

}  // namespace bridge
