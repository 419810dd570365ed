// The ranges of pair style pendular's arguments are dem's constants (dem/capillary.hpp,
// dem/model.hpp): lmp_pendular runs two spheres with a value at a limit (a clean run) and just
// beyond it (a LAMMPS error quoting the range). No LAMMPS headers here: the project's fmt.

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <ostream>
#include <string>
#include <vector>

#include "dem/capillary.hpp"
#include "dem/model.hpp"
#include "run_binary.hpp"

namespace {

namespace fs = std::filesystem;

using ::testing::HasSubstr;
using ::testing::Not;

const fs::path& scratch() {
  static const test_support::ScratchDir dir("pair_arguments_scratch");
  return dir.path();
}

// Two spheres (R1 = 1 mm, R2 = 1.2 mm) in contact, one step of pair style pendular with
// `arguments` after the table file; LAMMPS's output goes to scratch()/NAME.out.
test_support::Outcome run_pair_style(const std::string& name, const std::string& arguments) {
  const fs::path input = scratch() / (name + ".in");
  std::ofstream(input) << "units si\natom_style sphere\natom_modify map array\nboundary f f f\n"
                          "comm_modify vel yes\n"
                          "region box block -0.004 0.006 -0.004 0.004 -0.004 0.004\n"
                          "create_box 1 box\ncreate_atoms 1 single 0 0 0\n"
                          "create_atoms 1 single 0.0022 0 0\n"
                          "set atom 1 diameter 2e-3 density 2500\n"
                          "set atom 2 diameter 2.4e-3 density 2500\n"
                       << "pair_style pendular " << PENDULAR_LAMMPS_TEST_TABLE << " " << arguments
                       << "\npair_coeff * *\ntimestep 1e-7\nrun 1\n";
  return test_support::run_binary(LMP_PENDULAR_EXE, {"-in", input.string(), "-log", "none"},
                                  scratch(), (scratch() / (name + ".out")).string());
}

std::string output_of(const std::string& name) {
  return test_support::read_file(scratch() / (name + ".out"));
}

// One argument at a limit of its range or just beyond it, the others valid.
struct Limit {
  std::string name;
  std::string arguments;  // after the table file
  std::string refusal;    // "" for a clean run, else what the LAMMPS error must contain
};

void PrintTo(const Limit& c, std::ostream* os) {
  *os << c.name << ": pair_style pendular TABLE " << c.arguments;
}

class PairArguments : public testing::TestWithParam<Limit> {};

TEST_P(PairArguments, TheRangeIsDemsConstant) {
  const Limit& c = GetParam();
  const auto r = run_pair_style(c.name, c.arguments);
  const std::string output = output_of(c.name);
  if (c.refusal.empty()) {
    EXPECT_EQ(r.exit_code, 0) << output;
    EXPECT_THAT(output, Not(HasSubstr("ERROR")));
  } else {
    EXPECT_EQ(r.exit_code, 1) << output;
    EXPECT_THAT(output, HasSubstr("ERROR"));
    EXPECT_THAT(output, HasSubstr(c.refusal));
  }
}

std::string number(double value) {
  return fmt::format("{:.17g}", value);
}

double above(double value) {
  return std::nextafter(value, std::numeric_limits<double>::infinity());
}

double below(double value) {
  return std::nextafter(value, -std::numeric_limits<double>::infinity());
}

// The arguments with surface tension `gamma` (N/m), k_n/D̄ `kn` (Pa) and stiffness ratio `ratio`;
// the suction keeps s = u_c R1/γ within the test table's [50, 400] (R1 = 1 mm, R2 = 1.2 mm).
std::string arguments(double gamma, double kn, double ratio) {
  return fmt::format(
      "theta 10 suction {} surface_tension {} kn_per_diameter {} stiffness_ratio {} friction "
      "0.5",
      number(100.0 * gamma / 1e-3), number(gamma), number(kn), number(ratio));
}

std::vector<Limit> limits() {
  constexpr double kGamma = dem::Capillarity::kMaxSurfaceTension;
  constexpr double kKnMin = dem::ContactLaw::kMinNormalStiffnessPerDiameter;
  constexpr double kKnMax = dem::ContactLaw::kMaxNormalStiffnessPerDiameter;
  constexpr double kRatio = dem::ContactLaw::kMaxStiffnessRatio;
  const std::string kn_range = fmt::format("is not a number in [{:g}, {:g}] (Pa)", kKnMin, kKnMax);
  return {
      {"surface_tension_max", arguments(kGamma, 1e7, 0.5), ""},
      {"surface_tension_above_max", arguments(above(kGamma), 1e7, 0.5),
       fmt::format("surface_tension = '{}' is not a number in (0, {:g}] (N/m)",
                   number(above(kGamma)), kGamma)},
      {"kn_per_diameter_min", arguments(0.073, kKnMin, 0.5), ""},
      {"kn_per_diameter_below_min", arguments(0.073, below(kKnMin), 0.5),
       fmt::format("kn_per_diameter = '{}' {}", number(below(kKnMin)), kn_range)},
      {"kn_per_diameter_max", arguments(0.073, kKnMax, 0.5), ""},
      {"kn_per_diameter_above_max", arguments(0.073, above(kKnMax), 0.5),
       fmt::format("kn_per_diameter = '{}' {}", number(above(kKnMax)), kn_range)},
      {"stiffness_ratio_max", arguments(0.073, 1e7, kRatio), ""},
      {"stiffness_ratio_above_max", arguments(0.073, 1e7, above(kRatio)),
       fmt::format("stiffness_ratio = '{}' is not a number in [0, {:g}]", number(above(kRatio)),
                   kRatio)},
  };
}

INSTANTIATE_TEST_SUITE_P(Limits, PairArguments, testing::ValuesIn(limits()),
                         [](const testing::TestParamInfo<Limit>& param_info) {
                           return param_info.param.name;
                         });

}  // namespace
