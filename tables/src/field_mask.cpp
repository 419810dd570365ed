#include "tables/field_mask.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace tables {

std::optional<Field> field_from_name(std::string_view name) {
  for (std::size_t i = 0; i < kQuantityCount; ++i) {
    if (kQuantities[i].name == name) return field_at(i);
  }
  return std::nullopt;
}

FieldMask FieldMask::parse(std::string_view list) {
  auto trim = [](std::string_view s) {
    while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
    while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
    return s;
  };
  if (trim(list) == "all") return all();
  FieldMask mask;
  while (!list.empty()) {
    const std::size_t comma = list.find(',');
    const std::string_view item = trim(list.substr(0, comma));
    list = comma == std::string_view::npos ? std::string_view{} : list.substr(comma + 1);
    if (item.empty()) continue;
    const std::optional<Field> field = field_from_name(item);
    if (!field) {
      throw std::invalid_argument(
          fmt::format("unknown field '{}'; valid: all or {}", item, all().names()));
    }
    mask = mask.with(*field);
  }
  return mask;
}

std::string FieldMask::names() const {
  std::string out;
  for (std::size_t i = 0; i < kQuantityCount; ++i) {
    if (!contains(field_at(i))) continue;
    if (!out.empty()) out += ',';
    out += kQuantities[i].name;
  }
  return out;
}

}  // namespace tables
