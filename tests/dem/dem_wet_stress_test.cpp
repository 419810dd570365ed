// Stresses of the wet packing: the capillary stress from the bridges' tensors against
// Love-Weber sums of the bridge forces (exact solves and table), the closure of Eq. 2, the
// saturation as bridge volume over void volume, and the series of a scene with exact outputs.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "dem/capillary.hpp"
#include "dem/capillary_measure.hpp"
#include "dem/measure.hpp"
#include "dem/protocol.hpp"
#include "dem/scene.hpp"
#include "dem/simulation.hpp"
#include "tables/table_file.hpp"
#include "test_util.hpp"
#include "wet_fixture.hpp"

namespace dem {
namespace {

namespace fs = std::filesystem;

using test::fmt_sci;
using test::kDegree;
using test::max_abs;
using test::max_abs_diff;
using test::read_file;
using test::wet_temp_dir;

class WetPackingStress : public test::WetFixture {};

TEST_F(WetPackingStress, CapillaryStressFromTensorsEqualsLoveWeberWithExactSolves) {
  const Simulation sim = wet_packing();
  const Measurement m = measure(sim);
  std::vector<BridgeSample> exact = collect_bridges(sim);
  ASSERT_GT(exact.size(), 300u);
  ASSERT_EQ(evaluate_exact(spec_.contact_angle * kDegree, exact, 2), 0u);
  const CapillaryMeasurement ce = measure_capillary(sim, m, exact);
  EXPECT_LT(ce.identity_residual, 1e-6);
  RecordProperty("identity_exact", fmt_sci(ce.identity_residual));

  // Table path: per bridge the tensor error is at most tensor_max · F L; summed over the
  // packing and compared with the largest Love-Weber component (>= trace / 3 = Σ F L / 3V),
  // the relative error is at most 3 tensor_max (identity_max for the table's own identity).
  std::vector<BridgeSample> table = collect_bridges(sim);
  ASSERT_EQ(evaluate_with_table(*setup_.table, table), 0u);
  const CapillaryMeasurement ct = measure_capillary(sim, m, table);
  EXPECT_LT(ct.identity_residual, 3.0 * accuracy_.identity_max);
  EXPECT_LT(ct.identity_residual, 1e-6);  // the engine's target, whatever the table's accuracy
  EXPECT_LT(max_abs_diff(ct.cap_stress, ce.cap_stress) / max_abs(ce.cap_stress),
            3.0 * accuracy_.tensor_max);
  RecordProperty("identity_table", fmt_sci(ct.identity_residual));
  // The applied (table) forces and the exact ones: the force accuracy.
  EXPECT_LT(max_abs_diff(ct.cap_stress_forces, ce.cap_stress) / max_abs(ce.cap_stress),
            3.0 * (accuracy_.force_max + accuracy_.tensor_max));
  // Suction pulls the grains together: σ^cap is tensile.
  EXPECT_LT(ct.p_cap, 0.0);
}

TEST_F(WetPackingStress, EquationTwoClosesInTheQuasiStaticWetPacking) {
  const Simulation sim = wet_packing();
  const Measurement m = measure(sim);
  ASSERT_LT(m.unbalanced_force_ratio, 0.005);  // quasi-static (the fixture's end criterion)
  std::vector<BridgeSample> b = collect_bridges(sim);
  evaluate_with_table(*setup_.table, b);
  const CapillaryMeasurement c = measure_capillary(sim, m, b);
  EXPECT_LT(c.closure, 0.01);
  EXPECT_LT(c.closure_forces, 0.01);
  RecordProperty("closure", fmt_sci(c.closure));
  // The wet preparation held σ^cont at 10 kPa (stress = "contact") with a lower total p.
  EXPECT_NEAR(m.p_cont, 10e3, 0.01 * 10e3);
  EXPECT_NEAR(c.p_cont_eq5, m.p_cont, 0.01 * m.p_cont);
  EXPECT_LT(m.p, 0.7 * 10e3);
  EXPECT_NEAR(m.p, m.p_cont + c.p_cap, 0.01 * m.p_cont);
  // Bishop: Σ + u_c S_w δ.
  EXPECT_DOUBLE_EQ(c.p_bishop, m.p + c.suction * c.saturation);
  EXPECT_DOUBLE_EQ(c.q_bishop, m.q);
}

TEST_F(WetPackingStress, SaturationIsTheBridgeVolumeOverTheVoidVolume) {
  const Simulation sim = wet_packing();
  const Measurement m = measure(sim);
  std::vector<BridgeSample> b = collect_bridges(sim);
  ASSERT_EQ(evaluate_with_table(*setup_.table, b), 0u);
  const CapillaryMeasurement c = measure_capillary(sim, m, b);
  // Independently: each bridge's volume by a direct (r, s, d) lookup, the void volume from the
  // box and the spheres.
  const Particles& pa = sim.particles();
  const Interactions& in = sim.interactions();
  double water = 0.0, solid = 0.0;
  long long bridges = 0;
  for (std::size_t k = 0; k < in.state.size(); ++k) {
    if (!in.state[k].has_bridge()) continue;
    ++bridges;
    const double ra = pa.radius[in.first[k]], rb = pa.radius[in.second[k]];
    const double r1 = std::min(ra, rb);
    const double gap = (norm(pa.position[in.second[k]] - pa.position[in.first[k]]) - ra - rb) / r1;
    tables::BridgeQuantities q;
    ASSERT_EQ(setup_.table->lookup(std::max(ra, rb) / r1,
                                   spec_.suction_at(0.0) * r1 / spec_.surface_tension, gap,
                                   tables::FieldMask{tables::Field::kVolume}, q),
              tables::LookupStatus::kOk);
    water += q.volume * r1 * r1 * r1;
  }
  for (double r : pa.radius) solid += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double voids = sim.box().volume() - solid;
  EXPECT_EQ(c.bridges, bridges);
  EXPECT_NEAR(c.water_volume, water, 1e-12 * water);
  EXPECT_NEAR(c.saturation, water / voids, 1e-12 * water / voids);
  // Pendular regime at 25 kPa: a few percent (paper Table 2: 4-7 %).
  EXPECT_GT(c.saturation, 0.005);
  EXPECT_LT(c.saturation, 0.2);
  // Exact volumes: S_w to the table's volume accuracy.
  std::vector<BridgeSample> exact = collect_bridges(sim);
  ASSERT_EQ(evaluate_exact(spec_.contact_angle * kDegree, exact, 2), 0u);
  const CapillaryMeasurement ce = measure_capillary(sim, m, exact);
  EXPECT_NEAR(c.saturation, ce.saturation, accuracy_.volume_max * ce.saturation);
}

TEST_F(WetPackingStress, ExactOutputsSolveEveryBridgeAtTheOutputSteps) {
  // Three touching spheres in a row (two bridges), saved, then run by a scene with
  // exact_outputs: the series reports the identity of the exact solutions.
  const fs::path dir = wet_temp_dir("exact");
  {
    Simulation sim = two_spheres(r_min_, r_max_, -1e-3 * r_min_);
    Particles pa = sim.particles();
    pa.add({2.0 * (r_min_ + r_max_) - 2e-3 * r_min_, 0.0, 0.0}, r_min_, 20000.0);
    Simulation three(std::move(pa), sim.box(), sim.law(), sim.numerics());
    std::ofstream os(dir / "three.state", std::ios::binary);
    three.save(os);
  }
  const std::string text = "[sample]\nstate = \"" + (dir / "three.state").string() +
                           "\"\n[capillary]\nsuction = 25e3\nexact_outputs = true\ntable = \"" +
                           spec_.table +
                           "\"\n[output]\nprogress_seconds = 0\nsnapshots = false\n"
                           "[[stage]]\ntype = \"compress\"\npressure = 1.0\nmax_steps = 3\n";
  RunOptions opt;
  opt.progress = false;
  opt.threads = 1;
  opt.output_dir = dir;
  Runner r(parse_scene(text, "exact"), opt);
  r.run();
  const std::string series = read_file(dir / "series.csv");
  std::istringstream lines(series);
  std::string header, row, last;
  std::getline(lines, header);
  while (std::getline(lines, row)) last = row;
  auto column = [&](const std::string& name) {
    std::istringstream h(header), v(last);
    std::string key, value;
    while (std::getline(h, key, ',') && std::getline(v, value, ','))
      if (key == name) return std::stod(value);
    ADD_FAILURE() << "no column " << name;
    return 0.0;
  };
  EXPECT_EQ(column("n_bridges"), 2.0);
  EXPECT_EQ(column("n_bridges_failed"), 0.0);
  EXPECT_LT(column("cap_identity"), 1e-9);
  EXPECT_LT(column("p_cap"), 0.0);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace dem
