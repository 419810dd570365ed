#include "dem/output_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <streambuf>
#include <vector>

namespace dem {

FileError::FileError(const std::filesystem::path& path, const std::string& action, int error_number)
    : std::runtime_error(
          fmt::format("could not {} {}: {}", action, path.string(), std::strerror(error_number))),
      path_(path),
      action_(action),
      error_number_(error_number) {}

long check_posix(long result, const std::filesystem::path& path, const char* action) {
  if (result < 0) throw FileError(path, action, errno);
  return result;
}

FileDescriptor& FileDescriptor::operator=(FileDescriptor&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = other.release();
  }
  return *this;
}

FileDescriptor::~FileDescriptor() {
  if (fd_ >= 0) ::close(fd_);
}

void FileDescriptor::close(const std::filesystem::path& path) {
  const int fd = release();
  // Linux releases the descriptor even when close(2) fails: no retry.
  if (fd >= 0) check_posix(::close(fd), path, "write");
}

namespace {
// Writes all of [data, data + size) to fd; returns 0 or the errno of the failure.
int write_all(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return 0;
}
}  // namespace

/// The stream buffer: 64 KiB in memory, written out by write(2). After a failure every later
/// write fails too, and the first errno is kept for the report.
class OutputFile::Buffer : public std::streambuf {
 public:
  Buffer(FileDescriptor fd, std::uint64_t offset) : fd_(std::move(fd)), written_(offset) {
    data_.resize(std::size_t{1} << 16);
    setp(data_.data(), data_.data() + data_.size());
  }
  int error() const { return error_; }
  std::uint64_t size() const { return written_ + static_cast<std::uint64_t>(pptr() - pbase()); }
  FileDescriptor& fd() { return fd_; }
  /// Appends [data, data + size) so that no write(2) ends inside it: the buffered bytes are
  /// written first when it does not fit after them, and a record larger than the buffer is
  /// written by itself. False on failure.
  bool append_record(const char* data, std::size_t size) {
    if (error_ != 0) return false;
    if (size > static_cast<std::size_t>(epptr() - pptr()) && !drain()) return false;
    if (size > data_.size()) {
      error_ = write_all(fd_.get(), data, size);
      if (error_ != 0) return false;
      written_ += size;
      return true;
    }
    std::memcpy(pptr(), data, size);
    pbump(static_cast<int>(size));
    return true;
  }
  /// Writes the buffered bytes; false on failure (error() tells why).
  bool drain() {
    if (error_ != 0) return false;
    const std::size_t n = static_cast<std::size_t>(pptr() - pbase());
    if (n > 0) {
      error_ = write_all(fd_.get(), pbase(), n);
      if (error_ != 0) return false;
      written_ += n;
    }
    setp(data_.data(), data_.data() + data_.size());
    return true;
  }

 protected:
  int_type overflow(int_type c) override {
    if (!drain()) return traits_type::eof();
    if (traits_type::eq_int_type(c, traits_type::eof())) return traits_type::not_eof(c);
    *pptr() = traits_type::to_char_type(c);
    pbump(1);
    return c;
  }
  int sync() override { return drain() ? 0 : -1; }

 private:
  FileDescriptor fd_;
  std::vector<char> data_;
  std::uint64_t written_ = 0;
  int error_ = 0;
};

OutputFile::OutputFile(std::filesystem::path path, FileDescriptor fd, std::uint64_t offset)
    : path_(std::move(path)),
      buffer_(std::make_unique<Buffer>(std::move(fd), offset)),
      stream_(buffer_.get()) {}

OutputFile::~OutputFile() {
  if (buffer_->fd().valid()) buffer_->drain();  // errors are lost here: close() reports them
}

std::unique_ptr<OutputFile> OutputFile::create(const std::filesystem::path& path) {
  FileDescriptor fd(static_cast<int>(check_posix(
      ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644), path, "create")));
  return std::unique_ptr<OutputFile>(new OutputFile(path, std::move(fd), 0));
}

std::unique_ptr<OutputFile> OutputFile::resume(const std::filesystem::path& path,
                                               std::uint64_t keep_bytes) {
  FileDescriptor fd(static_cast<int>(
      check_posix(::open(path.c_str(), O_WRONLY | O_CLOEXEC), path, "open for writing")));
  check_posix(::ftruncate(fd.get(), static_cast<off_t>(keep_bytes)), path, "truncate");
  check_posix(::lseek(fd.get(), 0, SEEK_END), path, "seek in");
  return std::unique_ptr<OutputFile>(new OutputFile(path, std::move(fd), keep_bytes));
}

std::uint64_t OutputFile::size() const {
  return buffer_->size();
}

void OutputFile::check() const {
  if (buffer_->error() != 0) throw FileError(path_, "write", buffer_->error());
  if (!buffer_->fd().valid()) throw std::logic_error("write to the closed file " + path_.string());
}

void OutputFile::write_record(std::string_view record) {
  check();
  if (!buffer_->append_record(record.data(), record.size()))
    throw FileError(path_, "write", buffer_->error());
}

void OutputFile::flush() {
  check();
  if (!buffer_->drain()) throw FileError(path_, "write", buffer_->error());
}

void OutputFile::sync() {
  flush();
  check_posix(::fsync(buffer_->fd().get()), path_, "write");
}

void OutputFile::close() {
  flush();
  buffer_->fd().close(path_);
}

void sync_directory(const std::filesystem::path& directory) {
  const std::filesystem::path dir = directory.empty() ? "." : directory;
  FileDescriptor fd(static_cast<int>(
      check_posix(::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC), dir, "open")));
  check_posix(::fsync(fd.get()), dir, "sync");
  fd.close(dir);
}

void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  try {
    const auto file = OutputFile::create(tmp);
    try {
      write(file->stream());
    } catch (...) {
      file->check();  // a failed write(2) is the cause: report it, not the stream's failure
      throw;
    }
    file->sync();
    file->close();
    check_posix(::rename(tmp.c_str(), path.c_str()), path, "rename a temporary over");
  } catch (const FileError& e) {
    ::unlink(tmp.c_str());
    // Named after the file meant (the temporary is a detail), with the OS error.
    if (e.path() == tmp) throw FileError(path, e.action(), e.error_number());
    throw;
  } catch (...) {
    ::unlink(tmp.c_str());
    throw;
  }
  sync_directory(path.parent_path());
}

}  // namespace dem
