// Scenes, protocols and outputs: validation messages, the shipped scenes, wall stress against
// the Love-Weber contact stress, the strain paths of Eq. 14, and checkpoint restarts.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "dem/measure.hpp"
#include "dem/output.hpp"
#include "dem/protocol.hpp"
#include "dem/scene.hpp"
#include "test_util.hpp"

namespace dem {
namespace {

namespace fs = std::filesystem;

using test::read_file;
using ::testing::AllOf;
using ::testing::HasSubstr;

fs::path temp_dir(const std::string& name) {
  return test::temp_dir("dem_test_", name);
}

using test::BadScene;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

class SceneValidation : public ::testing::TestWithParam<BadScene> {};

TEST_P(SceneValidation, NamesTheKeyAndTheAllowedValues) {
  const auto& c = GetParam();
  EXPECT_THAT(
      [&] { parse_scene(c.text + "\n[[stage]]\ntype = \"save\"\nfile = \"x\"\n", "test.toml"); },
      ThrowsMessage<SceneError>(HasSubstr(c.expected)));
}

INSTANTIATE_TEST_SUITE_P(
    Errors, SceneValidation,
    ::testing::Values(
        BadScene{"MisspeltFriction", "[material]\nfrictoin = 0.3", "unknown key material.frictoin"},
        BadScene{"NegativeFriction", "[material]\nfriction = -0.1",
                 "material.friction = -0.1 is out of range; allowed [0, inf]"},
        BadScene{"FrictionNotANumber", "[material]\nfriction = \"high\"",
                 "material.friction must be a number"},
        BadScene{"ZeroCount", "[sample]\ncount = 0",
                 "sample.count = 0 is out of range; allowed [1, "},
        BadScene{"DiameterMaxBelowMin", "[sample]\ndiameter_min = 2e-5\ndiameter_max = 1e-5",
                 "sample.diameter_max"},
        BadScene{"StateWithCount", "[sample]\nstate = \"a.state\"\ncount = 10",
                 "sample.count cannot be combined"},
        BadScene{"StageDampingOne", "[[stage]]\ntype = \"compress\"\npressure = 1e4\ndamping = 1.0",
                 "stage[0].damping = 1 is out of range; allowed [0, 1)"},
        BadScene{"NumericsDampingOne", "[numerics]\ndamping = 1.0",
                 "numerics.damping = 1 is out of range; allowed [0, 1)"},
        BadScene{"ZeroTimeStepFactor", "[numerics]\ntime_step_factor = 0",
                 "numerics.time_step_factor"},
        BadScene{"UnknownSectionOutputs", "[outputs]\nseries_every = 3", "unknown key outputs"},
        BadScene{"ZeroSeriesEvery", "[output]\nseries_every = 0", "output.series_every = 0"},
        BadScene{"UnknownStageType", "[[stage]]\ntype = \"shear\"",
                 "stage[0].type = \"shear\" is not allowed"},
        BadScene{"CompressWithoutPressure", "[[stage]]\ntype = \"compress\"",
                 "missing required key stage[0].pressure"},
        BadScene{"MisspeltPressure", "[[stage]]\ntype = \"compress\"\npressur = 1e4",
                 "missing required key stage[0].pressure (the table has stage[0].pressur: "
                 "misspelt?)"},
        BadScene{"PressureOnALoadStage",
                 "[[stage]]\ntype = \"load\"\nR = 1\nstrain_rate = 1\ntarget_strain = 0.01\n"
                 "pressure = 3",
                 "unknown key stage[0].pressure"},
        BadScene{"NegativeR",
                 "[[stage]]\ntype = \"load\"\nR = -1\nstrain_rate = 1\ntarget_strain = 0.01",
                 "stage[0].R = -1 is out of range"},
        BadScene{"TomlSyntaxError", "[material\n", "TOML syntax error"},
        BadScene{"TinyDensity", "[material]\ndensity = 1e-300",
                 "material.density = 1e-300 is out of range"},
        BadScene{"TinyNormalStiffness", "[material]\nnormal_stiffness_per_diameter = 1e-30",
                 "material.normal_stiffness_per_diameter = 1e-30 is out of range"},
        BadScene{"TinyDiameters", "[sample]\ndiameter_min = 1e-100\ndiameter_max = 1e-100",
                 "sample.diameter_min = 1e-100 is out of range"},
        BadScene{"SaveToAnAbsolutePath", "[[stage]]\ntype = \"save\"\nfile = \"/tmp/x.state\"",
                 "inside the output"},
        BadScene{"SaveAboveTheOutputDirectory", "[[stage]]\ntype = \"save\"\nfile = \"../x.state\"",
                 "without '..'"},
        BadScene{"SaveToTheOutputDirectory", "[[stage]]\ntype = \"save\"\nfile = \".\"",
                 "inside the output"},
        BadScene{"SaveOverTheSeries", "[[stage]]\ntype = \"save\"\nfile = \"series.csv\"",
                 "would overwrite the run's own output series.csv"},
        BadScene{"SaveIntoTheSnapshots", "[[stage]]\ntype = \"save\"\nfile = \"snapshots/a.state\"",
                 "would overwrite the run's own output snapshots"},
        BadScene{"EmptyStatePath", "[sample]\nstate = \"\"",
                 "sample.state = \"\" must name a file; leave the key out to generate a cloud"},
        BadScene{"EmptyTablePath", "[capillary]\nsuction = 1e3\ntable = \"\"",
                 "capillary.table = \"\" must name a file; leave the key out to use"},
        BadScene{"EmptySaveFile", "[[stage]]\ntype = \"save\"\nfile = \"\"",
                 "stage[0].file must not be empty"}),
    test::bad_scene_name);

// A directory where a scene or state file is meant is named as such, not read as an empty or
// foreign file ("the scene has no [[stage]]", "not a dem state file").
TEST(ScenePaths, ADirectoryIsRefusedAsASceneOrStateFile) {
  const fs::path dir = temp_dir("directory_paths");
  EXPECT_THAT([&] { (void)load_scene(dir.string()); },
              ThrowsMessage<SceneError>(HasSubstr("is a directory, not a TOML file")));
  EXPECT_THAT([&] { (void)load_state_file(dir.string()); },
              ThrowsMessage<std::runtime_error>(HasSubstr("is a directory, not a state file")));
  const Scene scene = parse_scene(
      "[sample]\nstate = \"" + dir.string() + "\"\n[[stage]]\ntype = \"save\"\nfile = \"x\"\n",
      "test.toml");
  EXPECT_THAT([&] { (void)make_simulation(scene); },
              ThrowsMessage<SceneError>(HasSubstr("sample.state = \"" + dir.string() +
                                                  "\" is a directory; it must name a state file")));
  EXPECT_THAT([&] { (void)make_simulation(scene, dir.string()); },
              ThrowsMessage<std::runtime_error>(HasSubstr("is a directory, not a state file")));
  fs::remove_all(dir);
}

// A restart keeps the series rows up to its step in the current columns, matched by name: a
// file written with other columns (e.g. by another version of dem) stays consistent.
TEST(Series, RestartRewritesTheKeptRowsInTheCurrentColumns) {
  const auto dir = temp_dir("series_restart");
  const auto path = dir / "series.csv";
  {
    std::ofstream out(path);
    out << "step,time,p\n0,0,10\n100,0.5,11\n200,1,12\n";
  }
  auto column = [](std::string name) {
    return SeriesColumn{std::move(name), "", "", [](const SeriesContext&) { return 0.0; }};
  };
  SeriesWriter writer({column("step"), column("q"), column("p")});
  writer.open(path, 100);
  writer.flush();
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), "step,q,p\n0,nan,10\n100,nan,11\n");
}

