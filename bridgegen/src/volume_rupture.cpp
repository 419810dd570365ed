#include "bridgegen/volume_rupture.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace bridge {

namespace {

constexpr int kScan = 24;

// The bridge of volume V at suction s with the smallest δ1: V(δ1) rises from 0
// at δ1 → 0, so it is the first crossing of a scan, refined by bisection.
// Returns its gap, or −∞ when no bridge of that volume exists at s.
double gap_at_volume(BridgeSolver& solver, const BridgeParams& params, double volume,
                     double& delta1, long& profiles) {
  const double delta_max = solver.options().delta1_max;
  double lo = 0.0;
  double hi = 0.0;
  for (int i = 1; i <= kScan; ++i) {
    const double d = delta_max * i / kScan;
    const Profile p = solver.integrate_profile(params, d);
    ++profiles;
    if (p.status != Status::kOk) break;  // past the family's end
    if (p.quantities.volume >= volume) {
      hi = d;
      break;
    }
    lo = d;
  }
  if (hi == 0.0) return -std::numeric_limits<double>::infinity();
  Profile p;
  for (int i = 0; i < 50 && hi - lo > 1e-11 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    p = solver.integrate_profile(params, mid);
    ++profiles;
    if (p.status != Status::kOk) return -std::numeric_limits<double>::infinity();
    (p.quantities.volume < volume ? lo : hi) = mid;
  }
  delta1 = 0.5 * (lo + hi);
  p = solver.integrate_profile(params, delta1);
  ++profiles;
  return p.status == Status::kOk ? p.gap : -std::numeric_limits<double>::infinity();
}

}  // namespace

VolumeRupture rupture_at_volume(BridgeSolver& solver, double ratio, double theta, double volume) {
  if (!(volume > 0.0 && volume <= 1.0)) {
    throw std::invalid_argument(
        fmt::format("volume = {} is outside the allowed range (0, 1] (V/R1^3)", volume));
  }
  BridgeParams params{ratio, theta, 0.0};
  params.validate();
  VolumeRupture result;
  // Suction coordinate t with s = sinh(t): log-like for |s| >> 1, smooth through 0.
  auto gap_of = [&](double t, double& delta1) {
    params.suction = std::sinh(t);
    return gap_at_volume(solver, params, volume, delta1, result.profiles);
  };
  // Coarse scan of t, then golden-section on the best bracket.
  const double t_lo = std::asinh(-10.0);
  const double t_hi = std::asinh(1e4);
  constexpr int kCoarse = 24;
  double best_t = t_lo;
  double best_gap = -std::numeric_limits<double>::infinity();
  double delta1 = 0.0;
  for (int i = 0; i <= kCoarse; ++i) {
    const double t = t_lo + (t_hi - t_lo) * i / kCoarse;
    const double g = gap_of(t, delta1);
    if (g > best_gap) {
      best_gap = g;
      best_t = t;
    }
  }
  if (!std::isfinite(best_gap)) {
    result.reason = "no bridge of this volume for s in [-10, 1e4]";
    return result;
  }
  const double step = (t_hi - t_lo) / kCoarse;
  double a = std::max(t_lo, best_t - step);
  double b = std::min(t_hi, best_t + step);
  const double golden = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - golden * (b - a);
  double d = a + golden * (b - a);
  double fc = gap_of(c, delta1);
  double fd = gap_of(d, delta1);
  // d is flat at the maximum: t to 1e-5 gives the gap to ~1e-10.
  for (int i = 0; i < 60 && b - a > 1e-5; ++i) {
    if (fc > fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - golden * (b - a);
      fc = gap_of(c, delta1);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + golden * (b - a);
      fd = gap_of(d, delta1);
    }
  }
  const double t = 0.5 * (a + b);
  result.gap = gap_of(t, result.delta1);
  if (!std::isfinite(result.gap)) {
    result.reason = "golden-section search lost the bridge";
    return result;
  }
  result.suction = std::sinh(t);
  result.status = Status::kOk;
  return result;
}

}  // namespace bridge
