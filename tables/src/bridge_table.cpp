#include "tables/bridge_table.hpp"

#include <fmt/format.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace tables {

std::string_view to_string(NodeStatus status) {
  switch (status) {
    case NodeStatus::kOk:
      return "ok";
    case NodeStatus::kSolverFailure:
      return "solver failure";
    case NodeStatus::kFillingAngleLimit:
      return "filling-angle limit";
    case NodeStatus::kNotComputed:
      return "not computed";
  }
  return "unknown";
}

void TableGrid::validate() const {
  if (!(std::isfinite(theta) && theta >= 0 && theta < std::numbers::pi)) {
    throw std::invalid_argument(fmt::format("theta must be in [0, pi) rad, got {}", theta));
  }
  if (!(ratio.min() >= 1.0)) {
    throw std::invalid_argument(fmt::format(
        "ratio axis must start at r >= 1 (r = R2/R1, R1 the smaller radius), got {}", ratio.min()));
  }
  if (w.mapping() != AxisMapping::kLinear || w.min() != 0.0 || w.max() != 1.0) {
    throw std::invalid_argument(
        fmt::format("w axis must be linear on [0, 1], got {}", w.describe()));
  }
  if (!std::isfinite(gap_min)) throw std::invalid_argument("gap_min must be finite");
  if (!(overlap_factor >= 0.0 && std::isfinite(overlap_factor))) {
    throw std::invalid_argument(
        fmt::format("overlap_factor must be finite and >= 0, got {}", overlap_factor));
  }
}

BridgeTable::BridgeTable(TableGrid grid) : grid_(std::move(grid)) {
  grid_.validate();
  const std::size_t columns =
      static_cast<std::size_t>(grid_.ratio.size()) * static_cast<std::size_t>(grid_.suction.size());
  const std::size_t count = columns * static_cast<std::size_t>(grid_.w.size());
  rupture_surface_.assign(columns, std::numeric_limits<double>::quiet_NaN());
  status_.assign(count, NodeStatus::kNotComputed);
  nodes_.assign(count, BridgeQuantities{});
}

BridgeTable BridgeTable::assemble(TableGrid grid, std::vector<double> rupture_surface,
                                  std::vector<NodeStatus> status,
                                  std::vector<BridgeQuantities> nodes, Attributes attributes) {
  BridgeTable table(std::move(grid));
  if (rupture_surface.size() != table.rupture_surface_.size() ||
      status.size() != table.status_.size() || nodes.size() != table.nodes_.size()) {
    throw std::runtime_error(fmt::format(
        "array sizes (rupture {}, status {}, nodes {}) do not match the grid ({}, {}, {})",
        rupture_surface.size(), status.size(), nodes.size(), table.rupture_surface_.size(),
        table.status_.size(), table.nodes_.size()));
  }
  table.rupture_surface_ = std::move(rupture_surface);
  table.status_ = std::move(status);
  table.nodes_ = std::move(nodes);
  table.attributes_ = std::move(attributes);
  table.validate();
  return table;
}

std::size_t BridgeTable::column_index_(int i_r, int i_s) const {
  if (i_r < 0 || i_r >= ratio_size() || i_s < 0 || i_s >= suction_size()) {
    throw std::out_of_range(fmt::format("column (i_r = {}, i_s = {}) outside {} x {}", i_r, i_s,
                                        ratio_size(), suction_size()));
  }
  return static_cast<std::size_t>(i_r) * static_cast<std::size_t>(suction_size()) +
         static_cast<std::size_t>(i_s);
}

std::size_t BridgeTable::node_index(int i_r, int i_s, int i_w) const {
  const std::size_t column = column_index_(i_r, i_s);
  if (i_w < 0 || i_w >= w_size()) {
    throw std::out_of_range(fmt::format("gap node i_w = {} outside [0, {})", i_w, w_size()));
  }
  return column * static_cast<std::size_t>(w_size()) + static_cast<std::size_t>(i_w);
}

void BridgeTable::set_rupture_gap(int i_r, int i_s, double rupture_gap) {
  const std::size_t column = column_index_(i_r, i_s);
  if (!(std::isfinite(rupture_gap) && rupture_gap > grid_.gap_min)) {
    throw std::invalid_argument(fmt::format(
        "rupture gap at (i_r = {}, i_s = {}) is {}; it must be finite and > gap_min = {}", i_r, i_s,
        rupture_gap, grid_.gap_min));
  }
  rupture_surface_[column] = rupture_gap;
  const std::size_t n_w = static_cast<std::size_t>(w_size());
  for (std::size_t k = 0; k < n_w; ++k) nodes_[column * n_w + k].rupture_gap = rupture_gap;
}

void BridgeTable::set_column_failed(int i_r, int i_s, NodeStatus status) {
  if (status == NodeStatus::kOk) throw std::invalid_argument("set_column_failed with status ok");
  const std::size_t column = column_index_(i_r, i_s);
  rupture_surface_[column] = std::numeric_limits<double>::quiet_NaN();
  const std::size_t n_w = static_cast<std::size_t>(w_size());
  for (std::size_t k = 0; k < n_w; ++k) status_[column * n_w + k] = status;
}