TEST(Scene, NoStagesIsAnError) {
  EXPECT_THROW(parse_scene("[material]\nfriction = 0.3\n", "t"), SceneError);
}

TEST(Scene, EveryShippedSceneParses) {
  int count = 0;
  for (const auto& e : fs::recursive_directory_iterator(DEM_SCENE_DIR)) {
    if (e.path().extension() != ".toml") continue;
    SCOPED_TRACE(e.path().string());
    EXPECT_NO_THROW(load_scene(e.path().string()));
    ++count;
  }
  // default + dry: 16 tests, 4 preparations, Table 4 (1 + 2) + wet: 16 tests, 4 preparations
  EXPECT_GE(count, 1 + 16 + 4 + 3 + 16 + 4);
}

// A small packing (tests/dem/small_packing.toml) that CTest prepares once with the CLI; a
// standalone run of this binary prepares it itself.
class PreparedPacking : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = DEM_FIXTURE_DIR;
    if (fs::exists(dir_ / "prep.state") && fs::exists(dir_ / "series.csv") &&
        fs::last_write_time(dir_ / "prep.state") >
            fs::last_write_time(DEM_TEST_DIR "/small_packing.toml")) {
      state_ = (dir_ / "prep.state").string();
      return;
    }
    dir_ = temp_dir("prep");
    owned_ = true;
    RunOptions opt;
    opt.output_dir = dir_;
    opt.progress = false;
    Runner runner(load_scene(DEM_TEST_DIR "/small_packing.toml"), opt);
    ASSERT_TRUE(runner.run());
    state_ = (dir_ / "prep.state").string();
  }
  static void TearDownTestSuite() {
    if (owned_) fs::remove_all(dir_);
  }

  static inline bool owned_ = false;
  static fs::path dir_;
  static std::string state_;
};
fs::path PreparedPacking::dir_;
std::string PreparedPacking::state_;

