// The bridgegen command line and its files (CTest bridgegen.cli_files.*): points files as pandas,
// R and spreadsheets write them give the same results as a plain file; a malformed one is
// refused with the file and the line; a write that fails (a full disk: /dev/full, a full tmpfs)
// exits 1 naming the file and the system's reason and leaves no partial file; the JSON output
// reads back as JSON with the CSV output's values.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/mount.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "run_binary.hpp"

namespace {

namespace fs = std::filesystem;
using testing::HasSubstr;

const std::string kData = CSV_TEST_DATA;

using test_support::Outcome;
using test_support::read_file;

// One scratch directory per test process (CTest runs them in parallel).
fs::path scratch() {
  static const test_support::ScratchDir dir("cli_files_scratch");
  return dir.path();
}

// Runs bridgegen with `args` in scratch(), its standard output sent to `stdout_path` (a file
// of the scratch directory by default).
Outcome run(const std::vector<std::string>& args, const std::string& stdout_path = "") {
  return test_support::run_binary(BRIDGEGEN_EXE, args, scratch(), stdout_path);
}

const std::vector<std::string> kSinglePoint{"--ratio",   "1", "--theta", "10",
                                            "--suction", "1", "--gap",   "0.1"};

std::vector<std::string> with(std::vector<std::string> args, const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

// --- points files in the dialects users produce ---

class CliPointsDialect : public testing::TestWithParam<const char*> {};

TEST_P(CliPointsDialect, SolvesAsThePlainFile) {
  std::ofstream(scratch() / "plain.csv") << "ratio,theta,suction,gap\n1,10,1,0.1\n2,20,10,0.05\n";
  const Outcome plain = run({"solve", "--input", "plain.csv", "--threads", "1"});
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  const Outcome r = run({"solve", "--input", kData + "/" + GetParam(), "--threads", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, plain.out);
}

INSTANTIATE_TEST_SUITE_P(Cli, CliPointsDialect,
                         testing::Values("pandas.csv", "pandas_index.csv", "pandas_crlf.csv",
                                         "r_write_csv.csv", "r_write_csv_no_rownames.csv",
                                         "spreadsheet_csv_utf8.csv", "spaces.csv"),
                         [](const testing::TestParamInfo<const char*>& param) {
                           const std::string name = param.param;
                           return name.substr(0, name.find('.'));
                         });

struct MalformedPoints {
  const char* file;
  const char* message;  // after "--input: <path>:"
};

class CliMalformedPoints : public testing::TestWithParam<MalformedPoints> {};

TEST_P(CliMalformedPoints, ExitsWithTwoNamingFileAndLine) {
  const std::string path = kData + "/" + GetParam().file;
  const Outcome r = run({"solve", "--input", path});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("bridgegen: error: --input: " + path + ":" + GetParam().message));
  EXPECT_EQ(r.out, "");
}

INSTANTIATE_TEST_SUITE_P(
    Cli, CliMalformedPoints,
    testing::Values(
        MalformedPoints{"bad_unterminated_quote.csv", "3: field 2: unterminated quoted field"},
        MalformedPoints{"bad_ragged_row.csv", "3: the row has 3 fields, the header (line 1) has 4"},
        MalformedPoints{"bad_empty_field.csv", "3: column 'theta' is empty"},
        MalformedPoints{"bad_non_numeric.csv",
                        "3: column 'theta': 'twenty' is not a decimal number"},
        MalformedPoints{"bad_semicolons.csv", "1: the header is one field"}),
    [](const testing::TestParamInfo<MalformedPoints>& param) {
      const std::string name = param.param.file;
      return name.substr(0, name.find('.'));
    });

TEST(CliPoints, DuplicateColumnIsRefused) {
  std::ofstream(scratch() / "twice.csv") << "ratio,theta,suction,gap,gap\n1,10,1,0.1,0.2\n";
  const Outcome r = run({"solve", "--input", "twice.csv"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--input: 'twice.csv' has two columns 'gap'"));
}

// --- full disks: every output is checked at flush and close ---

// The inputs of the full-disk cases: a points file and a small table.
void make_inputs() {
  std::ofstream(scratch() / "pts.csv") << "ratio,theta,suction,gap\n1,10,1,0.1\n2,10,5,0.05\n";
  const Outcome r = run({"table", "-o", "query.h5", "--theta", "10", "--ratio-nodes", "4",
                         "--suction-nodes", "4", "--gap-nodes", "4", "--ratio-max", "2",
                         "--suction-min", "1", "--suction-max", "10", "--threads", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
}

class CliFullDisk : public testing::TestWithParam<std::vector<std::string>> {
 protected:
  static void SetUpTestSuite() { make_inputs(); }
};

TEST_P(CliFullDisk, OutputOnDevFullExitsWithOneNamingTheFile) {
  const Outcome r = run(with(GetParam(), {"--output", "/dev/full"}));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("bridgegen: failure: cannot write '/dev/full': No space left on "
                               "device"));
}

TEST_P(CliFullDisk, StandardOutputOnDevFullExitsWithOne) {
  const Outcome r = run(GetParam(), "/dev/full");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("bridgegen: failure: cannot write standard output: No space left on "
                               "device"));
}

INSTANTIATE_TEST_SUITE_P(
    Cli, CliFullDisk,
    testing::Values(std::vector<std::string>{"family", "--ratio", "1", "--theta", "10", "--suction",
                                             "1"},
                    std::vector<std::string>{"solve", "--input", "pts.csv", "--threads", "1"},
                    with({"solve"}, kSinglePoint), with({"solve", "--format", "csv"}, kSinglePoint),
                    std::vector<std::string>{"query", "--table", "query.h5", "--input", "pts.csv"},
                    with({"query", "--table", "query.h5"}, kSinglePoint),
                    std::vector<std::string>{"references", "--suction", "1", "--points", "4"}),
    [](const testing::TestParamInfo<std::vector<std::string>>& param) {
      std::string name = param.param[0] + "_" + std::to_string(param.index);
      return name;
    });

TEST(CliFullDiskInfo, HelpOnDevFullExitsWithOne) {
  const Outcome r = run({"--help"}, "/dev/full");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("cannot write standard output: No space left on device"));
}

TEST(CliFullDiskInfo, InfoOnDevFullExitsWithOne) {
  make_inputs();
  const Outcome r = run({"info", "query.h5"}, "/dev/full");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("cannot write standard output"));
}

// A real file system that fills up: a 64 KiB tmpfs (root only; skipped where mounting is not
// permitted). The output is larger, so the write fails part-way.
class CliSmallFileSystem : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratch() / "tmpfs";
    fs::create_directories(dir_);
    if (::mount("tmpfs", dir_.c_str(), "tmpfs", 0, "size=64k") != 0) {
      GTEST_SKIP() << "cannot mount a tmpfs here (" << std::strerror(errno) << ")";
    }
    mounted_ = true;
  }
  void TearDown() override {
    if (mounted_) ::umount(dir_.c_str());
  }
  fs::path dir_;
  bool mounted_ = false;
};

