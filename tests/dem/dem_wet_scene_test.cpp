// Wet scenes: the [capillary] keys and their messages, the suction schedule, table slices
// generated without margin, tables that do not cover the scene, are directories or give no
// force, and that a dry scene opens no table.

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>

#include "dem/capillary.hpp"
#include "dem/protocol.hpp"
#include "dem/scene.hpp"
#include "dem/wet.hpp"
#include "pendular/threads.hpp"
#include "tables/table_file.hpp"
#include "test_util.hpp"
#include "wet_fixture.hpp"

namespace dem {
namespace {

namespace fs = std::filesystem;

using test::wet_scene_text;
using test::wet_temp_dir;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

class WetSceneRun : public test::WetFixture {};

const std::string kSave = "\n[[stage]]\ntype = \"save\"\nfile = \"x\"\n";

TEST_F(WetSceneRun, ASliceGeneratedWithoutMarginCoversTheScene) {
  // capillary.generate.margin = 0 is allowed: the generated file must still cover the range
  // that setup_capillarity() then asks of it, and be accepted when read back.
  CapillarySpec spec = spec_;
  spec.range_margin = 0.0;
  spec.ratio_nodes = 4;
  spec.suction_nodes = 4;  // gap nodes as the fixture's: fewer would be refused as too coarse
  const fs::path dir = wet_temp_dir("margin0");
  spec.table = (dir / "slice.h5").string();
  CapillarySetup s;
  ASSERT_NO_THROW(s = setup_capillarity(spec, r_min_, r_max_, dir, false));
  EXPECT_TRUE(s.generated);
  EXPECT_TRUE(s.table->covers(s.range));
  ASSERT_NO_THROW(s = setup_capillarity(spec, r_min_, r_max_, dir, false));  // read back
  EXPECT_FALSE(s.generated);
  fs::remove_all(dir);
}

TEST_F(WetSceneRun, DryScenesOpenNoTableAndWetScenesDo) {
  RunOptions opt;
  opt.write_files = false;
  opt.progress = false;
  opt.threads = 1;
  const std::string stage =
      "[[stage]]\ntype = \"compress\"\npressure = 10e3\ncheck_every = 50\nmax_steps = 100\n";
  const std::int64_t before = table_files_opened();
  {
    Runner dry(parse_scene("[sample]\nstate = \"" + wet_state_.string() + "\"\n" + stage, "dry"),
               opt);
    EXPECT_EQ(dry.capillary(), nullptr);
    dry.run();
    // A wet saved state loaded by a dry scene loses its bridges.
    EXPECT_FALSE(dry.simulation().capillary_on());
    for (const PairState& s : dry.simulation().interactions().state) EXPECT_FALSE(s.has_bridge());
  }
  EXPECT_EQ(table_files_opened(), before);
  {
    Runner wet(parse_scene(wet_scene_text(wet_state_.string(), spec_.table, 0.1, stage), "wet"),
               opt);
    ASSERT_NE(wet.capillary(), nullptr);
    EXPECT_TRUE(wet.simulation().capillary_on());
  }
  EXPECT_EQ(table_files_opened(), before + 1);
}

TEST_F(WetSceneRun, AContactStressTargetBelowTheBridgesPullEndsTheStageUnmet) {
  // The dry packing wetted at 25 kPa holds itself together with σ^cap ≈ -6 kPa: a σ^cont target
  // of 1 kPa needs walls that pull. The stage ends, not met, once the packing is in equilibrium
  // off the walls, instead of running to max_steps.
  RunOptions opt;
  opt.write_files = false;
  opt.progress = false;
  opt.threads = 1;
  const std::int64_t max_steps = 1000000;
  const std::string stage = fmt::format(
      "[[stage]]\ntype = \"compress\"\nname = \"wet\"\ncapillary = true\nstress = \"contact\"\n"
      "pressure = 1e3\nmax_strain_rate = 10.0\nunbalanced_force = 0.005\n"
      "stress_tolerance = 0.005\nmax_steps = {}\n",
      max_steps);
  Runner r(parse_scene(wet_scene_text(dry_state_.string(), spec_.table, 0.1, stage), "pull"), opt);
  const std::int64_t start = r.simulation().step_count();
  ::testing::internal::CaptureStderr();
  const bool met = r.run();
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_FALSE(met);
  EXPECT_LT(r.simulation().step_count() - start, max_steps / 10);
  EXPECT_THAT(err, AllOf(HasSubstr("stage 0 (wet) stopped before its end criterion"),
                         HasSubstr("walls would have to pull")));
  for (int a = 0; a < 3; ++a) EXPECT_EQ(r.simulation().box().wall_stress(a), 0.0) << a;
}

TEST_F(WetSceneRun, ARunWhoseBridgeLookupsFailStops) {
  // A table whose nodes all failed covers the scene's range but gives no force: the run must
  // stop with an error rather than finish as a dry run under a wet label.
  tables::TableSet set = tables::read_table_file(spec_.table);
  for (tables::BridgeTable& t : set.tables())
    for (int i = 0; i < t.ratio_size(); ++i)
      for (int j = 0; j < t.suction_size(); ++j)
        for (int k = 0; k < t.w_size(); ++k)
          t.set_node_status(i, j, k, tables::NodeStatus::kSolverFailure);
  const fs::path dir = wet_temp_dir("failed_table");
  const fs::path table = dir / "failed.h5";
  tables::write_table_file(table, set);
  RunOptions opt;
  opt.write_files = false;
  opt.progress = false;
  opt.threads = 1;
  const std::string text =
      wet_scene_text(wet_state_.string(), table.string(), 0.1,
                     "[[stage]]\ntype = \"load\"\nR = 1\nstrain_rate = 1\ntarget_strain = 0.01\n");
  EXPECT_THAT(
      [&] {
        Runner r(parse_scene(text, "failed"), opt);
        r.run();
      },
      ThrowsMessage<std::runtime_error>(HasSubstr("bridge force lookups failed")));
  fs::remove_all(dir);
}

TEST_F(WetSceneRun, ATableThatDoesNotCoverTheSceneIsASceneError) {
  RunOptions opt;
  opt.write_files = false;
  opt.progress = false;
  opt.threads = 1;
  std::string text = wet_scene_text(wet_state_.string(), spec_.table, 0.1,
                                    "[[stage]]\ntype = \"save\"\nfile = \"x\"\n");
  text.replace(text.find("25e3"), 4, "125e3");
  EXPECT_THAT(
      [&] { Runner r(parse_scene(text, "uncovered"), opt); },
      ThrowsMessage<SceneError>(AllOf(HasSubstr("capillary.table"), HasSubstr("does not cover"))));
}

// capillary.suction and Runner::set_suction (pendular.Simulation.set_suction) take
// [0, CapillarySpec::kMaxSuction].
TEST_F(WetSceneRun, SuctionIsAllowedUpToTheSceneLimitInTheFileAndInARun) {
  constexpr double kMax = CapillarySpec::kMaxSuction;
  const double above = std::nextafter(kMax, std::numeric_limits<double>::infinity());
  const std::string range = fmt::format("is out of range; allowed [0, {:g}] Pa", kMax);
  const auto scene = [](double suction) {
    return fmt::format("[capillary]\nsuction = [[0.0, 1e3], [1.0, {:.17g}]]", suction) + kSave;
  };
  EXPECT_EQ(parse_scene(scene(kMax), "max").capillary.suction_max(), kMax);
  EXPECT_THAT([&] { parse_scene(scene(above), "above"); },
              ThrowsMessage<SceneError>(HasSubstr(
                  "capillary.suction[1] suction = " + fmt::format("{:g} ", above) + range)));
  RunOptions opt;
  opt.write_files = false;
  opt.progress = false;
  opt.threads = 1;
  Runner r(parse_scene(wet_scene_text(wet_state_.string(), spec_.table, 0.1, kSave), "run"), opt);
  EXPECT_THAT([&] { r.set_suction(above); }, ThrowsMessage<std::invalid_argument>(HasSubstr(
                                                 fmt::format("suction = {:g} ", above) + range)));
}

class WetSceneValidation : public ::testing::TestWithParam<test::BadScene> {};

TEST_P(WetSceneValidation, NamesTheKeyAndTheAllowedValues) {
  const auto& c = GetParam();
  EXPECT_THAT([&] { parse_scene(c.text, "test.toml"); },
              ThrowsMessage<SceneError>(HasSubstr(c.expected)));
}

INSTANTIATE_TEST_SUITE_P(
    Errors, WetSceneValidation,
    ::testing::Values(
        test::BadScene{"MisspeltSurfaceTension",
                       "[capillary]\nsuction = 1e3\nsurface_tensoin = 0.07" + kSave,
                       "unknown key capillary.surface_tensoin"},
        test::BadScene{"TableWithoutSuction", "[capillary]\ntable = \"t.h5\"" + kSave,
                       "missing required key capillary.suction"},
        test::BadScene{"NegativeSuction", "[capillary]\nsuction = -5.0" + kSave,
                       "capillary.suction = -5 is out of range; allowed [0, 1e+08] Pa"},
        test::BadScene{"ContactAngleAbove80Degrees",
                       "[capillary]\nsuction = 1e3\ncontact_angle = 90" + kSave,
                       "capillary.contact_angle = 90 is out of range; allowed [0, 80]"},
        test::BadScene{"ZeroSurfaceTension",
                       "[capillary]\nsuction = 1e3\nsurface_tension = 0" + kSave,
                       "capillary.surface_tension = 0 is out of range"},
        test::BadScene{"SuctionTimesNotIncreasing",
                       "[capillary]\nsuction = [[0.0, 1e3], [0.0, 2e3]]" + kSave,
                       "capillary.suction times must increase strictly"},
        test::BadScene{"SuctionEntryNotAPair", "[capillary]\nsuction = [[0.0, 1e3, 5.0]]" + kSave,
                       "capillary.suction[0] must be a [time, suction] pair"},
        test::BadScene{"SuctionNotANumber", "[capillary]\nsuction = \"high\"" + kSave,
                       "capillary.suction must be a number"},
        test::BadScene{"TooFewGapNodes",
                       "[capillary]\nsuction = 1e3\n[capillary.generate]\ngap_nodes = 2" + kSave,
                       "capillary.generate.gap_nodes = 2 is out of range"},
        test::BadScene{"UnknownGenerateKey",
                       "[capillary]\nsuction = 1e3\n[capillary.generate]\nnodes = 2" + kSave,
                       "unknown key capillary.generate.nodes"},
        test::BadScene{"CapillaryStageWithoutSection",
                       "[[stage]]\ntype = \"compress\"\npressure = 1e3\ncapillary = true",
                       "stage[0].capillary needs a [capillary] section"},
        test::BadScene{
            "WithinRuptureWithCapillarityOff",
            "[capillary]\nsuction = 1e3\n[[stage]]\ntype = \"compress\"\npressure = 1e3\n"
            "capillary = false\nbridges = \"within_rupture\"",
            "stage[0].bridges = \"within_rupture\" needs capillarity on"},
        test::BadScene{
            "UnknownBridgesMode",
            "[capillary]\nsuction = 1e3\n[[stage]]\ntype = \"compress\"\npressure = 1e3\n"
            "bridges = \"all\"",
            "stage[0].bridges = \"all\" is not allowed; allowed: contact, within_rupture"},
        test::BadScene{"UnknownStressMode",
                       "[[stage]]\ntype = \"compress\"\npressure = 1e3\nstress = \"walls\"",
                       "stage[0].stress = \"walls\" is not allowed; allowed: total, contact"},
        test::BadScene{"StressOnALoadStage",
                       "[[stage]]\ntype = \"load\"\nR = 1\nstrain_rate = 1\ntarget_strain = 0.01\n"
                       "stress = \"contact\"",
                       "unknown key stage[0].stress"}),
    test::bad_scene_name);

// capillary.surface_tension takes (0, Capillarity::kMaxSurfaceTension], the pair style's range.
TEST(WetScene, SurfaceTensionIsAllowedUpToTheCapillarityLimit) {
  constexpr double kMax = Capillarity::kMaxSurfaceTension;
  const auto scene = [](double gamma) {
    return fmt::format("[capillary]\nsuction = 1e3\nsurface_tension = {:.17g}", gamma) + kSave;
  };
  EXPECT_EQ(parse_scene(scene(kMax), "max").capillary.surface_tension, kMax);
  const double above = std::nextafter(kMax, std::numeric_limits<double>::infinity());
  EXPECT_THAT(
      [&] { parse_scene(scene(above), "above"); },
      ThrowsMessage<SceneError>(HasSubstr(fmt::format(
          "capillary.surface_tension = {:g} is out of range; allowed (0, {:g}]", above, kMax))));
}

// numerics.threads and capillary.generate.threads take [0, pendular::kMaxThreads], as the
// command lines' -j.
TEST(WetScene, ThreadCountsAreAllowedUpToTheSharedBound) {
  constexpr int kMax = pendular::kMaxThreads;
  const auto scene = [](int numerics, int generate) {
    return fmt::format(
               "[numerics]\nthreads = {}\n[capillary]\nsuction = 1e3\n"
               "[capillary.generate]\nthreads = {}",
               numerics, generate) +
           kSave;
  };
  const Scene sc = parse_scene(scene(kMax, kMax), "max");
  EXPECT_EQ(sc.threads, kMax);
  EXPECT_EQ(sc.capillary.generate_threads, kMax);
  EXPECT_THAT([&] { parse_scene(scene(kMax + 1, 0), "above"); },
              ThrowsMessage<SceneError>(HasSubstr(fmt::format(
                  "numerics.threads = {} is out of range; allowed [0, {}]", kMax + 1, kMax))));
  EXPECT_THAT(
      [&] { parse_scene(scene(0, kMax + 1), "above"); },
      ThrowsMessage<SceneError>(HasSubstr(fmt::format(
          "capillary.generate.threads = {} is out of range; allowed [0, {}]", kMax + 1, kMax))));
}

// capillary.table naming a directory says so, rather than that there is no such file.
TEST(WetScene, ATableThatIsADirectoryIsReportedAsOne) {
  CapillarySpec spec = parse_scene("[capillary]\nsuction = 1e3" + kSave, "dir").capillary;
  const fs::path dir = wet_temp_dir("table_dir");
  spec.table = dir.string();
  EXPECT_THAT([&] { setup_capillarity(spec, 1e-3, 2e-3, dir, false); },
              ThrowsMessage<std::runtime_error>(
                  HasSubstr("'" + dir.string() + "': is a directory, not a table file")));
  fs::remove_all(dir);
}

TEST(WetScene, SuctionScheduleIsPiecewiseLinearAndHeldAtItsEnds) {
  const Scene sc = parse_scene(
      "[capillary]\nsuction = [[1.0, 10.0], [3.0, 30.0], [4.0, 20.0]]" + kSave, "schedule");
  const CapillarySpec& c = sc.capillary;
  EXPECT_EQ(c.suction_at(0.0), 10.0);
  EXPECT_EQ(c.suction_at(1.0), 10.0);
  EXPECT_DOUBLE_EQ(c.suction_at(2.0), 20.0);
  EXPECT_DOUBLE_EQ(c.suction_at(3.5), 25.0);
  EXPECT_EQ(c.suction_at(9.0), 20.0);
  EXPECT_EQ(c.suction_min(), 10.0);
  EXPECT_EQ(c.suction_max(), 30.0);
  EXPECT_FALSE(c.constant_suction());
  // Without stage switches, capillarity is on from the start; with them, as switched.
  EXPECT_TRUE(sc.capillary_on_at(0));
  const Scene sw = parse_scene(
      "[capillary]\nsuction = 1e3\n[[stage]]\ntype = \"compress\"\npressure = 1e3\n"
      "capillary = false\n[[stage]]\ntype = \"compress\"\npressure = 1e3\n"
      "[[stage]]\ntype = \"compress\"\npressure = 1e3\ncapillary = true\n",
      "switches");
  EXPECT_FALSE(sw.capillary_on_at(0));
  EXPECT_FALSE(sw.capillary_on_at(1));
  EXPECT_TRUE(sw.capillary_on_at(2));
}

}  // namespace
}  // namespace dem
