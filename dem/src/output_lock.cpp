#include "dem/output_lock.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <string>
#include <thread>

#include "dem/scene.hpp"

namespace dem {

namespace {
// The PID in a lock file, or "" (its holder may not have written it yet).
std::string read_pid(int fd) {
  char text[32] = {};
  const ssize_t n = ::pread(fd, text, sizeof text - 1, 0);
  std::string pid = n > 0 ? std::string(text, static_cast<std::size_t>(n)) : std::string();
  while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
  return pid;
}
}  // namespace

OutputLock::OutputLock(const std::filesystem::path& directory) {
  std::filesystem::create_directories(directory);
  const std::filesystem::path path = directory / output_files::kLock;
  fd_ = FileDescriptor(static_cast<int>(check_posix(
      ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644), path, "create the lock file")));
  for (;;) {
    if (::flock(fd_.get(), LOCK_EX | LOCK_NB) == 0) break;
    if (errno == EINTR) continue;
    if (errno != EWOULDBLOCK) throw FileError(path, "lock", errno);
    // The holder writes its PID right after taking the lock: give it a moment.
    std::string pid = read_pid(fd_.get());
    for (int k = 0; k < 50 && pid.empty(); ++k) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      pid = read_pid(fd_.get());
    }
    throw OutputBusyError(fmt::format(
        "the output directory {} is in use by another dem run (PID {}, lock file {}): wait for "
        "it to end, or choose another --output",
        directory.string(), pid.empty() ? "unknown" : pid, path.string()));
  }
  const std::string pid = fmt::format("{}\n", ::getpid());
  check_posix(::ftruncate(fd_.get(), 0), path, "write");
  check_posix(::pwrite(fd_.get(), pid.data(), pid.size(), 0), path, "write");
}

}  // namespace dem
