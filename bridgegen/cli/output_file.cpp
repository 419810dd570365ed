#include "output_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <streambuf>

#include "io.hpp"

namespace bridge::cli {

namespace {

std::string reason(int error) {
  return std::strerror(error);
}

[[noreturn]] void write_failed(const std::string& path, int error) {
  throw std::runtime_error("cannot write '" + path + "': " + reason(error));
}

}  // namespace

/// A stream buffer on a file descriptor that keeps the first write error (errno) instead of
/// losing it in a stream state bit; after an error every later write fails too.
class OutputFile::Buffer : public std::streambuf {
 public:
  /// Writes to `fd`, and closes it at the end when `owned` (not standard output).
  Buffer(int fd, bool owned) : fd_(fd), owned_(owned) {
    setp(data_.data(), data_.data() + data_.size());
  }
  ~Buffer() override {
    if (fd_ >= 0 && owned_) ::close(fd_);
  }
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;

  int error() const { return error_; }
  int fd() const { return fd_; }
  /// Closes the descriptor; false (and error() set) if close reports a deferred write error.
  bool close() {
    const int fd = fd_;
    fd_ = -1;
    if (owned_ && ::close(fd) != 0 && error_ == 0) error_ = errno;
    return error_ == 0;
  }

 protected:
  int_type overflow(int_type c) override {
    if (!drain_()) return traits_type::eof();
    if (traits_type::eq_int_type(c, traits_type::eof())) return traits_type::not_eof(c);
    *pptr() = traits_type::to_char_type(c);
    pbump(1);
    return c;
  }
  int sync() override { return drain_() ? 0 : -1; }

 private:
  // Writes the buffered bytes, retrying short writes and interruptions.
  bool drain_() {
    if (error_ != 0) return false;
    const char* next = pbase();
    while (next < pptr()) {
      const ssize_t written = ::write(fd_, next, static_cast<std::size_t>(pptr() - next));
      if (written < 0 && errno == EINTR) continue;
      if (written <= 0) {
        error_ = written < 0 ? errno : EIO;
        return false;
      }
      next += written;
    }
    setp(data_.data(), data_.data() + data_.size());
    return true;
  }

  int fd_;
  bool owned_;
  int error_ = 0;
  std::array<char, 1 << 16> data_{};
};

OutputFile::OutputFile(const std::string& path, const char* option) : path_(path) {
  if (path.empty()) {
    // Standard output through the same checked buffer, after what the streams hold already.
    check_standard_output();
    buffer_ = std::make_unique<Buffer>(STDOUT_FILENO, false);
    stream_ = std::make_unique<std::ostream>(buffer_.get());
    return;
  }
  // A regular file (or a new one) is replaced atomically; a device, pipe or symbolic link is
  // written in place.
  struct stat info {};
  const bool exists = ::lstat(path.c_str(), &info) == 0;
  int fd = -1;
  if (!exists || S_ISREG(info.st_mode)) {
    for (int attempt = 0; fd < 0; ++attempt) {
      temporary_ = attempt == 0 ? fmt::format("{}.partial.{}", path, ::getpid())
                                : fmt::format("{}.partial.{}.{}", path, ::getpid(), attempt);
      fd = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
      if (fd < 0 && (errno != EEXIST || attempt >= 100)) {
        const int error = errno;
        temporary_.clear();
        throw UsageError(std::string(option) + ": cannot create '" + path + "': " + reason(error));
      }
    }
  } else {
    fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd < 0) {
      throw UsageError(std::string(option) + ": cannot write '" + path + "': " + reason(errno));
    }
  }
  // The replacement keeps the permissions of the file it replaces.
  if (exists && !temporary_.empty() && ::fchmod(fd, info.st_mode & 07777) != 0) {
    const int error = errno;
    ::close(fd);
    ::unlink(temporary_.c_str());
    throw UsageError(std::string(option) + ": cannot give '" + temporary_ +
                     "' the permissions of '" + path + "': " + reason(error));
  }
  buffer_ = std::make_unique<Buffer>(fd, true);
  stream_ = std::make_unique<std::ostream>(buffer_.get());
}

