#pragma once
// HDF5 files of bridge tables. Layout: tables/README.md.

#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "tables/table_set.hpp"

namespace tables {

/// Value of the root attribute "schema".
inline constexpr std::string_view kSchemaName = "pendular-bridge-table";
/// Value of the root attribute "schema_version" this build writes and reads.
inline constexpr int kSchemaVersion = 2;  // 2: overlap_factor (gap span), volume_includes_lens

/// The HDF5 group of the table for contact angle `theta` (rad) in a file: "theta_<deg>deg" with
/// the angle in degrees to 4 decimals, so two angles closer than that cannot share a file.
std::string table_group_name(double theta);

/// Receives progress messages of a writer (e.g. that it waits for another process).
using TableFileMessages = std::function<void(const std::string& message)>;

/// Writes every table of `set` (validated first) to `path`, replacing it. One writer at a time:
/// an advisory lock on `path`.lock (flock, whatever HDF5_USE_FILE_LOCKING says) is held while
/// the file is written to a unique `path`.partial.<pid>.<random>, synced and renamed into
/// place, so `path` is never a partial file; temporary files of killed writers are removed
/// then. `say` hears that the call waits for another writer. Every dataset gets a content
/// digest (README "Integrity"). Throws std::runtime_error naming the file and the cause (the OS
/// error for a full disk) or std::invalid_argument (bad metadata, e.g. a reserved attribute
/// name).
void write_table_file(const std::filesystem::path& path, const TableSet& set,
                      const TableFileMessages& say = {});

/// What read_table_file verified beyond the structure.
struct TableFileCheck {
  int datasets_verified = 0;       ///< datasets whose content digest matched
  int nodes_self_checked = 0;      ///< nodes of the physics self-check (self_check.hpp)
  double identity_max = 0.0;       ///< its largest μUNSAT identity residual, over all tables
  double contact_force_max = 0.0;  ///< its largest contact-line force residual
  /// What could not be verified: no digests (files of older versions), synthetic tables.
  std::vector<std::string> notes;
};

/// Reads and validates a file: schema name and version, every dataset present with the right
/// shape and type, axes strictly increasing and uniform in their mapping, finite values at ok
/// nodes, each dataset's content digest (when the file has them), and the physics self-check
/// of every table (self_check.hpp). Any problem, including a corrupted, truncated, altered or
/// unfinished (.partial) file, throws std::runtime_error starting with the file path. `check`,
/// if given, receives what was verified.
TableSet read_table_file(const std::filesystem::path& path, TableFileCheck* check = nullptr);

/// Reads `path`, or, when it does not exist, generates it with `generate()` and writes it, one
/// process at a time: under the lock of write_table_file, so that processes started together
/// on one missing path generate it once; the others wait (`say` hears it), then read what the
/// first wrote (`say` hears that too). `*generated` tells whether this call generated it.
/// Throws as read_table_file and write_table_file do, and whatever `generate` throws.
TableSet read_or_generate_table_file(const std::filesystem::path& path,
                                     const std::function<TableSet()>& generate,
                                     const TableFileMessages& say = {},
                                     TableFileCheck* check = nullptr, bool* generated = nullptr);

/// "waiting for process <pid>, which is writing <path> (lock <path>.lock)".
std::string waiting_message(const std::filesystem::path& path, long pid);

}  // namespace tables
