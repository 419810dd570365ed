#include "bridgegen/bridge_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace bridge {

namespace {
using std::numbers::pi;
}

double capillary_force_at_sphere1(const BridgeParams& params, double delta1) {
  const double y = std::sin(delta1);
  return 2.0 * pi * y * std::sin(delta1 + params.theta) + pi * params.suction * y * y;
}

double one_minus_cos(double angle) {
  const double h = std::sin(0.5 * angle);
  return 2.0 * h * h;
}

double cap_volume(double radius, double delta) {
  const double h = one_minus_cos(delta);
  return pi * radius * radius * radius * h * h * (3.0 - h) / 3.0;
}

double lens_volume(double ratio, double gap) {
  return tables::lens_volume(ratio, gap);
}

double gap_at_end(const BridgeParams& params, const ProfileEnd& end) {
  const double r = params.ratio;
  // d = (x − 1) + r (cos δ2 − 1) with r (1 − cos δ2) = y²/(r + r cos δ2): no
  // cancellation for thin bridges on large spheres.
  const double r_cos = std::sqrt(std::max((r - end.y) * (r + end.y), 0.0));
  return end.x_from_pole - end.y * end.y / (r + r_cos);
}

tables::BridgeQuantities bridge_quantities(const BridgeParams& params, double delta1,
                                           const ProfileEnd& end,
                                           const ProfileIntegrals& integrals) {
  const double r = params.ratio;
  const double theta = params.theta;
  const double s = params.suction;
  tables::BridgeQuantities q;
  q.delta1 = delta1;
  q.delta2 = std::asin(std::min(end.y / r, 1.0));
  q.force = capillary_force_at_sphere1(params, delta1);

  const double gap = gap_at_end(params, end);
  q.volume = integrals.revolution_volume - cap_volume(1.0, q.delta1) - cap_volume(r, q.delta2) +
             lens_volume(r, gap);
  q.area_nw = integrals.area;
  q.area_sw1 = 2.0 * pi * one_minus_cos(q.delta1);
  q.area_sw2 = 2.0 * pi * r * r * one_minus_cos(q.delta2);

  // Neck: where φ crosses 0 inside the bridge, y0 solves F = 2π y0 + π s y0²
  // (stable form of the quadratic root, also valid at s = 0).
  const double phi0 = delta1 + theta - 0.5 * pi;
  if (phi0 < 0.0 && end.phi > 0.0) {
    q.neck_radius = 2.0 * q.force / (2.0 * pi * (1.0 + std::sqrt(1.0 + s * q.force / pi)));
  } else {
    q.neck_radius = std::min(std::sin(delta1), end.y);
  }

  // μ_Ssw and μ_Γ are closed forms in the filling angles (physics.md §2).
  // 1 − cos α is formed without cancellation: filling angles can be ~1e-5.
  auto add_sphere = [&](double radius, double alpha) {
    const double h = one_minus_cos(alpha);
    const double c = 1.0 - h;
    const double r2 = radius * radius;
    const double r3 = r2 * radius;
    q.mu_ssw_axial += pi * r3 / 3.0 * 2.0 * h * (1.0 + c + c * c);
    q.mu_ssw_transverse += pi * r3 / 3.0 * h * h * (2.0 + c);
    const double sa = std::sin(alpha);
    q.mu_gamma_axial += pi * r2 * std::sin(2.0 * alpha) * std::sin(alpha + theta);
    q.mu_gamma_transverse += -pi * r2 * sa * sa * std::cos(alpha + theta);
  };
  add_sphere(1.0, q.delta1);
  add_sphere(r, q.delta2);

  q.mu_snw_axial = integrals.snw_axial;
  q.mu_snw_transverse = integrals.area - 0.5 * integrals.snw_axial;
  return q;
}

IdentityResidual identity_residual(const BridgeParams& params, double gap,
                                   const tables::BridgeQuantities& q) {
  const double s = params.suction;
  const double volume = q.volume - lens_volume(params.ratio, gap);
  const double force_moment = q.force * (1.0 + params.ratio + gap);
  const double axial = s * (volume + q.mu_ssw_axial) + q.mu_snw_axial + q.mu_gamma_axial;
  const double transverse =
      s * (volume + q.mu_ssw_transverse) + q.mu_snw_transverse + q.mu_gamma_transverse;
  // Relative to the largest term: at high suction on large spheres the terms
  // nearly cancel, and each carries the solver's relative error.
  const double scale = std::max({force_moment, s * std::abs(volume), s * std::abs(q.mu_ssw_axial),
                                 std::abs(q.mu_snw_axial), std::abs(q.mu_gamma_axial),
                                 std::abs(q.mu_gamma_transverse), 1e-300});
  return {(axial - force_moment) / scale, transverse / scale};
}

}  // namespace bridge
