#pragma once
// Checked output files. Every byte a run writes goes through one of these: a write, flush,
// fsync, close or rename that fails throws FileError naming the file and the OS error (a full
// disk must stop the run, not truncate its outputs). Whole files (states, checkpoints,
// snapshots) are written atomically: to NAME.tmp, fsynced, renamed over NAME, directory fsynced.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace dem {

/// An I/O failure on a named file; what() reads "could not write PATH: OS error".
class FileError : public std::runtime_error {
 public:
  FileError(const std::filesystem::path& path, const std::string& action, int error_number);
  const std::filesystem::path& path() const { return path_; }
  const std::string& action() const { return action_; }
  int error_number() const { return error_number_; }

 private:
  std::filesystem::path path_;
  std::string action_;
  int error_number_;
};

/// Throws FileError(path, action, errno) when `result` is negative (a POSIX call's failure).
long check_posix(long result, const std::filesystem::path& path, const char* action);

/// An owned POSIX file descriptor (closed on destruction; close() reports the error).
class FileDescriptor {
 public:
  FileDescriptor() = default;
  explicit FileDescriptor(int fd) : fd_(fd) {}
  FileDescriptor(FileDescriptor&& other) noexcept : fd_(other.release()) {}
  FileDescriptor& operator=(FileDescriptor&& other) noexcept;
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  ~FileDescriptor();
  int get() const { return fd_; }
  bool valid() const { return fd_ >= 0; }
  int release() {
    const int fd = fd_;
    fd_ = -1;
    return fd;
  }
  /// Closes now; throws FileError(path) if close(2) fails (on NFS, a late write error).
  void close(const std::filesystem::path& path);

 private:
  int fd_ = -1;
};

/// A file written through a buffered std::ostream. A failed write(2) is kept (errno) and
/// reported by the next flush(), sync() or close(), and by ok().
class OutputFile {
 public:
  /// Creates or truncates `path`.
  static std::unique_ptr<OutputFile> create(const std::filesystem::path& path);
  /// Opens the existing `path`, cuts it to its first `keep_bytes` bytes and appends after them.
  static std::unique_ptr<OutputFile> resume(const std::filesystem::path& path,
                                            std::uint64_t keep_bytes);
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  /// Closes without reporting (call close() to know the file is complete).
  ~OutputFile();

  std::ostream& stream() { return stream_; }
  const std::filesystem::path& path() const { return path_; }
  /// Bytes in the file once flushed (the kept ones of resume() included).
  std::uint64_t size() const;
  /// Appends `record` (e.g. a text line) so that it reaches the file whole: the buffer is
  /// written out at record boundaries only, so a kill between two write(2) calls leaves whole
  /// records. Not to be mixed with stream() on one file. Throws FileError on failure.
  void write_record(std::string_view record);
  /// Throws FileError if a write has failed so far.
  void check() const;
  /// Writes the buffer out; throws FileError on failure.
  void flush();
  /// flush() and fsync(2): the bytes are on the disk.
  void sync();
  /// flush() and close(2). The file cannot be written afterwards.
  void close();

 private:
  class Buffer;
  OutputFile(std::filesystem::path path, FileDescriptor fd, std::uint64_t offset);
  std::filesystem::path path_;
  std::unique_ptr<Buffer> buffer_;
  std::ostream stream_;
};

/// Writes `path` through `write(os)` atomically: a kill at any time leaves either the old file
/// or the complete new one (and at most a NAME.tmp beside it, overwritten by the next write);
/// the new file is on the disk when this returns. Throws FileError naming `path` and the OS
/// error; an exception of `write` propagates (the temporary is removed).
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write);

/// fsync(2) of a directory, so that a rename or a new entry in it survives a crash.
void sync_directory(const std::filesystem::path& directory);

}  // namespace dem
