#include "tables/synthetic.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "tables/self_check.hpp"

namespace tables::synthetic {

namespace {
using std::numbers::pi;

double derjaguin(double r) {
  return 2.0 * r / (1.0 + r);
}  // 2 R1 R2 / (R1 + R2), /R1
double size_factor(double s) {
  return 1.0 / (1.0 + 0.4 * s);
}  // ~ 1/s for large suction
}  // namespace

double rupture_gap(double theta, double r, double s) {
  const double a = size_factor(s);
  // Lian et al.'s (1 + θ/2) V^(1/3) with V ~ a²: d_rupt ~ s^(-2/3).
  return (1.0 + 0.5 * theta) * (0.02 + 0.45 * std::cbrt(a * a)) * std::cbrt(derjaguin(r));
}

BridgeQuantities quantities(double theta, double r, double s, double d) {
  const double rd = derjaguin(r);
  const double a = size_factor(s);
  const double d_rupt = rupture_gap(theta, r, s);
  // z ∝ sqrt(d_rupt - d): every quantity has the square-root singularity at
  // rupture, and is analytic in w = sqrt((d_rupt - d)/(d_rupt - gap_min)).
  const double z = std::sqrt(std::max(d_rupt - d, 0.0) / d_rupt);
  const double c = std::cos(theta);
  BridgeQuantities q;
  q.delta1 = 0.1 + 1.1 * std::sqrt(a) * (0.35 + 0.65 * std::tanh(1.2 * z));
  q.delta2 = q.delta1 / std::pow(r, 0.8);
  q.force = 2.0 * pi * c * rd * (0.45 + 0.55 * (1.0 - std::exp(-1.8 * z))) * (1.0 + 0.1 * a);
  q.volume = a * a * rd * (0.3 + z + 0.4 * z * z) * (1.0 + 0.2 * theta);
  q.area_nw = std::pow(a, 1.5) * rd * (1.0 + 0.8 * z) / (1.0 + 0.3 * z);
  q.area_sw1 = 2.0 * pi * (1.0 - std::cos(q.delta1));
  q.area_sw2 = 2.0 * pi * r * r * (1.0 - std::cos(q.delta2));
  q.neck_radius = std::sqrt(a) * (0.4 + 0.3 * z - 0.05 * z * z);
  q.rupture_gap = d_rupt;
  // Closed forms of physics.md §2 in δ1, δ2 (R1 = 1, R2 = r).
  const double radius[2] = {1.0, r};
  const double alpha[2] = {q.delta1, q.delta2};
  for (int p = 0; p < 2; ++p) {
    const double rp = radius[p];
    const double ca = std::cos(alpha[p]);
    q.mu_ssw_axial += pi * rp * rp * rp / 3.0 * 2.0 * (1.0 - ca * ca * ca);
    q.mu_ssw_transverse += pi * rp * rp * rp / 3.0 * (1.0 - ca) * (1.0 - ca) * (2.0 + ca);
    q.mu_gamma_axial += pi * rp * rp * std::sin(2.0 * alpha[p]) * std::sin(alpha[p] + theta);
    q.mu_gamma_transverse -=
        pi * rp * rp * std::sin(alpha[p]) * std::sin(alpha[p]) * std::cos(alpha[p] + theta);
  }
  q.mu_snw_axial = q.area_nw * (0.3 + 0.2 * z);
  q.mu_snw_transverse = q.area_nw * (1.0 - 0.15 * z);
  return q;
}

BridgeTable make_table(const TableGrid& grid) {
  BridgeTable table(grid);
  table.attributes()[kSyntheticAttribute] = 1.0;  // not bridges: no physics self-check
  for (int i = 0; i < table.ratio_size(); ++i) {
    const double r = table.ratio_axis().value(i);
    for (int j = 0; j < table.suction_size(); ++j) {
      const double s = table.suction_axis().value(j);
      table.set_rupture_gap(i, j, rupture_gap(grid.theta, r, s));
      for (int k = 0; k < table.w_size(); ++k) {
        table.set_node(i, j, k, quantities(grid.theta, r, s, table.gap_at(i, j, k)));
      }
    }
  }
  return table;
}

}  // namespace tables::synthetic
