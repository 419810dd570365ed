// The ranges of pair style pendular's arguments are dem's (dem/capillary.hpp, dem/model.hpp):
// lmp_pendular runs two spheres with a value at the limit (a clean run) and just beyond it (a
// LAMMPS error quoting the range). No LAMMPS headers here, so the project's fmt may be used.

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "dem/capillary.hpp"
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

const char* const kLaw = " kn_per_diameter 1e7 stiffness_ratio 0.5 friction 0.5";

TEST(PairArguments, SurfaceTensionIsAllowedUpToTheCapillarityLimit) {
  constexpr double kMax = dem::Capillarity::kMaxSurfaceTension;
  // s = u_c R1/γ within the test table's [50, 400] at γ = kMax: u_c = 100 kMax / R1.
  const std::string suction = fmt::format("{:.17g}", 100.0 * kMax / 1e-3);
  const auto at_max = run_pair_style(
      "gamma_max",
      fmt::format("theta 10 suction {} surface_tension {:.17g}{}", suction, kMax, kLaw));
  const std::string at_max_output = output_of("gamma_max");
  EXPECT_EQ(at_max.exit_code, 0) << at_max_output;
  EXPECT_THAT(at_max_output, Not(HasSubstr("ERROR")));

  const double above = std::nextafter(kMax, std::numeric_limits<double>::infinity());
  const auto beyond = run_pair_style(
      "gamma_above",
      fmt::format("theta 10 suction {} surface_tension {:.17g}{}", suction, above, kLaw));
  EXPECT_EQ(beyond.exit_code, 1);
  EXPECT_THAT(output_of("gamma_above"),
              HasSubstr(fmt::format("surface_tension = '{:.17g}' is not a number in (0, {:g}] "
                                    "(N/m)",
                                    above, kMax)));
}

}  // namespace
