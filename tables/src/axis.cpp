#include "tables/axis.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace tables {

std::string_view to_string(AxisMapping mapping) {
  switch (mapping) {
    case AxisMapping::kLinear:
      return "linear";
    case AxisMapping::kLog:
      return "log";
  }
  return "?";
}

std::optional<AxisMapping> axis_mapping_from_string(std::string_view text) {
  if (text == "linear") return AxisMapping::kLinear;
  if (text == "log") return AxisMapping::kLog;
  return std::nullopt;
}

Axis::Axis(AxisMapping mapping, double min, double max, int size, double offset)
    : mapping_(mapping), offset_(mapping == AxisMapping::kLog ? offset : 0.0) {
  if (size < 4) {
    throw std::invalid_argument(
        fmt::format("axis needs at least 4 nodes (cubic stencil), got {}", size));
  }
  if (!std::isfinite(min) || !std::isfinite(max) || !(min < max)) {
    throw std::invalid_argument(
        fmt::format("axis bounds must be finite with min < max, got [{}, {}]", min, max));
  }
  if (mapping == AxisMapping::kLog && !(std::isfinite(offset) && min + offset > 0)) {
    throw std::invalid_argument(
        fmt::format("log axis needs min + offset > 0, got min {}, offset {}", min, offset));
  }
  nodes_.resize(static_cast<std::size_t>(size));
  const double x0 = mapped(min);
  const double h = (mapped(max) - x0) / (size - 1);
  for (int i = 0; i < size; ++i) nodes_[static_cast<std::size_t>(i)] = unmapped(x0 + i * h);
  // Exact end nodes: s = 0 must be the catenoid node, not 1e-17.
  nodes_.front() = min;
  nodes_.back() = max;
  for (int i = 1; i < size; ++i) {
    if (!(nodes_[static_cast<std::size_t>(i)] > nodes_[static_cast<std::size_t>(i - 1)])) {
      throw std::invalid_argument(fmt::format("axis spacing underflows: {}", describe()));
    }
  }
}

Axis Axis::from_nodes(std::string_view name, AxisMapping mapping, double offset,
                      std::vector<double> nodes) {
  if (nodes.size() < 4) {
    throw std::runtime_error(
        fmt::format("axis '{}' has {} nodes, at least 4 are needed", name, nodes.size()));
  }
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (!std::isfinite(nodes[i])) {
      throw std::runtime_error(fmt::format("axis '{}' node {} is not finite", name, i));
    }
    if (i > 0 && !(nodes[i] > nodes[i - 1])) {
      throw std::runtime_error(
          fmt::format("axis '{}' is not strictly increasing: node {} = {} <= node {} = {}", name, i,
                      nodes[i], i - 1, nodes[i - 1]));
    }
  }
  if (mapping == AxisMapping::kLog && !(std::isfinite(offset) && nodes.front() + offset > 0)) {
    throw std::runtime_error(fmt::format(
        "axis '{}' is log-mapped with offset {} but its first node is {} (needs node + offset > 0)",
        name, offset, nodes.front()));
  }
  Axis axis;
  axis.mapping_ = mapping;
  axis.offset_ = mapping == AxisMapping::kLog ? offset : 0.0;
  axis.nodes_ = std::move(nodes);
  // Lookups find cells from the mapped end points alone, so the stored nodes
  // must be where the mapping puts them.
  const double x0 = axis.mapped_min();
  const double h = axis.spacing();
  for (int i = 1; i + 1 < axis.size(); ++i) {
    const double x = axis.mapped(axis.value(i));
    if (std::abs(x - (x0 + i * h)) > 1e-9 * h) {
      throw std::runtime_error(
          fmt::format("axis '{}' is not uniform in its {} mapping: node {} = {}, expected {}", name,
                      to_string(mapping), i, axis.value(i), axis.unmapped(x0 + i * h)));
    }
  }
  return axis;
}

double Axis::mapped(double v) const {
  return mapping_ == AxisMapping::kLog ? std::log(v + offset_) : v;
}

double Axis::unmapped(double x) const {
  return mapping_ == AxisMapping::kLog ? std::exp(x) - offset_ : x;
}

std::string Axis::describe() const {
  const std::string map =
      mapping_ == AxisMapping::kLog ? fmt::format("log(v + {})", offset_) : "linear";
  return fmt::format("{}, {} nodes in [{}, {}]", map, size(), min(), max());
}

}  // namespace tables
