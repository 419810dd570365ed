// Generated tables against the solver they come from: exact at the nodes,
// within a measured error bound between them, rupture exactly at the
// interpolated surface, deterministic, and unchanged by an HDF5 round trip.

#include "bridgegen/table_generator.hpp"

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>
#include <string>
#include <variant>

#include "pendular/threads.hpp"
#include "tables/interpolator.hpp"
#include "tables/table_file.hpp"

namespace bridge {
namespace {

using testing::AllOf;
using testing::HasSubstr;
using testing::ThrowsMessage;

using std::numbers::pi;

// A small table over a realistic DEM range (equal to 2:1 radii, s = 1-100):
// 6 x 8 x 12 nodes, two contact angles; ~1 s to build on one core.
TableOptions small_options() {
  TableOptions options;
  options.theta_deg = {0.0, 30.0};
  options.ratio_max = 2.0;
  options.ratio_nodes = 6;
  options.suction_min = 1.0;
  options.suction_max = 100.0;
  options.suction_offset = 0.0;
  options.suction_nodes = 8;
  options.gap_nodes = 12;
  options.gap_min = -0.02;
  return options;
}

class GeneratedTable : public testing::Test {
 protected:
  static void SetUpTestSuite() { set_ = new tables::TableSet(generate_tables(small_options())); }
  static void TearDownTestSuite() {
    delete set_;
    set_ = nullptr;
  }
  static const tables::TableSet& set() { return *set_; }

