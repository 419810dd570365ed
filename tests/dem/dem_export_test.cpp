// dem export (export.hpp): the written LAMMPS and Yade files read back to dem's positions, radii,
// masses and box (shortest round-trip text, so exactly), the law and walls of the include file
// and snippet, and bad input named.

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "dem/export.hpp"
#include "dem/output_file.hpp"
#include "dem/protocol.hpp"
#include "test_util.hpp"

namespace dem {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// A gas stepped until some spheres touch (a mean contact diameter from contacts).
Simulation touching_gas() {
  Simulation sim = test::random_gas(300, 0.25, 0.5, 0.0, 0.2, 0.05);
  sim.run(1500);
  return sim;
}

// Lines after the section header `name` (and its blank line), up to the next blank line.
std::vector<std::string> section(const std::string& text, const std::string& name) {
  std::istringstream is(text);
  std::string line;
  while (std::getline(is, line) && line.rfind(name, 0) != 0) {
  }
  std::vector<std::string> out;
  std::getline(is, line);  // blank
  while (std::getline(is, line) && !line.empty()) out.push_back(line);
  return out;
}

// Value of `key = value` (the first word after '=') in the Python snippet.
std::string python_value(const std::string& text, const std::string& key) {
  std::istringstream is(text);
  std::string line;
  while (std::getline(is, line))
    if (line.rfind(key + " = ", 0) == 0) return line.substr(key.size() + 3);
  return "";
}

TEST(DemExport, LammpsDataReadsBackToPositionsRadiiMassesBoxAndVelocities) {
  const Simulation sim = touching_gas();
  const auto dir = test::temp_dir("dem_export_", "lammps");
  const auto files = export_state(sim, ExportFormat::kLammps, dir / "packing.data");
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[1], dir / "packing.in");
  const std::string data = test::read_file(files[0]);
  const Particles& pa = sim.particles();
  const Box& box = sim.box();
  EXPECT_THAT(data, HasSubstr(fmt::format("\n{} atoms\n1 atom types\n", pa.size())));
  std::istringstream bounds(data.substr(data.find("atom types") + 11));
  for (int a = 0; a < 3; ++a) {
    double lo = 0, hi = 0;
    std::string l, h;
    bounds >> lo >> hi >> l >> h;
    EXPECT_EQ(lo, box.walls[2 * a].position) << l;
    EXPECT_EQ(hi, box.walls[2 * a + 1].position) << h;
  }
  const auto atoms = section(data, "Atoms # sphere");
  ASSERT_EQ(atoms.size(), pa.size());
  for (std::size_t p = 0; p < pa.size(); ++p) {
    std::istringstream is(atoms[p]);
    std::size_t id = 0;
    int type = 0;
    double d = 0, rho = 0, x = 0, y = 0, z = 0;
    is >> id >> type >> d >> rho >> x >> y >> z;
    ASSERT_EQ(id, p + 1);
    EXPECT_EQ(type, 1);
    EXPECT_EQ(0.5 * d, pa.radius[p]);
    const double r = pa.radius[p];
    EXPECT_NEAR(rho * 4.0 / 3.0 * std::numbers::pi * r * r * r / pa.mass[p], 1.0, 1e-15);
    EXPECT_EQ(x, pa.position[p].x);
    EXPECT_EQ(y, pa.position[p].y);
    EXPECT_EQ(z, pa.position[p].z);
  }
  const auto velocities = section(data, "Velocities");
  ASSERT_EQ(velocities.size(), pa.size());
  for (std::size_t p = 0; p < pa.size(); ++p) {
    std::istringstream is(velocities[p]);
    std::size_t id = 0;
    Vec3 v, w;
    is >> id >> v.x >> v.y >> v.z >> w.x >> w.y >> w.z;
    EXPECT_EQ(id, p + 1);
    EXPECT_EQ(v.x, pa.velocity[p].x);
    EXPECT_EQ(v.z, pa.velocity[p].z);
    EXPECT_EQ(w.y, pa.angular_velocity[p].y);
  }
}

TEST(DemExport, LammpsIncludeHasTheMeanStiffnessTheWallPlanesTheTimeStepAndSkin) {
  const Simulation sim = touching_gas();
  // The mean contact diameter, independently: over the pairs in contact.
  double sum = 0;
  int contacts = 0;
  const Interactions& in = sim.interactions();
  for (std::size_t k = 0; k < in.first.size(); ++k)
    if (in.state[k].in_contact())
      sum += sim.particles().radius[in.first[k]] + sim.particles().radius[in.second[k]], ++contacts;
  ASSERT_GT(contacts, 0);
  EXPECT_DOUBLE_EQ(mean_contact_diameter(sim), sum / contacts);
  std::ostringstream os;
  write_lammps_input(os, sim, "packing.data");
  const std::string text = os.str();
  const double kn = sim.law().normal_stiffness_per_diameter * mean_contact_diameter(sim);
  EXPECT_THAT(text, HasSubstr(fmt::format("pair_style gran/hooke/history {:.17g} {:.17g} 0 0 "
                                          "0.5 0\n",
                                          kn, 0.5 * kn)));
  EXPECT_THAT(text, HasSubstr("variable data index packing.data\nread_data ${data}\n"));
  for (int a = 0; a < 3; ++a)
    EXPECT_THAT(text, HasSubstr(fmt::format("{}plane {:.17g} {:.17g}\n", "xyz"[a],
                                            sim.box().walls[2 * a].position,
                                            sim.box().walls[2 * a + 1].position)));
  EXPECT_THAT(text, HasSubstr(fmt::format("timestep {:.17g}\n", sim.numerics().time_step)));
  EXPECT_THAT(text, HasSubstr(fmt::format("neighbor {:.17g} bin\n", sim.numerics().verlet_skin)));
}

