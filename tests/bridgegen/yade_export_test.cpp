// Yade capillary files: units converted to Yade's (R2, degrees, F/(2π γ R2)), the generator's
// grid (rupture distance at zero pressure, geometric pressures, blocks by distance), rows equal
// to independent solves, the file layout Yade's reader parses, and bad options refused.
// The end-to-end check with Yade itself is yade_capillary_check.py.

#include "bridgegen/yade_export.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

namespace bridge {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDegree = kPi / 180.0;

using testing::HasSubstr;
using testing::ThrowsMessage;

YadeExportOptions small_options(double theta_deg) {
  YadeExportOptions options;
  options.theta_deg = theta_deg;
  options.ratios = {1.0, 2.0};
  options.distances = 6;
  options.pressures = 8;
  return options;
}

TEST(YadeRow, ConvertsFromR1ToR2Units) {
  BridgeSolver solver;
  const double r = 2.0;
  const BridgeResult result = solver.solve({r, 10.0 * kDegree, 25.0}, 0.01);
  ASSERT_EQ(result.status, Status::kOk);
  const tables::BridgeQuantities& q = result.quantities;
  const YadeRow row = to_yade_row(q, r, 0.01 / r, 25.0 * r);
  EXPECT_DOUBLE_EQ(row.force * 2.0 * kPi * r, q.force);  // F/(2π γ R2) · 2π R2 / R1
  EXPECT_DOUBLE_EQ(row.volume * r * r * r, q.volume);
  EXPECT_DOUBLE_EQ(row.delta1 * kDegree, q.delta1);
  EXPECT_GT(row.delta1, row.delta2);  // the smaller sphere is the more wetted
  // tr ∫ n⊗n dS = the interface area, in R2² units.
  EXPECT_NEAR(2.0 * row.nn11 + row.nn33, q.area_nw / (r * r), 1e-14);
  EXPECT_GT(row.nn11, 0.0);
  EXPECT_GT(row.nn33, 0.0);
}

// Yade's generator (writesCapFile.m) states the rupture distances it finds at zero pressure,
// θ = 0, with its finite-difference profiles (step 2e-6): D_max/R2 = 0.3995 (r = 1), 0.2772
// (r = 2), 0.1615 (r = 5). The exact fold is within their 1e-3 accuracy.
struct MaxDistanceCase {
  double ratio;
  double generator_value;
};
void PrintTo(const MaxDistanceCase& c, std::ostream* os) {
  *os << "r = " << c.ratio;
}
class YadeMaxDistance : public testing::TestWithParam<MaxDistanceCase> {};

TEST_P(YadeMaxDistance, MatchesTheGeneratorsRuptureAtZeroPressure) {
  BridgeSolver solver;
  YadeExportOptions options = small_options(0.0);
  const YadeGrid grid = yade_grid(GetParam().ratio, options, solver);
  EXPECT_NEAR(grid.rupture_distance / GetParam().generator_value, 1.0, 1e-3);
}
INSTANTIATE_TEST_SUITE_P(Generator, YadeMaxDistance,
                         testing::Values(MaxDistanceCase{1.0, 0.3995}, MaxDistanceCase{2.0, 0.2772},
                                         MaxDistanceCase{5.0, 0.1615}));

TEST(YadeGrid, IsTheGeneratorsGrid) {
  BridgeSolver solver;
  YadeExportOptions options = small_options(30.0);
  const YadeGrid grid = yade_grid(2.0, options, solver);
  ASSERT_EQ(grid.distances.size(), 6u);
  ASSERT_EQ(grid.pressures.size(), 8u);
  EXPECT_EQ(grid.distances.front(), 0.0);
  EXPECT_EQ(grid.distances.back(), grid.rupture_distance);
  for (std::size_t i = 1; i < grid.distances.size(); ++i) {
    EXPECT_NEAR(grid.distances[i] - grid.distances[i - 1], grid.rupture_distance / 5, 1e-15);
  }
  EXPECT_EQ(grid.pressures[0], 0.0);
  EXPECT_EQ(grid.pressures[1], 0.002);
  EXPECT_EQ(grid.pressures.back(), grid.max_pressure);
  const double ratio = grid.pressures[2] / grid.pressures[1];
  for (std::size_t k = 2; k < grid.pressures.size(); ++k) {
    EXPECT_NEAR(grid.pressures[k] / grid.pressures[k - 1], ratio, 1e-12 * ratio);
  }
  // The largest pressure is an integer of the generator's sequence (its guess, ×1.2 rounded
  // down) and wets the contact by at most 0.7° on average.
  EXPECT_EQ(grid.max_pressure, std::floor(grid.max_pressure));
  EXPECT_LE(grid.contact_filling_angle, 0.7);
  EXPECT_GT(grid.contact_filling_angle, 0.0);
}

class YadeExport : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    files_ = new std::vector<YadeFile>(export_yade(small_options(30.0)));
  }
  static void TearDownTestSuite() {
    delete files_;
    files_ = nullptr;
  }
  static const std::vector<YadeFile>& files() { return *files_; }

 private:
  static std::vector<YadeFile>* files_;
};
std::vector<YadeFile>* YadeExport::files_ = nullptr;

