#include "tables/interpolator.hpp"

namespace tables {

std::string_view status_name(LookupStatus status) noexcept {
  switch (status) {
    case LookupStatus::kOk:
      return "ok";
    case LookupStatus::kNoBridge:
      return "no_bridge";
    case LookupStatus::kOutOfRange:
      return "out_of_range";
    case LookupStatus::kGapBelowRange:
      return "gap_below_range";
    case LookupStatus::kFailedNode:
      return "failed_node";
    case LookupStatus::kFieldNotStored:
      return "field_not_stored";
  }
  return "unknown";
}

}  // namespace tables