double BridgeTable::rupture_gap(int i_r, int i_s) const {
  return rupture_surface_[column_index_(i_r, i_s)];
}

double BridgeTable::gap_at(int i_r, int i_s, int i_w) const {
  const double d_rupt = rupture_gap(i_r, i_s);
  if (std::isnan(d_rupt)) {
    throw std::logic_error(
        fmt::format("gap_at: set_rupture_gap({}, {}) has not been called", i_r, i_s));
  }
  const double w = grid_.w.value(i_w);
  // Written so that w = 0 gives d_rupt (and w = 1 gap_min when k = 0) exactly.
  if (i_w == w_size() - 1 && grid_.overlap_factor == 0.0) return grid_.gap_min;
  return d_rupt - w * w * gap_span(d_rupt, grid_.gap_min, grid_.overlap_factor);
}

void BridgeTable::set_node(int i_r, int i_s, int i_w, const BridgeQuantities& quantities,
                           NodeStatus status) {
  const std::size_t index = node_index(i_r, i_s, i_w);
  const double d_rupt = rupture_surface_[index / static_cast<std::size_t>(w_size())];
  if (status == NodeStatus::kOk && std::isnan(d_rupt)) {
    throw std::logic_error(fmt::format(
        "set_node({}, {}, {}) with status ok before set_rupture_gap of its column", i_r, i_s, i_w));
  }
  nodes_[index] = quantities;
  nodes_[index].rupture_gap = d_rupt;
  status_[index] = status;
}

BridgeQuantities& BridgeTable::node_quantities(int i_r, int i_s, int i_w) {
  return nodes_[node_index(i_r, i_s, i_w)];
}

const BridgeQuantities& BridgeTable::node_quantities(int i_r, int i_s, int i_w) const {
  return nodes_[node_index(i_r, i_s, i_w)];
}

NodeStatus BridgeTable::node_status(int i_r, int i_s, int i_w) const {
  return status_[node_index(i_r, i_s, i_w)];
}

void BridgeTable::set_node_status(int i_r, int i_s, int i_w, NodeStatus status) {
  status_[node_index(i_r, i_s, i_w)] = status;
}

std::size_t BridgeTable::failed_node_count() const {
  std::size_t count = 0;
  for (NodeStatus s : status_) count += s != NodeStatus::kOk;
  return count;
}

std::string BridgeTable::node_label_(std::size_t index) const {
  const std::size_t n_w = static_cast<std::size_t>(w_size());
  const std::size_t n_s = static_cast<std::size_t>(suction_size());
  const int i_w = static_cast<int>(index % n_w);
  const int i_s = static_cast<int>(index / n_w % n_s);
  const int i_r = static_cast<int>(index / n_w / n_s);
  return fmt::format("node (i_r = {}, i_s = {}, i_w = {}) at r = {}, s = {}, w = {}", i_r, i_s, i_w,
                     grid_.ratio.value(i_r), grid_.suction.value(i_s), grid_.w.value(i_w));
}

void BridgeTable::validate() const {
  grid_.validate();
  const std::size_t n_w = static_cast<std::size_t>(w_size());
  for (std::size_t i = 0; i < status_.size(); ++i) {
    const auto code = static_cast<int>(status_[i]);
    if (code < 0 || code >= kNodeStatusCount) {
      throw std::runtime_error(
          fmt::format("status of {} has unknown code {}", node_label_(i), code));
    }
    if (status_[i] != NodeStatus::kOk) continue;
    const double d_rupt = rupture_surface_[i / n_w];
    if (!(std::isfinite(d_rupt) && d_rupt > grid_.gap_min)) {
      throw std::runtime_error(fmt::format(
          "{} is ok but the rupture gap of its column is {} (must be finite and > gap_min = {})",
          node_label_(i), d_rupt, grid_.gap_min));
    }
    for (const QuantityInfo& q : kQuantities) {
      const double v = nodes_[i].*q.member;
      if (!std::isfinite(v)) {
        throw std::runtime_error(fmt::format("quantity '{}' at {} is {} but its status is ok",
                                             q.name, node_label_(i), v));
      }
    }
    if (nodes_[i].rupture_gap != d_rupt) {
      throw std::runtime_error(fmt::format(
          "quantity 'rupture_gap' at {} is {} but the rupture surface of its column is {}",
          node_label_(i), nodes_[i].rupture_gap, d_rupt));
    }
  }
}

namespace {
bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}
}  // namespace

bool BridgeTable::operator==(const BridgeTable& other) const {
  if (!(grid_ == other.grid_) || status_ != other.status_ || attributes_ != other.attributes_ ||
      rupture_surface_.size() != other.rupture_surface_.size() ||
      nodes_.size() != other.nodes_.size()) {
    return false;
  }
  for (std::size_t i = 0; i < rupture_surface_.size(); ++i) {
    if (!same_bits(rupture_surface_[i], other.rupture_surface_[i])) return false;
  }
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    for (const QuantityInfo& q : kQuantities) {
      if (!same_bits(nodes_[i].*q.member, other.nodes_[i].*q.member)) return false;
    }
  }
  return true;
}

}  // namespace tables