TEST(DemExport, YadeSpheresReadBackAndTheSnippetHasTheBoxAndLaw) {
  const Simulation sim = touching_gas();
  const auto dir = test::temp_dir("dem_export_", "yade");
  const auto files = export_state(sim, ExportFormat::kYade, dir / "spheres.txt");
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[1], dir / "spheres.py");
  std::istringstream is(test::read_file(files[0]));
  std::string line;
  std::size_t p = 0;
  const Particles& pa = sim.particles();
  while (std::getline(is, line)) {
    if (line.empty() || line[0] == '#') continue;
    ASSERT_LT(p, pa.size());
    std::istringstream ls(line);
    double x = 0, y = 0, z = 0, r = 0;
    ls >> x >> y >> z >> r;
    EXPECT_EQ(x, pa.position[p].x);
    EXPECT_EQ(y, pa.position[p].y);
    EXPECT_EQ(z, pa.position[p].z);
    EXPECT_EQ(r, pa.radius[p]);
    ++p;
  }
  EXPECT_EQ(p, pa.size());
  const std::string py = test::read_file(files[1]);
  const Box& b = sim.box();
  EXPECT_EQ(python_value(py, "sphere_file"),
            "'spheres.txt'  # x y z r, relative to the working "
            "directory");
  EXPECT_THAT(python_value(py, "box_lo"),
              HasSubstr(fmt::format("({:.17g}, {:.17g}, {:.17g})", b.walls[0].position,
                                    b.walls[2].position, b.walls[4].position)));
  EXPECT_THAT(python_value(py, "box_hi"),
              HasSubstr(fmt::format("({:.17g}, {:.17g}, {:.17g})", b.walls[1].position,
                                    b.walls[3].position, b.walls[5].position)));
  EXPECT_EQ(std::stod(python_value(py, "kn_per_diameter")),
            sim.law().normal_stiffness_per_diameter);
  EXPECT_EQ(std::stod(python_value(py, "friction")), sim.law().friction);
  EXPECT_EQ(std::stod(python_value(py, "time_step")), sim.numerics().time_step);
  EXPECT_THAT(py, HasSubstr("def add_walls(material):"));
}

TEST(DemExport, AnUnknownFormatIsNamedWithTheAllowedOnes) {
  EXPECT_THAT([] { parse_export_format("xyz"); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("--format: 'xyz' is not a format; allowed: lammps, yade")));
}

TEST(DemExport, AnOutputThatItsSecondFileWouldOverwriteIsRefused) {
  EXPECT_THAT([] { export_file_names(ExportFormat::kLammps, "run/packing.in"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("--output: 'run/packing.in'")));
  EXPECT_THAT([] { export_file_names(ExportFormat::kYade, "spheres.py"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("snippet (.py)")));
  EXPECT_THAT([] { export_file_names(ExportFormat::kYade, "dir/"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("is not a file name")));
}

TEST(DemExport, AMissingOrCorruptStateFileIsNamed) {
  const auto dir = test::temp_dir("dem_export_", "bad");
  EXPECT_THAT([&] { load_state_file((dir / "none.state").string()); },
              ThrowsMessage<std::runtime_error>(HasSubstr("cannot open state file")));
  std::ofstream(dir / "junk.state") << "not a state";
  EXPECT_THAT([&] { load_state_file((dir / "junk.state").string()); },
              ThrowsMessage<std::runtime_error>(HasSubstr("junk.state")));
}

TEST(DemExport, AnUnwritableOutputNamesTheFile) {
  const Simulation sim = touching_gas();
  const auto dir = test::temp_dir("dem_export_", "unwritable");
  EXPECT_THAT([&] { export_state(sim, ExportFormat::kLammps, dir / "no" / "p.data"); },
              ThrowsMessage<FileError>(HasSubstr("p.data")));
}

TEST(DemExport, PositionsOfAnotherLengthAreRefused) {
  const Simulation sim = touching_gas();
  const std::vector<Vec3> two(2);
  std::ostringstream os;
  EXPECT_THAT([&] { write_lammps_data(os, sim.particles(), sim.box(), "t", {.position = two}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("the positions has 2 entries")));
}

}  // namespace
}  // namespace dem