TEST_F(YadeExport, BlocksHoldThePressuresWithABridge) {
  ASSERT_EQ(files().size(), 2u);
  BridgeSolver solver;
  for (const YadeFile& file : files()) {
    EXPECT_EQ(file.failed, 0);
    ASSERT_EQ(file.blocks.size(), 6u);
    // At contact every pressure has a bridge; at the rupture distance only zero pressure.
    EXPECT_EQ(file.blocks.front().size(), 8u);
    ASSERT_EQ(file.blocks.back().size(), 1u);
    EXPECT_EQ(file.blocks.back().front().pressure, 0.0);
    for (std::size_t i = 0; i < file.blocks.size(); ++i) {
      const std::vector<YadeRow>& block = file.blocks[i];
      for (std::size_t k = 0; k < block.size(); ++k) {
        EXPECT_EQ(block[k].distance, file.grid.distances[i]);
        EXPECT_EQ(block[k].pressure, file.grid.pressures[k]);  // a prefix of the pressures
      }
      // The first pressure left out has no bridge at this distance.
      if (block.size() < file.grid.pressures.size()) {
        const double p = file.grid.pressures[block.size()];
        const Rupture fold = solver.rupture({file.grid.ratio, 30.0 * kDegree, p / file.grid.ratio});
        EXPECT_LT(fold.gap / file.grid.ratio, file.grid.distances[i]);
      }
    }
  }
}

TEST_F(YadeExport, RowsAreIndependentSolves) {
  BridgeSolver solver;
  const YadeFile& file = files()[1];
  const double r = file.grid.ratio;
  for (const std::size_t i : {std::size_t{0}, std::size_t{2}, std::size_t{4}}) {
    for (const YadeRow& row : file.blocks[i]) {
      const BridgeResult exact =
          solver.solve({r, 30.0 * kDegree, row.pressure / r}, row.distance * r);
      ASSERT_EQ(exact.status, Status::kOk);
      const YadeRow expected = to_yade_row(exact.quantities, r, row.distance, row.pressure);
      EXPECT_NEAR(row.force, expected.force, 1e-10 * expected.force);
      EXPECT_NEAR(row.volume, expected.volume, 1e-9 * expected.volume);
      EXPECT_NEAR(row.delta2, expected.delta2, 1e-9 * expected.delta2);
    }
  }
}

