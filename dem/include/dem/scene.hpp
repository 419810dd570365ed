#pragma once
// Scene files (TOML): material, sample, numerics, outputs and the protocol stages.
// Every key is validated; see dem/README.md for the full key reference.

#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "dem/generate.hpp"
#include "dem/menisci_fusion.hpp"
#include "dem/model.hpp"

namespace dem {

/// A scene that cannot be used; the message names the key and the allowed values.
class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class StageType { kCompress, kLoad, kSave };

/// What a stage does to the capillary model at its start.
enum class CapillarySwitch { kKeep, kOn, kOff };
/// Where bridges form when a stage starts with capillarity on.
enum class BridgeCreation {
  kContact,        ///< only at contacts (D <= 0), now and later (wetting path, the paper's)
  kWithinRupture,  ///< also at every pair closer than its rupture gap (drying path)
};

struct StageSpec {
  StageType type = StageType::kCompress;
  std::string name;        ///< label in logs and the series file
  double friction = -1.0;  ///< μ set at stage start; < 0 keeps the current one
  double damping = -1.0;   ///< Cundall damping set at stage start, [0, 1); < 0 keeps it
  CapillarySwitch capillary = CapillarySwitch::kKeep;  ///< switch the capillary model
  BridgeCreation bridges = BridgeCreation::kContact;   ///< bridges formed at the stage start
  // compress: isotropic stress servo on all six walls, until equilibrium at `pressure`
  double pressure = 0.0;  ///< Pa, wall stress target (or, see below, σ^cont's)
  /// true: `pressure` is the target of the contact stress σ^cont = Σ - σ^cap (Eq. 2), i.e. the
  /// wall targets are pressure + σ^cap_aa, updated at every check (wet preparations).
  bool contact_pressure = false;
  double max_strain_rate = 10.0;      ///< 1/s, wall speed limit as a strain rate
  double stress_tolerance = 0.01;     ///< max_a |Σ_aa - pressure| / pressure to finish
  double unbalanced_force = 0.01;     ///< unbalanced force ratio to finish
  std::int64_t check_every = 100;     ///< steps between termination checks
  std::int64_t max_steps = 10000000;  ///< the stage gives up (with a warning) after these
  // load: strain-controlled axisymmetric proportional path, paper Eq. 14
  double ratio = 1.0;          ///< R >= 0 (0: dε1 = 0, dε2 = dε3 > 0)
  double strain_rate = 0.0;    ///< 1/s, rate of ||ε||
  double target_strain = 0.0;  ///< ||ε|| at the end of the stage
  // save
  std::string file;  ///< state file, relative to the output directory
};

/// What a run writes into its output directory (besides the save stages' files, which may not
/// take these names).
namespace output_files {
inline constexpr const char* kSeries = "series.csv";
inline constexpr const char* kSnapshots = "snapshots";  ///< directory of the VTU files
inline constexpr const char* kSnapshotIndex = "snapshots.pvd";
inline constexpr const char* kCheckpoint = "checkpoint.state";
inline constexpr const char* kFinalState = "final.state";
inline constexpr const char* kLock = "run.lock";  ///< the running dem's PID (output_lock.hpp)
inline constexpr std::array<const char*, 6> kAll = {kSeries,     kSnapshots,  kSnapshotIndex,
                                                    kCheckpoint, kFinalState, kLock};
}  // namespace output_files

/// One point of the suction schedule.
struct SuctionPoint {
  double time = 0.0;     ///< s, since capillarity was switched on
  double suction = 0.0;  ///< u_c, Pa
};

/// The `[capillary]` section: capillary bridges from an interpolated table (dem/README.md).
struct CapillarySpec {
  /// The largest u_c of the schedule and of Runner::set_suction (Pa): s = u_c R1/γ must stay
  /// within the tables' 1e5.
  static constexpr double kMaxSuction = 1e8;
  /// u_c (Pa) in [0, kMaxSuction], finite: what the scene and Runner::set_suction accept.
  static bool suction_in_range(double u) {
    return std::isfinite(u) && u >= 0.0 && u <= kMaxSuction;
  }

  bool enabled = false;               ///< the section is present (a wet scene)
  std::vector<SuctionPoint> suction;  ///< u_c schedule, piecewise linear, held at its ends
  double surface_tension = 0.073;     ///< γ_nw, N/m
  double contact_angle = 10.0;        ///< θ, degrees
  std::string table;                  ///< HDF5 table file; generated and written if missing
                                      ///< (empty: generated into the output directory)
  bool exact_outputs = false;         ///< output-step bridge quantities by exact solves
  /// A wet stage ends with a warning when more than this fraction of the spheres carry
  /// overlapping menisci (menisci_overlaps.hpp); 1 never warns.
  double overlap_warning = 0.05;
  /// Forces of overlapping menisci: isolated bridges, or Yade's convention ("none", "yade",
  /// "yade_binary"; menisci_fusion.hpp).
  MenisciFusion fusion = MenisciFusion::kNone;
  // Generation of a missing table (bridgegen): the slice the scene needs, plus a margin.
  int ratio_nodes = 6;     ///< nodes in ln r over [1, r_max (1 + margin)]
  int suction_nodes = 0;   ///< nodes in ln s; 0: 6 + 24 per decade of the range
  int gap_nodes = 32;      ///< nodes in w (gap coordinate)
  double gap_min = -0.05;  ///< deepest overlap tabulated, D/R1
  /// k of tables::gap_span: > 0 tabulates small bridges only down to about -k d_rupt; 0 (the
  /// default here) every column down to gap_min: a scene's slice is narrow, and it covers the
  /// overlaps of packings (~0.01 R1) at every suction.
  double overlap_factor = 0.0;
  double range_margin = 0.05;  ///< relative widening of the r and s ranges
  int generate_threads = 0;    ///< 0: all cores

  /// u_c (Pa) at `time` (s) since capillarity was switched on.
  double suction_at(double time) const;
  double suction_min() const;  ///< Pa, over the schedule
  double suction_max() const;  ///< Pa, over the schedule
  bool constant_suction() const { return suction.size() <= 1; }
};

struct Scene {
  std::string source;  ///< file name (for messages)
  std::string text;    ///< file contents (hashed into checkpoints)

  ContactLaw law;
  double density = 20000.0;  ///< kg/m^3

  std::string state_file;  ///< start from this saved state instead of generating a cloud
  CloudSpec cloud;

  double damping = 0.05;
  double time_step_factor = 0.3;    ///< dt / critical_time_step
  double verlet_skin = 0.05;        ///< fraction of D_min
  double interaction_margin = 0.0;  ///< fraction of D_min
  double servo_gain = 0.25;
  int threads = 0;

  std::int64_t series_every = 1000;  ///< steps between time-series rows
  std::int64_t snapshot_every = 0;   ///< steps between VTU snapshots (0: stage ends only)
  bool snapshots = true;
  double progress_seconds = 5.0;      ///< wall-clock seconds between progress lines (0: off)
  std::int64_t checkpoint_every = 0;  ///< steps between checkpoints (0: none)

  CapillarySpec capillary;

  std::vector<StageSpec> stages;

  /// True when capillarity is on during stage `index` (the section is present and either no
  /// stage sets `capillary`, or the last stage up to `index` that does sets it on).
  bool capillary_on_at(std::size_t index) const;
};

/// Parses and validates a scene file. Throws SceneError.
Scene load_scene(const std::string& path);
/// Same, from text (`source` names it in messages).
Scene parse_scene(const std::string& text, const std::string& source);

const char* stage_type_name(StageType type);

}  // namespace dem
