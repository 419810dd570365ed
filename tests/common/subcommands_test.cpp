// The subcommand messages of the command lines: the first argument that is not an option is the
// subcommand, a known name or alias passes, anything else is named with the list.

#include "pendular/subcommands.hpp"

#include <gtest/gtest.h>

#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace {

struct Case {
  const char* name;
  std::vector<const char*> argv;  // after the program name
  std::optional<std::string> unknown;
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.name;
}

class UnknownSubcommand : public testing::TestWithParam<Case> {};

TEST_P(UnknownSubcommand, NamesTheWordAndTheSubcommands) {
  CLI::App app{"test"};
  app.add_subcommand("solve", "");
  app.add_subcommand("family", "")->alias("fam");
  app.add_subcommand("table", "");
  std::vector<const char*> argv{"prog"};
  argv.insert(argv.end(), GetParam().argv.begin(), GetParam().argv.end());
  EXPECT_EQ(pendular::cli::unknown_subcommand(app, static_cast<int>(argv.size()), argv.data()),
            GetParam().unknown);
  EXPECT_EQ(pendular::cli::missing_subcommand(app),
            "a subcommand is required (one of: solve, family, table)");
}

INSTANTIATE_TEST_SUITE_P(
    Words, UnknownSubcommand,
    testing::Values(Case{"Mistyped",
                         {"slove", "--ratio", "2"},
                         "unknown subcommand 'slove' (one of: solve, family, table)"},
                    Case{"AfterAFlag",
                         {"--help", "rnu"},
                         "unknown subcommand 'rnu' (one of: solve, family, table)"},
                    Case{"Known", {"family", "extra"}, std::nullopt},
                    Case{"Alias", {"fam"}, std::nullopt},
                    Case{"OptionsOnly", {"--version"}, std::nullopt},
                    Case{"Nothing", {}, std::nullopt}),
    [](const testing::TestParamInfo<Case>& param_info) {
      return std::string(param_info.param.name);
    });

}  // namespace
