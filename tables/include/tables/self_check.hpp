#pragma once
// Physics self-check of a table of exact bridges, run on every table a file opens
// (read_table_file): at a fixed sample of nodes, the per-bridge μUNSAT identity and the force
// at both contact lines must hold as they do for the solver's output (~1e-10). A table whose
// force, volume, angles, μ tensors or rupture gaps were altered breaks them at once.

#include <string>

#include "tables/bridge_table.hpp"

namespace tables {

/// Table attribute (1) of analytic stand-ins (synthetic.hpp), which are not bridges: the
/// self-check does not apply to them.
inline constexpr const char* kSyntheticAttribute = "synthetic";

struct SelfCheck {
  int nodes = 0;  ///< ok nodes of the sample checked
  /// Largest residual of s (V - lens + μ_Ssw) + μ_Snw + μ_Γ = F L e1⊗e1 (axial and transverse
  /// components, L = 1 + r + d), relative to the largest of its terms.
  double identity = 0.0;
  /// Largest |F_k - F| / scale over the contact lines k = 1, 2, F_k = 2π y_k sin(δ_k + θ) +
  /// π s y_k², y_1 = sin δ1, y_2 = r sin δ2, scale the largest of |F| and F_k's two terms.
  double contact_force = 0.0;
  /// The bound both stay under in a table of exact bridges: 1e-6, or 1e3 × the table's
  /// solver_rel_tol attribute when that is larger (at most 1e-2).
  double tolerance = 0.0;
  std::string worst;  ///< the node and check of the largest residual
  bool passed() const { return identity <= tolerance && contact_force <= tolerance; }
};

/// The sample is every combination of 3 ratio, 4 suction and 5 w nodes spread over the axes
/// (both ends included) plus 64 nodes from a fixed pseudo-random sequence; nodes that are not
/// ok are skipped.
SelfCheck self_check(const BridgeTable& table);

}  // namespace tables
