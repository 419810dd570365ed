#pragma once
// One run per output directory: a run holds an advisory lock (flock(2)) on a lock file inside
// its output directory, holding its PID, for its whole life. The kernel releases the lock when
// the process ends in any way (SIGKILL included), so a stale lock file never blocks a new run.
// flock is advisory: it excludes dem runs, not other programs; on NFS it needs a server that
// supports it.

#include <filesystem>
#include <stdexcept>

#include "dem/output_file.hpp"

namespace dem {

/// Another run holds the directory; what() names the directory and that run's PID.
class OutputBusyError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class OutputLock {
 public:
  /// Creates `directory` if needed and takes its lock (`directory`/run.lock), writing this
  /// process's PID into the file. Throws OutputBusyError if another process holds it,
  /// FileError if the lock file cannot be made.
  explicit OutputLock(const std::filesystem::path& directory);

 private:
  FileDescriptor fd_;
};

}  // namespace dem
