// `bridgegen export-yade` on the command line (CTest bridgegen.cli.export_yade.*): bad values
// exit with 2 before any work and name the option and its range; a run writes the named files
// and nothing else.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "run_binary.hpp"

namespace {

namespace fs = std::filesystem;

using test_support::Outcome;

// One scratch directory per test process (CTest runs them two at a time), with a file where a
// directory is expected.
const fs::path& scratch() {
  static const test_support::ScratchDir dir("export_yade_scratch", [](const fs::path& path) {
    std::ofstream(path / "a_file") << "not a directory\n";
  });
  return dir.path();
}

// Runs `bridgegen export-yade` with `args` in scratch().
Outcome run(const std::vector<std::string>& args) {
  std::vector<std::string> words = {"export-yade"};
  words.insert(words.end(), args.begin(), args.end());
  return test_support::run_binary(BRIDGEGEN_EXE, words, scratch());
}

struct BadInput {
  const char* name;
  std::vector<std::string> args;
  std::string message;  // must appear on stderr
};
void PrintTo(const BadInput& c, std::ostream* os) {
  *os << c.name;
}

class ExportYadeBadInput : public testing::TestWithParam<BadInput> {};

TEST_P(ExportYadeBadInput, ExitsWithTwoNamingTheOption) {
  std::vector<std::string> args = {"--output", "out"};
  args.insert(args.end(), GetParam().args.begin(), GetParam().args.end());
  const Outcome r = run(args);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(GetParam().message), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(scratch() / "out"));  // refused before any work
}

INSTANTIATE_TEST_SUITE_P(
    Options, ExportYadeBadInput,
    testing::Values(
        BadInput{
            "ThetaAbove80", {"--theta", "90"}, "--theta = 90 is outside the allowed range [0, 80]"},
        BadInput{"ThetaNaN", {"--theta", "nan"}, "--theta = nan is outside"},
        BadInput{"ThetaMissing", {}, "--theta is required"},
        BadInput{"RatiosDecreasing",
                 {"--theta", "0", "--ratios", "1,2,1.5"},
                 "--ratios = 1.5 follows 2: the ratios must increase strictly"},
        BadInput{"RatioBelow1",
                 {"--theta", "0", "--ratios", "0.5"},
                 "--ratios = 0.5 is outside the allowed range [1, 1000]"},
        BadInput{"RatiosEmptyItem", {"--theta", "0", "--ratios", "1,"}, "--ratios: item 2"},
        BadInput{"OneDistance",
                 {"--theta", "0", "--distances", "1"},
                 "--distances = 1 is outside the allowed range [2, 100000]"},
        BadInput{"TwoPressures",
                 {"--theta", "0", "--pressures", "2"},
                 "--pressures = 2 is outside the allowed range [3, 100000]"},
        BadInput{"FirstPressureZero",
                 {"--theta", "0", "--first-pressure", "0"},
                 "--first-pressure = 0 is outside the allowed range (0, 1]"},
        BadInput{"FillingAngle50",
                 {"--theta", "0", "--contact-filling-angle", "50"},
                 "--contact-filling-angle = 50 is outside the allowed range (0, 45]"},
        BadInput{"SuffixWithSlash", {"--theta", "0", "--suffix", "a/b"}, "must not contain '/'"},
        BadInput{"ThreadsHuge",
                 {"--theta", "0", "--threads", "100000"},
                 "--threads = 100000 is outside the allowed range [0, 1024]"}),
    [](const testing::TestParamInfo<BadInput>& p) { return p.param.name; });

TEST(ExportYade, WritesTheNamedFilesOnly) {
  const Outcome r = run({"--theta", "20", "--ratios", "1.5", "--distances", "4", "--pressures", "5",
                         "--suffix", "_t20", "--output", "small", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;  // --quiet: no progress bar
  const fs::path file = scratch() / "small" / "M(r=1.5)_t20";
  std::ifstream in(file);
  double ratio = 0;
  int blocks = 0;
  in >> ratio >> blocks;
  EXPECT_EQ(ratio, 1.5);
  EXPECT_EQ(blocks, 4);
  EXPECT_EQ(std::distance(fs::directory_iterator(scratch() / "small"), fs::directory_iterator()),
            1);
  EXPECT_NE(r.out.find("1 files"), std::string::npos) << r.out;
}

// Bad usage found before any solving, not a failure at the end of the run.
TEST(ExportYade, AnOutputThatIsAFileIsRefusedUpFront) {
  const Outcome r = run({"--theta", "0", "--ratios", "1", "--distances", "3", "--pressures", "3",
                         "--output", "a_file", "--quiet"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--output: cannot write into 'a_file': 'a_file' is not a directory"),
            std::string::npos)
      << r.err;
}

}  // namespace
