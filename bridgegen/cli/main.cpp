// bridgegen: exact liquid bridges between two spheres, and the tables built from them.
#include <fmt/format.h>
#include <unistd.h>

#include <cctype>
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"
#include "io.hpp"
#include "pendular/subcommands.hpp"
#include "pendular/version.hpp"

namespace {

// The libraries name a bad value by its member ("ratio_max = 1e+300 is outside ..."); the user
// gave it as an option of the same name in kebab case (--ratio-max). Renames every "name = "
// that is an option of the subcommand that ran, so the error names what was typed.
std::string with_option_names(const CLI::App& app, const std::string& message) {
  const std::vector<CLI::App*> invoked = app.get_subcommands();
  if (invoked.empty()) return message;
  const CLI::App& command = *invoked.front();
  std::string out;
  std::size_t i = 0;
  while (i < message.size()) {
    const bool word_start = std::islower(static_cast<unsigned char>(message[i])) &&
                            (i == 0 || !(std::isalnum(static_cast<unsigned char>(message[i - 1])) ||
                                         message[i - 1] == '_' || message[i - 1] == '-'));
    if (!word_start) {
      out += message[i++];
      continue;
    }
    std::size_t end = i;
    while (end < message.size() &&
           (std::isalnum(static_cast<unsigned char>(message[end])) || message[end] == '_')) {
      ++end;
    }
    std::string name = message.substr(i, end - i);
    if (message.compare(end, 3, " = ") == 0) {
      std::string option = fmt::format("--{}", name);
      for (char& c : option) c = c == '_' ? '-' : c;
      if (command.get_option_no_throw(option) != nullptr) name = option;
    }
    out += name;
    i = end;
  }
  return out;
}

int run(int argc, char** argv) {
  // Help, info and bench text goes through C stdio, which keeps a write error's flag but not
  // its errno once the buffer is dropped: a buffer larger than any of these texts defers the
  // only write to check_standard_output's flush, which reports the reason. (Terminals stay
  // line-buffered; --output files and stdout results have their own checked buffer.)
  if (isatty(STDOUT_FILENO) == 0) std::setvbuf(stdout, nullptr, _IOFBF, std::size_t{1} << 20);
  CLI::App app{
      "bridgegen: axisymmetric Laplace-Young liquid bridges between two spheres\n"
      "(dimensionless with the smaller radius R1 and the surface tension gamma)"};
  app.set_version_flag("--version",
                       fmt::format("bridgegen {} ({})", pendular::kVersion, pendular::kGitCommit));
  app.require_subcommand(1);
  bridge::cli::register_solve_command(app);
  bridge::cli::register_family_command(app);
  bridge::cli::register_table_commands(app);
  bridge::cli::register_references_command(app);
  bridge::cli::register_bench_command(app);
  bridge::cli::register_table_bench_command(app);
  bridge::cli::register_export_yade_command(app);
  bridge::cli::require_decimal_numbers(app);
  try {
    app.parse(argc, argv);
    // What a subcommand printed (a table's info, a bench) must have reached its destination.
    bridge::cli::check_standard_output();
  } catch (const CLI::ParseError& e) {
    // Help and version (exit code 0) print as CLI11 prints them. Other parse errors (unknown or
    // missing options, bad values) get the prefix of bridgegen's own errors: app.exit() would
    // print CLI11's bare message.
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) {
      app.exit(e);
      try {
        bridge::cli::check_standard_output();
      } catch (const std::exception& write_error) {
        fmt::print(stderr, "bridgegen: failure: {}\n", write_error.what());
        return 1;
      }
      return 0;
    }
    // CLI11 says only "A subcommand is required", also for a mistyped one: name the word and
    // the subcommands.
    const bool no_subcommand =
        app.get_subcommands().empty() && dynamic_cast<const CLI::RequiredError*>(&e) != nullptr;
    fmt::print(stderr, "bridgegen: error: {}\nRun with --help for more information.\n",
               no_subcommand ? pendular::cli::unknown_subcommand(app, argc, argv)
                                   .value_or(pendular::cli::missing_subcommand(app))
                             : std::string(e.what()));
    return 2;
  } catch (const bridge::cli::UsageError& e) {
    fmt::print(stderr, "bridgegen: error: {}\n", e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "bridgegen: error: {}\n", with_option_names(app, e.what()));
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "bridgegen: failure: {}\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (...) {
    // What run() cannot report itself: a failure setting up the options, or in writing a
    // message (fmt::print on a closed stderr, std::bad_alloc).
    std::fputs("bridgegen: failure: unexpected exception\n", stderr);
    return 1;
  }
}
