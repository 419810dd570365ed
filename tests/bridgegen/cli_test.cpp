// The bridgegen command line on bad input (CTest bridgegen.cli.*): every case runs the binary
// and checks the exit code and that the message names the option and the allowed range. A bad
// value is an error (exit 2) before any work, never a crash, a hang, a NaN, a silently ignored
// or clamped value, or a file that bridgegen itself cannot read back.

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "run_binary.hpp"

namespace {

namespace fs = std::filesystem;

using test_support::Outcome;
using test_support::read_file;

// One scratch directory per test process (CTest runs them two at a time), with the points
// files the cases read.
fs::path scratch() {
  static const test_support::ScratchDir dir("cli_test_scratch", [](const fs::path& path) {
    std::ofstream(path / "pts.csv") << "ratio,theta,suction,gap\n1,10,1,0.1\n2,20,10,0.05\n";
    std::ofstream(path / "hex.csv") << "ratio,theta,suction,gap\n0x2,10,1,0.1\n";
    fs::create_directories(path / "out_dir");
    std::ofstream(path / "negative_suction.csv") << "ratio,theta,suction,gap\n1,10,1,0.1\n"
                                                    "1,10,-5,0.1\n";
  });
  return dir.path();
}

// Runs bridgegen with `args` in scratch().
Outcome run(const std::vector<std::string>& args) {
  return test_support::run_binary(BRIDGEGEN_EXE, args, scratch());
}

std::string describe(const std::vector<std::string>& args) {
  return test_support::describe("bridgegen", args);
}

// --- refused up front: exit 2, and the message says what is wrong with which option ---

struct BadInput {
  const char* name;
  std::vector<std::string> args;
  std::string message;  // must appear on stderr
};

void PrintTo(const BadInput& c, std::ostream* os) {
  *os << describe(c.args);
}

class CliBadInput : public testing::TestWithParam<BadInput> {};

TEST_P(CliBadInput, ExitsWithTwoNamingTheOption) {
  const BadInput& c = GetParam();
  const Outcome r = run(c.args);
  EXPECT_EQ(r.exit_code, 2) << describe(c.args) << "\nstderr: " << r.err;
  EXPECT_NE(r.err.find(c.message), std::string::npos)
      << describe(c.args) << "\nexpected on stderr: " << c.message << "\nstderr: " << r.err;
}

const std::vector<std::string> kPoint = {"--ratio",   "2", "--theta", "10",
                                         "--suction", "1", "--gap",   "0.1"};

std::vector<std::string> solve_point(std::vector<std::string> extra) {
  std::vector<std::string> args = {"solve"};
  args.insert(args.end(), kPoint.begin(), kPoint.end());
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

const std::string kThreadsRange = "is outside the allowed range [0, 1024]";
// Node counts of a quick table (θ = 10° by default); `table` refuses a bad range before
// generating anything.
const std::vector<std::string> kSmallTable = {
    "table", "-o", "cli_bad.h5", "--ratio-nodes", "4", "--suction-nodes", "4", "--gap-nodes", "4"};

// A quick table written to `output`.
std::vector<std::string> table_to(const std::string& output) {
  return {"table", "-o", output, "--ratio-nodes", "4", "--suction-nodes", "4", "--gap-nodes", "4"};
}

std::vector<std::string> small_table(std::vector<std::string> extra) {
  std::vector<std::string> args = kSmallTable;
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

INSTANTIATE_TEST_SUITE_P(Threads, CliBadInput,
                         testing::Values(
                             // libgomp crashes or runs out of memory creating that many threads.
                             BadInput{"solve_batch_huge",
                                      {"solve", "--input", "pts.csv", "--threads", "100000"},
                                      "--threads = 100000 " + kThreadsRange},
                             BadInput{"solve_batch_int_max",
                                      {"solve", "--input", "pts.csv", "--threads", "2147483647"},
                                      "--threads = 2147483647 " + kThreadsRange},
                             // Checked even where unused: a single solve runs no threads.
                             BadInput{"solve_single_negative", solve_point({"--threads", "-3"}),
                                      "--threads = -3 " + kThreadsRange},
                             BadInput{"table_huge", small_table({"--threads", "100000"}),
                                      "--threads = 100000 " + kThreadsRange},
                             BadInput{"table_bench_huge",
                                      {"table-bench", "--threads", "100000"},
                                      "--threads = 100000 " + kThreadsRange}),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

INSTANTIATE_TEST_SUITE_P(
    Bench, CliBadInput,
    testing::Values(
        // inf would never return; nan and negative values would skip their table.
        BadInput{"min_seconds_inf",
                 {"bench", "--min-seconds", "inf"},
                 "--min-seconds = inf is outside the allowed range [0, 3600]"},
        BadInput{"min_seconds_nan",
                 {"bench", "--min-seconds", "nan"},
                 "--min-seconds = nan is outside the allowed range [0, 3600]"},
        BadInput{"min_seconds_negative",
                 {"bench", "--min-seconds", "-1"},
                 "--min-seconds = -1 is outside the allowed range [0, 3600]"},
        BadInput{"accuracy_points_negative",
                 {"bench", "--accuracy-points", "-5"},
                 "--accuracy-points = -5 is outside the allowed range [0, 1e5]"},
        BadInput{"stress_negative",
                 {"bench", "--stress", "-3"},
                 "--stress = -3 is outside the allowed range [0, 1e7]"}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

INSTANTIATE_TEST_SUITE_P(
    TableRanges, CliBadInput,
    testing::Values(
        // Nodes this close would write a file that `info` refuses ("axis ... is not uniform").
        BadInput{"suction_too_narrow",
                 small_table({"--ratio-max", "1.1", "--suction-min", "1", "--suction-max",
                              "1.00000001"}),
                 "--suction-max = 1.00000001 is too close to --suction-min = 1 for "
                 "--suction-nodes = 4"},
        BadInput{"ratio_too_narrow", small_table({"--ratio-max", "1.0000001"}),
                 "--ratio-max = 1.0000001 is too close to 1 for --ratio-nodes = 4"},
        BadInput{"ratio_too_narrow_names_minimum", small_table({"--ratio-max", "1.0000001"}),
                 "the minimum is --ratio-max = 1.0000031"},
        BadInput{"suction_reversed", small_table({"--suction-min", "100", "--suction-max", "1"}),
                 "--suction-max = 1 is outside the allowed range (--suction-min = 100, 1e5]"},
        BadInput{"theta_trailing_comma", small_table({"--theta", "10,"}),
                 "--theta: item 2 of '10,' is empty"},
        BadInput{"theta_leading_comma", small_table({"--theta", ",10"}),
                 "--theta: item 1 of ',10' is empty"},
        // Not read as hexadecimal (16 degrees).
        BadInput{"theta_hex", small_table({"--theta", "0x10"}),
                 "--theta: '0x10' is not a decimal number"},
        // Refused before any solving, the angle in degrees.
        BadInput{"theta_duplicate", small_table({"--theta", "10,10"}),
                 "--theta = 10 is given twice"},
        BadInput{"theta_same_group", small_table({"--theta", "10,10.00001"}),
                 "--theta = 10.00001 and 10 are the same table"},
        // Refused, not floored.
        BadInput{"rel_tol_tiny", small_table({"--rel-tol", "1e-20"}),
                 "--rel-tol = 1e-20 is outside the allowed range [1e-15, 1e-3]"}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

INSTANTIATE_TEST_SUITE_P(
    TableBench, CliBadInput,
    testing::Values(
        // A reversed or non-positive range is refused before any sample is drawn.
        BadInput{"suction_reversed",
                 {"table-bench", "--suction-min", "100", "--suction-max", "1"},
                 "--suction-max = 1 is outside the allowed range (--suction-min = 100, 1e5]"},
        BadInput{"suction_min_zero",
                 {"table-bench", "--suction-min", "0"},
                 "--suction-min = 0 is outside the allowed range (0, 1e5)"},
        BadInput{"suction_min_negative",
                 {"table-bench", "--suction-min", "-1"},
                 "--suction-min = -1 is outside the allowed range (0, 1e5)"},
        BadInput{"ratio_max_below_one",
                 {"table-bench", "--ratio-max", "0.5"},
                 "--ratio-max = 0.5 is outside the allowed range (1, 1000]"},
        BadInput{"presets_trailing_x",
                 {"table-bench", "--presets", "4x4x4x"},
                 "--presets: '4x4x4x' is not RxSxW"},
        BadInput{"presets_unknown",
                 {"table-bench", "--presets", "coarse,huge"},
                 "--presets: 'huge' is neither a preset"}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

INSTANTIATE_TEST_SUITE_P(References, CliBadInput,
                         testing::Values(
                             // Each item is a whole decimal number: no prefix of it is read.
                             BadInput{"suction_word",
                                      {"references", "--suction", "abc"},
                                      "--suction: 'abc' is not a decimal number"},
                             BadInput{"suction_empty_item",
                                      {"references", "--suction", "1,,2"},
                                      "--suction: item 2 of '1,,2' is empty"},
                             BadInput{"suction_overflow",
                                      {"references", "--suction", "1e999"},
                                      "--suction: '1e999' is beyond the range of a double"},
                             BadInput{"suction_trailing_junk",
                                      {"references", "--suction", "1x"},
                                      "--suction: '1x' is not a decimal number"},
                             BadInput{"suction_junk_then_number",
                                      {"references", "--suction", "5junk,10"},
                                      "--suction: '5junk' is not a decimal number"},
                             BadInput{"suction_empty",
                                      {"references", "--suction", ""},
                                      "--suction: item 1 of '' is empty"}),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

INSTANTIATE_TEST_SUITE_P(
    SingleValues, CliBadInput,
    testing::Values(
        // An empty value is not 0.
        BadInput{"solve_theta_empty",
                 {"solve", "--ratio", "2", "--theta", "", "--suction", "1", "--gap", "0.1"},
                 "--theta: '' is not a decimal number"},
        BadInput{"solve_ratio_empty",
                 {"solve", "--ratio", "", "--theta", "10", "--suction", "1", "--gap", "0.1"},
                 "--ratio: '' is not a decimal number"},
        BadInput{"query_theta_empty",
                 {"query", "--table", "none.h5", "--ratio", "2", "--theta", "", "--suction", "1",
                  "--gap", "0.1"},
                 "--theta: '' is not a decimal number"},
        BadInput{"solve_ratio_hex",
                 {"solve", "--ratio", "0x10", "--theta", "10", "--suction", "1", "--gap", "0.1"},
                 "--ratio: '0x10' is not a decimal number"},
        // The value as given (shortest round trip), not as %f shows it.
        BadInput{
            "solve_ratio_just_below_one",
            {"solve", "--ratio", "0.9999999999", "--theta", "10", "--suction", "1", "--gap", "0.1"},
            "--ratio = 0.9999999999 is outside the allowed range [1, 1000]"},
        BadInput{"solve_ratio_huge",
                 {"solve", "--ratio", "1e300", "--theta", "10", "--suction", "1", "--gap", "0.1"},
                 "--ratio = 1e+300 is outside the allowed range [1, 1000]"},
        BadInput{"solve_rel_tol_tiny", solve_point({"--rel-tol", "1e-20"}),
                 "--rel-tol = 1e-20 is outside the allowed range [1e-15, 1e-3]"},
        BadInput{"solve_abs_tol_tiny", solve_point({"--abs-tol", "1e-20"}),
                 "--abs-tol = 1e-20 is outside the allowed range [1e-15, 1e-3]"},
        // query refuses what solve refuses.
        BadInput{"query_input_with_ratio",
                 {"query", "--table", "none.h5", "--input", "pts.csv", "--ratio", "2"},
                 "--ratio cannot be combined with --input"},
        // A batch cell follows the same rules (not read as hexadecimal).
        BadInput{"solve_input_hex_cell",
                 {"solve", "--input", "hex.csv"},
                 "--input: hex.csv:2: column 'ratio': '0x2' is not a decimal number"},
        BadInput{"solve_input_with_ratio",
                 {"solve", "--input", "pts.csv", "--ratio", "2"},
                 "--ratio cannot be combined with --input"}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

// --- --abs-tol: a tolerance no integrator can meet is refused, as --rel-tol's are ---

const std::vector<std::string> kFamily = {"family",    "--ratio", "2",         "--theta", "10",
                                          "--suction", "1",       "--samples", "4"};

std::vector<std::string> family(std::vector<std::string> extra) {
  std::vector<std::string> args = kFamily;
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

const std::string kAbsTolRange = "is outside the allowed range [1e-15, 1e-3]";

INSTANTIATE_TEST_SUITE_P(
    AbsTol, CliBadInput,
    testing::Values(
        // Below 1e-15 every profile would fail on a DOP853 step underflow.
        BadInput{"family_tiny", family({"--abs-tol", "1e-300"}),
                 "bridgegen: error: --abs-tol = 1e-300 " + kAbsTolRange},
        BadInput{"family_below_bound", family({"--abs-tol", "1e-16"}),
                 "--abs-tol = 1e-16 " + kAbsTolRange},
        BadInput{"family_zero", family({"--abs-tol", "0"}), "--abs-tol = 0 " + kAbsTolRange},
        BadInput{"family_negative", family({"--abs-tol", "-1e-10"}),
                 "--abs-tol = -1e-10 " + kAbsTolRange},
        BadInput{"family_too_loose", family({"--abs-tol", "0.01"}),
                 "--abs-tol = 0.01 " + kAbsTolRange},
        BadInput{"family_nan", family({"--abs-tol", "nan"}), "--abs-tol = nan " + kAbsTolRange},
        // table refuses it too: its solves would fail as family's do.
        BadInput{"table_tiny", small_table({"--abs-tol", "1e-300"}),
                 "--abs-tol = 1e-300 " + kAbsTolRange}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

TEST(CliFamily, AbsTolAtItsBoundsSolves) {
  for (const char* tolerance : {"1e-15", "1e-3"}) {
    const Outcome r = run(family({"--abs-tol", tolerance}));
    ASSERT_EQ(r.exit_code, 0) << tolerance << "\n" << r.err;
    EXPECT_NE(r.out.find(",fold,ok,"), std::string::npos) << tolerance << "\n" << r.out;
    EXPECT_EQ(r.out.find("solver_failure"), std::string::npos) << tolerance << "\n" << r.out;
  }
}

// --- imposed suction is s >= 0: solve and family refuse a negative one before solving (only
// references goes down to -10) ---

const std::string kImposedSuctionRange = "is outside the allowed range [0, 1e5]";

INSTANTIATE_TEST_SUITE_P(
    NegativeSuction, CliBadInput,
    testing::Values(
        BadInput{"solve_single",
                 {"solve", "--ratio", "1", "--theta", "10", "--suction", "-2", "--gap", "0.01"},
                 "bridgegen: error: --suction = -2 " + kImposedSuctionRange},
        BadInput{
            "solve_just_below_zero",
            {"solve", "--ratio", "1", "--theta", "10", "--suction", "-1e-300", "--gap", "0.01"},
            "--suction = -1e-300 " + kImposedSuctionRange},
        BadInput{"solve_batch_row",
                 {"solve", "--input", "negative_suction.csv"},
                 "--input: negative_suction.csv:3: suction = -5 " + kImposedSuctionRange},
        BadInput{"family",
                 {"family", "--ratio", "1", "--theta", "10", "--suction", "-10", "--samples", "3"},
                 "bridgegen: error: --suction = -10 " + kImposedSuctionRange},
        BadInput{"family_below_references_range",
                 {"family", "--ratio", "1", "--theta", "10", "--suction", "-11"},
                 "--suction = -11 " + kImposedSuctionRange},
        BadInput{"references_below_its_range",
                 {"references", "--suction", "-10.5"},
                 "--suction = -10.5 is outside the allowed range [-10, 1e5]"}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

// Zero is the catenoid family, in range; references keeps its negative suctions.
TEST(CliSuction, ZeroSolvesAndReferencesTakesNegativeSuction) {
  const Outcome zero =
      run({"solve", "--ratio", "1", "--theta", "10", "--suction", "0", "--gap", "0.01"});
  EXPECT_EQ(zero.exit_code, 0) << zero.err;
  EXPECT_NE(zero.out.find("\"status\": \"ok\""), std::string::npos) << zero.out;
  const Outcome references =
      run({"references", "--ratio", "1", "--theta", "0", "--suction", "-0.5", "--points", "3"});
  EXPECT_EQ(references.exit_code, 0) << references.err;
  EXPECT_EQ(std::count(references.out.begin(), references.out.end(), '\n'), 4) << references.out;
}

// --- output paths are checked before any work: an empty path, a directory, a missing or
// unwritable directory part are bad usage (exit 2), not a failure at the end of the run ---

INSTANTIATE_TEST_SUITE_P(
    OutputPaths, CliBadInput,
    testing::Values(
        BadInput{"table_directory", table_to("out_dir"),
                 "bridgegen: error: --output: 'out_dir' is a directory, not a file"},
        BadInput{"table_missing_directory", table_to("no_such_dir/t.h5"),
                 "bridgegen: error: --output: cannot write 'no_such_dir/t.h5': directory "
                 "'no_such_dir': No such file or directory"},
        BadInput{"table_directory_part_is_a_file", table_to("pts.csv/t.h5"),
                 "--output: cannot write 'pts.csv/t.h5': 'pts.csv' is not a directory"},
        BadInput{"table_empty", table_to(""), "--output: an empty path is not a file name"},
        BadInput{"solve_directory", solve_point({"--output", "out_dir"}),
                 "--output: 'out_dir' is a directory, not a file"},
        BadInput{"solve_empty", solve_point({"--output", ""}),
                 "bridgegen: error: --output: an empty path is not a file name"},
        BadInput{"solve_batch_missing_directory",
                 {"solve", "--input", "pts.csv", "--output", "no_such_dir/out.csv"},
                 "--output: cannot write 'no_such_dir/out.csv'"},
        BadInput{"family_empty", family({"--output", ""}),
                 "--output: an empty path is not a file name"},
        BadInput{"query_directory",
                 {"query", "--table", "none.h5", "--input", "pts.csv", "--output", "out_dir"},
                 "--output: 'out_dir' is a directory, not a file"},
        BadInput{"references_missing_directory",
                 {"references", "--output", "no_such_dir/refs.csv"},
                 "--output: cannot write 'no_such_dir/refs.csv'"},
        BadInput{"table_bench_csv_directory",
                 {"table-bench", "--csv", "out_dir"},
                 "--csv: 'out_dir' is a directory, not a file"},
        BadInput{"export_yade_into_a_file",
                 {"export-yade", "--theta", "10", "--output", "pts.csv"},
                 "--output: cannot write into 'pts.csv': 'pts.csv' is not a directory"},
        BadInput{"export_yade_below_a_file",
                 {"export-yade", "--theta", "10", "--output", "pts.csv/yade"},
                 "--output: cannot write into 'pts.csv/yade': 'pts.csv' is not a directory"},
        BadInput{"export_yade_empty",
                 {"export-yade", "--theta", "10", "--output", ""},
                 "--output: an empty path is not a directory name"}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

// A refused table path leaves nothing behind (no lock file beside it).
TEST(CliOutput, RefusedTablePathLeavesNoLockFile) {
  fs::remove(scratch() / "out_dir.lock");
  const Outcome r = run(table_to("out_dir"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_FALSE(fs::exists(scratch() / "out_dir.lock"));
}

// --- CLI11's own parse errors carry bridgegen's prefix, as every other error does ---

INSTANTIATE_TEST_SUITE_P(
    ParseErrors, CliBadInput,
    testing::Values(
        // CLI11's own messages, after the prefix.
        BadInput{"unknown_option", solve_point({"--bogus"}),
                 "bridgegen: error: The following argument was not expected: --bogus\n"},
        BadInput{"missing_required",
                 {"family", "--ratio", "2", "--suction", "1"},
                 "bridgegen: error: --theta is required\n"},
        BadInput{"bad_number",
                 {"family", "--ratio", "x", "--theta", "10", "--suction", "1"},
                 "bridgegen: error: --ratio: 'x' is not a decimal number\n"},
        BadInput{"bad_integer", small_table({"--threads", "1.5"}),
                 "bridgegen: error: --threads: '1.5' is not a decimal integer\n"},
        // An integer beyond int names the option's range, not only "Could not convert".
        BadInput{"integer_overflow_names_the_range",
                 small_table({"--ratio-nodes", "99999999999999999999"}),
                 "bridgegen: error: --ratio-nodes: '99999999999999999999' is outside the allowed "
                 "range [4, 4096]\n"},
        BadInput{"integer_beyond_int_names_the_range", family({"--samples", "-2147483649"}),
                 "--samples: '-2147483649' is outside the allowed range [2, 1e6]\n"},
        BadInput{"integer_overflow_of_threads", solve_point({"--threads", "+0099999999999"}),
                 "--threads: '+0099999999999' is outside the allowed range [0, 1024]\n"},
        BadInput{"not_a_choice", solve_point({"--format", "xml"}),
                 "bridgegen: error: --format: xml not in {json,csv}\n"},
        BadInput{"option_twice", solve_point({"--ratio", "3"}),
                 "bridgegen: error: --ratio: At Most 1 required but received 2\n"},
        BadInput{"no_subcommand",
                 {},
                 "bridgegen: error: a subcommand is required (one of: solve, family, table, "
                 "query, info, references, bench, table-bench, export-yade)\n"},
        // A mistyped subcommand is named, with the valid ones.
        BadInput{"unknown_subcommand",
                 {"slove", "--ratio", "1"},
                 "bridgegen: error: unknown subcommand 'slove' (one of: solve, family, table, "
                 "query, info, references, bench, table-bench, export-yade)\n"},
        BadInput{"unknown_subcommand_after_a_flag",
                 {"--help-me", "slove"},
                 "bridgegen: error: unknown subcommand 'slove' (one of: solve,"},
        BadInput{"missing_positional", {"info"}, "bridgegen: error: table is required\n"}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

// The message starts with the prefix: no bare CLI11 line comes before it.
TEST(CliParse, ErrorStartsWithThePrefix) {
  const Outcome r = run({"solve", "--bogus"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind("bridgegen: error: ", 0), 0u) << r.err;
}

// Help and version are not errors: printed on stdout, exit 0, no prefix.
TEST(CliParse, HelpAndVersionExitZero) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"--help"}, {"--version"}, {"family", "--help"}, {"-h"}}) {
    const Outcome r = run(args);
    EXPECT_EQ(r.exit_code, 0) << describe(args) << "\n" << r.err;
    EXPECT_EQ(r.err, "") << describe(args);
    EXPECT_FALSE(r.out.empty()) << describe(args);
    EXPECT_EQ(r.out.find("bridgegen: error"), std::string::npos) << describe(args) << "\n" << r.out;
  }
  EXPECT_EQ(run({"--version"}).out.rfind("bridgegen ", 0), 0u);
  EXPECT_NE(run({"family", "--help"}).out.find("--abs-tol"), std::string::npos);
}

// --- the bridge parameters are one option each, with one help text, in every subcommand ---

TEST(CliHelp, BridgeParametersHaveOneHelpText) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> texts = {
      {"radius ratio r = R2/R1 (R1 the smaller radius), [1, 1000]",
       {"solve", "family", "query", "references"}},
      {"contact angle [degrees], [0, 80]",
       {"solve", "family", "query", "references", "table", "table-bench"}},
      {"suction s = u_c R1/gamma, [0, 1e5]", {"solve", "family", "query"}},
      {"suction s = u_c R1/gamma, [-10, 1e5]; a comma-separated list", {"references"}},
      {"gap d = D/R1, >= -0.1 (negative: overlap)", {"solve", "query"}},
  };
  for (const auto& [text, commands] : texts) {
    for (const std::string& command : commands) {
      const Outcome r = run({command, "--help"});
      ASSERT_EQ(r.exit_code, 0) << command << "\n" << r.err;
      EXPECT_NE(r.out.find(text), std::string::npos) << command << " --help:\n" << r.out;
    }
  }
}

// --- a directory given as a table says so (not "no such file"); exit 1 as for a
// missing file ---

TEST(CliTables, ADirectoryIsNotATable) {
  fs::create_directories(scratch() / "a_dir.h5");
  const std::string expected =
      "bridgegen: failure: cannot read bridge table file 'a_dir.h5': is a directory, not a "
      "table file";
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"info", "a_dir.h5"},
        {"query", "--table", "a_dir.h5", "--ratio", "2", "--theta", "10", "--suction", "1", "--gap",
         "0.1"}}) {
    const Outcome r = run(args);
    EXPECT_EQ(r.exit_code, 1) << describe(args) << "\n" << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << describe(args) << "\n" << r.err;
  }
}

// --- integers are decimal: CLI11 alone reads 010 as the octal 8 ---

TEST(CliNumbers, LeadingZerosAreDecimal) {
  const Outcome r = run({"references", "--suction", "1", "--points", "010"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 11) << r.out;  // header + 10 gaps
}

// --- single-mode --output is honoured, not ignored ---

TEST(CliSolve, SingleSolveWritesOutput) {
  fs::remove(scratch() / "single.json");
  const Outcome r = run(solve_point({"--output", "single.json"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_NE(read_file(scratch() / "single.json").find("\"status\": \"ok\""), std::string::npos);
}

// --- references never writes inf: an approximation without a finite value is an empty cell ---

TEST(CliReferences, NoInfiniteCells) {
  // Willett's numeric fit overflows here (r = 1000, θ = 80°, s = 1e4, V/R³ ~ 1e-9).
  const Outcome r = run(
      {"references", "--ratio", "1000", "--theta", "80", "--suction", "10000", "--points", "12"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 13) << r.out;
  EXPECT_EQ(r.out.find("inf"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("nan"), std::string::npos) << r.out;
}

// --- query: the status names of solve, and exit codes from the status itself ---

class CliQuery : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    const Outcome r = run({"table", "-o", "query.h5", "--theta", "10", "--ratio-nodes", "4",
                           "--suction-nodes", "4", "--gap-nodes", "4", "--ratio-max", "2",
                           "--suction-min", "1", "--suction-max", "10", "--threads", "1"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static Outcome query(const std::string& ratio, const std::string& gap) {
    return run({"query", "--table", "query.h5", "--ratio", ratio, "--theta", "10", "--suction", "5",
                "--gap", gap});
  }
};

// A point outside the table is a bad input (exit 2), named with solve's status names.
TEST_F(CliQuery, OutOfRangeExitsWithTwo) {
  const Outcome r = query("20", "0.01");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.out.find("\"status\": \"out_of_range\""), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("ratio in [1, 2]"), std::string::npos) << r.err;
}

TEST_F(CliQuery, GapBelowRangeExitsWithTwo) {
  const Outcome r = query("1.5", "-0.09");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.out.find("\"status\": \"gap_below_range\""), std::string::npos) << r.out;
}

TEST_F(CliQuery, NoBridgeIsSolvesName) {
  const Outcome r = query("1.5", "5");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"status\": \"no_bridge\""), std::string::npos) << r.out;
}

TEST_F(CliQuery, BatchRowsCarryTheStatusNames) {
  std::ofstream(scratch() / "query_points.csv")
      << "ratio,theta,suction,gap\n1.5,10,5,0.01\n1.5,10,5,5\n20,10,5,0.01\n1.5,10,5,-0.09\n";
  const Outcome r = run({"query", "--table", "query.h5", "--input", "query_points.csv"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* status : {",ok,", ",no_bridge,", ",out_of_range,", ",gap_below_range,"}) {
    EXPECT_NE(r.out.find(status), std::string::npos) << status << "\n" << r.out;
  }
}

// A batch row whose angle the table lacks names the file and line, as the other batch errors
// do, before any row is written (also on standard output).
TEST_F(CliQuery, BatchRowWithAMissingAngleNamesItsLine) {
  std::ofstream(scratch() / "query_angles.csv")
      << "ratio,theta,suction,gap\n1.5,10,5,0.01\n1.5,20,5,0.01\n";
  const Outcome r = run({"query", "--table", "query.h5", "--input", "query_angles.csv"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("bridgegen: error: --input: query_angles.csv:3: column 'theta' = 20: the "
                       "table has no contact angle within 1e-9 rad of it (available: 10 degrees)"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.out, "");
}

// --- table: whatever it accepts to write, it reads back ---

struct TableRange {
  const char* name;
  std::vector<std::string> args;
  bool accepted;
};

void PrintTo(const TableRange& c, std::ostream* os) {
  *os << describe(c.args);
}

class CliTableRoundTrip : public testing::TestWithParam<TableRange> {};

// Either `table` refuses the range (exit 2, naming the option) or `info` reads the file back.
TEST_P(CliTableRoundTrip, RefusedOrReadsBack) {
  const TableRange& c = GetParam();
  const std::string file = std::string("round_trip_") + c.name + ".h5";
  fs::remove(scratch() / file);
  std::vector<std::string> args = {
      "table", "-o",          file, "--theta",   "10", "--ratio-nodes", "4", "--suction-nodes",
      "4",     "--gap-nodes", "4",  "--threads", "1"};
  args.insert(args.end(), c.args.begin(), c.args.end());
  const Outcome made = run(args);
  if (made.exit_code == 0) {
    const Outcome info = run({"info", file});
    EXPECT_EQ(info.exit_code, 0) << describe(args) << " wrote a file info refuses:\n" << info.err;
  } else {
    EXPECT_EQ(made.exit_code, 2) << made.err;
    EXPECT_NE(made.err.find("is too close to"), std::string::npos) << made.err;
  }
  EXPECT_EQ(made.exit_code == 0, c.accepted) << describe(args) << "\n" << made.err;
}

INSTANTIATE_TEST_SUITE_P(
    Narrow, CliTableRoundTrip,
    testing::Values(
        // Ranges whose nodes a file cannot store: refused.
        TableRange{"suction_too_narrow_to_store",
                   {"--ratio-max", "1.1", "--suction-min", "1", "--suction-max", "1.00000001"},
                   false},
        TableRange{
            "ratio_too_narrow_to_store", {"--ratio-max", "1.0000001", "--suction-min", "1"}, false},
        // Narrow but accepted: the minima the errors suggest, and a few just above them.
        TableRange{"ratio_at_minimum", {"--ratio-max", "1.0000031", "--suction-min", "1"}, true},
        TableRange{"suction_at_minimum",
                   {"--ratio-max", "1.1", "--suction-min", "1", "--suction-max", "1.0000031"},
                   true},
        TableRange{"ratio_narrow", {"--ratio-max", "1.00002", "--suction-min", "1"}, true},
        TableRange{"suction_narrow_high",
                   {"--ratio-max", "1.1", "--suction-min", "1000", "--suction-max", "1000.1",
                    "--suction-offset", "0"},
                   true},
        TableRange{"suction_narrow_offset",
                   {"--ratio-max", "1.1", "--suction-min", "0", "--suction-max", "0.0001",
                    "--suction-offset", "0.001"},
                   true}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

}  // namespace
