// Yade's convention for the forces of overlapping menisci (capillary.fusion, menisci_fusion.hpp):
// the reduction itself; three- and four-sphere configurations whose caps on the middle sphere
// just overlap or just miss, against the same bridges alone; the wet packing under it, where
// σ^cap is the stress of the reduced forces (the per-bridge identity and Eq. 2 hold) and the
// engine's fusion numbers are the output-step detection's; the scene key.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "dem/capillary_measure.hpp"
#include "dem/menisci_fusion.hpp"
#include "dem/menisci_overlaps.hpp"
#include "dem/scene.hpp"
#include "dem/simulation.hpp"
#include "dem/wet.hpp"
#include "test_util.hpp"
#include "wet_fixture.hpp"

namespace dem {
namespace {

namespace fs = std::filesystem;

using test::fmt_sci;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// --- The reduction.

struct ReductionCase {
  std::string name;
  MenisciFusion mode;
  std::uint32_t fusion_number;
  double expected;  // of an isolated value 6
};

class FusedValue : public ::testing::TestWithParam<ReductionCase> {};

TEST_P(FusedValue, IsYadesReductionOfTheIsolatedForce) {
  const ReductionCase& c = GetParam();
  EXPECT_EQ(fused_value(c.mode, c.fusion_number, 6.0), c.expected);
}

INSTANTIATE_TEST_SUITE_P(
    Modes, FusedValue,
    ::testing::Values(ReductionCase{"NoneKeepsAFusedBridge", MenisciFusion::kNone, 3, 6.0},
                      ReductionCase{"YadeKeepsAnIsolatedBridge", MenisciFusion::kYade, 0, 6.0},
                      ReductionCase{"YadeHalvesOneFusion", MenisciFusion::kYade, 1, 3.0},
                      ReductionCase{"YadeDividesByFusionsPlusOne", MenisciFusion::kYade, 2, 2.0},
                      ReductionCase{"BinaryKeepsAnIsolatedBridge", MenisciFusion::kYadeBinary, 0,
                                    6.0},
                      ReductionCase{"BinaryDropsOneFusion", MenisciFusion::kYadeBinary, 1, 0.0},
                      ReductionCase{"BinaryDropsManyFusions", MenisciFusion::kYadeBinary, 5, 0.0}),
    [](const ::testing::TestParamInfo<ReductionCase>& c) { return c.param.name; });

// --- Partners around a middle sphere.
//
// Sphere 0 (radius R0) at the origin, partners k = 1, 2, ... (radius Rp) in the xy plane at the
// angles α_k from x, all at the gap d = 0.05 R1, bridged with create_bridges_within_rupture().
// Their own table slice (R0, Rp in [1, 1.2] mm, u_c = 73 Pa, s ≈ 1): filling angles of about
// 0.7 rad, so that two caps on the middle sphere can meet while the partners stay more than a
// rupture distance apart (no bridge between them).
constexpr double kRadius = 1e-3;   // m
constexpr double kSuction = 73.0;  // Pa
constexpr double kGap = 0.05;      // D/R1

struct PartnerCase {
  std::string name;
  double middle_radius, partner_radius;  // × kRadius
  // α_k / (δ_a + δ_b), δ the middle sphere's filling angle of a partner's bridge (all equal).
  std::vector<double> angles;
  std::vector<std::uint32_t> fusion_numbers;  // expected, per partner
};

class PartnersAroundTheMiddleSphere : public ::testing::TestWithParam<PartnerCase> {
 protected:
  static void SetUpTestSuite() {
    dir_ = test::temp_dir("dem_fusion_test_", "partners");
    spec_.enabled = true;
    spec_.suction = {{0.0, kSuction}};
    spec_.table = (dir_ / "bridges.h5").string();
    setup_ = setup_capillarity(spec_, kRadius, 1.2 * kRadius, dir_, false);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  // The middle sphere's filling angle (rad) of a bridge between radii r0 (middle) and rp at the
  // gap kGap, from a direct lookup.
  static double middle_filling_angle(double r0, double rp) {
    const double r1 = std::min(r0, rp);
    tables::BridgeQuantities q;
    EXPECT_EQ(setup_.table->lookup(std::max(r0, rp) / r1, kSuction * r1 / spec_.surface_tension,
                                   kGap, {tables::Field::kDelta1, tables::Field::kDelta2}, q),
              tables::LookupStatus::kOk);
    return r0 <= rp ? q.delta1 : q.delta2;
  }

  // Sphere 0 and the partners at `angles` (rad), with bridges and one step of forces. Returns
  // the bridge force (N) of each partner's pair, in partner order.
  static std::vector<double> bridge_forces(double r0, double rp, const std::vector<double>& angles,
                                           MenisciFusion mode,
                                           std::vector<std::uint32_t>* fusion_numbers = nullptr) {
    Particles pa;
    pa.add({}, r0, 2650.0);
    const double distance = r0 + rp + kGap * std::min(r0, rp);
    for (double a : angles)
      pa.add({distance * std::cos(a), distance * std::sin(a), 0.0}, rp, 2650.0);
    Box box;
    for (int a = 0; a < 3; ++a) {
      box.walls[2 * a].position = -20.0 * distance;
      box.walls[2 * a + 1].position = 20.0 * distance;
    }
    ContactLaw law;
    Numerics nu;
    nu.time_step = 0.3 * critical_time_step(pa, law);
    nu.verlet_skin = 0.02 * std::min(r0, rp);
    nu.interaction_margin = 1.05 * setup_.rupture_distance_max;
    nu.threads = 1;
    Simulation sim(std::move(pa), box, law, nu);
    sim.set_menisci_fusion(mode);
    sim.set_capillarity(setup_.table, spec_.surface_tension, kSuction);
    EXPECT_EQ(sim.create_bridges_within_rupture(), static_cast<std::int64_t>(angles.size()))
        << "the partners must be bridged to the middle sphere alone";
    sim.step();
    const Interactions& in = sim.interactions();
    std::vector<double> forces(angles.size(), -1.0);
    if (fusion_numbers) fusion_numbers->assign(angles.size(), 0);
    for (std::size_t k = 0; k < in.first.size(); ++k) {
      if (!in.state[k].has_bridge()) continue;
      EXPECT_EQ(in.first[k], 0u);
      forces.at(in.second[k] - 1) = in.state[k].bridge_force;
      if (fusion_numbers) fusion_numbers->at(in.second[k] - 1) = sim.fusion_numbers()[k];
    }
    return forces;
  }

  static inline fs::path dir_;
  static inline CapillarySpec spec_;
  static inline CapillarySetup setup_;
};

TEST_P(PartnersAroundTheMiddleSphere, GetTheirIsolatedForcesDividedAsYades) {
  const PartnerCase& c = GetParam();
  const double r0 = c.middle_radius * kRadius, rp = c.partner_radius * kRadius;
  const double delta = middle_filling_angle(r0, rp);
  std::vector<double> angles;
  for (double a : c.angles) angles.push_back(a * 2.0 * delta);
  // Each bridge alone: sphere 0 and that partner at the same positions.
  std::vector<double> isolated;
  for (double a : angles) isolated.push_back(bridge_forces(r0, rp, {a}, MenisciFusion::kNone)[0]);
  ASSERT_GT(*std::min_element(isolated.begin(), isolated.end()), 0.0);

  const std::vector<double> none = bridge_forces(r0, rp, angles, MenisciFusion::kNone);
  std::vector<std::uint32_t> counted;
  const std::vector<double> yade = bridge_forces(r0, rp, angles, MenisciFusion::kYade, &counted);
  const std::vector<double> binary = bridge_forces(r0, rp, angles, MenisciFusion::kYadeBinary);
  EXPECT_EQ(counted, c.fusion_numbers);
  for (std::size_t k = 0; k < angles.size(); ++k) {
    SCOPED_TRACE("partner " + std::to_string(k + 1));
    const double n = c.fusion_numbers[k];
    EXPECT_EQ(none[k], isolated[k]);  // "none" leaves merged menisci untouched
    EXPECT_EQ(yade[k], isolated[k] / (n + 1.0));
    EXPECT_EQ(binary[k], n > 0 ? 0.0 : isolated[k]);
  }
}

// Angles in units of δ_a + δ_b: 1 - 1e-6 just overlapping, 1 + 1e-6 just apart. The middle
// sphere's filling angle is δ2 when it is the larger sphere, δ1 when the smaller.
INSTANTIATE_TEST_SUITE_P(
    Caps, PartnersAroundTheMiddleSphere,
    ::testing::Values(
        PartnerCase{"TwoJustOverlapping", 1.0, 1.0, {0.0, 1.0 - 1e-6}, {1, 1}},
        PartnerCase{"TwoJustApart", 1.0, 1.0, {0.0, 1.0 + 1e-6}, {0, 0}},
        PartnerCase{"ThreeInAnArcOverlappingTheirNeighbours",
                    1.0,
                    1.0,
                    {0.0, 1.0 - 1e-6, 2.0 * (1.0 - 1e-6)},
                    {1, 2, 1}},
        PartnerCase{
            "ThreeInAnArcJustApart", 1.0, 1.0, {0.0, 1.0 + 1e-6, 2.0 * (1.0 + 1e-6)}, {0, 0, 0}},
        PartnerCase{"LargerPartnersJustOverlapping", 1.0, 1.2, {0.0, 1.0 - 1e-6}, {1, 1}},
        PartnerCase{"LargerPartnersJustApart", 1.0, 1.2, {0.0, 1.0 + 1e-6}, {0, 0}},
        PartnerCase{"SmallerPartnersJustOverlapping", 1.2, 1.0, {0.0, 1.0 - 1e-6}, {1, 1}},
        PartnerCase{"SmallerPartnersJustApart", 1.2, 1.0, {0.0, 1.0 + 1e-6}, {0, 0}}),
    [](const ::testing::TestParamInfo<PartnerCase>& c) { return c.param.name; });

// --- The wet packing under Yade's convention.

class FusedWetPacking : public test::WetFixture {
 protected:
  // The fixture's wet packing with capillary.fusion = `mode` and the bridge forces of one force
  // evaluation under it, at the positions it was made at (the step's motion undone: the reduced
  // forces unbalance the packing, and one step moves the gaps by ~1e-4 of their forces).
  static Simulation fused(MenisciFusion mode) {
    Simulation sim = wet_packing();
    sim.set_menisci_fusion(mode);
    const std::vector<Vec3> positions = sim.particles().position;
    const CapillaryCounters before = sim.capillary_counters();
    sim.step();
    EXPECT_EQ(sim.capillary_counters().created, before.created);
    EXPECT_EQ(sim.capillary_counters().ruptured, before.ruptured);
    sim.mutable_particles().position = positions;
    return sim;
  }