TEST_F(PreparedPacking, WallStressMatchesLoveWeberStressWithinOnePercent) {
  std::ifstream in(state_, std::ios::binary);
  const Simulation sim = Simulation::load(in);
  const Measurement m = measure(sim);
  ASSERT_LT(m.unbalanced_force_ratio, 0.005);
  ASSERT_NEAR(m.p, 10e3, 0.005 * 10e3);
  for (int a = 0; a < 3; ++a)
    EXPECT_NEAR(m.contact_stress.diag(a), m.wall_stress[a], 0.01 * m.wall_stress[a]) << a;
  // Isotropic preparation: shear components small against p.
  EXPECT_LT(std::abs(m.contact_stress.xy), 0.05 * m.p);
  EXPECT_LT(m.stress_mismatch, 0.01);
  EXPECT_GT(m.coordination, 4.0);
  EXPECT_LT(m.porosity, 0.5);  // 250 spheres: the wall layers weigh heavily
}

class LoadingPath : public PreparedPacking, public ::testing::WithParamInterface<double> {};

TEST_P(LoadingPath, FollowsEquation14) {
  const double r = GetParam();
  const std::string text = "[sample]\nstate = \"" + state_ +
                           "\"\n[output]\nprogress_seconds = 0\n[[stage]]\ntype = \"load\"\n"
                           "R = " +
                           std::to_string(r) + "\nstrain_rate = 5.0\ntarget_strain = 2e-3\n";
  RunOptions opt;
  opt.write_files = false;
  opt.progress = false;
  Runner runner(parse_scene(text, "load"), opt);
  ASSERT_TRUE(runner.run());
  const Box& box = runner.simulation().box();
  std::array<double, 3> e{};
  for (int a = 0; a < 3; ++a)
    e[a] = std::log(runner.protocol().reference_length[a] / box.length(a));
  const double en = std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
  // Ends on the first step past the target: overshoot below one strain increment.
  EXPECT_GE(en, 2e-3);
  EXPECT_LT(en - 2e-3, 5.0 * runner.simulation().numerics().time_step * 1.01);
  EXPECT_NEAR(e[1], e[2], 1e-9);
  if (r == 0.0) {
    EXPECT_EQ(e[0], 0.0);
    EXPECT_GT(e[2], 0.0);
  } else {
    EXPECT_GT(e[0], 0.0);
    // dε1 + 2R dε3 = 0, up to the O(ε̇ dt) difference between log and linear increments.
    EXPECT_NEAR(e[0] + 2.0 * r * e[2], 0.0, 1e-6 * e[0]);
  }
}

INSTANTIATE_TEST_SUITE_P(PaperPaths, LoadingPath, ::testing::Values(0.0, 0.2, 1.0, 5.0),
                         [](const auto& param_info) {
                           std::string name = "R" + std::to_string(param_info.param);
                           std::replace(name.begin(), name.end(), '.', '_');
                           return name;
                         });