OutputFile::~OutputFile() {
  if (closed_ || !buffer_) return;
  if (path_.empty()) buffer_->pubsync();  // what was written so far, as any stream would
  stream_.reset();
  buffer_.reset();
  if (!temporary_.empty()) ::unlink(temporary_.c_str());
}

std::ostream& OutputFile::stream() {
  return *stream_;
}

void OutputFile::close() {
  if (closed_) return;
  closed_ = true;
  stream_->flush();
  Buffer& buffer = *buffer_;
  // Regular files reach the disk before they replace `path` (a crash leaves the old file or the
  // new one); fsync of a device or pipe is not needed and may be refused.
  if (buffer.error() == 0 && !temporary_.empty() && ::fsync(buffer.fd()) != 0) {
    const int error = errno;
    buffer.close();
    ::unlink(temporary_.c_str());
    write_failed(path_, error);
  }
  const bool ok = buffer.close();
  const int error = buffer.error();
  stream_.reset();
  buffer_.reset();
  if (!ok) {
    if (!temporary_.empty()) ::unlink(temporary_.c_str());
    if (path_.empty()) {
      throw std::runtime_error("cannot write standard output: " + reason(error));
    }
    write_failed(path_, error);
  }
  if (!temporary_.empty() && std::rename(temporary_.c_str(), path_.c_str()) != 0) {
    const int rename_error = errno;
    ::unlink(temporary_.c_str());
    throw std::runtime_error("cannot write '" + path_ + "': renaming '" + temporary_ +
                             "' into place: " + reason(rename_error));
  }
}

namespace {

// "" when `directory` is a directory this process can create files in.
std::string directory_problem(const std::string& directory) {
  struct stat info {};
  if (::stat(directory.c_str(), &info) != 0) {
    return fmt::format("directory '{}': {}", directory, reason(errno));
  }
  if (!S_ISDIR(info.st_mode)) return fmt::format("'{}' is not a directory", directory);
  if (::access(directory.c_str(), W_OK | X_OK) != 0) {
    return fmt::format("cannot create files in '{}': {}", directory, reason(errno));
  }
  return "";
}

std::string parent_of(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

}  // namespace

std::string output_file_problem(const std::string& path) {
  if (path.empty()) return "an empty path is not a file name";
  struct stat info {};
  if (::stat(path.c_str(), &info) == 0) {
    if (S_ISDIR(info.st_mode)) return fmt::format("'{}' is a directory, not a file", path);
    struct stat link {};
    // A device, a pipe or a symbolic link is written in place (see OutputFile).
    if (::lstat(path.c_str(), &link) == 0 && !S_ISREG(link.st_mode)) {
      if (::access(path.c_str(), W_OK) != 0) {
        return fmt::format("cannot write '{}': {}", path, reason(errno));
      }
      return "";
    }
  }
  const std::string problem = directory_problem(parent_of(path));
  return problem.empty() ? "" : fmt::format("cannot write '{}': {}", path, problem);
}

std::string output_directory_problem(const std::string& path) {
  if (path.empty()) return "an empty path is not a directory name";
  // The nearest existing ancestor: the directories below it are created.
  std::string existing = path;
  struct stat info {};
  while (::stat(existing.c_str(), &info) != 0) {
    if (errno != ENOENT && errno != ENOTDIR)
      return fmt::format("cannot write into '{}': {}", path, reason(errno));
    const std::string parent = parent_of(existing);
    if (parent == existing) break;
    existing = parent;
  }
  const std::string problem = directory_problem(existing);
  return problem.empty() ? "" : fmt::format("cannot write into '{}': {}", path, problem);
}

void check_standard_output() {
  // std::cout hands its text to stdio, whose flush does the write (and sets errno).
  errno = 0;
  std::cout.flush();
  const bool flushed = std::fflush(stdout) == 0;
  const int error = errno;
  if (!flushed || std::ferror(stdout) || !std::cout) {
    throw std::runtime_error(
        "cannot write standard output: " +
        (error != 0 ? reason(error) : std::string("the stream reports an error")));
  }
}

}  // namespace bridge::cli
