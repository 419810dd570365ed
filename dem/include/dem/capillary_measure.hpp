#pragma once
// Packing-scale capillary measurements at output steps (paper Eqs. 2-6 and 23; physics.md §2-3):
// water volume and saturation, σ^cap from the microstructure tensors (Eq. 4) and from the
// capillary forces (Love-Weber), σ^cont through Eq. 5, the closure of Eq. 2 and Bishop's stress.
// Stresses are compression positive, u_n = 0 (gauge), Σ the wall stress (diagonal).

#include <array>
#include <cstdint>
#include <vector>

#include "dem/measure.hpp"
#include "dem/simulation.hpp"
#include "dem/vec3.hpp"
#include "tables/fields.hpp"

namespace dem {

/// One bridge at an output step, in the dimensionless variables of its table (physics.md §1).
struct BridgeSample {
  std::uint32_t pair = 0;               ///< index in Interactions::first / second / state
  std::uint32_t first = 0, second = 0;  ///< the pair's spheres; `direction` points first -> second
  bool first_is_smaller = true;  ///< sphere `first` has the radius R1 (and the filling angle δ1)
  double r1 = 0.0;               ///< m, the smaller radius R1
  double ratio = 1.0;            ///< r = R2/R1 >= 1
  double suction = 0.0;          ///< s = u_c R1/γ
  double gap = 0.0;              ///< d = D/R1 at the current positions (negative: overlap)
  /// d at which q was evaluated: gap, or the deepest tabulated (solvable) gap for a deeper
  /// overlap. The μ_Vw lens and the identity's F L use it, so that they match q.
  double evaluated_gap = 0.0;
  double distance = 0.0;       ///< m, centre distance L
  Vec3 direction;              ///< unit branch vector e1, first -> second sphere
  tables::BridgeQuantities q;  ///< dimensionless quantities at (r, s, d), valid if ok
  bool ok = false;
  /// Not ok because the output positions put the gap just beyond rupture: the bridge is
  /// deleted at the next step's force evaluation. Not a failure.
  bool beyond_rupture = false;
};

/// Every bridge of the simulation at its current positions (q not filled). Empty when dry.
std::vector<BridgeSample> collect_bridges(const Simulation& sim);

/// Fills q of every sample by interpolation in `table` (all fields it holds; a gap below the
/// deepest tabulated one is held there, as in the force loop). Returns the number of samples
/// left not ok for another reason than a gap beyond rupture (lookup failures).
std::size_t evaluate_with_table(const tables::Interpolator& table,
                                std::vector<BridgeSample>& bridges);

struct CapillaryMeasurement {
  double suction = 0.0;             ///< u_c, Pa (0 when capillarity is off)
  long long bridges = 0;            ///< bridges
  long long separated_bridges = 0;  ///< bridges whose spheres do not touch (D > 0)
  long long failed_bridges = 0;     ///< bridges whose quantities could not be evaluated
  /// Bridges deeper in overlap than the table (or the solver) covers, evaluated at its
  /// deepest gap, as their force is held there: 0 unless the table's gap_min is too shallow.
  long long deep_bridges = 0;
  double water_volume = 0.0;              ///< V_w, m^3: sum of the bridge liquid volumes
  double void_volume = 0.0;               ///< V_v = V - V_s, m^3
  double saturation = 0.0;                ///< S_w = V_w / (V_w + V_n), V_n = V_v - V_w (Eq. 6)
  Sym3 cap_stress;                        ///< Pa, σ^cap from the μ tensors, Eq. 4
  Sym3 cap_stress_forces;                 ///< Pa, σ^cap as Love-Weber of the applied forces
  double p_cap = 0.0, q_cap = 0.0;        ///< Pa, invariants of σ^cap (Eq. 4)
  double q_cap_mises = 0.0;               ///< Pa, sqrt(3 J2) of σ^cap
  std::array<double, 3> principal_cap{};  ///< Pa, principal values of σ^cap, descending
  Sym3 contact_stress_eq5;                ///< Pa, σ^cont = Σ - u_n δ - σ^cap (Eq. 5)
  double p_cont_eq5 = 0.0, q_cont_eq5 = 0.0;
  /// max_ij |Σ - u_n δ - σ^cont(Eq. 3) - σ^cap(Eq. 4)|_ij / max(|p|, |p_cont|, |p_cap|)
  double closure = 0.0;
  /// Same with σ^cap from the applied capillary forces: the mechanical equilibrium alone.
  double closure_forces = 0.0;
  /// max_ij |σ^cap(Eq. 4) - σ^cap(Love-Weber of the forces of the same evaluation)|_ij /
  /// max_ij |σ^cap(Love-Weber)|: the per-bridge μUNSAT identity summed over the packing.
  double identity_residual = 0.0;
  /// Menisci whose wetted caps overlap on a shared sphere (menisci_overlaps.hpp): the pairs of
  /// such caps, the spheres carrying one and the bridges in one.
  long long menisci_overlaps = 0, spheres_with_overlaps = 0, bridges_in_overlaps = 0;
  std::array<double, 3> bishop{};  ///< Pa, Σ_aa - u_n + u_c S_w (Eq. 23 with χ = S_w)
  double p_bishop = 0.0, q_bishop = 0.0;
};

/// σ^cap (Pa) as the Love-Weber stress of the capillary forces of the last force evaluation,
/// with the current branch vectors: -(1/V) Σ F L e1 ⊗ e1. No table lookups (cheap).
Sym3 capillary_force_stress(const Simulation& sim);

/// The capillary measurements from evaluated bridge samples and the dry measurement `m` of the
/// same state. Serial, O(bridges): output steps only.
CapillaryMeasurement measure_capillary(const Simulation& sim, const Measurement& m,
                                       const std::vector<BridgeSample>& bridges);

}  // namespace dem
