#pragma once
// Output files of the bridgegen CLI, with every write checked: a full disk, a quota or an I/O
// error is an error naming the file and the operating system's reason, never a truncated file
// with exit code 0.

#include <memory>
#include <ostream>
#include <string>

namespace bridge::cli {

/// A named output file, or standard output when the path is empty. A regular file is written
/// under a temporary name beside it and renamed over `path` by close(), so that `path` is
/// either the complete output or untouched; other paths (a device such as /dev/stdout, a pipe)
/// are written in place.
class OutputFile {
 public:
  /// Throws UsageError naming `option`, the path and the reason when it cannot be created.
  OutputFile(const std::string& path, const char* option);
  ~OutputFile();  ///< without close() (an error path): discards the temporary file
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  std::ostream& stream();
  /// Flushes and closes (and renames into place); throws std::runtime_error "cannot write
  /// '<path>': <reason>" if any write, the flush, the close or the rename failed.
  void close();

 private:
  class Buffer;
  std::string path_;
  std::string temporary_;  ///< empty when writing in place or to standard output
  std::unique_ptr<Buffer> buffer_;
  std::unique_ptr<std::ostream> stream_;
  bool closed_ = false;
};

/// Why `path` cannot be given as an output file, or "" when it can: an empty path, a directory,
/// a directory part that is missing, not a directory or not writable, an existing device or
/// pipe that is not writable. Checked before any work, so that a run does not end on it.
std::string output_file_problem(const std::string& path);
/// The same for an output directory, created when missing: an empty path, an existing path that
/// is not a writable directory, a missing one whose nearest existing ancestor is not.
std::string output_directory_problem(const std::string& path);

/// Flushes standard output and throws std::runtime_error "cannot write standard output:
/// <reason>" if anything written to it was lost (for `bridgegen ... > /dev/full`).
void check_standard_output();

}  // namespace bridge::cli
