// Axes, field masks and the generator-facing BridgeTable API.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tables/axis.hpp"
#include "tables/bridge_table.hpp"
#include "tables/field_mask.hpp"
#include "tables/table_set.hpp"
#include "test_util.hpp"

namespace tables {
namespace {

using testing::HasSubstr;
using testing::ThrowsMessage;

TEST(Axis, EndNodesExactAndUniformInMappedCoordinate) {
  const Axis axis = Axis::log(0.0, 1000.0, 31, 0.5);
  EXPECT_EQ(axis.value(0), 0.0);  // the catenoid node must be exactly s = 0
  EXPECT_EQ(axis.value(30), 1000.0);
  const double h = axis.spacing();
  for (int i = 1; i < axis.size(); ++i) {
    EXPECT_NEAR(axis.mapped(axis.value(i)) - axis.mapped(axis.value(i - 1)), h, 1e-12);
  }
  EXPECT_DOUBLE_EQ(axis.inv_spacing() * h, 1.0);
}

TEST(Axis, RejectsUnusableDefinitions) {
  EXPECT_THROW(Axis::linear(1.0, 2.0, 3), std::invalid_argument);  // cubic needs 4 nodes
  EXPECT_THROW(Axis::linear(2.0, 1.0, 8), std::invalid_argument);
  EXPECT_THROW(Axis::linear(1.0, std::numeric_limits<double>::infinity(), 8),
               std::invalid_argument);
  EXPECT_THROW(Axis::log(0.0, 10.0, 8, 0.0), std::invalid_argument);  // ln(0)
}

TEST(Axis, FromNodesChecksOrderAndUniformity) {
  const Axis axis = Axis::log(0.0, 100.0, 9, 0.5);
  EXPECT_EQ(Axis::from_nodes("s", AxisMapping::kLog, 0.5, axis.values()), axis);
  std::vector<double> swapped = axis.values();
  std::swap(swapped[3], swapped[4]);
  EXPECT_THAT([&] { Axis::from_nodes("suction", AxisMapping::kLog, 0.5, swapped); },
              ThrowsMessage<std::runtime_error>(HasSubstr("not strictly increasing: node 4")));
  std::vector<double> bent = axis.values();
  bent[4] *= 1.01;
  EXPECT_THROW(Axis::from_nodes("suction", AxisMapping::kLog, 0.5, bent), std::runtime_error);
  // Uniform in s but declared log: not where the mapping puts them.
  EXPECT_THROW(
      Axis::from_nodes("suction", AxisMapping::kLog, 0.5, Axis::linear(0.0, 100.0, 9).values()),
      std::runtime_error);
}

TEST(FieldMask, ParsesNamesAndRoundTrips) {
  const FieldMask mask = FieldMask::parse("force, volume,mu_gamma_axial");
  EXPECT_EQ(mask, (FieldMask{Field::kForce, Field::kVolume, Field::kMuGammaAxial}));
  EXPECT_EQ(mask.count(), 3);
  EXPECT_EQ(FieldMask::parse(mask.names()), mask);
  EXPECT_EQ(FieldMask::parse("all"), FieldMask::all());
  EXPECT_EQ(FieldMask::all().count(), 15);
  EXPECT_TRUE(FieldMask::all().contains(mask));
  EXPECT_FALSE(mask.contains(FieldMask::all()));
  EXPECT_THROW(FieldMask::parse("force,volumes"), std::invalid_argument);
  for (std::size_t i = 0; i < kQuantityCount; ++i) {
    EXPECT_EQ(field_from_name(kQuantities[i].name), field_at(i));
  }
}

TEST(BridgeTable, GapAtSpansRuptureToGapMin) {
  BridgeTable table(test::small_grid());
  EXPECT_THROW(table.gap_at(1, 2, 3), std::logic_error);  // rupture not set yet
  table.set_rupture_gap(1, 2, 0.3);
  EXPECT_EQ(table.gap_at(1, 2, 0), 0.3);
  EXPECT_EQ(table.gap_at(1, 2, table.w_size() - 1), -0.05);
  for (int k = 1; k < table.w_size(); ++k) {
    EXPECT_LT(table.gap_at(1, 2, k), table.gap_at(1, 2, k - 1));
    const double w = table.w_axis().value(k);
    EXPECT_NEAR(std::sqrt((0.3 - table.gap_at(1, 2, k)) / 0.35), w, 1e-15);
  }
}

TEST(BridgeTable, GeneratorFillsNodesAndStatus) {
  BridgeTable table(test::small_grid());
  EXPECT_EQ(table.failed_node_count(), table.node_count());                 // all kNotComputed
  EXPECT_THROW(table.set_rupture_gap(0, 0, -0.06), std::invalid_argument);  // below gap_min
  EXPECT_THROW(table.set_rupture_gap(0, 0, std::nan("")), std::invalid_argument);
  EXPECT_THROW(table.set_node(0, 0, 0, BridgeQuantities{}), std::logic_error);
  EXPECT_THROW(table.set_rupture_gap(8, 0, 0.3), std::out_of_range);
  EXPECT_THROW(table.node_quantities(0, 0, 8), std::out_of_range);
  table.set_rupture_gap(0, 0, 0.25);
  BridgeQuantities q;
  q.force = 3.0;
  table.set_node(0, 0, 4, q);
  EXPECT_EQ(table.node_quantities(0, 0, 4).force, 3.0);
  EXPECT_EQ(table.node_quantities(0, 0, 4).rupture_gap, 0.25);  // copied from the column
  EXPECT_EQ(table.node_status(0, 0, 4), NodeStatus::kOk);
  EXPECT_EQ(table.failed_node_count(), table.node_count() - 1);
  table.set_column_failed(0, 0);
  EXPECT_TRUE(std::isnan(table.rupture_gap(0, 0)));
  EXPECT_EQ(table.node_status(0, 0, 4), NodeStatus::kSolverFailure);
  EXPECT_NO_THROW(table.validate());
}

TEST(BridgeTable, ValidateNamesTheBadNode) {
  BridgeTable table = synthetic::make_table(test::small_grid());
  EXPECT_NO_THROW(table.validate());
  table.node_quantities(2, 3, 4).volume = std::numeric_limits<double>::infinity();
  EXPECT_THAT(
      [&] { table.validate(); },
      ThrowsMessage<std::runtime_error>(HasSubstr("'volume' at node (i_r = 2, i_s = 3, i_w = 4)")));
  table.set_node_status(2, 3, 4, NodeStatus::kSolverFailure);  // a failed node may hold anything
  EXPECT_NO_THROW(table.validate());
  table.node_quantities(1, 1, 1).rupture_gap += 1e-9;
  EXPECT_THROW(table.validate(), std::runtime_error);
}

TEST(BridgeTable, RejectsBadGrids) {
  TableGrid grid = test::small_grid();
  grid.ratio = Axis::linear(0.5, 2.0, 8);  // r = R2/R1 >= 1 by convention
  EXPECT_THROW(BridgeTable{grid}, std::invalid_argument);
  grid = test::small_grid();
  grid.w = Axis::linear(0.0, 2.0, 8);
  EXPECT_THROW(BridgeTable{grid}, std::invalid_argument);
  grid = test::small_grid();
  grid.theta = -0.1;
  EXPECT_THROW(BridgeTable{grid}, std::invalid_argument);
}

TEST(TableSet, KeepsDistinctAnglesSorted) {
  TableSet set;
  set.add(BridgeTable(test::small_grid(4, 4, 4, 0.5)));
  set.add(BridgeTable(test::small_grid(4, 4, 4, 0.1)));
  EXPECT_THROW(set.add(BridgeTable(test::small_grid(4, 4, 4, 0.1))), std::invalid_argument);
  ASSERT_EQ(set.size(), 2u);
  EXPECT_EQ(set.tables()[0].theta(), 0.1);
  EXPECT_EQ(&set.at(0.5), &set.tables()[1]);
  EXPECT_EQ(set.find(0.3), nullptr);
  EXPECT_THAT([&] { set.at(0.3); }, ThrowsMessage<std::runtime_error>(HasSubstr("available")));
}

}  // namespace
}  // namespace tables
