#pragma once
// HDF5 files of bridge tables. Layout: tables/README.md.

#include <filesystem>
#include <string_view>

#include "tables/table_set.hpp"

namespace tables {

/// Value of the root attribute "schema".
inline constexpr std::string_view kSchemaName = "pendular-bridge-table";
/// Value of the root attribute "schema_version" this build writes and reads.
inline constexpr int kSchemaVersion = 2;  // 2: overlap_factor (gap span), volume_includes_lens

/// The HDF5 group of the table for contact angle `theta` (rad) in a file: "theta_<deg>deg" with
/// the angle in degrees to 4 decimals, so two angles closer than that cannot share a file.
std::string table_group_name(double theta);

/// Writes every table of `set` (validated first) to `path`, replacing it. The
/// file is written next to `path` and renamed into place, so a failed write
/// never leaves a half-written table under that name. Throws std::runtime_error
/// (with the HDF5 call and object path) or std::invalid_argument (bad
/// metadata, e.g. a reserved attribute name).
void write_table_file(const std::filesystem::path& path, const TableSet& set);

/// Reads and validates a file: schema name and version, every dataset present
/// with the right shape and type, axes strictly increasing and uniform in their
/// mapping, finite values at ok nodes. Any problem, including a corrupted or
/// truncated file, throws std::runtime_error starting with the file path.
TableSet read_table_file(const std::filesystem::path& path);

}  // namespace tables
