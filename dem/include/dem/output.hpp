#pragma once
// Outputs: time-series CSV with a column registry (extensible: the wet module adds columns),
// VTU particle/box snapshots and a ParaView .pvd collection.

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "dem/capillary_measure.hpp"
#include "dem/measure.hpp"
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
class SeriesWriter {
 public:
  SeriesWriter(std::vector<SeriesColumn> columns) : columns_(std::move(columns)) {}
  void add_column(SeriesColumn column) { columns_.push_back(std::move(column)); }
  const std::vector<SeriesColumn>& columns() const { return columns_; }
  /// Opens `path`; with keep_until_step >= 0, keeps the rows with step <= it (restart),
  /// rewritten in these columns (matched by name; nan where the old file lacks one), and
  /// appends after them, otherwise starts a new file.
  void open(const std::filesystem::path& path, std::int64_t keep_until_step);
  void write(const SeriesContext& ctx);
  void flush() { out_.flush(); }

 private:
  std::vector<SeriesColumn> columns_;
  std::ofstream out_;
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
