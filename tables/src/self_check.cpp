#include "tables/self_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <variant>
#include <vector>

#include "tables/interpolator.hpp"
#include "text.hpp"

namespace tables {

namespace {

constexpr double kPi = std::numbers::pi;

double attribute_or(const BridgeTable& table, const char* name, double fallback) {
  const auto it = table.attributes().find(name);
  if (it == table.attributes().end()) return fallback;
  const double* value = std::get_if<double>(&it->second);
  return value != nullptr ? *value : fallback;
}

struct NodeIndex {
  int r, s, w;
};

std::vector<NodeIndex> sample_nodes(const BridgeTable& table) {
  const int n_r = table.ratio_size(), n_s = table.suction_size(), n_w = table.w_size();
  std::vector<NodeIndex> nodes;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 4; ++b)
      for (int c = 0; c < 5; ++c)
        nodes.push_back({a * (n_r - 1) / 2, b * (n_s - 1) / 3, c * (n_w - 1) / 4});
  std::uint64_t state = 0x9e3779b97f4a7c15ULL;  // fixed: the same sample on every open
  auto next = [&state](int n) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<int>((state >> 33) % static_cast<std::uint64_t>(n));
  };
  for (int k = 0; k < 64; ++k) nodes.push_back({next(n_r), next(n_s), next(n_w)});
  return nodes;
}

}  // namespace

SelfCheck self_check(const BridgeTable& table) {
  SelfCheck out;
  const double rel_tol = attribute_or(table, "solver_rel_tol", 0.0);
  out.tolerance = std::clamp(1e3 * rel_tol, 1e-6, 1e-2);
  const bool lens_included = attribute_or(table, kVolumeIncludesLensAttribute, 0.0) == 1.0;
  const double theta = table.theta();
  double worst = -1.0;
  auto record = [&](double residual, const NodeIndex& n, const char* what) {
    // NaN counts as the worst residual of all.
    if (!(residual <= worst)) {
      worst = std::isnan(residual) ? INFINITY : residual;
      char value[32];
      std::snprintf(value, sizeof value, "%.3g", residual);
      out.worst = detail::concat(what, " at node (i_r, i_s, i_w) = (", n.r, ", ", n.s, ", ", n.w,
                                 "): ", value);
    }
  };
  for (const NodeIndex& n : sample_nodes(table)) {
    if (table.node_status(n.r, n.s, n.w) != NodeStatus::kOk) continue;
    ++out.nodes;
    const BridgeQuantities& q = table.node_quantities(n.r, n.s, n.w);
    const double r = table.ratio_axis().value(n.r);
    const double s = table.suction_axis().value(n.s);
    const double d = table.gap_at(n.r, n.s, n.w);

    const double volume = lens_included ? q.volume - lens_volume(r, d) : q.volume;
    const double moment = q.force * (1.0 + r + d);
    const double axial = s * (volume + q.mu_ssw_axial) + q.mu_snw_axial + q.mu_gamma_axial;
    const double transverse =
        s * (volume + q.mu_ssw_transverse) + q.mu_snw_transverse + q.mu_gamma_transverse;
    const double scale =
        std::max({std::abs(moment), s * std::abs(volume), s * std::abs(q.mu_ssw_axial),
                  std::abs(q.mu_snw_axial), std::abs(q.mu_gamma_axial),
                  std::abs(q.mu_gamma_transverse), 1e-300});
    const double identity = std::max(std::abs(axial - moment), std::abs(transverse)) / scale;
    out.identity = std::isnan(identity) ? INFINITY : std::max(out.identity, identity);
    record(identity, n, "uUNSAT identity residual");

    const double radius[2] = {1.0, r};
    const double delta[2] = {q.delta1, q.delta2};
    for (int k = 0; k < 2; ++k) {
      const double y = radius[k] * std::sin(delta[k]);
      const double tension = 2.0 * kPi * y * std::sin(delta[k] + theta);
      const double pressure = kPi * s * y * y;
      const double line_scale =
          std::max({std::abs(q.force), std::abs(tension), std::abs(pressure), 1e-300});
      const double residual = std::abs(tension + pressure - q.force) / line_scale;
      out.contact_force = std::isnan(residual) ? INFINITY : std::max(out.contact_force, residual);
      record(residual, n,
             k == 0 ? "force at contact line 1 against the force"
                    : "force at contact line 2 against the force");
    }
  }
  return out;
}

}  // namespace tables
