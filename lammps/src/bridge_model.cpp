#include "bridge_model.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <system_error>

#include "tables/gap_cell_check.hpp"
#include "tables/table_file.hpp"

namespace pendular::lammps {

namespace {
constexpr double kDegree = std::numbers::pi / 180.0;
}  // namespace

BridgeFile read_bridge_file(const std::filesystem::path& path, double theta_deg) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw std::runtime_error(
        fmt::format("pair_style pendular: table file '{}' does not exist", path.string()));
  tables::TableSet set;
  try {
    set = tables::read_table_file(path);
  } catch (const std::exception& e) {
    throw std::runtime_error(
        fmt::format("pair_style pendular: table file '{}' is not a valid bridge table: {}",
                    path.string(), e.what()));
  }
  const tables::BridgeTable* table = set.find(theta_deg * kDegree, 1e-6 * kDegree);
  if (!table) {
    std::string angles;
    for (const auto& t : set.tables())
      angles += (angles.empty() ? "" : ", ") + fmt::format("{:g}", t.theta() / kDegree);
    throw std::runtime_error(fmt::format(
        "pair_style pendular: theta {:g} deg is not in table file '{}' (it holds: {} deg)",
        theta_deg, path.string(), angles.empty() ? "none" : angles));
  }
  BridgeFile out;
  out.path = path;
  out.table = std::make_shared<const tables::BridgeTable>(*table);
  return out;
}

tables::SceneRange packing_range(const PackingRange& p) {
  tables::SceneRange r;
  r.ratio_min = 1.0;
  r.ratio_max = p.radius_max / p.radius_min * (1.0 + 1e-9);
  r.suction_min = p.suction_min * p.radius_min / p.surface_tension * (1.0 - 1e-9);
  r.suction_max = p.suction_max * p.radius_max / p.surface_tension * (1.0 + 1e-9);
  return r;
}

BridgeModel make_bridge_model(const BridgeFile& file, const PackingRange& p) {
  BridgeModel m;
  m.range = packing_range(p);
  const tables::BridgeTable& t = *file.table;
  if (!(p.radius_min > 0.0) || !(p.radius_max >= p.radius_min))
    throw std::runtime_error(
        fmt::format("pair_style pendular: the atoms' radii must be positive (found {:g} to {:g} m)",
                    p.radius_min, p.radius_max));
  if (m.range.ratio_max > t.ratio_axis().max() || m.range.suction_min < t.suction_axis().min() ||
      m.range.suction_max > t.suction_axis().max())
    throw std::runtime_error(fmt::format(
        "pair_style pendular: (r, s) outside the table '{}': the packing needs r = R2/R1 in "
        "[1, {:.6g}] and s = suction R1 / surface_tension in [{:.6g}, {:.6g}] (radii {:g} to {:g} "
        "m, suction {:g} to {:g} Pa, surface_tension {:g} N/m); the table holds r in [{:.6g}, "
        "{:.6g}], s in [{:.6g}, {:.6g}]",
        file.path.string(), m.range.ratio_max, m.range.suction_min, m.range.suction_max,
        p.radius_min, p.radius_max, p.suction_min, p.suction_max, p.surface_tension,
        t.ratio_axis().min(), t.ratio_axis().max(), t.suction_axis().min(),
        t.suction_axis().max()));
  try {
    m.table = std::make_shared<const tables::Interpolator>(t, m.range, tables::FieldMask::all());
  } catch (const std::exception& e) {
    throw std::runtime_error(
        fmt::format("pair_style pendular: (r, s) outside the table '{}' or table unusable: {}",
                    file.path.string(), e.what()));
  }
  m.rupture_distance_max = max_rupture_distance(*m.table, p);
  m.cell_fit_error = tables::gap_cell_fit_error(*m.table, m.range);
  if (m.cell_fit_error > kMaxCellFitError)
    throw std::runtime_error(fmt::format(
        "pair_style pendular: table '{}' is too coarse in the gap for the cached bridge force "
        "(the polynomial on a w interval differs from the interpolation by {:.2g}, more than "
        "{:g}); generate it with more gap nodes (bridgegen table --gap-nodes)",
        file.path.string(), m.cell_fit_error, kMaxCellFitError));
  return m;
}

double max_rupture_distance(const tables::Interpolator& table, const PackingRange& p) {
  constexpr int kRadii = 16, kSuctions = 16;
  double best = 0.0;
  for (int c = 0; c <= kSuctions; ++c) {
    const double uc = p.suction_min + (p.suction_max - p.suction_min) * c / kSuctions;
    for (int a = 0; a <= kRadii; ++a) {
      const double r1 = p.radius_min + (p.radius_max - p.radius_min) * a / kRadii;
      for (int b = 0; b <= kRadii; ++b) {
        const double r2 = r1 + (p.radius_max - r1) * b / kRadii;
        double d_rupt = 0.0;
        if (table.rupture_gap(r2 / r1, uc * r1 / p.surface_tension, d_rupt) ==
            tables::LookupStatus::kOk)
          best = std::max(best, d_rupt * r1);
      }
    }
  }
  return best;
}

void suction_limits(const BridgeModel& model, const PackingRange& p, double& lo, double& hi) {
  const tables::SceneRange r = model.table->range();
  lo = r.suction_min * p.surface_tension / p.radius_min;
  hi = r.suction_max * p.surface_tension / p.radius_max;
}

}  // namespace pendular::lammps
