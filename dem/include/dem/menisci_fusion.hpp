#pragma once
// Yade's convention for the forces of overlapping menisci (scene key capillary.fusion;
// docs/menisci-overlaps.md). A bridge's fusion number n counts the other bridges whose wetted
// caps overlap its own, on either of its spheres (wetted_caps.hpp). Yade's capillary law
// (Law2_ScGeom_CapillaryPhys_Capillarity with fusionDetection) counts it every step from the
// current filling angles and directions, and reduces the capillary force of a bridge with
// n > 0: to F / (n + 1) (binaryFusion = false) or to 0 (binaryFusion = true). The bridge's
// volume and filling angles stay those of the isolated bridge. A convention for comparison
// with Yade, not a model of merged menisci.

#include <cstdint>
#include <string_view>

namespace dem {

enum class MenisciFusion : std::uint8_t {
  kNone,        ///< isolated bridges: every force is the table's (the default)
  kYade,        ///< F / (n + 1) (Yade's fusionDetection with binaryFusion = false)
  kYadeBinary,  ///< 0 as soon as n > 0 (Yade's fusionDetection with binaryFusion = true)
};

/// The scene's names of the modes: "none", "yade", "yade_binary".
constexpr std::string_view menisci_fusion_name(MenisciFusion mode) {
  switch (mode) {
    case MenisciFusion::kYade:
      return "yade";
    case MenisciFusion::kYadeBinary:
      return "yade_binary";
    case MenisciFusion::kNone:
      break;
  }
  return "none";
}

/// The applied value of a bridge quantity proportional to its force (the force itself, N, or
/// its Eq. 4 tensor) whose isolated-bridge value is `isolated`, for a bridge of fusion number
/// `fusion_number` under `mode`: isolated / (n + 1) for kYade (a division, as Yade's), 0 for
/// kYadeBinary, unchanged when n = 0 or with kNone.
[[gnu::always_inline]] inline double fused_value(MenisciFusion mode, std::uint32_t fusion_number,
                                                 double isolated) {
  if (fusion_number == 0 || mode == MenisciFusion::kNone) return isolated;
  if (mode == MenisciFusion::kYadeBinary) return 0.0;
  return isolated / (static_cast<double>(fusion_number) + 1.0);
}

}  // namespace dem
