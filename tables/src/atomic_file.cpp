#include "atomic_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <random>
#include <stdexcept>
#include <system_error>

#include "text.hpp"

namespace tables::detail {

namespace {

constexpr std::string_view kPartial = ".partial";

std::string os_error(int error) {
  return std::generic_category().message(error);
}

// A file descriptor, closed on destruction (errors of an explicit close() are reported).
class Descriptor {
 public:
  explicit Descriptor(int fd) : fd_(fd) {}
  ~Descriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
  int get() const { return fd_; }
  int release_and_close() {
    const int fd = fd_;
    fd_ = -1;
    return ::close(fd);
  }

 private:
  int fd_;
};

std::filesystem::path directory_of(const std::filesystem::path& path) {
  return path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
}

std::filesystem::path unique_partial_name(const std::filesystem::path& path) {
  std::random_device device;
  const unsigned long long random = (static_cast<unsigned long long>(device()) << 32) ^ device();
  std::filesystem::path name = path;
  name += fmt::format("{}.{}.{:x}", kPartial, ::getpid(), random);
  return name;
}

// Writers hold the lock while their temporary file exists, so with the lock held any other
// temporary file of `path` belongs to a writer that was killed.
void remove_stale_partials(const std::filesystem::path& path) {
  const std::string prefix = path.filename().string() + std::string(kPartial);
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(directory_of(path), error)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) == 0 && is_partial_name(entry.path())) {
      std::error_code ignored;
      std::filesystem::remove(entry.path(), ignored);
    }
  }
}

void write_all(int fd, std::span<const std::byte> bytes, const std::filesystem::path& file) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0)
      throw std::runtime_error(concat("cannot write '", file.string(), "': ", os_error(errno)));
    done += static_cast<std::size_t>(n);
  }
}

}  // namespace

std::filesystem::path lock_path(const std::filesystem::path& path) {
  std::filesystem::path lock = path;
  lock += ".lock";
  return lock;
}

bool is_partial_name(const std::filesystem::path& path) {
  const std::string name = path.filename().string();
  const std::size_t at = name.rfind(kPartial);
  if (at == std::string::npos || at == 0) return false;
  const std::string tail = name.substr(at + kPartial.size());
  if (tail.empty()) return true;  // <name>.partial
  // .<pid>.<hex>
  const std::size_t dot = tail.find('.', 1);
  if (tail[0] != '.' || dot == std::string::npos || dot == 1 || dot + 1 == tail.size())
    return false;
  return tail.find_first_not_of("0123456789", 1) == dot &&
         tail.find_first_not_of("0123456789abcdef", dot + 1) == std::string::npos;
}

WriterLock::WriterLock(const std::filesystem::path& path,
                       const std::function<void(long pid)>& on_wait) {
  const std::filesystem::path lock = lock_path(path);
  fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd_ < 0) {
    throw std::runtime_error(
        concat("cannot open the lock file '", lock.string(), "': ", os_error(errno)));
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    if (errno != EWOULDBLOCK) {
      const int error = errno;
      ::close(fd_);
      throw std::runtime_error(concat("cannot lock '", lock.string(), "': ", os_error(error)));
    }
    if (on_wait) {
      char text[32] = {};
      const ssize_t n = ::pread(fd_, text, sizeof text - 1, 0);
      on_wait(n > 0 ? std::strtol(text, nullptr, 10) : 0);
    }
    int result = 0;
    while ((result = ::flock(fd_, LOCK_EX)) != 0 && errno == EINTR) {
    }
    if (result != 0) {
      const int error = errno;
      ::close(fd_);
      throw std::runtime_error(concat("cannot lock '", lock.string(), "': ", os_error(error)));
    }
  }
  // The holder's PID, for the messages of waiting processes (best effort: not needed for
  // the locking itself).
  const std::string pid = concat(::getpid(), "\n");
  if (::ftruncate(fd_, 0) == 0) {
    [[maybe_unused]] const ssize_t n = ::pwrite(fd_, pid.data(), pid.size(), 0);
  }
}

WriterLock::~WriterLock() {
  if (fd_ >= 0) {
    [[maybe_unused]] const int truncated = ::ftruncate(fd_, 0);
    ::close(fd_);  // releases the flock
  }
}

void replace_file(const std::filesystem::path& path, std::span<const std::byte> bytes) {
  remove_stale_partials(path);
  const std::filesystem::path temporary = unique_partial_name(path);
  try {
    Descriptor fd(::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666));
    if (fd.get() < 0) {
      throw std::runtime_error(
          concat("cannot create '", temporary.string(), "': ", os_error(errno)));
    }
    write_all(fd.get(), bytes, temporary);
    if (::fsync(fd.get()) != 0) {
      throw std::runtime_error(concat("cannot sync '", temporary.string(), "': ", os_error(errno)));
    }
    if (fd.release_and_close() != 0) {
      throw std::runtime_error(
          concat("cannot close '", temporary.string(), "': ", os_error(errno)));
    }
    if (::rename(temporary.c_str(), path.c_str()) != 0) {
      throw std::runtime_error(concat("cannot rename '", temporary.string(), "' to '",
                                      path.string(), "': ", os_error(errno)));
    }
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw;
  }
  // The rename reaches the disk with the directory (best effort: some file systems refuse
  // fsync on a directory, and the file itself is complete either way).
  Descriptor directory(::open(directory_of(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (directory.get() >= 0) ::fsync(directory.get());
}

}  // namespace tables::detail
