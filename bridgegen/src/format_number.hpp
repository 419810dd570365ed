#pragma once
// Numbers in error messages: the shortest text that reads back as the same double, so that a
// rejected value is shown as given (std::to_string's %f shows 0.9999999999 as 1.000000 and
// prints 1e300 with 300 digits).

#include <charconv>
#include <cmath>
#include <string>

namespace bridge::detail {

inline std::string shortest(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char text[64];
  const auto end = std::to_chars(text, text + sizeof text, value, std::chars_format::general).ptr;
  return std::string(text, end);
}

}  // namespace bridge::detail
