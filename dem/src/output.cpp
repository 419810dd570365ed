#include "dem/output.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "dem/menisci_overlaps.hpp"
#include "dem/scene.hpp"

namespace dem {

std::vector<SeriesColumn> default_series_columns() {
  using C = const SeriesContext&;
  std::vector<SeriesColumn> c;
  auto add = [&](std::string name, std::string unit, std::string description,
                 std::function<double(C)> f) {
    c.push_back({std::move(name), std::move(unit), std::move(description), std::move(f)});
  };
  add("step", "-", "time step index", [](C x) { return static_cast<double>(x.sim.step_count()); });
  add("time", "s", "simulated time", [](C x) { return x.sim.time(); });
  add("stage", "-", "index of the protocol stage (0-based)",
      [](C x) { return static_cast<double>(x.stage); });
  add("eps1", "-", "log strain along x (axis 1), compression positive",
      [](C x) { return x.strain[0]; });
  add("eps2", "-", "log strain along y", [](C x) { return x.strain[1]; });
  add("eps3", "-", "log strain along z", [](C x) { return x.strain[2]; });
  add("eps_v", "-", "volumetric strain eps1 + eps2 + eps3 (Eq. 15)",
      [](C x) { return x.strain[0] + x.strain[1] + x.strain[2]; });
  add("eps_norm", "-", "||eps|| = sqrt(eps1^2 + eps2^2 + eps3^2) (Eq. 16)", [](C x) {
    return std::sqrt(x.strain[0] * x.strain[0] + x.strain[1] * x.strain[1] +
                     x.strain[2] * x.strain[2]);
  });
  add("sigma11", "Pa", "wall stress along x", [](C x) { return x.m.wall_stress[0]; });
  add("sigma22", "Pa", "wall stress along y", [](C x) { return x.m.wall_stress[1]; });
  add("sigma33", "Pa", "wall stress along z", [](C x) { return x.m.wall_stress[2]; });
  add("scont11", "Pa", "contact stress (Eq. 3) xx", [](C x) { return x.m.contact_stress.xx; });
  add("scont22", "Pa", "contact stress yy", [](C x) { return x.m.contact_stress.yy; });
  add("scont33", "Pa", "contact stress zz", [](C x) { return x.m.contact_stress.zz; });
  add("scont12", "Pa", "contact stress xy", [](C x) { return x.m.contact_stress.xy; });
  add("scont13", "Pa", "contact stress xz", [](C x) { return x.m.contact_stress.xz; });
  add("scont23", "Pa", "contact stress yz", [](C x) { return x.m.contact_stress.yz; });
  add("p", "Pa", "mean wall stress (Eq. 19)", [](C x) { return x.m.p; });
  add("q", "Pa", "sigma11 - (sigma22 + sigma33)/2 (Eq. 20)", [](C x) { return x.m.q; });
  add("p_cont", "Pa", "mean contact stress (Eq. 17)", [](C x) { return x.m.p_cont; });
  add("q_cont", "Pa", "scont11 - (scont22 + scont33)/2 (Eq. 18)", [](C x) { return x.m.q_cont; });
  add("q_cont_mises", "Pa", "sqrt(3 J2) of scont (frame independent)",
      [](C x) { return x.m.q_cont_mises; });
  add("scont_I", "Pa", "largest principal value of scont",
      [](C x) { return x.m.principal_cont[0]; });
  add("scont_II", "Pa", "middle principal value of scont",
      [](C x) { return x.m.principal_cont[1]; });
  add("scont_III", "Pa", "smallest principal value of scont",
      [](C x) { return x.m.principal_cont[2]; });
  add("porosity", "-", "n = 1 - V_s/V (Eq. 11)", [](C x) { return x.m.porosity; });
  add("coordination", "-", "z_c without rattlers (Eq. 12)", [](C x) { return x.m.coordination; });
  add("coordination_walls", "-", "z_c with the spheres' wall contacts counted (Yade)",
      [](C x) { return x.m.coordination_walls; });
  add("porosity_inner", "-", "porosity of the box one D_max inside the walls (by centres)",
      [](C x) { return x.m.porosity_inner; });
  add("coordination_inner", "-", "z_c of the spheres with centres in that inner box",
      [](C x) { return x.m.coordination_inner; });
  add("n_contacts", "-", "N_c, sphere-sphere contacts",
      [](C x) { return static_cast<double>(x.m.contacts); });
  add("n_wall_contacts", "-", "sphere-wall contacts",
      [](C x) { return static_cast<double>(x.m.wall_contacts); });
  add("n_rattlers", "-", "N_0 + N_1", [](C x) { return static_cast<double>(x.m.rattlers); });
  add("e_el", "J/m^3", "elastic energy density (Eq. 21)", [](C x) { return x.m.elastic_energy; });
  add("lambda", "-", "dissipation index over the last row interval (Eq. 22)",
      [](C x) { return x.lambda; });
  add("unbalanced", "-", "unbalanced force ratio", [](C x) { return x.m.unbalanced_force_ratio; });
  add("kinetic_energy", "J", "translational + rotational kinetic energy",
      [](C x) { return x.m.kinetic_energy; });
  add("stress_mismatch", "-", "max_a |sigma_aa - scont_aa| / p",
      [](C x) { return x.m.stress_mismatch; });
  add("inertial_number", "-", "max strain rate * mean D * sqrt(rho/p)",
      [](C x) { return x.m.inertial_number; });
  add("volume", "m^3", "box volume", [](C x) { return x.m.volume; });
  add("friction", "-", "current sphere-sphere friction coefficient",
      [](C x) { return x.sim.law().friction; });
  return c;
}

std::vector<SeriesColumn> capillary_series_columns() {
  using C = const SeriesContext&;
  std::vector<SeriesColumn> c;
  auto add = [&](std::string name, std::string unit, std::string description,
                 std::function<double(const CapillaryMeasurement&)> f) {
    c.push_back({std::move(name), std::move(unit), std::move(description),
                 [f = std::move(f)](C x) { return x.cap ? f(*x.cap) : 0.0; }});
  };
  using M = const CapillaryMeasurement&;
  add("suction", "Pa", "imposed suction u_c (0 while capillarity is off)",
      [](M m) { return m.suction; });
  add("n_bridges", "-", "number of capillary bridges",
      [](M m) { return static_cast<double>(m.bridges); });
  add("n_bridges_separated", "-", "bridges between spheres that do not touch (D > 0)",
      [](M m) { return static_cast<double>(m.separated_bridges); });
  add("n_bridges_failed", "-", "bridges whose quantities could not be evaluated",
      [](M m) { return static_cast<double>(m.failed_bridges); });
  add("n_bridges_deep", "-",
      "bridges deeper in overlap than the table covers, held at its deepest gap",
      [](M m) { return static_cast<double>(m.deep_bridges); });
  add("water_volume", "m^3", "V_w, sum of the bridge volumes", [](M m) { return m.water_volume; });
  add("saturation", "-", "S_w = V_w / (V_w + V_n) (Eq. 6)", [](M m) { return m.saturation; });
  const char* comp[6] = {"11", "22", "33", "12", "13", "23"};
  auto sym = [](const Sym3& s, int k) {
    const double v[6] = {s.xx, s.yy, s.zz, s.xy, s.xz, s.yz};
    return v[k];
  };
  for (int k = 0; k < 6; ++k)
    add(std::string("scap") + comp[k], "Pa",
        std::string("capillary stress, Eq. 4 (mu tensors), ") + comp[k],
        [k, sym](M m) { return sym(m.cap_stress, k); });
  for (int k = 0; k < 6; ++k)
    add(std::string("scap_lw") + comp[k], "Pa",
        std::string("capillary stress, Love-Weber of the capillary forces, ") + comp[k],
        [k, sym](M m) { return sym(m.cap_stress_forces, k); });
  add("p_cap", "Pa", "mean of scap (Eq. 4)", [](M m) { return m.p_cap; });
  add("q_cap", "Pa", "scap11 - (scap22 + scap33)/2", [](M m) { return m.q_cap; });
  add("q_cap_mises", "Pa", "sqrt(3 J2) of scap", [](M m) { return m.q_cap_mises; });
  add("scap_I", "Pa", "largest principal value of scap", [](M m) { return m.principal_cap[0]; });
  add("scap_II", "Pa", "middle principal value of scap", [](M m) { return m.principal_cap[1]; });
  add("scap_III", "Pa", "smallest principal value of scap", [](M m) { return m.principal_cap[2]; });
  for (int k = 0; k < 6; ++k)
    add(std::string("scont_eq5_") + comp[k], "Pa",
        std::string("contact stress through Eq. 5, Sigma - scap, ") + comp[k],
        [k, sym](M m) { return sym(m.contact_stress_eq5, k); });
  add("p_cont_eq5", "Pa", "mean of scont_eq5", [](M m) { return m.p_cont_eq5; });
  add("q_cont_eq5", "Pa", "scont_eq5_11 - (scont_eq5_22 + scont_eq5_33)/2",
      [](M m) { return m.q_cont_eq5; });
  add("closure", "-", "max_ij |Sigma - scont - scap|_ij / max(|p|, |p_cont|, |p_cap|) (Eq. 2)",
      [](M m) { return m.closure; });
  add("closure_lw", "-", "same with scap_lw (mechanical equilibrium alone)",
      [](M m) { return m.closure_forces; });
  add("cap_identity", "-",
      "max_ij |scap - Love-Weber of the same evaluation's forces|_ij / max_ij |Love-Weber|",
      [](M m) { return m.identity_residual; });
  add("sbish11", "Pa", "Bishop stress Sigma + u_c S_w (Eq. 23, chi = S_w), 11",
      [](M m) { return m.bishop[0]; });
  add("sbish22", "Pa", "Bishop stress, 22", [](M m) { return m.bishop[1]; });
  add("sbish33", "Pa", "Bishop stress, 33", [](M m) { return m.bishop[2]; });
  add("p_bish", "Pa", "p + u_c S_w", [](M m) { return m.p_bishop; });
  add("q_bish", "Pa", "q (Bishop's stress is the total stress plus an isotropic term)",
      [](M m) { return m.q_bishop; });
  add("menisci_overlaps", "-",
      "pairs of bridges whose wetted caps overlap on a shared sphere (merged menisci)",
      [](M m) { return static_cast<double>(m.menisci_overlaps); });
  add("spheres_with_overlaps", "-", "spheres carrying at least one pair of overlapping caps",
      [](M m) { return static_cast<double>(m.spheres_with_overlaps); });
  add("bridges_in_overlaps", "-", "bridges whose cap overlaps another bridge's cap",
      [](M m) { return static_cast<double>(m.bridges_in_overlaps); });
  return c;
}

namespace {
std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t begin = 0;
  for (std::size_t k = 0; k <= line.size(); ++k) {
    if (k == line.size() || line[k] == ',') {
      fields.push_back(line.substr(begin, k - begin));
      begin = k + 1;
    }
  }
  return fields;
}
}  // namespace

