// A dem state as input of LAMMPS or Yade (export.hpp).

#include "dem/export.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <ostream>
#include <stdexcept>

#include "dem/output_file.hpp"

namespace dem {
namespace {

// Shortest text that reads back to the same double.
constexpr const char* kExact = "{:.17g}";

void check_span(std::span<const Vec3> values, std::size_t n, const char* name) {
  if (!values.empty() && values.size() != n)
    throw std::invalid_argument(
        fmt::format("export: {} has {} entries for {} spheres", name, values.size(), n));
}

double sphere_volume(double r) {
  return 4.0 / 3.0 * std::numbers::pi * r * r * r;
}

std::string number(double v) {
  return fmt::format(kExact, v);
}

}  // namespace

ExportFormat parse_export_format(std::string_view name) {
  if (name == "lammps") return ExportFormat::kLammps;
  if (name == "yade") return ExportFormat::kYade;
  throw std::invalid_argument(
      fmt::format("--format: '{}' is not a format; allowed: lammps, yade", name));
}

double mean_contact_diameter(const Simulation& sim) {
  const Particles& pa = sim.particles();
  const Interactions& in = sim.interactions();
  double sum = 0.0;
  std::size_t contacts = 0;
  for (std::size_t k = 0; k < in.first.size(); ++k) {
    if (!in.state[k].in_contact()) continue;
    sum += pa.radius[in.first[k]] + pa.radius[in.second[k]];
    ++contacts;
  }
  if (contacts > 0) return sum / static_cast<double>(contacts);
  for (double r : pa.radius) sum += 2.0 * r;
  return sum / static_cast<double>(pa.size());
}

void write_lammps_data(std::ostream& os, const Particles& particles, const Box& box,
                       std::string_view title, const LammpsAtoms& atoms) {
  const std::size_t n = particles.size();
  check_span(atoms.position, n, "the positions");
  check_span(atoms.velocity, n, "the velocities");
  check_span(atoms.angular_velocity, n, "the angular velocities");
  if (atoms.velocity.empty() != atoms.angular_velocity.empty())
    throw std::invalid_argument("export: velocities need angular velocities too");
  const std::span<const Vec3> x = atoms.position.empty() ? particles.position : atoms.position;
  fmt::print(os, "{}\n\n{} atoms\n1 atom types\n\n", title, n);
  for (int a = 0; a < 3; ++a)
    fmt::print(os, "{:.17g} {:.17g} {}lo {}hi\n", box.walls[2 * a].position,
               box.walls[2 * a + 1].position, "xyz"[a], "xyz"[a]);
  fmt::print(os, "\nAtoms # sphere\n\n");
  for (std::size_t p = 0; p < n; ++p)
    fmt::print(os, "{} 1 {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", p + 1,
               2.0 * particles.radius[p], particles.mass[p] / sphere_volume(particles.radius[p]),
               x[p].x, x[p].y, x[p].z);
  const bool given = !atoms.velocity.empty();
  if (!given && !atoms.velocities) return;
  const std::span<const Vec3> v = given ? atoms.velocity : particles.velocity;
  const std::span<const Vec3> w = given ? atoms.angular_velocity : particles.angular_velocity;
  fmt::print(os, "\nVelocities\n\n");
  for (std::size_t p = 0; p < n; ++p)
    fmt::print(os, "{} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", p + 1, v[p].x, v[p].y,
               v[p].z, w[p].x, w[p].y, w[p].z);
}

void write_lammps_input(std::ostream& os, const Simulation& sim,
                        const std::filesystem::path& data_file) {
  const ContactLaw& law = sim.law();
  const double d_mean = mean_contact_diameter(sim);
  const double kn = law.normal_stiffness(d_mean);
  const double kt = law.stiffness_ratio * kn;
  if (std::isinf(law.friction) || std::isinf(law.wall_friction))
    throw std::invalid_argument(
        "export: friction = inf (no sliding) has no gran/hooke/history equivalent");
  fmt::print(os,
             "# dem state for LAMMPS (written by dem export): include it, then add the fixes "
             "of the run\n"
             "# (fix nve/sphere, damping) and run. dem's law: k_n = {} Pa x D_pair (D_pair = "
             "r_i + r_j),\n"
             "# k_t/k_n = {}, mu = {}, walls k_n = {} Pa x 2r with mu_wall = {}; here one "
             "stiffness k_n = {} Pa x {} m\n"
             "# (the mean contact diameter) for the pairs and the walls.\n"
             "units si\ndimension 3\nboundary f f f\natom_style sphere\natom_modify map array\n"
             "newton off\ncomm_modify vel yes\n"
             "variable data index {}\nread_data ${{data}}\n",
             number(law.normal_stiffness_per_diameter), number(law.stiffness_ratio),
             number(law.friction), number(law.normal_stiffness_per_diameter),
             number(law.wall_friction), number(law.normal_stiffness_per_diameter), number(d_mean),
             data_file.string());
  fmt::print(os, "pair_style gran/hooke/history {} {} 0 0 {} 0\npair_coeff * *\n", number(kn),
             number(kt), number(law.friction));
  const Box& box = sim.box();
  for (int a = 0; a < 3; ++a)
    fmt::print(os, "fix wall_{0} all wall/gran hooke/history {1} {2} 0 0 {3} 0 {0}plane {4} {5}\n",
               "xyz"[a], number(kn), number(kt), number(law.wall_friction),
               number(box.walls[2 * a].position), number(box.walls[2 * a + 1].position));
  fmt::print(os, "timestep {}\nneighbor {} bin\nneigh_modify delay 0 every 1 check yes\n",
             number(sim.numerics().time_step), number(sim.numerics().verlet_skin));
}

void write_yade_spheres(std::ostream& os, const Particles& particles, std::string_view title) {
  fmt::print(os, "# {}\n# x y z r (m)\n", title);
  for (std::size_t p = 0; p < particles.size(); ++p)
    fmt::print(os, "{:.17g} {:.17g} {:.17g} {:.17g}\n", particles.position[p].x,
               particles.position[p].y, particles.position[p].z, particles.radius[p]);
}

void write_yade_snippet(std::ostream& os, const Simulation& sim,
                        const std::filesystem::path& sphere_file) {
  const ContactLaw& law = sim.law();
  const Particles& pa = sim.particles();
  double density = 0.0;
  for (std::size_t p = 0; p < pa.size(); ++p) density += pa.mass[p] / sphere_volume(pa.radius[p]);
  density /= static_cast<double>(pa.size());
  const Box& box = sim.box();
  const auto bound = [&](int side) {
    return fmt::format("({}, {}, {})", number(box.walls[side].position),
                       number(box.walls[2 + side].position), number(box.walls[4 + side].position));
  };
  const auto py_number = [](double v) {
    return std::isinf(v) ? std::string("float('inf')") : number(v);
  };
  fmt::print(os,
             "# dem state for Yade (written by dem export): exec() it in a Yade script, then\n"
             "# load_spheres(material) and add_walls(wall_material). dem's law: k_n = "
             "kn_per_diameter x (r_i + r_j),\n"
             "# k_t = stiffness_ratio x k_n, Coulomb friction; walls k_n = kn_per_diameter x 2r. "
             "Yade's FrictPhys with\n"
             "# young = 2 kn_per_diameter and poisson = stiffness_ratio gives k_n = young r_i r_j "
             "/ (r_i + r_j) x 2\n"
             "# (equal to dem's for equal spheres and against the walls).\n"
             "sphere_file = '{}'  # x y z r, relative to the working directory\n"
             "box_lo = {}  # m\nbox_hi = {}  # m\n"
             "kn_per_diameter = {}  # Pa\nstiffness_ratio = {}\nfriction = {}\n"
             "wall_friction = {}\ndensity = {}  # kg/m^3, mean mass / volume\n"
             "time_step = {}  # s\nverlet_skin = {}  # m, largest listed gap\n\n"
             "def load_spheres(material):\n"
             "    from yade import ymport\n"
             "    return O.bodies.append(ymport.text(sphere_file, material=material))\n\n"
             "def add_walls(material):\n"
             "    from yade import utils\n"
             "    ids = []\n"
             "    for axis in range(3):\n"
             "        ids.append(O.bodies.append(utils.wall(box_lo[axis], axis, sense=1, "
             "material=material)))\n"
             "        ids.append(O.bodies.append(utils.wall(box_hi[axis], axis, sense=-1, "
             "material=material)))\n"
             "    return ids\n",
             sphere_file.string(), bound(0), bound(1), number(law.normal_stiffness_per_diameter),
             number(law.stiffness_ratio), py_number(law.friction), py_number(law.wall_friction),
             number(density), number(sim.numerics().time_step), number(sim.numerics().verlet_skin));
}

std::vector<std::filesystem::path> export_file_names(ExportFormat format,
                                                     const std::filesystem::path& output) {
  if (output.empty() || !output.has_filename())
    throw std::invalid_argument(fmt::format("--output: '{}' is not a file name", output.string()));
  std::filesystem::path second = output;
  second.replace_extension(format == ExportFormat::kLammps ? ".in" : ".py");
  if (second == output)
    throw std::invalid_argument(fmt::format(
        "--output: '{}' would be overwritten by its own {} file; choose another extension",
        output.string(), format == ExportFormat::kLammps ? "include (.in)" : "snippet (.py)"));
  return {output, second};
}

std::vector<std::filesystem::path> export_state(const Simulation& sim, ExportFormat format,
                                                const std::filesystem::path& output) {
  std::vector<std::filesystem::path> files = export_file_names(format, output);
  const std::string title = fmt::format("dem state: {} spheres, dt = {} s", sim.particles().size(),
                                        number(sim.numerics().time_step));
  if (format == ExportFormat::kLammps) {
    write_file_atomically(files[0], [&](std::ostream& os) {
      write_lammps_data(os, sim.particles(), sim.box(), title, {.velocities = true});
    });
    write_file_atomically(
        files[1], [&](std::ostream& os) { write_lammps_input(os, sim, files[0].filename()); });
  } else {
    write_file_atomically(
        files[0], [&](std::ostream& os) { write_yade_spheres(os, sim.particles(), title); });
    write_file_atomically(
        files[1], [&](std::ostream& os) { write_yade_snippet(os, sim, files[0].filename()); });
  }
  return files;
}

}  // namespace dem
