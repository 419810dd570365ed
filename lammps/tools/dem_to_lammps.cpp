// dem_to_lammps: exports a dem state (wet or dry) to LAMMPS input for pair style pendular, and
// writes dem's own reference results for the comparison (tests/lammps/dem_packing_test.sh).
//
//   dem_to_lammps SCENE.toml STATE OUT_DIR [STEPS]
//
// The state is first advanced by one dem step with damping 0 and the walls held (LAMMPS has no
// Cundall damping; the comparison runs with fixed frictionless walls): that step evaluates the
// forces at the state's positions x0. Written to OUT_DIR:
//   packing.data  dem::write_lammps_data (export.hpp): atoms at x0, velocities
//                 at x0 for velocity Verlet (dem's half-step v plus dt/2 F/m, ω likewise)
//   setup.in      masses (dem's, exactly), the walls as planes (k_n/D̄ · 2r per sphere, no
//                 friction, no damping: fix addforce of dem's expression, since fix wall/gran has
//                 one stiffness per fix), the pair_style line with read_history, the time step
//   history.txt   the pair states of the evaluation at x0 (pair_style pendular read_history)
//   reference_step0.txt   per pair: ID_I ID_J and dem's force on I (N) at x0; then lines
//                 "sigma_cap" (Love-Weber of the capillary forces) and "sigma_cont" (sphere-sphere
//                 contacts only, and "sigma_cont_walls" with the wall contacts: dem's series)
//   reference_final.txt   after STEPS - 1 more dem steps (x at LAMMPS step STEPS): ID x y z,
//                 and the stresses of the last evaluation

#include <fmt/format.h>
#include <fmt/os.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "dem/capillary_measure.hpp"
#include "dem/export.hpp"
#include "dem/measure.hpp"
#include "dem/output_file.hpp"
#include "dem/scene.hpp"
#include "dem/simulation.hpp"
#include "dem/wet.hpp"