// The layout Yade's Tableau reader parses: r, block count, then per block a row count (the rest
// of its line ignored) and that many rows of 8 numbers; every number reads back exactly.
TEST_F(YadeExport, FileReadsBackAsYadesReaderParsesIt) {
  const YadeFile& file = files()[1];
  std::stringstream text;
  write_yade_file(file, text);
  double ratio = 0;
  int blocks = 0;
  text >> ratio >> blocks;
  EXPECT_EQ(ratio, 2.0);
  ASSERT_EQ(blocks, static_cast<int>(file.blocks.size()));
  for (const std::vector<YadeRow>& block : file.blocks) {
    int rows = 0;
    text >> rows;
    text.ignore(200, '\n');
    ASSERT_EQ(rows, static_cast<int>(block.size()));
    for (const YadeRow& row : block) {
      double v[8];
      for (double& x : v) text >> x;
      EXPECT_EQ(v[0], row.distance);
      EXPECT_EQ(v[1], row.pressure);
      EXPECT_EQ(v[2], row.volume);
      EXPECT_EQ(v[3], row.force);
      EXPECT_EQ(v[4], row.delta1);
      EXPECT_EQ(v[5], row.delta2);
      EXPECT_EQ(v[6], row.nn11);
      EXPECT_EQ(v[7], row.nn33);
    }
  }
  std::string rest;
  text >> rest;
  EXPECT_TRUE(text.eof() && rest.empty());
}

TEST_F(YadeExport, WritesNamedFilesIntoADirectory) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("yade_export_test_" + std::to_string(getpid()));
  const auto paths = write_yade_files(files(), dir, "_theta30");
  ASSERT_EQ(paths.size(), 2u);
  EXPECT_EQ(paths[0].filename(), "M(r=1)_theta30");
  EXPECT_EQ(paths[1].filename(), "M(r=2)_theta30");
  std::ifstream in(paths[1]);
  double ratio = 0;
  in >> ratio;
  EXPECT_EQ(ratio, 2.0);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir),
                          std::filesystem::directory_iterator()),
            2);  // no temporary left behind
  std::filesystem::remove_all(dir);
}

TEST(YadeFileName, IsTheShortestDecimal) {
  EXPECT_EQ(yade_file_name(1.0, ""), "M(r=1)");
  EXPECT_EQ(yade_file_name(1.1, ""), "M(r=1.1)");
  EXPECT_EQ(yade_file_name(1.25, "_x"), "M(r=1.25)_x");
  EXPECT_EQ(yade_file_name(10.0, ""), "M(r=10)");
}

struct BadOption {
  const char* name;
  void (*apply)(YadeExportOptions&);
  const char* message;
};
void PrintTo(const BadOption& b, std::ostream* os) {
  *os << b.name;
}
class YadeExportOptionsTest : public testing::TestWithParam<BadOption> {};

TEST_P(YadeExportOptionsTest, RefusesNamingTheOption) {
  YadeExportOptions options;
  GetParam().apply(options);
  EXPECT_THAT([&] { options.validate(); },
              ThrowsMessage<std::invalid_argument>(HasSubstr(GetParam().message)));
}
INSTANTIATE_TEST_SUITE_P(
    Bad, YadeExportOptionsTest,
    testing::Values(
        BadOption{"ThetaAbove80", [](YadeExportOptions& o) { o.theta_deg = 81; }, "theta = 81"},
        BadOption{"ThetaNaN", [](YadeExportOptions& o) { o.theta_deg = NAN; }, "theta = nan"},
        BadOption{"RatioBelow1",
                  [](YadeExportOptions& o) {
                    o.ratios = {0.5, 1};
                  },
                  "ratios = 0.5"},
        BadOption{"RatiosNotIncreasing",
                  [](YadeExportOptions& o) {
                    o.ratios = {1, 2, 2};
                  },
                  "increase strictly"},
        BadOption{"NoRatio", [](YadeExportOptions& o) { o.ratios = {}; }, "ratios is empty"},
        BadOption{"OneDistance", [](YadeExportOptions& o) { o.distances = 1; }, "distances = 1"},
        BadOption{"TwoPressures", [](YadeExportOptions& o) { o.pressures = 2; }, "pressures = 2"},
        BadOption{"FirstPressureZero", [](YadeExportOptions& o) { o.first_pressure = 0; },
                  "first_pressure = 0"},
        BadOption{"FillingAngle90", [](YadeExportOptions& o) { o.contact_filling_angle = 90; },
                  "contact_filling_angle = 90"},
        BadOption{"SuffixWithSlash", [](YadeExportOptions& o) { o.suffix = "a/b"; }, "'/'"}),
    [](const testing::TestParamInfo<BadOption>& p) { return p.param.name; });

}  // namespace
}  // namespace bridge