  static CapillaryMeasurement measured(const Simulation& sim) {
    std::vector<BridgeSample> b = collect_bridges(sim);
    EXPECT_EQ(evaluate_with_table(*setup_.table, b), 0u);
    return measure_capillary(sim, measure(sim), b);
  }
};

// σ^cap (Eq. 4) is the stress of the reduced forces: each fused bridge's tensor is reduced as
// its force. So the per-bridge identity holds, Eq. 4 equals the Love-Weber stress of the applied
// forces (to the table's accuracy), and Eq. 2 closes exactly when the mechanical balance does
// (closure against closure_lw: the same Σ and σ^cont).
TEST_F(FusedWetPacking, TakesSigmaCapFromTheReducedForcesAndKeepsTheIdentityAndEquationTwo) {
  Simulation sim = fused(MenisciFusion::kYade);
  const CapillaryMeasurement c = measured(sim);
  ASSERT_GT(c.bridges_in_overlaps, 20);  // the convention acts on a part of the bridges
  EXPECT_LT(c.identity_residual, 1e-6);
  // The table's error per bridge, force and tensors (as in WetPackingStress).
  const double tolerance = 3.0 * (accuracy_.force_max + accuracy_.tensor_max);
  const double mismatch =
      test::max_abs_diff(c.cap_stress, c.cap_stress_forces) / test::max_abs(c.cap_stress_forces);
  EXPECT_LT(mismatch, tolerance);
  EXPECT_NEAR(c.closure, c.closure_forces, tolerance);
  RecordProperty("scap_mismatch", fmt_sci(mismatch));
  RecordProperty("bridges", std::to_string(c.bridges));
  RecordProperty("bridges_in_overlaps", std::to_string(c.bridges_in_overlaps));
  // Eq. 4 of the isolated bridges is not the stress of these forces.
  sim.set_menisci_fusion(MenisciFusion::kNone);
  const CapillaryMeasurement isolated = measured(sim);
  const double isolated_mismatch =
      test::max_abs_diff(isolated.cap_stress, isolated.cap_stress_forces) /
      test::max_abs(isolated.cap_stress_forces);
  EXPECT_GT(isolated_mismatch, 100.0 * tolerance);
  RecordProperty("scap_mismatch_isolated_tensors", fmt_sci(isolated_mismatch));
  // The reduced forces pull less than the isolated bridges' tensors say.
  EXPECT_LT(std::abs(c.p_cap), std::abs(isolated.p_cap));
  // Volumes stay the isolated bridges' (as Yade's): the saturation does not change.
  EXPECT_EQ(isolated.saturation, c.saturation);
}

TEST_F(FusedWetPacking, CountsTheFusionNumbersOfTheOutputStepDetection) {
  Simulation sim = wet_packing();
  sim.set_menisci_fusion(MenisciFusion::kYadeBinary);
  // The detection at these positions, then one step: its force evaluation counts there.
  std::vector<BridgeSample> b = collect_bridges(sim);
  ASSERT_EQ(evaluate_with_table(*setup_.table, b), 0u);
  const MenisciOverlaps detected = find_menisci_overlaps(sim.particles().size(), b);
  const CapillaryMeasurement columns = measure_capillary(sim, measure(sim), b);
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> expected;
  for (std::size_t k = 0; k < b.size(); ++k)
    expected[{b[k].first, b[k].second}] = detected.per_bridge[k];
  const CapillaryCounters before = sim.capillary_counters();
  sim.step();
  // The same bridges (none formed or broke in the step), so the same caps.
  ASSERT_EQ(sim.capillary_counters().created, before.created);
  ASSERT_EQ(sim.capillary_counters().ruptured, before.ruptured);
  const Interactions& in = sim.interactions();
  const auto numbers = sim.fusion_numbers();
  ASSERT_EQ(numbers.size(), in.first.size());
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> counted;
  long long fused_without_force = 0;
  for (std::size_t k = 0; k < in.first.size(); ++k) {
    if (!in.state[k].has_bridge()) {
      EXPECT_EQ(numbers[k], 0u);
      continue;
    }
    counted[{in.first[k], in.second[k]}] = numbers[k];
    fused_without_force += numbers[k] > 0 && in.state[k].bridge_force == 0.0;
  }
  EXPECT_EQ(counted, expected);
  // The series columns: menisci_overlaps = Σ n / 2, bridges_in_overlaps = the bridges with
  // n > 0, which yade_binary leaves without force.
  const long long sum = std::accumulate(numbers.begin(), numbers.end(), 0LL);
  EXPECT_EQ(sum, 2 * columns.menisci_overlaps);
  EXPECT_EQ(fused_without_force, columns.bridges_in_overlaps);
  ASSERT_GT(columns.bridges_in_overlaps, 20);
}

// The fused pass (its cross pairs computed before the sweep with two threads, its bridges in
// 2-lane or wider kernels) gives the same bits whatever the threads and lanes, while bridges
// stretch, break and form; and not those of the isolated bridges.
TEST_F(FusedWetPacking, RunsAreBitIdenticalAcrossThreadCountsAndLaneWidths) {
  Simulation one = wet_packing(), two = wet_packing(), narrow = wet_packing(),
             isolated = wet_packing();
  two.set_threads(2);
  narrow.set_lane_limit(2);
  for (Simulation* sim : {&one, &two, &narrow, &isolated}) {
    if (sim != &isolated) sim->set_menisci_fusion(MenisciFusion::kYade);
    test::blow_apart(*sim);
    sim->run(200);
  }
  EXPECT_TRUE(test::same_motion(one, two));
  EXPECT_TRUE(test::same_motion(one, narrow));
  EXPECT_FALSE(test::same_motion(one, isolated));
  EXPECT_GT(one.capillary_counters().ruptured, 0);
}

TEST_F(FusedWetPacking, IsOffByDefaultAndCountsNothingThen) {
  Simulation sim = wet_packing();
  EXPECT_EQ(sim.menisci_fusion(), MenisciFusion::kNone);
  sim.step();
  EXPECT_TRUE(sim.fusion_numbers().empty());
}

// --- The scene key.

const std::string kWet = "[capillary]\nsuction = 1e3\n";
const std::string kSave = "[[stage]]\ntype = \"save\"\nfile = \"x\"\n";

struct KeyCase {
  std::string name, line;
  MenisciFusion expected;
};

class FusionKey : public ::testing::TestWithParam<KeyCase> {};

TEST_P(FusionKey, SelectsTheMode) {
  EXPECT_EQ(parse_scene(kWet + GetParam().line + kSave, "s").capillary.fusion, GetParam().expected);
}

INSTANTIATE_TEST_SUITE_P(
    Values, FusionKey,
    ::testing::Values(KeyCase{"AbsentIsNone", "", MenisciFusion::kNone},
                      KeyCase{"None", "fusion = \"none\"\n", MenisciFusion::kNone},
                      KeyCase{"Yade", "fusion = \"yade\"\n", MenisciFusion::kYade},
                      KeyCase{"YadeBinary", "fusion = \"yade_binary\"\n",
                              MenisciFusion::kYadeBinary}),
    [](const ::testing::TestParamInfo<KeyCase>& c) { return c.param.name; });

TEST(FusionKey, RejectsOtherValuesNamingTheKeyAndTheAllowedOnes) {
  for (const std::string line : {"fusion = \"Yade\"\n", "fusion = \"linear\"\n"})
    EXPECT_THAT(
        [&] { parse_scene(kWet + line + kSave, "s"); },
        ThrowsMessage<SceneError>(AllOf(HasSubstr("capillary.fusion"), HasSubstr("\"none\""),
                                        HasSubstr("\"yade\""), HasSubstr("\"yade_binary\""))));
  EXPECT_THAT([&] { parse_scene(kWet + "fusion = true\n" + kSave, "s"); },
              ThrowsMessage<SceneError>(HasSubstr("capillary.fusion must be a string")));
}

}  // namespace
}  // namespace dem
