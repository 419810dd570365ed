#include "dem/capillary_measure.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dem/capillary.hpp"
#include "dem/menisci_overlaps.hpp"
#include "dem/stress_invariants.hpp"
#include "tensor.hpp"

namespace dem {

namespace {

// Σ (Pa, compression positive) of the box: the normal components are the wall stresses (mean
// force of the two opposite walls over the face area); the shear components, which the walls
// do not report, are the boundary average -(1/V) Σ f ⊗ (x_c - x_0) over the sphere-wall
// contacts (f on the sphere, x_c on the wall plane, x_0 the box centre). With frictionless
// walls they come from the moments of the normal wall forces alone.
Sym3 total_stress(const Simulation& sim, const Measurement& m) {
  const Particles& pa = sim.particles();
  const Interactions& in = sim.interactions();
  const Box& box = sim.box();
  Vec3 centre;
  for (int a = 0; a < 3; ++a)
    centre[a] = 0.5 * (box.walls[2 * a].position + box.walls[2 * a + 1].position);
  Sym3 s;
  for (std::size_t e = 0; e < in.wall_particle.size(); ++e) {
    const PairState& st = in.wall_state[e];
    if (!st.in_contact()) continue;
    const std::uint32_t p = in.wall_particle[e];
    const Vec3 xc = pa.position[p] + (pa.radius[p] - in.wall_out[e].arm_reduction) * st.normal;
    s.add_outer(in.wall_out[e].force, xc - centre, -1.0 / m.volume);
  }
  s.xx = m.wall_stress[0];
  s.yy = m.wall_stress[1];
  s.zz = m.wall_stress[2];
  return s;
}

}  // namespace

std::vector<BridgeSample> collect_bridges(const Simulation& sim) {
  std::vector<BridgeSample> out;
  if (!sim.capillary_on()) return out;
  const Particles& pa = sim.particles();
  const Interactions& in = sim.interactions();
  const Capillarity& cap = sim.capillarity();
  for (std::size_t k = 0; k < in.state.size(); ++k) {
    if (!in.state[k].has_bridge()) continue;
    const std::uint32_t i = in.first[k], j = in.second[k];
    BridgeSample b;
    b.pair = static_cast<std::uint32_t>(k);
    b.first = i;
    b.second = j;
    const double ri = pa.radius[i], rj = pa.radius[j];
    b.first_is_smaller = ri <= rj;
    b.r1 = std::min(ri, rj);
    b.ratio = std::max(ri, rj) / b.r1;
    b.suction = cap.suction / cap.surface_tension * b.r1;
    const Vec3 l = pa.position[j] - pa.position[i];
    b.distance = norm(l);
    b.direction = (1.0 / b.distance) * l;
    b.gap = (b.distance - ri - rj) / b.r1;
    out.push_back(b);
  }
  return out;
}

std::size_t evaluate_with_table(const tables::Interpolator& table,
                                std::vector<BridgeSample>& bridges) {
  std::size_t failed = 0;
  const tables::FieldMask mask = table.fields();
  for (BridgeSample& b : bridges) {
    const tables::PairPoint point = table.prepare(b.ratio, b.suction);
    b.evaluated_gap = b.gap;
    tables::LookupStatus st = table.lookup(point, b.gap, mask, b.q);
    if (st == tables::LookupStatus::kGapBelowRange) {
      b.evaluated_gap = deepest_gap(point);
      st = table.lookup(point, b.evaluated_gap, mask, b.q);
    }
    b.ok = st == tables::LookupStatus::kOk;
    b.beyond_rupture = st == tables::LookupStatus::kNoBridge;
    failed += !b.ok && !b.beyond_rupture;
  }
  return failed;
}

Sym3 capillary_force_stress(const Simulation& sim) {
  Sym3 s;
  if (!sim.capillary_on()) return s;
  const Particles& pa = sim.particles();
  const Interactions& in = sim.interactions();
  // As for σ^cont: f on j = -F e1, so f ⊗ l = -F L e1 ⊗ e1.
  for (std::size_t k = 0; k < in.state.size(); ++k) {
    const PairState& st = in.state[k];
    if (!st.has_bridge()) continue;
    const Vec3 l = pa.position[in.second[k]] - pa.position[in.first[k]];
    s.add_outer(l, l, st.bridge_force / norm(l));
  }
  return to_sym3(to_matrix(s) * (-1.0 / sim.box().volume()));
}

CapillaryMeasurement measure_capillary(const Simulation& sim, const Measurement& m,
                                       const std::vector<BridgeSample>& bridges) {
  CapillaryMeasurement c;
  const Capillarity& cap = sim.capillarity();
  const Particles& pa = sim.particles();
  const double uc = cap.on() ? cap.suction : 0.0;
  const double gamma = cap.surface_tension;
  c.suction = uc;

  // Eq. 4, bridge by bridge in its own frame, rotated to the global one:
  // T = t δ + (a - t) e1 ⊗ e1 with a, t the axial and transverse components of
  // u_c (μ_Vw + μ_Ssw) + γ (μ_Snw + μ_Γ). μ_Vw pairs the whole-cap μ_Ssw with V minus the
  // overlap lens (physics.md §2), so that the identity T = F L e1 ⊗ e1 holds for overlaps too.
  // With a fusion mode, T and F of a bridge with fusion number n (at these positions) are both
  // fused_value()s, as its applied force: σ^cap is that of the modified forces (V_w, S_w keep
  // the isolated volumes, as Yade's).
  const MenisciOverlaps overlaps = find_menisci_overlaps(pa.size(), bridges);
  const MenisciFusion fusion = sim.menisci_fusion();
  Eigen::Matrix3d tensors = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d forces_eval = Eigen::Matrix3d::Zero();
  for (std::size_t index = 0; index < bridges.size(); ++index) {
    const BridgeSample& b = bridges[index];
    const std::uint32_t fusion_number = overlaps.per_bridge[index];
    ++c.bridges;
    c.separated_bridges += b.gap > 0.0;
    if (!b.ok) {
      c.failed_bridges += !b.beyond_rupture;
      continue;
    }
    c.deep_bridges += b.evaluated_gap != b.gap;
    const double r1 = b.r1, r1_2 = r1 * r1, r1_3 = r1_2 * r1;
    const tables::BridgeQuantities& q = b.q;
    c.water_volume += q.volume * r1_3;
    const double v_solid_free = (q.volume - lens_volume(b.ratio, b.evaluated_gap)) * r1_3;
    const double axial = fused_value(fusion, fusion_number,
                                     uc * (v_solid_free + q.mu_ssw_axial * r1_3) +
                                         gamma * (q.mu_snw_axial + q.mu_gamma_axial) * r1_2);
    const double transverse =
        fused_value(fusion, fusion_number,
                    uc * (v_solid_free + q.mu_ssw_transverse * r1_3) +
                        gamma * (q.mu_snw_transverse + q.mu_gamma_transverse) * r1_2);
    const Eigen::Vector3d e1 = to_vector(b.direction);
    const Eigen::Matrix3d axis = e1 * e1.transpose();
    tensors += transverse * Eigen::Matrix3d::Identity() + (axial - transverse) * axis;
    // F L of the same evaluation (L at the evaluated gap; it is the current L unless the
    // overlap is deeper than tabulated).
    const double f = fused_value(fusion, fusion_number, q.force * gamma * r1);
    const double l =
        (b.evaluated_gap == b.gap) ? b.distance : r1 * (1.0 + b.ratio + b.evaluated_gap);
    forces_eval += (f * l) * axis;
  }
  const Sym3 forces_applied = capillary_force_stress(sim);
  const double inv_v = 1.0 / m.volume;
  tensors *= -inv_v;
  forces_eval *= -inv_v;
  c.cap_stress = to_sym3(tensors);
  c.cap_stress_forces = forces_applied;
  const StressInvariants cap_invariants = stress_invariants(c.cap_stress);
  c.p_cap = cap_invariants.p;
  c.q_cap = cap_invariants.q;
  c.q_cap_mises = cap_invariants.q_mises;
  c.principal_cap = cap_invariants.principal;
  const double lw = forces_eval.cwiseAbs().maxCoeff();
  c.identity_residual = lw > 0.0 ? (tensors - forces_eval).cwiseAbs().maxCoeff() / lw : 0.0;

  double solid = 0.0;
  for (double r : pa.radius) solid += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  c.void_volume = m.volume - solid;
  // Eq. 6: V_w + V_n is the void volume.
  c.saturation = c.void_volume > 0.0 ? c.water_volume / c.void_volume : 0.0;

  const Eigen::Matrix3d total = to_matrix(total_stress(sim, m));  // Σ - u_n δ with u_n = 0
  c.contact_stress_eq5 = to_sym3(total - tensors);
  const StressInvariants eq5 = stress_invariants(c.contact_stress_eq5);
  c.p_cont_eq5 = eq5.p;
  c.q_cont_eq5 = eq5.q;
  const double ref = std::max({std::abs(m.p), std::abs(m.p_cont), std::abs(c.p_cap)});
  if (ref > 0.0) {
    const Eigen::Matrix3d unbalanced = total - to_matrix(m.contact_stress);
    c.closure = (unbalanced - tensors).cwiseAbs().maxCoeff() / ref;
    c.closure_forces = (unbalanced - to_matrix(forces_applied)).cwiseAbs().maxCoeff() / ref;
  }
  c.menisci_overlaps = overlaps.cap_pairs;
  c.spheres_with_overlaps = overlaps.spheres;
  c.bridges_in_overlaps = overlaps.bridges;
  for (int a = 0; a < 3; ++a) c.bishop[a] = m.wall_stress[a] + uc * c.saturation;
  c.p_bishop = m.p + uc * c.saturation;
  c.q_bishop = m.q;
  return c;
}

}  // namespace dem
