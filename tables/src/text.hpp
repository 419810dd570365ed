#pragma once
// Message text for exceptions (not used on hot paths).

#include <fmt/format.h>

#include <iterator>
#include <string>

namespace tables::detail {

/// The arguments formatted by fmt's "{}" one after the other (doubles in their shortest
/// round-trip form, so that messages show the exact offending value).
template <class... Args>
std::string concat(const Args&... args) {
  std::string out;
  (fmt::format_to(std::back_inserter(out), "{}", args), ...);
  return out;
}

}  // namespace tables::detail
