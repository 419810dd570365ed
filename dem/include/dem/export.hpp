#pragma once
// A dem state written for another DEM engine (`dem export`, docs/dem-cli.md): LAMMPS's data file
// (atom_style sphere) with an include file of the walls and contact law, or Yade's sphere text
// (x y z r per line, as yade.ymport.text reads it) with a Python snippet of the walls.

#include <filesystem>
#include <iosfwd>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "dem/simulation.hpp"

namespace dem {

enum class ExportFormat { kLammps, kYade };

/// "lammps" or "yade"; throws std::invalid_argument naming --format and the allowed values.
ExportFormat parse_export_format(std::string_view name);

/// Mean contact diameter D̄ (m): the mean of r_i + r_j over the sphere-sphere contacts, or the
/// mean sphere diameter when none touches. The one stiffness of a LAMMPS input is k_n/D̄ · D̄.
double mean_contact_diameter(const Simulation& sim);

/// What the LAMMPS data file holds besides dem's spheres and box. Empty spans take the
/// particles' own values; velocities are written only when `velocity` (and then also
/// `angular_velocity`) is given or `velocities` is set (dem's leapfrog values v(t - dt/2)).
struct LammpsAtoms {
  std::span<const Vec3> position = {};          ///< m, one per sphere, or empty
  std::span<const Vec3> velocity = {};          ///< m/s, one per sphere, or empty
  std::span<const Vec3> angular_velocity = {};  ///< rad/s, one per sphere, or empty
  bool velocities = false;                      ///< write the particles' velocities
};

/// LAMMPS data file, atom_style sphere: the box is the walls' planes, one atom type, per atom
/// "ID 1 diameter density x y z" with the density mass / volume (dem's masses exactly), IDs from
/// 1 in dem's order. Throws std::invalid_argument if a span has not one entry per sphere.
void write_lammps_data(std::ostream& os, const Particles& particles, const Box& box,
                       std::string_view title, const LammpsAtoms& atoms = {});

/// LAMMPS include file for the data file `data_file`: units si, the atom and comm settings of
/// granular spheres, read_data, pair gran/hooke/history with one k_n = k_n/D̄ · D̄
/// (mean_contact_diameter), k_t = ratio · k_n, μ, no viscosity; the six walls as fix wall/gran
/// planes (k_n likewise, μ_wall, no viscosity, fixed); the time step; dem's skin as neighbor.
/// The per-pair stiffness of dem and its walls' k_n/D̄ · 2r become that one mean stiffness.
void write_lammps_input(std::ostream& os, const Simulation& sim,
                        const std::filesystem::path& data_file);

/// Yade sphere text: "x y z r" per sphere, in dem's order, after '#' comment lines.
void write_yade_spheres(std::ostream& os, const Particles& particles, std::string_view title);

/// Python snippet for Yade: the sphere file, the box bounds, dem's law (k_n/D̄, k_t/k_n, μ,
/// μ_wall), the spheres' mean density (mass / volume), dt, the Verlet skin, and
/// add_walls(material) appending the six walls (yade.utils.wall planes, each facing the spheres)
/// and returning their ids.
void write_yade_snippet(std::ostream& os, const Simulation& sim,
                        const std::filesystem::path& sphere_file);

/// The files `dem export` writes for `output`: LAMMPS, `output` (data) and `output` with the
/// extension .in (include file); Yade, `output` (spheres) and `output` with the extension .py.
/// Throws std::invalid_argument when the second name would be `output` itself.
std::vector<std::filesystem::path> export_file_names(ExportFormat format,
                                                     const std::filesystem::path& output);

/// Writes a state in `format` to the files of export_file_names (each atomically; FileError
/// names a file that cannot be written). Returns their paths.
std::vector<std::filesystem::path> export_state(const Simulation& sim, ExportFormat format,
                                                const std::filesystem::path& output);

}  // namespace dem
