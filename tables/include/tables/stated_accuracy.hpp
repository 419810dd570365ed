#pragma once
// The accuracy a generator states for a table (table attributes written by bridgegen's
// generate_tables): the largest relative errors of the table's interpolation against exact
// solves at a fixed sample of points between the nodes. Checks of a table in use (dem's
// identity residual, `dem tables --check`) compare their errors with it.

#include <optional>
#include <variant>

#include "tables/bridge_table.hpp"

namespace tables {

inline constexpr const char* kAccuracyForceAttribute = "accuracy_force_max";
inline constexpr const char* kAccuracyVolumeAttribute = "accuracy_volume_max";
/// Per bridge, max(|T_axial - F L|, |T_transverse|) / (F L) of the interpolated quantities, T
/// the Eq. 4 tensor s (V - lens + μ_Ssw) + μ_Snw + μ_Γ.
inline constexpr const char* kAccuracyIdentityAttribute = "accuracy_identity_max";
inline constexpr const char* kAccuracySamplesAttribute = "accuracy_samples";

/// A maximum over a sample is not a bound: errors elsewhere may exceed it, by a factor of a few
/// where the sample missed the worst cells. Checks allow this factor before they fail.
inline constexpr double kAccuracyMargin = 10.0;

struct StatedAccuracy {
  double force_max = 0.0;     ///< relative
  double volume_max = 0.0;    ///< relative
  double identity_max = 0.0;  ///< relative to F L
  int samples = 0;            ///< points compared
};

/// The stated accuracy of a table, or nullopt when it states none (older files, synthetic
/// tables) or an attribute is not a finite non-negative number.
inline std::optional<StatedAccuracy> stated_accuracy(const BridgeTable& table) {
  auto number = [&table](const char* name) -> std::optional<double> {
    const auto it = table.attributes().find(name);
    if (it == table.attributes().end()) return std::nullopt;
    const double* value = std::get_if<double>(&it->second);
    if (value == nullptr || !(*value >= 0.0 && *value < 1e300)) return std::nullopt;
    return *value;
  };
  const auto force = number(kAccuracyForceAttribute);
  const auto volume = number(kAccuracyVolumeAttribute);
  const auto identity = number(kAccuracyIdentityAttribute);
  const auto samples = number(kAccuracySamplesAttribute);
  if (!force || !volume || !identity || !samples || *samples < 1) return std::nullopt;
  return StatedAccuracy{*force, *volume, *identity, static_cast<int>(*samples)};
}

}  // namespace tables
