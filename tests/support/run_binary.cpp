#include "run_binary.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <system_error>

namespace test_support {
namespace {

namespace fs = std::filesystem;

// One shell word: in single quotes, each ' written as '\''.
std::string quoted(const std::string& word) {
  std::string text = "'";
  for (const char c : word) {
    if (c == '\'') {
      text += "'\\''";
    } else {
      text += c;
    }
  }
  text += '\'';
  return text;
}

}  // namespace

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

ScratchDir::ScratchDir(const std::string& name, const std::function<void(const fs::path&)>& fill)
    : path_(fs::current_path() / name / std::to_string(::getpid())) {
  std::error_code ignored;
  fs::remove_all(path_, ignored);
  fs::create_directories(path_);
  if (fill) fill(path_);
}

ScratchDir::~ScratchDir() {
  std::error_code ignored;
  fs::remove_all(path_, ignored);
}

Outcome run_binary(const std::string& binary, const std::vector<std::string>& args,
                   const fs::path& dir, const std::string& stdout_path) {
  const fs::path out = dir / "stdout.txt";
  const fs::path err = dir / "stderr.txt";
  std::error_code ignored;
  fs::remove(out, ignored);  // a run that writes its output elsewhere reads back ""
  fs::remove(err, ignored);
  std::string command = "cd " + quoted(dir.string()) + " && timeout 300 " + quoted(binary);
  for (const std::string& arg : args) {
    command += ' ';
    command += quoted(arg);
  }
  command += " > ";
  command += quoted(stdout_path.empty() ? out.string() : stdout_path);
  command += " 2> ";
  command += quoted(err.string());
  const int status = std::system(command.c_str());
  Outcome result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.out = read_file(out);
  result.err = read_file(err);
  return result;
}

std::string describe(const std::string& binary, const std::vector<std::string>& args) {
  std::string text = binary;
  for (const std::string& arg : args) {
    text += ' ';
    text += quoted(arg);
  }
  return text;
}

}  // namespace test_support
