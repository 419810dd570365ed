#pragma once
// Runs a scene: sample set-up, the protocol stages, outputs, checkpoints and restarts.

#include <array>
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "dem/output.hpp"
#include "dem/scene.hpp"
#include "dem/simulation.hpp"
#include "dem/wet.hpp"

namespace dem {

struct RunOptions {
  std::filesystem::path output_dir = "dem-output";
  std::string restart_file;            ///< continue from this checkpoint (same scene)
  std::string from_state;              ///< start from this saved state (overrides sample.state)
  int threads = -1;                    ///< >= 0 overrides numerics.threads
  bool progress = true;                ///< progress lines on stderr
  bool write_files = true;             ///< series, snapshots, final state (off in some tests)
  std::int64_t stop_after_steps = -1;  ///< >= 0: stop after this many steps of this run,
                                       ///< writing a checkpoint
  bool check_memory = true;            ///< refuse a scene whose estimate exceeds the available
                                       ///< memory (memory_check.hpp)
  bool stop_at_stage_end = false;      ///< run() returns at the end of each stage (scripting)
  bool keep_rows = false;              ///< keep every series row in memory (Runner::rows)
  /// Set (e.g. by a signal handler) to a nonzero signal number: run() stops after the step in
  /// progress, writing a checkpoint as --stop-after does (Runner::stopped_by_signal).
  const std::atomic<int>* stop_request = nullptr;
};

/// Protocol position and bookkeeping; saved in checkpoints so a restart is bit-identical.
struct ProtocolState {
  std::uint64_t stage = 0;
  std::int64_t stage_step = 0;
  std::array<double, 3> reference_length{};  ///< m, strain reference (start of the last load)
  std::array<double, 3> last_strain{};       ///< at the previous series row, for λ
  std::array<double, 3> last_stress{};
  double last_elastic_energy = 0.0;
  std::int64_t last_row_step = -1;
  std::vector<SnapshotEntry> snapshots;
  bool capillary_on = false;      ///< the capillary model is on (wet scenes)
  double capillary_origin = 0.0;  ///< s, simulated time it was switched on (suction schedule)
};

/// Builds the initial simulation of a scene (generated cloud or saved state), dry: bridges of
/// a saved state are kept in its pair states until the Runner switches capillarity on or
/// clears them. With `check_memory_first`, a sample (or saved state) whose memory estimate
/// exceeds the available memory is refused (MemoryError) before anything is allocated.
/// Throws SceneError / std::runtime_error.
Simulation make_simulation(const Scene& scene, const std::string& state_override = "",
                           bool check_memory_first = true);

/// A saved state as it was written (the saved material and numerics), for inspection. Throws
/// std::runtime_error naming the file when it cannot be opened or read.
Simulation load_state_file(const std::string& path);

/// Smallest and largest sphere radius (m).
std::pair<double, double> radius_range(const Particles& particles);

class OutputLock;

/// Writes into options.output_dir, which it holds locked for its lifetime (output_lock.hpp):
/// the series (series.csv), snapshots, checkpoints and the final state. Every write is checked
/// (a failure throws FileError naming the file and the OS error); whole files are written
/// atomically. A restart from a checkpoint cuts the series back to the length the checkpoint
/// records and rewrites the snapshots after it, so that every output file of a run killed at
/// any time and restarted is byte-identical to an uninterrupted run's.
class Runner {
 public:
  /// Throws OutputBusyError if another run holds the output directory, MemoryError if the
  /// scene does not fit in memory (RunOptions::check_memory), SceneError / std::runtime_error.
  Runner(Scene scene, RunOptions options);
  ~Runner();
  /// Runs all remaining stages. Returns true if every stage met its end criterion.
  bool run();

  const Simulation& simulation() const { return sim_; }
  const ProtocolState& protocol() const { return proto_; }
  SeriesWriter& series() { return series_; }
  /// Checkpoint = protocol state + series length + simulation state, sealed by a checksum;
  /// written atomically after the series is synced to the disk.
  void save_checkpoint(const std::filesystem::path& path);
  /// Seconds spent in outputs (series, snapshots, checkpoints).
  double output_seconds() const { return output_seconds_; }
  /// The bridge table of a wet scene; null for a dry scene (which never opens a table).
  const CapillarySetup* capillary() const { return wet_.table ? &wet_ : nullptr; }
  /// Output-step bridge quantities: table lookups, or exact solves (capillary.exact_outputs).
  std::vector<BridgeSample> evaluate_bridges() const;

  // --- Scripting (the Python module): run in pieces and change the suction between them. ---

  /// The next run() stops after `steps` steps of that call (< 0: no limit).
  void set_stop_after_steps(std::int64_t steps) { opt_.stop_after_steps = steps; }
  /// The next run() returns at the end of the stage it is in.
  void set_stop_at_stage_end(bool stop) { opt_.stop_at_stage_end = stop; }
  /// Every stage has run.
  bool finished() const { return proto_.stage >= scene_.stages.size(); }
  /// The signal number of RunOptions::stop_request that stopped the last run(), or 0.
  int stopped_by_signal() const { return stopped_by_signal_; }
  const Scene& scene() const { return scene_; }
  /// Replaces the suction schedule by the constant u_c = `suction` (Pa), effective at once if
  /// capillarity is on. Throws std::invalid_argument when the scene is dry, or when the table
  /// does not cover the suctions u_c R/γ of the packing's sphere sizes.
  void set_suction(double suction);
  /// The series columns (the wet ones included in a wet scene) and the values of the rows kept
  /// so far (RunOptions::keep_rows), in the order of the columns.
  const std::vector<SeriesColumn>& columns() const { return series_.columns(); }
  const std::vector<std::vector<double>>& rows() const { return rows_; }
  /// The values of every column for the current state, as a row written now would hold them
  /// (λ is NaN: it needs the previous row).
  std::vector<double> current_row() const;

 private:
  void begin_stage_(const StageSpec& s);
  void apply_load_velocities_(const StageSpec& s);
  bool stage_finished_(const StageSpec& s, bool& met);
  bool contact_target_unreachable_(const StageSpec& s);  // says why, when it is
  /// The context of a series row for the current state: `m` measured, `cm` filled in a wet
  /// scene (λ NaN: the caller sets it from the previous row).
  SeriesContext row_context_(const Measurement& m, CapillaryMeasurement& cm) const;
  void write_row_();
  void write_snapshot_();
  void progress_(const StageSpec& s, bool force);
  std::array<double, 3> strain_() const;
  void switch_capillarity_(bool on);
  void update_suction_();
  void update_contact_targets_(const StageSpec& s);
  void read_checkpoint_(const std::string& path);

  std::unique_ptr<OutputLock> lock_;  // first: taken before, released after every write
  Scene scene_;
  RunOptions opt_;
  Simulation sim_;
  ProtocolState proto_;
  SeriesWriter series_;
  CapillarySetup wet_;
  std::uint64_t scene_hash_ = 0;
  std::uint64_t restart_series_bytes_ = 0;  // series length and rows a checkpoint recorded
  std::uint64_t restart_series_rows_ = 0;
  double output_seconds_ = 0.0;
  std::vector<std::vector<double>> rows_;  // RunOptions::keep_rows
  double last_progress_ = -1e300;
  double start_seconds_ = 0.0;
  std::int64_t start_step_ = 0;
  int stopped_by_signal_ = 0;
};

/// 64-bit FNV-1a (stable across platforms), for scene identity in checkpoints.
std::uint64_t fnv1a(const std::string& text);

}  // namespace dem