std::string SeriesWriter::header_() const {
  std::string h;
  for (std::size_t k = 0; k < columns_.size(); ++k) h += (k ? "," : "") + columns_[k].name;
  return h + '\n';
}

std::vector<std::string> SeriesWriter::convert_rows_(std::istream& in, const std::string& header,
                                                     std::int64_t keep_until_step,
                                                     std::uint64_t max_rows) {
  // The kept rows are rewritten in this writer's columns, found by name in the old header, so
  // that a restart by a version with other columns keeps a consistent file: a column the old
  // file lacks is nan in its rows.
  const std::vector<std::string> old_names = split_csv(header);
  std::vector<int> from;  // per column: its index in the old rows, or -1
  for (const SeriesColumn& c : columns_) {
    const auto it = std::find(old_names.begin(), old_names.end(), c.name);
    from.push_back(it == old_names.end() ? -1 : static_cast<int>(it - old_names.begin()));
  }
  std::vector<std::string> kept;
  std::string line;
  while (kept.size() < max_rows && std::getline(in, line)) {
    const double step = std::strtod(line.c_str(), nullptr);
    if (keep_until_step >= 0 && !(step <= static_cast<double>(keep_until_step))) continue;
    const std::vector<std::string> values = split_csv(line);
    std::string row;
    for (std::size_t k = 0; k < columns_.size(); ++k) {
      if (k) row += ',';
      const int i = from[k];
      row += i >= 0 && static_cast<std::size_t>(i) < values.size() ? values[i] : "nan";
    }
    kept.push_back(std::move(row));
  }
  return kept;
}