namespace {

using dem::Sym3;
using dem::Vec3;

// σ^cont of the sphere-sphere contacts alone (the pair style's part), Eq. 3 as dem's measure().
Sym3 sphere_contact_stress(const dem::Simulation& sim) {
  const auto& pa = sim.particles();
  const auto& in = sim.interactions();
  Sym3 s;
  for (std::size_t k = 0; k < in.first.size(); ++k) {
    const dem::PairState& st = in.state[k];
    if (!st.in_contact()) continue;
    s.add_outer(st.contact_force(), pa.position[in.second[k]] - pa.position[in.first[k]], -1.0);
  }
  const double inv_v = 1.0 / sim.box().volume();
  s.xx *= inv_v, s.yy *= inv_v, s.zz *= inv_v, s.xy *= inv_v, s.xz *= inv_v, s.yz *= inv_v;
  return s;
}

std::string sym(const Sym3& s) {
  return fmt::format("{:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}", s.xx, s.yy, s.zz, s.xy,
                     s.xz, s.yz);
}

void write_stresses(std::FILE* f, const dem::Simulation& sim) {
  const dem::Measurement m = dem::measure(sim);
  fmt::print(f, "sigma_cap {}\n", sym(dem::capillary_force_stress(sim)));
  fmt::print(f, "sigma_cont {}\n", sym(sphere_contact_stress(sim)));
  fmt::print(f, "sigma_cont_walls {}\n", sym(m.contact_stress));
  if (sim.capillary_on()) {
    std::vector<dem::BridgeSample> bridges = dem::collect_bridges(sim);
    dem::evaluate_with_table(*sim.capillarity().table, bridges);
    const dem::CapillaryMeasurement c = dem::measure_capillary(sim, m, bridges);
    fmt::print(f, "sigma_cap_mu {}\n", sym(c.cap_stress));
    fmt::print(f, "liquid_volume {:.17g}\n", c.water_volume);
  }
}

int run(int argc, char** argv) {
  if (argc < 4) {
    fmt::print(stderr, "usage: dem_to_lammps SCENE.toml STATE OUT_DIR [STEPS]\n");
    return 2;
  }
  const dem::Scene scene = dem::load_scene(argv[1]);
  std::ifstream is(argv[2], std::ios::binary);
  if (!is) throw std::runtime_error(fmt::format("cannot open {}", argv[2]));
  dem::Simulation sim = dem::Simulation::load(is);
  const std::filesystem::path out = argv[3];
  const long steps = argc > 4 ? std::stol(argv[4]) : 1000;
  if (steps < 1) throw std::runtime_error("STEPS must be >= 1");
  std::filesystem::create_directories(out);

  sim.set_damping(0.0);
  sim.set_threads(1);
  for (auto& w : sim.mutable_box().walls) {
    w.mode = dem::WallMode::kVelocity;
    w.velocity = 0.0;
  }
  const auto& pa0 = sim.particles();
  double r_min = pa0.radius[0], r_max = pa0.radius[0];
  for (double r : pa0.radius) r_min = std::min(r_min, r), r_max = std::max(r_max, r);
  const dem::CapillarySpec& cs = scene.capillary;
  const bool wet = cs.enabled;
  dem::CapillarySetup setup;
  if (wet) {
    setup = dem::setup_capillarity(cs, r_min, r_max, ".", false);
    dem::Numerics nu = sim.numerics();
    nu.interaction_margin = std::max(nu.interaction_margin, 1.05 * setup.rupture_distance_max);
    sim.configure(sim.law(), nu);
    sim.set_capillarity(setup.table, cs.surface_tension, cs.suction_at(0.0));
  }
  const double dt = sim.numerics().time_step;
  const std::vector<Vec3> x0 = sim.particles().position;
  const std::vector<Vec3> v_half = sim.particles().velocity;
  const std::vector<Vec3> w_half = sim.particles().angular_velocity;
  sim.step();  // the evaluation at x0
  const auto& pa = sim.particles();
  const auto& in = sim.interactions();
  const dem::ContactLaw& law = sim.law();
  const std::size_t n = pa.size();
  const dem::Box& box = sim.box();

  {
    std::vector<Vec3> v(n), w(n);
    for (std::size_t p = 0; p < n; ++p) {
      v[p] = v_half[p] + (0.5 * dt / pa.mass[p]) * pa.force[p];
      w[p] = w_half[p] + (0.5 * dt / pa.inertia[p]) * pa.torque[p];
    }
    const std::string title = fmt::format(
        "dem state {} exported by dem_to_lammps (positions at the evaluation x0)", argv[2]);
    dem::write_file_atomically(out / "packing.data", [&](std::ostream& os) {
      dem::write_lammps_data(os, pa, box, title,
                             {.position = x0, .velocity = v, .angular_velocity = w});
    });
  }
  {
    auto f = fmt::output_file((out / "setup.in").string());
    f.print("# written by dem_to_lammps: dem's masses, walls and contact law\n");
    for (std::size_t p = 0; p < n; ++p) f.print("set atom {} mass {:.17g}\n", p + 1, pa.mass[p]);
    // dem's walls: k_n = k_n/D̄ · 2r per sphere, no friction. fix wall/gran has one k_n per fix
    // (and LAMMPS 32 groups), so the planes are an addforce of the same expression.
    const double knd = law.normal_stiffness_per_diameter;
    f.print("compute radius all property/atom radius\n");
    for (int a = 0; a < 3; ++a) {
      const char c = "xyz"[a];
      // Overlaps r - (x - lo) and r - (hi - x) (dem's side (x - wall) + r), positive part.
      f.print("variable lo_{0} atom c_radius-({0}-({1:.17g}))\n", c, box.walls[2 * a].position);
      f.print("variable hi_{0} atom c_radius-(({1:.17g})-{0})\n", c, box.walls[2 * a + 1].position);
      f.print(
          "variable wall_{0} atom ({1:.17g}*(2.0*c_radius))*((v_lo_{0}>0.0)*v_lo_{0})-"
          "({1:.17g}*(2.0*c_radius))*((v_hi_{0}>0.0)*v_hi_{0})\n",
          c, knd);
    }
    f.print("fix walls all addforce v_wall_x v_wall_y v_wall_z\n");
    const std::string friction =
        std::isinf(law.friction) ? std::string("inf") : fmt::format("{:.17g}", law.friction);
    if (wet)
      f.print(
          "pair_style pendular {} theta {:.17g} suction {:.17g} surface_tension {:.17g} "
          "kn_per_diameter {:.17g} stiffness_ratio {:.17g} friction {} read_history {}\n",
          std::filesystem::absolute(setup.table_path).string(), cs.contact_angle,
          cs.suction_at(0.0), cs.surface_tension, law.normal_stiffness_per_diameter,
          law.stiffness_ratio, friction, (out / "history.txt").string());
    else
      f.print(
          "pair_style pendular none kn_per_diameter {:.17g} stiffness_ratio {:.17g} friction "
          "{} read_history {}\n",
          law.normal_stiffness_per_diameter, law.stiffness_ratio, friction,
          (out / "history.txt").string());
    f.print("pair_coeff * *\ntimestep {:.17g}\n", dt);
    f.print("neighbor {:.17g} bin\nneigh_modify delay 0 every 1 check yes\n", 0.2 * r_min);
  }
  {
    auto h = fmt::output_file((out / "history.txt").string());
    auto r = fmt::output_file((out / "reference_step0.txt").string());
    h.print("# ID_I ID_J shear_force(3) normal(3) normal_force flags bridge_force\n");
    for (std::size_t k = 0; k < in.first.size(); ++k) {
      const dem::PairState& s = in.state[k];
      if (!s.flags) continue;
      const std::uint32_t i = in.first[k], j = in.second[k];
      h.print("{} {} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {} {:.17g}\n", i + 1,
              j + 1, s.shear_force.x, s.shear_force.y, s.shear_force.z, s.normal.x, s.normal.y,
              s.normal.z, s.normal_force, s.flags, s.bridge_force);
      // The kernel's expression of the force on i (contact, then the bridge along the branch).
      const Vec3 d = x0[j] - x0[i];
      const Vec3 nrm = (1.0 / std::sqrt(dem::norm2(d))) * d;
      Vec3 fi{};
      if (s.in_contact()) fi = s.shear_force - s.normal_force * s.normal;
      fi += s.bridge_force * nrm;
      r.print("{} {} {:.17g} {:.17g} {:.17g}\n", i + 1, j + 1, fi.x, fi.y, fi.z);
    }
  }
  // Stresses of the evaluation at x0, with the branch vectors at x0 (as the pair style's).
  {
    dem::Simulation at_x0 = sim;
    for (std::size_t p = 0; p < n; ++p) at_x0.mutable_particles().position[p] = x0[p];
    std::FILE* f = std::fopen((out / "reference_step0.txt").string().c_str(), "a");
    write_stresses(f, at_x0);
    std::fclose(f);
  }
  sim.run(steps - 1);
  // The positions at LAMMPS's step STEPS, and the evaluation there (one more step, measured at
  // those positions).
  const std::vector<Vec3> x_end = sim.particles().position;
  sim.step();
  for (std::size_t p = 0; p < n; ++p) sim.mutable_particles().position[p] = x_end[p];
  {
    std::FILE* f = std::fopen((out / "reference_final.txt").string().c_str(), "w");
    for (std::size_t p = 0; p < n; ++p)
      fmt::print(f, "{} {:.17g} {:.17g} {:.17g}\n", p + 1, pa.position[p].x, pa.position[p].y,
                 pa.position[p].z);
    write_stresses(f, sim);
    fmt::print(f, "bridges {} created {} ruptured {}\n", dem::collect_bridges(sim).size(),
               sim.capillary_counters().created, sim.capillary_counters().ruptured);
    std::fclose(f);
  }
  fmt::print("exported {} spheres, {} pair states, dt = {:g} s, {} dem steps\n", n, in.first.size(),
             dt, steps);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    fmt::print(stderr, "dem_to_lammps: error: {}\n", e.what());
    return 1;
  }
}