 private:
  static tables::TableSet* set_;
};
tables::TableSet* GeneratedTable::set_ = nullptr;

TEST_F(GeneratedTable, EveryNodeSolved) {
  ASSERT_EQ(set().size(), 2u);
  for (const auto& table : set().tables()) EXPECT_EQ(table.failed_node_count(), 0u);
}

// The provenance a reader needs to trust (or redo) a table.
TEST_F(GeneratedTable, RecordsTheSolverThatMadeIt) {
  const auto& attributes = set().tables().front().attributes();
  ASSERT_TRUE(attributes.count("solver_integrator"));
  EXPECT_EQ(std::get<std::string>(attributes.at("solver_integrator")), "dop853");
  EXPECT_EQ(std::get<double>(attributes.at("solver_rel_tol")), SolverOptions{}.rel_tol);
}

// A node of the table is a direct solve at the node's gap.
TEST_F(GeneratedTable, NodesAreDirectSolves) {
  const tables::BridgeTable& table = set().tables().back();
  BridgeSolver solver;
  for (auto [i_r, i_s, i_w] : {std::array{1, 2, 3}, {5, 7, 11}, {0, 0, 6}, {3, 5, 1}}) {
    const BridgeParams params{table.ratio_axis().value(i_r), table.theta(),
                              table.suction_axis().value(i_s)};
    const BridgeResult direct = solver.solve(params, table.gap_at(i_r, i_s, i_w));
    ASSERT_EQ(direct.status, Status::kOk) << direct.reason;
    const tables::BridgeQuantities& node = table.node_quantities(i_r, i_s, i_w);
    for (const auto& info : tables::kQuantities) {
      const double expected = direct.quantities.*info.member;
      EXPECT_NEAR(node.*info.member, expected, 1e-9 * std::abs(expected) + 1e-14) << info.name;
    }
  }
}

// The interpolator reproduces the nodes (to rounding) and, between them, the
// direct solution within the small table's measured accuracy: force error
// measured 8.1e-4 over this grid (h = 0.14 in ln r, 0.66 in ln s, 0.09 in w);
// bound 2e-3 (ln-interpolated force; the values themselves give 2.2e-3).
TEST_F(GeneratedTable, InterpolationMatchesDirectSolvesBetweenNodes) {
  const tables::BridgeTable& table = set().tables().back();
  const tables::Interpolator interpolator(table);
  BridgeSolver solver;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double worst_force = 0.0;
  for (int k = 0; k < 40; ++k) {
    const double r = 1.0 + unit(rng);
    const double s = std::exp(unit(rng) * std::log(100.0));
    const BridgeParams params{r, table.theta(), s};
    const Rupture fold = solver.rupture(params);
    const double gap = -0.01 + unit(rng) * (0.95 * fold.gap + 0.01);
    const BridgeResult direct = solver.solve(params, gap, fold);
    ASSERT_EQ(direct.status, Status::kOk);
    tables::BridgeQuantities q;
    ASSERT_EQ(interpolator.lookup(r, s, gap, q), tables::LookupStatus::kOk);
    worst_force = std::max(worst_force, std::abs(q.force / direct.quantities.force - 1.0));
  }
  RecordProperty("worst_force", std::to_string(worst_force));
  EXPECT_LE(worst_force, 2e-3);
}

// d > d_rupt(r, s) means no bridge, at exactly the interpolated surface.
TEST_F(GeneratedTable, RuptureAtTheInterpolatedSurface) {
  const tables::Interpolator interpolator(set().tables().front());
  const double r = 1.37;
  const double s = 12.5;
  double rupture = 0.0;
  ASSERT_EQ(interpolator.rupture_gap(r, s, rupture), tables::LookupStatus::kOk);
  double force = 0.0;
  EXPECT_EQ(interpolator.force(r, s, rupture, force), tables::LookupStatus::kOk);
  EXPECT_GT(force, 0.0);
  EXPECT_EQ(interpolator.force(r, s, std::nextafter(rupture, 1.0), force),
            tables::LookupStatus::kNoBridge);
  // The interpolated surface is close to the exact fold.
  BridgeSolver solver;
  const Rupture fold = solver.rupture({r, 0.0, s});
  EXPECT_NEAR(rupture, fold.gap, 2e-3 * fold.gap);
}

TEST_F(GeneratedTable, RoundTripThroughHdf5IsExact) {
  const auto path = std::filesystem::temp_directory_path() / "bridgegen_table_test.h5";
  tables::write_table_file(path, set());
  const tables::TableSet back = tables::read_table_file(path);
  std::filesystem::remove(path);
  ASSERT_EQ(back.size(), set().size());
  for (std::size_t i = 0; i < back.size(); ++i) {
    EXPECT_TRUE(back.tables()[i] == set().tables()[i]) << "table " << i;
  }
  EXPECT_EQ(back.provenance.generator, "bridgegen table");
}

// Each node depends only on its inputs: one thread or two give the same bits.
TEST(TableGenerator, DeterministicAcrossThreadCounts) {
  TableOptions options = small_options();
  options.theta_deg = {10.0};
  options.ratio_nodes = 4;
  options.suction_nodes = 4;
  options.gap_nodes = 6;
  options.threads = 1;
  const tables::TableSet one = generate_tables(options);
  options.threads = 2;
  const tables::TableSet two = generate_tables(options);
  EXPECT_TRUE(one.tables().front() == two.tables().front());
}

TEST(TableGenerator, OptionsValidateThemselves) {
  TableOptions options = small_options();
  options.ratio_nodes = 2;
  EXPECT_THROW(options.validate(), std::invalid_argument);
  options = small_options();
  options.theta_deg = {95.0};
  EXPECT_THROW(options.validate(), std::invalid_argument);
  options = small_options();
  options.suction_min = 0.0;
  options.suction_offset = 0.0;
  EXPECT_THROW(options.validate(), std::invalid_argument);
  EXPECT_THROW(TableOptions::preset("huge"), std::invalid_argument);
}

// The message of validate(), or "" when the options are accepted.
std::string validation_error(const TableOptions& options) {
  try {
    options.validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// validate() as a callable, for ThrowsMessage.
auto validating(const TableOptions& options) {
  return [options] { options.validate(); };
}

TEST(TableGenerator, OptionsBeyondTheirRangeAreNamed) {
  TableOptions options = small_options();
  options.threads = 100000;  // OpenMP crashes creating that many
  EXPECT_THAT(validating(options), ThrowsMessage<std::invalid_argument>(HasSubstr(
                                       "threads = 100000 is outside the allowed range [0, 1024]")));
  options = small_options();
  options.suction_offset = 1e300;
  EXPECT_THAT(validating(options), ThrowsMessage<std::invalid_argument>(
                                       HasSubstr("suction_offset = 1e+300 is outside")));
  options = small_options();
  options.suction_min = 100.0;
  options.suction_max = 1.0;
  EXPECT_THAT(validating(options),
              ThrowsMessage<std::invalid_argument>(HasSubstr("suction_max = 1 is outside")));
}

// The thread and node bounds are the shared constants: each is accepted, one beyond refused
// with the range the constant gives.
TEST(TableGenerator, ThreadAndNodeBoundsAreTheSharedConstants) {
  TableOptions options = small_options();
  options.threads = pendular::kMaxThreads;
  EXPECT_EQ(validation_error(options), "");
  options.threads = pendular::kMaxThreads + 1;
  EXPECT_THAT(validating(options), ThrowsMessage<std::invalid_argument>(HasSubstr(fmt::format(
                                       "threads = {} is outside the allowed range [0, {}]",
                                       pendular::kMaxThreads + 1, pendular::kMaxThreads))));
  for (int TableOptions::*axis :
       {&TableOptions::ratio_nodes, &TableOptions::suction_nodes, &TableOptions::gap_nodes}) {
    for (int nodes : {TableOptions::kMinNodes, TableOptions::kMaxNodes}) {
      options = small_options();
      options.*axis = nodes;
      EXPECT_EQ(validation_error(options), "") << nodes;
    }
    for (int nodes : {TableOptions::kMinNodes - 1, TableOptions::kMaxNodes + 1}) {
      options = small_options();
      options.*axis = nodes;
      EXPECT_THAT(validating(options), ThrowsMessage<std::invalid_argument>(HasSubstr(fmt::format(
                                           "{} is outside the allowed range [{}, {}]", nodes,
                                           TableOptions::kMinNodes, TableOptions::kMaxNodes))));
    }
  }
}

// Two angles that the file would give one group name are refused before any solving.
TEST(TableGenerator, RepeatedContactAnglesAreRefused) {
  TableOptions options = small_options();
  options.theta_deg = {10.0, 20.0, 10.0};
  EXPECT_THAT(validating(options),
              ThrowsMessage<std::invalid_argument>(HasSubstr("theta = 10 is given twice")));
  options.theta_deg = {10.0, 10.00001};
  EXPECT_THAT(validating(options),
              ThrowsMessage<std::invalid_argument>(HasSubstr("the same table to 1e-4 degrees")));
  options.theta_deg = {10.0, 10.001};
  EXPECT_NO_THROW(options.validate());
}

// Axes too narrow for their node count are refused by the width rule, naming the option and the
// smallest bound that works, and never by the reader's own check (the second line of defence):
// over random narrow ranges, either the rule refuses or the axes are accepted.
TEST(TableGenerator, NarrowAxesAreRefusedByTheWidthRule) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  long refused = 0, accepted = 0;
  for (int k = 0; k < 3000; ++k) {
    // One narrow axis at a time, from far too narrow (1e-10 wide) to comfortably wide (0.1).
    TableOptions options = small_options();
    const int nodes = 4 + static_cast<int>(unit(rng) * unit(rng) * 4092);
    const double width = std::exp(std::log(1e-10) + unit(rng) * std::log(1e9));
    if (k % 2 == 0) {
      options.ratio_nodes = nodes;
      options.ratio_max = 1.0 + width;
    } else {
      options.suction_nodes = nodes;
      options.suction_offset = unit(rng) < 0.3 ? 0.0 : std::exp(std::log(1e-3) + unit(rng) * 14.0);
      options.suction_min = std::exp(std::log(1e-3) + unit(rng) * std::log(1e7));
      options.suction_max = options.suction_min * (1.0 + width);
      if (options.suction_max > 1e5 || options.suction_offset > 1e5) continue;
    }
    const std::string error = validation_error(options);
    if (error.empty()) {
      ++accepted;
    } else {
      ++refused;
      EXPECT_THAT(error, AllOf(HasSubstr("is too close to"), HasSubstr("the minimum is")));
    }
  }
  EXPECT_GT(refused, 100);
  EXPECT_GT(accepted, 100);
}

// Ranges whose stored nodes would not read back as a uniform log axis are refused up front,
// naming the option, the node count and the smallest bound that works.
TEST(TableGenerator, RangesTooNarrowToStoreAreRefused) {
  TableOptions options = small_options();
  options.theta_deg = {10.0};
  options.ratio_nodes = options.suction_nodes = options.gap_nodes = 4;
  options.ratio_max = 1.1;
  options.suction_min = 1.0;
  options.suction_max = 1.00000001;
  options.suction_offset = 0.01;
  EXPECT_THAT(
      validating(options),
      ThrowsMessage<std::invalid_argument>(HasSubstr(
          "suction_max = 1.00000001 is too close to suction_min = 1 for suction_nodes = 4")));
  options.suction_max = 10.0;
  options.ratio_max = 1.0000001;
  EXPECT_THAT(validating(options),
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("ratio_max = 1.0000001 is too close to 1 for ratio_nodes = 4")));
}

// Narrow but accepted ranges: generate -> write -> read gives the same table.
struct NarrowCase {
  const char* name;
  TableOptions options;
};

void PrintTo(const NarrowCase& c, std::ostream* os) {
  *os << c.name;
}

class NarrowTable : public testing::TestWithParam<NarrowCase> {};

TEST_P(NarrowTable, RoundTripsThroughHdf5) {
  const TableOptions& options = GetParam().options;
  ASSERT_NO_THROW(options.validate());
  const tables::TableSet set = generate_tables(options);
  const auto path = std::filesystem::temp_directory_path() /
                    ("bridgegen_narrow_" + std::to_string(::getpid()) + ".h5");
  tables::write_table_file(path, set);
  tables::TableSet back;
  EXPECT_NO_THROW(back = tables::read_table_file(path));
  std::filesystem::remove(path);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_TRUE(back.tables().front() == set.tables().front());
}

TableOptions narrow(double ratio_max, double suction_min, double suction_max, double offset,
                    int nodes) {
  TableOptions options;
  options.theta_deg = {10.0};
  options.ratio_max = ratio_max;
  options.suction_min = suction_min;
  options.suction_max = suction_max;
  options.suction_offset = offset;
  options.ratio_nodes = options.suction_nodes = nodes;
  options.gap_nodes = 4;
  options.threads = 1;
  return options;
}

// The smallest widths the errors suggest for 4 nodes, and a few more narrow ranges.
INSTANTIATE_TEST_SUITE_P(
    Accepted, NarrowTable,
    testing::Values(NarrowCase{"ratio_at_minimum", narrow(1.0000031, 1.0, 10.0, 0.01, 4)},
                    NarrowCase{"suction_at_minimum", narrow(1.1, 1.0, 1.0000031, 0.01, 4)},
                    NarrowCase{"both_narrow_6_nodes", narrow(1.00005, 1000.0, 1000.1, 0.0, 6)},
                    NarrowCase{"suction_from_zero", narrow(1.1, 0.0, 1e-4, 1e-3, 5)}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

}  // namespace
}  // namespace bridge