void SeriesWriter::create_(const std::filesystem::path& path,
                           const std::vector<std::string>& kept) {
  out_ = OutputFile::create(path);
  out_->write_record(header_());
  for (const auto& l : kept) out_->write_record(l + '\n');
  rows_ = kept.size();
}

void SeriesWriter::open(const std::filesystem::path& path, std::int64_t keep_until_step) {
  std::vector<std::string> kept;
  if (keep_until_step >= 0) {
    std::ifstream in(path);
    std::string header;
    if (std::getline(in, header))
      kept = convert_rows_(in, header, keep_until_step, std::numeric_limits<std::uint64_t>::max());
  }
  create_(path, kept);
}

void SeriesWriter::resume(const std::filesystem::path& path, std::uint64_t bytes,
                          std::uint64_t rows) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot restart: cannot open the series file " + path.string());
  std::error_code size_error;
  const std::uintmax_t size = std::filesystem::file_size(path, size_error);
  std::string kept(size_error || size < bytes ? 0 : bytes, '\0');
  in.read(kept.data(), static_cast<std::streamsize>(kept.size()));
  const auto lines = static_cast<std::uint64_t>(std::count(kept.begin(), kept.end(), '\n'));
  if (!in || kept.empty() || lines != rows + 1 || kept.back() != '\n')
    throw std::runtime_error(fmt::format(
        "cannot restart: the series file {} does not begin with the {} bytes ({} rows) its "
        "checkpoint records: it was shortened or replaced since",
        path.string(), bytes, rows));
  in.close();
  const std::string header = header_();
  if (kept.compare(0, header.size(), header) == 0) {
    out_ = OutputFile::resume(path, bytes);
    rows_ = rows;
    return;
  }
  std::istringstream old(kept);
  std::string old_header;
  std::getline(old, old_header);
  create_(path, convert_rows_(old, old_header, -1, rows));
}

