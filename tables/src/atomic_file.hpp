#pragma once
// Files written whole or not at all, one writer at a time (private to tables/).
//
// A writer takes an advisory lock on PATH.lock (flock, independent of HDF5's own file locking,
// so HDF5_USE_FILE_LOCKING=FALSE changes nothing), writes PATH.partial.<pid>.<random>, syncs it
// to the disk and renames it onto PATH. Readers never see a partial file under PATH. Temporary
// files are only written under the lock, so any that exist while a writer holds it were left
// by killed writers: the writer removes them.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <span>
#include <string>

namespace tables::detail {

/// PATH.lock, the lock file of PATH.
std::filesystem::path lock_path(const std::filesystem::path& path);

/// True when the file name has the form of a temporary file of a writer: "<name>.partial" or
/// "<name>.partial.<pid>.<random>".
bool is_partial_name(const std::filesystem::path& path);

/// An exclusive flock on PATH.lock, held for the object's lifetime. The holder's PID is written
/// into the lock file, so that a process waiting for it can say whom it waits for.
class WriterLock {
 public:
  /// Blocks until the lock is free. `on_wait(pid)` is called once before blocking when another
  /// process holds it (pid 0 if unknown). Throws std::runtime_error naming the lock file.
  explicit WriterLock(const std::filesystem::path& path,
                      const std::function<void(long pid)>& on_wait = {});
  ~WriterLock();
  WriterLock(const WriterLock&) = delete;
  WriterLock& operator=(const WriterLock&) = delete;

 private:
  int fd_ = -1;
};

/// Replaces `path` with `bytes` atomically, to be called with the WriterLock of `path` held:
/// removes stale temporary files of `path`, writes a unique temporary file, fsyncs it, renames
/// it onto `path` and fsyncs the directory. On failure the temporary file is removed and
/// std::runtime_error names the file and the OS error (e.g. "No space left on device").
void replace_file(const std::filesystem::path& path, std::span<const std::byte> bytes);

}  // namespace tables::detail
