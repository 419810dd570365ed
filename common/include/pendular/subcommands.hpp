#pragma once
// The messages of the command lines (bridgegen, dem) for a missing or mistyped subcommand:
// CLI11 says only "A subcommand is required" in both cases.

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

namespace pendular::cli {

/// The names of `app`'s subcommands in the order they were added, "solve, family, table".
std::string subcommand_names(const CLI::App& app);

/// "unknown subcommand 'WORD' (one of: NAMES)" when the first argument of `argv` that is not an
/// option (the top levels take flags only) names no subcommand of `app`; nullopt when it names
/// one, or when every argument is an option.
std::optional<std::string> unknown_subcommand(const CLI::App& app, int argc,
                                              const char* const* argv);

/// "a subcommand is required (one of: NAMES)".
std::string missing_subcommand(const CLI::App& app);

}  // namespace pendular::cli