TEST_F(PreparedPacking, CheckpointRestartReproducesTheUninterruptedRun) {
  const std::string text = "[sample]\nstate = \"" + state_ +
                           "\"\n[output]\nseries_every = 100\nprogress_seconds = 0\n"
                           "[[stage]]\ntype = \"compress\"\nfriction = 0.5\npressure = 10e3\n"
                           "unbalanced_force = 0.02\nstress_tolerance = 0.02\ncheck_every = 500\n"
                           "damping = 0.2\n"
                           "[[stage]]\ntype = \"load\"\nR = 0.2\nstrain_rate = 5.0\n"
                           "target_strain = 2e-3\n";
  const fs::path whole = temp_dir("whole"), split = temp_dir("split");
  RunOptions opt;
  opt.progress = false;
  opt.output_dir = whole;
  std::int64_t start = 0;
  {
    Runner r(parse_scene(text, "restart"), opt);
    start = r.simulation().step_count();
    ASSERT_TRUE(r.run());
    ASSERT_GT(r.simulation().step_count() - start, 1500);
    EXPECT_EQ(r.simulation().numerics().damping, 0.2);  // the stage's, kept by the next one
  }
  opt.output_dir = split;
  opt.stop_after_steps = 1234;  // mid-stage, between series rows
  {
    Runner r(parse_scene(text, "restart"), opt);
    EXPECT_FALSE(r.run());
    EXPECT_EQ(r.simulation().step_count(), start + 1234);
  }
  opt.stop_after_steps = -1;
  opt.restart_file = (split / "checkpoint.state").string();
  {
    Runner r(parse_scene(text, "restart"), opt);
    ASSERT_TRUE(r.run());
  }
  EXPECT_EQ(read_file(whole / "final.state"), read_file(split / "final.state"));
  // State files are written to a temporary and renamed into place: none is left behind.
  for (const auto& e : fs::directory_iterator(whole))
    EXPECT_NE(e.path().extension(), ".tmp") << e.path();
  const std::string series = read_file(whole / "series.csv");
  EXPECT_GT(std::count(series.begin(), series.end(), '\n'), 10);
  EXPECT_EQ(series, read_file(split / "series.csv"));
  // A checkpoint refuses a different scene.
  opt.restart_file = (split / "checkpoint.state").string();
  EXPECT_THROW(Runner(parse_scene(text + "\n# edited\n", "other"), opt), std::runtime_error);
  fs::remove_all(whole);
  fs::remove_all(split);
}

// A checkpoint is sealed like a state file (XXH3-64 of all its bytes): a flipped bit anywhere,
// in the protocol fields, the series length or the state, is refused on restart.
TEST(Checkpoint, EveryFlippedByteIsRefusedOnRestart) {
  const std::string text =
      "[sample]\ncount = 30\nseed = 3\n[output]\nseries_every = 10\nsnapshots = false\n"
      "progress_seconds = 0\n[[stage]]\ntype = \"compress\"\npressure = 1e3\n";
  const Scene scene = parse_scene(text, "flips");
  const fs::path dir = temp_dir("checkpoint_flips");
  RunOptions opt;
  opt.progress = false;
  opt.output_dir = dir;
  opt.stop_after_steps = 60;
  {
    Runner r(scene, opt);
    EXPECT_FALSE(r.run());
  }
  const std::string bytes = read_file(dir / "checkpoint.state");
  ASSERT_GT(bytes.size(), 1000u);
  opt.stop_after_steps = -1;
  opt.write_files = false;  // reads the checkpoint only
  opt.restart_file = (dir / "flipped.state").string();
  int loaded = 0;
  for (std::size_t at = 0; at < bytes.size() && loaded < 10; ++at) {
    std::string flipped = bytes;
    flipped[at] = static_cast<char>(flipped[at] ^ (1 << (at % 8)));  // every bit position
    std::ofstream(opt.restart_file, std::ios::binary) << flipped;
    try {
      Runner r(scene, opt);
      ADD_FAILURE() << "byte " << at << " flipped, the checkpoint loaded";
      ++loaded;
    } catch (const std::runtime_error& e) {
      if (at == bytes.size() / 2) {
        EXPECT_THAT(e.what(), AllOf(HasSubstr("flipped.state"), HasSubstr("checksum mismatch")));
      }
    }
  }
  std::ofstream(opt.restart_file, std::ios::binary) << bytes;
  EXPECT_NO_THROW(Runner(scene, opt));
  fs::remove_all(dir);
}

TEST_F(PreparedPacking, SeriesHasDocumentedColumnsAndSnapshotsOpen) {
  const std::string series = read_file(dir_ / "series.csv");
  const std::string header = series.substr(0, series.find('\n'));
  for (const char* col :
       {"step",       "time",    "eps1",    "eps2",       "eps3",           "eps_v",
        "eps_norm",   "sigma11", "sigma22", "sigma33",    "scont11",        "scont23",
        "p",          "q",       "p_cont",  "q_cont",     "porosity",       "coordination",
        "n_contacts", "e_el",    "lambda",  "unbalanced", "kinetic_energy", "stress_mismatch"})
    EXPECT_NE(("," + header + ",").find(std::string(",") + col + ","), std::string::npos) << col;
  EXPECT_TRUE(fs::exists(dir_ / "snapshots.pvd"));
  const std::string vtu = read_file(dir_ / "snapshots" / "particles_00001.vtu");
  EXPECT_NE(vtu.find("NumberOfPoints=\"250\""), std::string::npos);
}

}  // namespace
}  // namespace dem
