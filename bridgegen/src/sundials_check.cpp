#include "sundials_check.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <stdexcept>

namespace bridge::detail {

std::string cvode_flag_name(int flag) {
  char* name = CVodeGetReturnFlagName(flag);  // malloc'ed by CVODES
  std::string result = name != nullptr ? name : "unknown flag";
  std::free(name);  // NOLINT(cppcoreguidelines-no-malloc): CVODES API contract
  return result;
}

void check_cvode(int flag, std::string_view call, std::string_view detail) {
  if (flag >= 0) return;
  if (detail.empty()) {
    throw std::runtime_error(fmt::format("{}: {} ({})", call, cvode_flag_name(flag), flag));
  }
  throw std::runtime_error(
      fmt::format("{}: {} ({}): {}", call, cvode_flag_name(flag), flag, detail));
}

void throw_creation_failed(std::string_view creator) {
  throw std::runtime_error(fmt::format("{} failed", creator));
}

SunContext make_context() {
  SUNContext context = nullptr;
  // Its code is a SUNDIALS error code, not a CVODE flag: any failure leaves no context.
  const int code = SUNContext_Create(nullptr, &context);
  return SunContext(code == 0 ? context : nullptr, "SUNContext_Create");
}

NVector make_vector(sunindextype length, SUNContext context) {
  return NVector(N_VNew_Serial(length, context), "N_VNew_Serial");
}

}  // namespace bridge::detail