std::vector<double> SeriesWriter::values(const SeriesContext& ctx) const {
  std::vector<double> out;
  out.reserve(columns_.size());
  for (const SeriesColumn& c : columns_) out.push_back(c.value(ctx));
  return out;
}

void SeriesWriter::write(const SeriesContext& ctx) {
  std::string row;
  for (std::size_t k = 0; k < columns_.size(); ++k) {
    const double v = columns_[k].value(ctx);
    if (k) row += ',';
    // Shortest round-trip form; NaN (undefined λ) is written as nan.
    row += std::isnan(v) ? std::string("nan") : fmt::format("{}", v);
  }
  row += '\n';
  // Whole rows only reach the file, so that a kill at any moment leaves none cut (and a full
  // disk stops the run at the row that did not fit).
  out_->write_record(row);
  ++rows_;
}

namespace {
void data_array(std::ostream& os, const char* name, int components, const auto& emit) {
  os << "        <DataArray type=\"Float64\" Name=\"" << name << "\" NumberOfComponents=\""
     << components << "\" format=\"ascii\">\n";
  emit();
  os << "        </DataArray>\n";
}
}  // namespace

void write_particles_vtu(const std::filesystem::path& path, const Simulation& sim) {
  const Particles& pa = sim.particles();
  const Interactions& in = sim.interactions();
  std::vector<int> contacts(pa.size(), 0);
  for (std::size_t k = 0; k < in.state.size(); ++k)
    if (in.state[k].in_contact()) {
      ++contacts[in.first[k]];
      ++contacts[in.second[k]];
    }
  write_file_atomically(path, [&](std::ostream& os) {
    const std::size_t n = pa.size();
    os << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
          "byte_order=\"LittleEndian\">\n  <UnstructuredGrid>\n    <Piece NumberOfPoints=\""
       << n << "\" NumberOfCells=\"0\">\n      <Points>\n";
    auto vec = [&](const std::vector<Vec3>& v) {
      return [&os, &v] {
        for (const Vec3& a : v) os << fmt::format("{:.9g} {:.9g} {:.9g}\n", a.x, a.y, a.z);
      };
    };
    data_array(os, "position", 3, vec(pa.position));
    os << "      </Points>\n      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
    data_array(os, "radius", 1, [&] {
      for (double r : pa.radius) os << fmt::format("{:.9g}\n", r);
    });
    data_array(os, "velocity", 3, vec(pa.velocity));
    data_array(os, "angular_velocity", 3, vec(pa.angular_velocity));
    data_array(os, "force", 3, vec(pa.force));
    data_array(os, "contacts", 1, [&] {
      for (int c : contacts) os << c << '\n';
    });
    os << "      </PointData>\n      <Cells>\n"
          "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\"></DataArray>\n"
          "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\"></DataArray>\n"
          "        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\"></DataArray>\n"
          "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  });
}

void write_bridges_vtu(const std::filesystem::path& path, const Simulation& sim,
                       const std::vector<BridgeSample>& bridges) {
  const Particles& pa = sim.particles();
  const Interactions& in = sim.interactions();
  write_file_atomically(path, [&](std::ostream& os) {
    const std::size_t n = pa.size(), nb = bridges.size();
    os << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
          "byte_order=\"LittleEndian\">\n  <UnstructuredGrid>\n    <Piece NumberOfPoints=\""
       << n << "\" NumberOfCells=\"" << nb << "\">\n      <Points>\n";
    data_array(os, "position", 3, [&] {
      for (const Vec3& a : pa.position) os << fmt::format("{:.9g} {:.9g} {:.9g}\n", a.x, a.y, a.z);
    });
    os << "      </Points>\n      <CellData Scalars=\"force\">\n";
    auto cell = [&](const char* name, auto value) {
      data_array(os, name, 1, [&] {
        for (const BridgeSample& b : bridges) os << fmt::format("{:.9g}\n", value(b));
      });
    };
    cell("force", [&](const BridgeSample& b) { return in.state[b.pair].bridge_force; });
    cell("volume",
         [](const BridgeSample& b) { return b.ok ? b.q.volume * b.r1 * b.r1 * b.r1 : 0.0; });
    cell("gap", [](const BridgeSample& b) { return b.gap * b.r1; });
    cell("delta1", [](const BridgeSample& b) { return b.ok ? b.q.delta1 : 0.0; });
    cell("delta2", [](const BridgeSample& b) { return b.ok ? b.q.delta2 : 0.0; });
    const MenisciOverlaps overlaps = find_menisci_overlaps(n, bridges);
    data_array(os, "overlaps", 1, [&] {
      for (std::uint32_t c : overlaps.per_bridge) os << c << '\n';
    });
    os << "      </CellData>\n      <Cells>\n"
          "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
    for (const BridgeSample& b : bridges)
      os << in.first[b.pair] << ' ' << in.second[b.pair] << '\n';
    os << "        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" "
          "format=\"ascii\">\n";
    for (std::size_t k = 0; k < nb; ++k) os << 2 * (k + 1) << '\n';
    os << "        </DataArray>\n        <DataArray type=\"UInt8\" Name=\"types\" "
          "format=\"ascii\">\n";
    for (std::size_t k = 0; k < nb; ++k) os << "3\n";  // VTK_LINE
    os << "        </DataArray>\n      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n"
          "</VTKFile>\n";
  });
}

void write_box_vtu(const std::filesystem::path& path, const Box& box) {
  write_file_atomically(path, [&](std::ostream& os) {
    const double x0 = box.walls[0].position, x1 = box.walls[1].position;
    const double y0 = box.walls[2].position, y1 = box.walls[3].position;
    const double z0 = box.walls[4].position, z1 = box.walls[5].position;
    os << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
          "byte_order=\"LittleEndian\">\n  <UnstructuredGrid>\n    <Piece NumberOfPoints=\"8\" "
          "NumberOfCells=\"1\">\n      <Points>\n        <DataArray type=\"Float64\" "
          "NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (const auto& [x, y, z] :
         {std::array{x0, y0, z0}, std::array{x1, y0, z0}, std::array{x1, y1, z0},
          std::array{x0, y1, z0}, std::array{x0, y0, z1}, std::array{x1, y0, z1},
          std::array{x1, y1, z1}, std::array{x0, y1, z1}})
      os << fmt::format("{:.9g} {:.9g} {:.9g}\n", x, y, z);
    os << "        </DataArray>\n      </Points>\n      <CellData>\n"
          "        <DataArray type=\"Float64\" Name=\"wall_stress\" NumberOfComponents=\"3\" "
          "format=\"ascii\">\n"
       << fmt::format("{:.9g} {:.9g} {:.9g}\n", box.wall_stress(0), box.wall_stress(1),
                      box.wall_stress(2))
       << "        </DataArray>\n      </CellData>\n      <Cells>\n"
          "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">0 1 2 3 4 5 6 "
          "7</DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" "
          "format=\"ascii\">8</DataArray>\n        <DataArray type=\"UInt8\" Name=\"types\" "
          "format=\"ascii\">12</DataArray>\n      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n"
          "</VTKFile>\n";
  });
}

std::string snapshot_name(std::int64_t index, bool box) {
  return fmt::format("{}/{}_{:05d}.vtu", output_files::kSnapshots, box ? "box" : "particles",
                     index);
}

std::string bridges_snapshot_name(std::int64_t index) {
  return fmt::format("{}/bridges_{:05d}.vtu", output_files::kSnapshots, index);
}

void write_pvd(const std::filesystem::path& path, const std::vector<SnapshotEntry>& entries,
               bool bridges) {
  write_file_atomically(path, [&](std::ostream& os) {
    os << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  "
          "<Collection>\n";
    for (const auto& e : entries) {
      os << fmt::format("    <DataSet timestep=\"{}\" part=\"0\" file=\"{}\"/>\n", e.time,
                        snapshot_name(e.index, false));
      os << fmt::format("    <DataSet timestep=\"{}\" part=\"1\" file=\"{}\"/>\n", e.time,
                        snapshot_name(e.index, true));
      if (bridges)
        os << fmt::format("    <DataSet timestep=\"{}\" part=\"2\" file=\"{}\"/>\n", e.time,
                          bridges_snapshot_name(e.index));
    }
    os << "  </Collection>\n</VTKFile>\n";
  });
}

}  // namespace dem
