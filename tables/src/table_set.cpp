#include "tables/table_set.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace tables {

void TableSet::add(BridgeTable table) {
  if (find(table.theta(), 1e-12) != nullptr) {
    throw std::invalid_argument(
        fmt::format("a table for theta = {} rad is already in the set", table.theta()));
  }
  const auto pos =
      std::lower_bound(tables_.begin(), tables_.end(), table.theta(),
                       [](const BridgeTable& t, double theta) { return t.theta() < theta; });
  tables_.insert(pos, std::move(table));
}

const BridgeTable* TableSet::find(double theta, double tolerance) const {
  for (const BridgeTable& t : tables_) {
    if (std::abs(t.theta() - theta) <= tolerance) return &t;
  }
  return nullptr;
}

const BridgeTable& TableSet::at(double theta, double tolerance) const {
  if (const BridgeTable* t = find(theta, tolerance)) return *t;
  std::string available;
  for (const BridgeTable& t : tables_) {
    available +=
        fmt::format("{}{} deg", available.empty() ? "" : ", ", t.theta() * 180 / std::numbers::pi);
  }
  throw std::runtime_error(fmt::format("no table for theta = {} deg; available: {}",
                                       theta * 180 / std::numbers::pi,
                                       available.empty() ? "none" : available));
}

}  // namespace tables
