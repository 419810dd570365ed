#pragma once
// Outputs: time-series CSV with a column registry (extensible: the wet module adds columns),
// VTU particle/box snapshots and a ParaView .pvd collection.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "dem/capillary_measure.hpp"
#include "dem/measure.hpp"
#include "dem/output_file.hpp"
#include "dem/simulation.hpp"

namespace dem {

/// Everything a time-series column can read.
struct SeriesContext {
  const Simulation& sim;
  const Measurement& m;
  int stage = 0;
  std::array<double, 3> strain{};  ///< log strains since the reference box, compression positive
  double lambda = 0.0;             ///< Eq. 22 over the last row interval (NaN if Σ:dε = 0)
  const CapillaryMeasurement* cap = nullptr;  ///< wet scenes (zeros while capillarity is off)
};

struct SeriesColumn {
  std::string name;
  std::string unit;
  std::string description;
  std::function<double(const SeriesContext&)> value;
};

/// The dry columns, in file order (documented in dem/README.md).
std::vector<SeriesColumn> default_series_columns();
/// The columns a wet scene appends (documented in dem/README.md); they read SeriesContext::cap.
std::vector<SeriesColumn> capillary_series_columns();

/// CSV writer: header line of column names, then one row per call, full double precision.
/// Every write is checked: a failure throws FileError naming the file and the OS error. Rows
/// reach the file whole (OutputFile::write_record): a run killed at any moment leaves a file of
/// whole lines.
class SeriesWriter {
 public:
  SeriesWriter(std::vector<SeriesColumn> columns) : columns_(std::move(columns)) {}
  void add_column(SeriesColumn column) { columns_.push_back(std::move(column)); }
  const std::vector<SeriesColumn>& columns() const { return columns_; }
  /// Opens `path`; with keep_until_step >= 0, keeps the rows with step <= it (a restart from a
  /// checkpoint that records no series length), rewritten in these columns (matched by name;
  /// nan where the old file lacks one), and appends after them, otherwise starts a new file.
  void open(const std::filesystem::path& path, std::int64_t keep_until_step);
  /// Restart: keeps the first `bytes` bytes of `path` (its header and `rows` rows, as a
  /// checkpoint recorded them) and appends after them; whatever follows (rows written after
  /// the checkpoint, a row cut by a kill) is dropped. A file with other columns (written by
  /// another dem version) has the kept rows rewritten in these columns, as open() does. Throws
  /// std::runtime_error if the file is shorter or its first `bytes` do not hold `rows` rows.
  void resume(const std::filesystem::path& path, std::uint64_t bytes, std::uint64_t rows);
  void write(const SeriesContext& ctx);
  /// The values a row written for `ctx` holds, in column order (full precision).
  std::vector<double> values(const SeriesContext& ctx) const;
  void flush() { out_->flush(); }
  /// flush() and fsync: the rows so far are on the disk (before a checkpoint records them).
  void sync() { out_->sync(); }
  /// Completes the file (flush and close, checked).
  void close() { out_->close(); }
  std::uint64_t bytes() const { return out_->size(); }  ///< file length once flushed
  std::uint64_t rows() const { return rows_; }          ///< data rows (the header excluded)

 private:
  std::string header_() const;
  void create_(const std::filesystem::path& path, const std::vector<std::string>& kept);
  /// The data rows of `in` (after its header line) rewritten in these columns.
  std::vector<std::string> convert_rows_(std::istream& in, const std::string& header,
                                         std::int64_t keep_until_step, std::uint64_t max_rows);

  std::vector<SeriesColumn> columns_;
  std::unique_ptr<OutputFile> out_;
  std::uint64_t rows_ = 0;
};

/// Particles as VTU points: radius, velocity, angular velocity, force, contact count.
void write_particles_vtu(const std::filesystem::path& path, const Simulation& sim);
/// The bridges as line cells between sphere centres (points: all spheres), with cell data
/// force (N), volume (m^3), gap (m), filling angles (rad) and overlaps (the other bridges whose
/// wetted cap meets this one's, menisci_overlaps.hpp); from evaluated samples.
void write_bridges_vtu(const std::filesystem::path& path, const Simulation& sim,
                       const std::vector<BridgeSample>& bridges);
/// The box between the wall planes as one hexahedron with the wall stresses as field data.
void write_box_vtu(const std::filesystem::path& path, const Box& box);

struct SnapshotEntry {
  double time = 0.0;
  std::int64_t index = 0;
};
/// ParaView collection of the snapshots written so far (part 0: particles, part 1: box, part 2:
/// bridges when `bridges`).
void write_pvd(const std::filesystem::path& path, const std::vector<SnapshotEntry>& entries,
               bool bridges = false);
std::string snapshot_name(std::int64_t index, bool box);
std::string bridges_snapshot_name(std::int64_t index);

}  // namespace dem
