#include "dem/measure.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "dem/stress_invariants.hpp"
#include "tensor.hpp"

namespace dem {

double unbalanced_force_ratio(const Simulation& sim) {
  const Particles& pa = sim.particles();
  const Interactions& in = sim.interactions();
  double net = 0.0;
  for (const Vec3& f : pa.force) net += norm(f);
  double contact = 0.0;
  long long nc = 0;
  // Contact forces alone (a pair's output also holds its capillary bridge in wet runs).
  for (std::size_t k = 0; k < in.state.size(); ++k)
    if (in.state[k].in_contact()) {
      contact += norm(in.state[k].contact_force());
      ++nc;
    }
  for (std::size_t e = 0; e < in.wall_state.size(); ++e)
    if (in.wall_state[e].in_contact()) {
      contact += norm(in.wall_out[e].force);
      ++nc;
    }
  if (nc == 0 || contact <= 0.0) return net > 0.0 ? 1.0 : 0.0;
  return (net / static_cast<double>(pa.size())) / (contact / static_cast<double>(nc));
}

Measurement measure(const Simulation& sim) {
  Measurement m;
  const Particles& pa = sim.particles();
  const Interactions& in = sim.interactions();
  const Box& box = sim.box();
  const ContactLaw& law = sim.law();
  const std::size_t n = pa.size();
  m.volume = box.volume();
  for (int a = 0; a < 3; ++a) {
    m.box_length[a] = box.length(a);
    m.wall_stress[a] = box.wall_stress(a);
    m.strain_rate[a] = -(box.walls[2 * a + 1].velocity - box.walls[2 * a].velocity) / box.length(a);
  }
  m.p = (m.wall_stress[0] + m.wall_stress[1] + m.wall_stress[2]) / 3.0;
  m.q = m.wall_stress[0] - 0.5 * (m.wall_stress[1] + m.wall_stress[2]);

  std::vector<int> count(n, 0);
  Sym3 s;
  double energy = 0.0;
  for (std::size_t k = 0; k < in.first.size(); ++k) {
    const PairState& st = in.state[k];
    if (!st.in_contact()) continue;
    const std::uint32_t i = in.first[k], j = in.second[k];
    ++count[i];
    ++count[j];
    ++m.contacts;
    // Eq. 3 with f the contact force on j (= -force on i) and l the branch vector i -> j.
    // Capillary forces are not contact forces: they enter σ^cap (capillary_measure.hpp).
    s.add_outer(st.contact_force(), pa.position[j] - pa.position[i], -1.0);
    const double kn = law.normal_stiffness(pa.radius[i] + pa.radius[j]);
    energy +=
        st.normal_force * st.normal_force / kn + norm2(st.shear_force) / (law.stiffness_ratio * kn);
  }
  for (std::size_t e = 0; e < in.wall_particle.size(); ++e) {
    const PairState& st = in.wall_state[e];
    if (!st.in_contact()) continue;
    const std::uint32_t p = in.wall_particle[e];
    ++m.wall_contacts;
    // A wall contact adds f (x) (x_contact - x_p), the contact on the wall plane: with this the
    // sum is the exact mean stress of the grains, equal to the wall stress in equilibrium.
    const double arm = pa.radius[p] - in.wall_out[e].arm_reduction;
    s.add_outer(in.wall_out[e].force, arm * st.normal, -1.0);
    const double kn = law.normal_stiffness(2.0 * pa.radius[p]);
    energy +=
        st.normal_force * st.normal_force / kn + norm2(st.shear_force) / (law.stiffness_ratio * kn);
  }
  const double inv_v = 1.0 / m.volume;
  s = to_sym3(to_matrix(s) * inv_v);
  m.contact_stress = s;
  const StressInvariants inv = stress_invariants(s);
  m.p_cont = inv.p;
  m.q_cont = inv.q;
  m.q_cont_mises = inv.q_mises;
  m.principal_cont = inv.principal;
  m.elastic_energy = 0.5 * energy * inv_v;

  long long n0 = 0, n1 = 0;
  for (int c : count) {
    n0 += (c == 0);
    n1 += (c == 1);
  }
  m.rattlers = n0 + n1;
  const long long active = static_cast<long long>(n) - n0 - n1;
  m.coordination = active > 0 ? static_cast<double>(2 * m.contacts - n1) / active : 0.0;
  // Eq. 12 as Yade's avgNumInteractions(skipFree=True) evaluates it: 2 N_c is the sum of the
  // spheres' contact counts, which include their wall contacts (the walls themselves, outside
  // the spheres' bounding box, are not counted).
  {
    std::vector<int> with_walls = count;
    for (std::size_t e = 0; e < in.wall_particle.size(); ++e)
      if (in.wall_state[e].in_contact()) ++with_walls[in.wall_particle[e]];
    long long w0 = 0, w1 = 0;
    for (int c : with_walls) {
      w0 += (c == 0);
      w1 += (c == 1);
    }
    const long long w_active = static_cast<long long>(n) - w0 - w1;
    m.coordination_walls =
        w_active > 0 ? static_cast<double>(2 * m.contacts + m.wall_contacts - w1) / w_active : 0.0;
  }

  double solid = 0.0, kinetic = 0.0, diameter = 0.0, mass = 0.0, solid_mass_volume = 0.0;
  for (std::size_t p = 0; p < n; ++p) {
    const double r = pa.radius[p];
    const double vs = 4.0 / 3.0 * std::numbers::pi * r * r * r;
    solid += vs;
    kinetic += 0.5 * pa.mass[p] * norm2(pa.velocity[p]) +
               0.5 * pa.inertia[p] * norm2(pa.angular_velocity[p]);
    diameter += 2.0 * r;
    mass += pa.mass[p];
    solid_mass_volume += vs;
  }
  m.porosity = 1.0 - solid * inv_v;

  // Inner box one D_max inside the walls: the ordered, looser wall layers dominate small
  // samples. Solid volume inside it by exact spherical caps per face (edges and corners of the
  // inner box are counted twice, a negligible error).
  {
    double d_max = 0.0;
    for (double r : pa.radius) d_max = std::max(d_max, 2.0 * r);
    std::array<double, 3> lo{}, hi{};
    double inner_volume = 1.0, inner_solid = 0.0;
    for (int a = 0; a < 3; ++a) {
      lo[a] = box.walls[2 * a].position + d_max;
      hi[a] = box.walls[2 * a + 1].position - d_max;
      inner_volume *= std::max(0.0, hi[a] - lo[a]);
    }
    auto cap = [](double r, double h) {  // volume beyond a plane at distance h from the centre
      if (h >= r) return 0.0;
      if (h <= -r) return 4.0 / 3.0 * std::numbers::pi * r * r * r;
      return std::numbers::pi * (r - h) * (r - h) * (2.0 * r + h) / 3.0;
    };
    long long inner_n = 0, inner_n0 = 0, inner_n1 = 0, inner_sum = 0;
    for (std::size_t p = 0; p < n; ++p) {
      const double r = pa.radius[p];
      const Vec3& x = pa.position[p];
      double v = 4.0 / 3.0 * std::numbers::pi * r * r * r;
      bool inside = true;
      for (int a = 0; a < 3; ++a) {
        v -= cap(r, x[a] - lo[a]) + cap(r, hi[a] - x[a]);
        inside = inside && x[a] > lo[a] && x[a] < hi[a];
      }
      inner_solid += std::max(0.0, v);
      if (!inside) continue;
      ++inner_n;
      inner_n0 += (count[p] == 0);
      inner_n1 += (count[p] == 1);
      inner_sum += count[p];
    }
    m.porosity_inner = inner_volume > 0.0 ? 1.0 - inner_solid / inner_volume : 0.0;
    const long long inner_active = inner_n - inner_n0 - inner_n1;
    m.coordination_inner = inner_active > 0 ? static_cast<double>(inner_sum - inner_n1) /
                                                  static_cast<double>(inner_active)
                                            : 0.0;
  }
  m.kinetic_energy = kinetic;
  m.unbalanced_force_ratio = unbalanced_force_ratio(sim);

  double mismatch = 0.0;
  for (int a = 0; a < 3; ++a) mismatch = std::max(mismatch, std::abs(m.wall_stress[a] - s.diag(a)));
  m.stress_mismatch = std::abs(m.p) > 0.0 ? mismatch / std::abs(m.p) : 0.0;

  const double rate = std::max(
      {std::abs(m.strain_rate[0]), std::abs(m.strain_rate[1]), std::abs(m.strain_rate[2])});
  const double density = mass / solid_mass_volume;
  m.inertial_number =
      m.p > 0.0 ? rate * (diameter / static_cast<double>(n)) * std::sqrt(density / m.p) : 0.0;
  return m;
}

}  // namespace dem
