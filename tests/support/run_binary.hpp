#pragma once
// Test support: running a command-line binary as a user would and capturing what it says, in
// a scratch directory of the test process (the CLI tests of bridgegen).

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace test_support {

/// What a run of a binary gave: its exit code (128 + the signal when it was killed, 124 when
/// the timeout stopped it), its standard output and its standard error.
struct Outcome {
  int exit_code = -1;
  std::string out;
  std::string err;
};

/// The whole content of a file ("" when it cannot be read).
std::string read_file(const std::filesystem::path& path);

/// A scratch directory of this process, WORKING_DIR/`name`/PID (CTest runs test processes in
/// parallel: no two share one), created empty, filled by `fill` and removed with its content
/// when destroyed.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name,
                      const std::function<void(const std::filesystem::path&)>& fill = {});
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

/// Runs `binary` with `args` (each passed as one word, however empty, quotes included) in
/// `dir`, under `timeout 300` so that a hang fails the test instead of stalling it. Standard
/// output goes to `stdout_path` when given (then Outcome::out is ""), else to DIR/stdout.txt;
/// standard error to DIR/stderr.txt.
Outcome run_binary(const std::string& binary, const std::vector<std::string>& args,
                   const std::filesystem::path& dir, const std::string& stdout_path = "");

/// The command line of a run, `binary 'arg' 'arg'...`, for failure messages.
std::string describe(const std::string& binary, const std::vector<std::string>& args);

}  // namespace test_support