TEST_F(CliSmallFileSystem, FullFileSystemLeavesThePreviousFileAndNoPartial) {
  const fs::path target = dir_ / "family.csv";
  std::ofstream(target) << "previous\n";
  // 2000 profiles are ~700 kB of CSV.
  const Outcome r = run({"family", "--ratio", "1", "--theta", "10", "--suction", "1", "--samples",
                         "2000", "--output", target.string()});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("cannot write '" + target.string() + "': No space left on device"));
  EXPECT_EQ(read_file(target), "previous\n");
  std::vector<std::string> left;
  for (const auto& entry : fs::directory_iterator(dir_)) left.push_back(entry.path().filename());
  EXPECT_THAT(left, testing::ElementsAre("family.csv"));
}

TEST_F(CliSmallFileSystem, OutputThatFitsIsWritten) {
  const fs::path target = dir_ / "family.csv";
  const std::vector<std::string> family{"family",    "--ratio", "1",         "--theta", "10",
                                        "--suction", "1",       "--samples", "20"};
  const Outcome to_stdout = run(family);
  ASSERT_EQ(to_stdout.exit_code, 0) << to_stdout.err;
  const Outcome r = run(with(family, {"--output", target.string()}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_file(target), to_stdout.out);
  EXPECT_GT(to_stdout.out.size(), 1000u);
}

TEST(CliOutput, ReplacedFileKeepsItsPermissionsAndLeavesNoTemporary) {
  const fs::path target = scratch() / "kept_mode.json";
  std::ofstream(target) << "previous\n";
  fs::permissions(target, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  const Outcome r = run(with(with({"solve"}, kSinglePoint), {"--output", target.string()}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(read_file(target), HasSubstr("\"status\": \"ok\""));
  EXPECT_EQ(fs::status(target).permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  for (const auto& entry : fs::directory_iterator(scratch())) {
    EXPECT_EQ(entry.path().string().find(".partial."), std::string::npos) << entry.path();
  }
}

// --- JSON output reads back as JSON ---

TEST(CliJson, SingleSolveIsJsonWithTheCsvValues) {
  const Outcome json = run(with({"solve"}, kSinglePoint));
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const Outcome csv = run(with({"solve", "--format", "csv"}, kSinglePoint));
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  const nlohmann::json parsed = nlohmann::json::parse(json.out);
  EXPECT_EQ(parsed.at("status"), "ok");
  EXPECT_EQ(parsed.at("ratio"), 1.0);
  EXPECT_EQ(parsed.at("theta"), 10.0);
  // The CSV row's force, to the last digit (both are shortest round-trip forms).
  std::istringstream lines(csv.out);
  std::string header, row;
  std::getline(lines, header);
  std::getline(lines, row);
  std::vector<std::string> names, cells;
  for (std::istringstream h(header); std::getline(h, names.emplace_back(), ',');) {
  }
  for (std::istringstream c(row); std::getline(c, cells.emplace_back(), ',');) {
  }
  for (std::size_t k = 0; k < names.size() && k < cells.size(); ++k) {
    if (names[k] == "force" || names[k] == "volume" || names[k] == "rupture_gap") {
      EXPECT_EQ(parsed.at(names[k]).get<double>(), std::stod(cells[k])) << names[k];
    }
  }
  EXPECT_GT(parsed.at("stats").at("profiles").get<int>(), 0);
}

TEST(CliJson, UncomputedQuantitiesAreNull) {
  // Far beyond rupture: no bridge, so no force, but a known rupture gap.
  const Outcome r = run({"solve", "--ratio", "1", "--theta", "10", "--suction", "1", "--gap", "5"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json parsed = nlohmann::json::parse(r.out);
  EXPECT_EQ(parsed.at("status"), "no_bridge");
  EXPECT_TRUE(parsed.at("force").is_null());
  EXPECT_TRUE(parsed.at("rupture_gap").is_number());
  EXPECT_TRUE(parsed.at("reason").is_string());
}

}  // namespace
