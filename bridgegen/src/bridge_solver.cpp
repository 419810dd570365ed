#include "bridgegen/bridge_solver.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>

#include "bridgegen/bridge_geometry.hpp"
#include "profile_integration.hpp"

namespace bridge {

namespace {

using std::numbers::pi;

std::string range_error(const char* name, double value, const char* range) {
  return fmt::format("{} = {} is outside the allowed range {}", name, value, range);
}

}  // namespace

void BridgeParams::validate() const {
  if (!(ratio >= 1.0 && ratio <= kRatioMax)) {
    throw std::invalid_argument(range_error("ratio", ratio, "[1, 1000] (R2/R1, R1 the smaller)"));
  }
  if (!(theta >= 0.0 && theta <= kThetaMax + 1e-12)) {
    throw std::invalid_argument(
        range_error("theta", theta * 180.0 / pi, "[0, 80] degrees (contact angle)"));
  }
  if (!(suction >= kSuctionMin && suction <= kSuctionMax)) {
    throw std::invalid_argument(range_error("suction", suction, "[-10, 1e5] (u_c R1/gamma)"));
  }
}

void BridgeParams::validate_imposed_suction() const {
  if (!(suction >= kImposedSuctionMin && suction <= kSuctionMax)) {
    throw std::invalid_argument(range_error(
        "suction", suction,
        "[0, 1e5] (u_c R1/gamma; negative suction only in references and fixed-volume rupture)"));
  }
  validate();
}

void SolverOptions::validate() const {
  if (!(rel_tol > 0.0 && rel_tol <= 1e-3)) {
    throw std::invalid_argument(range_error("rel_tol", rel_tol, "(0, 1e-3]"));
  }
  if (!(abs_tol > 0.0 && abs_tol <= 1e-3)) {
    throw std::invalid_argument(range_error("abs_tol", abs_tol, "(0, 1e-3]"));
  }
  if (max_steps < 10) {
    throw std::invalid_argument(
        range_error("max_steps", static_cast<double>(max_steps), "[10, inf)"));
  }
  if (!(max_order >= 1 && max_order <= 12)) {
    throw std::invalid_argument(range_error("max_order", max_order, "[1, 12]"));
  }
  if (!(delta1_max > 0.0 && delta1_max < pi)) {
    throw std::invalid_argument(range_error("delta1_max", delta1_max, "(0, pi) rad"));
  }
  if (!(gap_rel_tol > 0.0 && gap_rel_tol <= 1e-4)) {
    throw std::invalid_argument(range_error("gap_rel_tol", gap_rel_tol, "(0, 1e-4]"));
  }
}

std::string_view to_string(Integrator integrator) {
  return integrator == Integrator::kCvodes ? "cvodes" : "dop853";
}

Integrator parse_integrator(const std::string& name) {
  if (name == "dop853") return Integrator::kDop853;
  if (name == "cvodes") return Integrator::kCvodes;
  throw std::invalid_argument(fmt::format("integrator = '{}' is not one of: dop853, cvodes", name));
}

std::string_view to_string(Status status) {
  switch (status) {
    case Status::kOk:
      return "ok";
    case Status::kNoBridge:
      return "no_bridge";
    case Status::kFillingAngleLimit:
      return "filling_angle_limit";
    case Status::kSolverFailure:
      return "solver_failure";
  }
  return "unknown";
}

// ---------------------------------------------------------------------------

namespace {

// Searches (the fold, the δ1 of a gap) converge from afar on profiles at a
// looser tolerance, then finish on full-tolerance profiles: only those decide
// the result. kCoarseTolerance keeps d'(δ1) accurate to ~1e-8, far below the
// slopes that steer the search before kSwitchStep.
constexpr double kCoarseTolerance = 1e-8;
constexpr double kSwitchStep = 1e-4;  // |Δδ1|/δ1 below which searches go to full tolerance

std::unique_ptr<detail::ProfileIntegrator> make_integrator(const SolverOptions& options) {
  return options.integrator == Integrator::kCvodes ? detail::make_cvodes_integrator(options)
                                                   : detail::make_dop853_integrator(options);
}

// abs_tol stays: scaled with rel_tol it would dominate the error of small
// bridges (lengths ~1e-5 at s ~ 1e5) and undo the 1e-8.
SolverOptions coarse_options(SolverOptions options) {
  options.rel_tol = std::max(options.rel_tol, kCoarseTolerance);
  return options;
}

}  // namespace

struct BridgeSolver::Impl {
  explicit Impl(SolverOptions opts)
      : options(opts),
        integrator(make_integrator(opts)),
        coarse_integrator(make_integrator(coarse_options(opts))) {}

  SolverOptions options;
  std::unique_ptr<detail::ProfileIntegrator> integrator;
  std::unique_ptr<detail::ProfileIntegrator> coarse_integrator;

  Profile integrate(const BridgeParams& params, double delta1, bool with_derivative,
                    bool coarse = false);
};

Profile BridgeSolver::Impl::integrate(const BridgeParams& params, double delta1,
                                      bool with_derivative, bool coarse) {
  Profile profile;
  profile.quantities.delta1 = delta1;
  const detail::ProfileEquation equation{params.suction, params.theta, params.ratio};

  const double phi0 = delta1 + params.theta - 0.5 * pi;
  detail::ProfileStart start;
  start.with_derivative = with_derivative;
  start.state = {-one_minus_cos(delta1),  // x − 1: small numbers keep their precision
                 std::sin(delta1),       phi0, -std::sin(delta1), std::cos(delta1), 1.0};
  // The end condition g0 must be approached from below; a profile that starts
  // at or past it (δ1 + θ beyond the family's end) has no second contact line.
  if (detail::end_condition(equation, start.state[1], phi0) >= 0.0) {
    profile.status = Status::kFillingAngleLimit;
    profile.reason = "delta1 + theta is past the end of the bridge family";
    return profile;
  }
  start.force = capillary_force_at_sphere1(params, delta1);
  // No pendular profile is longer than a few half circumferences of the pair.
  start.sigma_max = 4.0 * pi * (1.0 + params.ratio);

  const detail::ProfileRun run = (coarse ? coarse_integrator : integrator)->run(equation, start);
  profile.stats = {1, run.steps, run.rhs_evals, run.force_drift};
  switch (run.stop) {
    case detail::ProfileStop::kFailure:
      profile.reason = run.reason;
      return profile;
    case detail::ProfileStop::kTooLong:
      profile.status = Status::kFillingAngleLimit;
      profile.reason = "the profile does not meet sphere 2 at the contact angle";
      return profile;
    case detail::ProfileStop::kPinchOff:
      profile.status = Status::kFillingAngleLimit;
      profile.reason = "the profile pinches off on the axis";
      return profile;
    case detail::ProfileStop::kContact:
      break;
  }
  if (run.sigma <= 1e-9 * (1.0 + params.ratio)) {
    profile.status = Status::kFillingAngleLimit;
    profile.reason = "the profile ends where it starts (filling angle past the family's end)";
    return profile;
  }

  const double* u = run.state.data();
  const ProfileEnd end{u[0], u[1], u[2]};
  const auto& q = run.integrals;
  profile.quantities = bridge_quantities(params, delta1, end, {q[0], q[1], q[2]});
  profile.gap = gap_at_end(params, end);
  if (!std::isfinite(profile.gap)) {
    profile.reason = "non-finite gap at the end of the profile";
    return profile;
  }

  if (with_derivative) {
    // The end σ* moves with δ1: g0(u(σ*, δ1)) = 0, so dσ*/dδ1 = −(∂g0/∂u·u_δ)/(∂g0/∂u·u').
    const double y = u[1];
    const double c = std::cos(u[2]);
    const double sn = std::sin(u[2]);
    const double root = std::sqrt(std::max(params.ratio * params.ratio - y * y, 1e-300));
    const double dphi = params.suction + c / y;
    const double g_sigma = dphi + sn / root;
    const double g_delta = u[5] + u[4] / root;
    const double dsigma = -g_delta / g_sigma;
    const double dx = u[3] + c * dsigma;
    const double dy = u[4] + sn * dsigma;
    profile.dgap_ddelta1 = dx - y * dy / root;  // d = x + sqrt(r² − y²) − 1 − r
  }
  profile.status = Status::kOk;
  return profile;
}

// ---------------------------------------------------------------------------

BridgeSolver::BridgeSolver(SolverOptions options) {
  options.validate();
  impl_ = std::make_unique<Impl>(options);
}
BridgeSolver::~BridgeSolver() = default;
BridgeSolver::BridgeSolver(BridgeSolver&&) noexcept = default;
BridgeSolver& BridgeSolver::operator=(BridgeSolver&&) noexcept = default;

const SolverOptions& BridgeSolver::options() const {
  return impl_->options;
}

Profile BridgeSolver::integrate_profile(const BridgeParams& params, double delta1,
                                        bool with_derivative) {
  params.validate();
  if (!(delta1 > 0.0 && delta1 < pi)) {
    throw std::invalid_argument(range_error("delta1", delta1, "(0, pi) rad"));
  }
  return impl_->integrate(params, delta1, with_derivative);
}

namespace {

// Largest δ1 whose profile starts below the end condition g0 (see
// profile_roots): δ1 + 2θ + asin(sin δ1 / r) < π. g0 at σ = 0 is increasing in
// δ1 on (0, π/2], so bisection finds the end of the family.
double family_end(const BridgeParams& params, double delta1_max) {
  auto g0 = [&](double d) {
    return d + 2.0 * params.theta + std::asin(std::min(std::sin(d) / params.ratio, 1.0)) - pi;
  };
  if (g0(std::min(delta1_max, 0.5 * pi)) < 0.0) return delta1_max;
  double lo = 0.0;
  double hi = std::min(delta1_max, 0.5 * pi);
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (g0(mid) < 0.0 ? lo : hi) = mid;
  }
  return lo;
}

void accumulate(SolverStats& total, const SolverStats& one) {
  total.profiles += one.profiles;
  total.steps += one.steps;
  total.rhs_evals += one.rhs_evals;
  total.force_drift = one.force_drift;  // the last profile is the one reported
}

}  // namespace

Rupture BridgeSolver::rupture(const BridgeParams& params) {
  params.validate();
  Rupture result;
  const double delta_max = family_end(params, impl_->options.delta1_max);
  auto slope = [&](double delta1, Profile& p, bool coarse = true) {
    p = impl_->integrate(params, delta1, true, coarse);
    accumulate(result.stats, p.stats);
    return p.status == Status::kOk && std::isfinite(p.dgap_ddelta1);
  };

  // Bracket the fold, d'(δ1) = 0, by doubling/halving from a scale-aware
  // guess: bridges shrink like 1/sqrt(s) at high suction.
  Profile p;
  double guess = std::min({0.5, 1.5 / std::sqrt(1.0 + params.suction), 0.5 * delta_max});
  double lo = 0.0;
  double hi = 0.0;
  double slope_lo = 0.0;
  double slope_hi = 0.0;
  // An invalid profile lies past the end of the family: shrink towards δ1 → 0,
  // where every family starts as a tiny bridge at contact.
  while (!slope(guess, p)) {
    if (p.status == Status::kSolverFailure || guess < 1e-6) {
      result.reason =
          fmt::format("fold search: profile at delta1 = {} failed: {}", guess, p.reason);
      return result;
    }
    guess *= 0.5;
  }
  if (p.dgap_ddelta1 > 0.0) {
    lo = guess;
    slope_lo = p.dgap_ddelta1;
    for (double delta = guess;;) {
      delta = std::min(2.0 * delta, 0.5 * (delta + delta_max));
      if (!slope(delta, p) || p.dgap_ddelta1 <= 0.0) {
        hi = delta;
        slope_hi = p.status == Status::kOk ? p.dgap_ddelta1 : -1.0;
        break;
      }
      lo = delta;
      slope_lo = p.dgap_ddelta1;
      if (delta_max - delta < 1e-6) {
        result.reason = "fold search: d(delta1) still rising at delta1_max";
        return result;
      }
    }
  } else {
    hi = guess;
    slope_hi = p.dgap_ddelta1;
    for (double delta = guess;;) {
      delta *= 0.5;
      if (delta < 1e-8) {
        result.reason = "fold search: no rising branch above delta1 = 1e-8";
        return result;
      }
      if (!slope(delta, p)) {
        result.reason =
            fmt::format("fold search: profile at delta1 = {} failed: {}", delta, p.reason);
        return result;
      }
      if (p.dgap_ddelta1 > 0.0) {
        lo = delta;
        slope_lo = p.dgap_ddelta1;
        break;
      }
      hi = delta;
      slope_hi = p.dgap_ddelta1;
    }
  }

  // Secant on d'(δ1) through the last two iterates, kept inside [lo, hi]
  // (bisection when it would leave). An invalid profile counts as "past the
  // fold". Near the fold d ≈ d_rupt − ½|d''|(δ1 − δ*)², so the gap still
  // missing at an iterate is d'²/(2|d''|): stop when that is below 1e-14 d.
  double prev_delta = lo;
  double prev_slope = slope_lo;
  double cur_delta = hi;
  double cur_slope = slope_hi;
  double best_delta = lo;
  double best_gap = -std::numeric_limits<double>::infinity();
  double best_slope = std::numeric_limits<double>::infinity();
  double curvature = 0.0;  // d''(δ1) < 0 near the fold
  bool coarse = true;      // until the secant steps are below kSwitchStep
  // Secant steps and curvature take two slopes of the same tolerance: a coarse
  // and a fine slope a tiny step apart differ by the coarse error, not by d''.
  bool cur_is_fine = false;
  bool prev_is_fine = false;
  for (int iteration = 0; iteration < 100; ++iteration) {
    double delta = 0.5 * (lo + hi);
    if (cur_is_fine == prev_is_fine && cur_slope != prev_slope) {
      delta = cur_delta - cur_slope * (cur_delta - prev_delta) / (cur_slope - prev_slope);
    } else if (curvature < 0.0) {
      delta = cur_delta - cur_slope / curvature;
    }
    if (!(delta > lo && delta < hi)) delta = 0.5 * (lo + hi);
    if (coarse &&
        (std::abs(delta - cur_delta) <= kSwitchStep * delta || hi - lo <= kSwitchStep * hi)) {
      // Coarse slopes this close to the fold may have the wrong sign: widen
      // the bracket they set before the full-tolerance iterations.
      coarse = false;
      lo = std::max(0.5 * lo, lo - 10.0 * kSwitchStep * delta);
      hi = std::min(delta_max, hi + 10.0 * kSwitchStep * delta);
    }
    const bool ok = slope(delta, p, coarse);
    const double sl = ok ? p.dgap_ddelta1 : -1.0;
    if (ok && !coarse && p.gap > best_gap) {
      best_gap = p.gap;
      best_delta = delta;
      best_slope = sl;
    }
    (sl > 0.0 ? lo : hi) = delta;
    if (ok) {
      if (cur_is_fine == !coarse && std::abs(delta - cur_delta) > 0.0) {
        curvature = (sl - cur_slope) / (delta - cur_delta);
      }
      prev_delta = cur_delta;
      prev_slope = cur_slope;
      prev_is_fine = cur_is_fine;
      cur_delta = delta;
      cur_slope = sl;
      cur_is_fine = !coarse;
      const double missing =
          curvature < 0.0 ? sl * sl / (-2.0 * curvature) : std::numeric_limits<double>::infinity();
      if (!coarse && (missing <= 1e-14 * std::abs(p.gap) || hi - lo <= 1e-12 * hi)) break;
    } else if (!coarse && hi - lo <= 1e-12 * hi) {
      break;
    }
  }
  if (!std::isfinite(best_gap)) {
    result.reason = "fold search: no valid profile near the fold";
    return result;
  }
  // A true fold has d' = 0; a bracket closed on the family's end does not.
  if (std::abs(best_slope) * best_delta > 1e-5 * std::abs(best_gap)) {
    result.reason =
        "fold search: the family ends (profiles stop meeting sphere 2) before "
        "d(delta1) turns over";
    return result;
  }
  result.status = Status::kOk;
  result.delta1 = best_delta;
  result.gap = best_gap;
  result.gap_curvature = curvature;
  return result;
}

BridgeResult BridgeSolver::solve(const BridgeParams& params, double gap) {
  params.validate();
  const Rupture fold = rupture(params);
  BridgeResult result = solve(params, gap, fold);
  SolverStats stats = fold.stats;
  accumulate(stats, result.stats);
  stats.force_drift = result.stats.force_drift;
  result.stats = stats;
  return result;
}

BridgeResult BridgeSolver::solve(const BridgeParams& params, double gap, const Rupture& fold) {
  params.validate();
  if (!(gap >= kGapMin && std::isfinite(gap))) {
    throw std::invalid_argument(range_error("gap", gap, "[-0.1, inf) (D/R1, negative = overlap)"));
  }
  BridgeResult result;
  result.gap = gap;
  if (fold.status != Status::kOk) {
    result.status = fold.status;
    result.reason = fold.reason;
    return result;
  }
  if (gap > fold.gap) {
    result.status = Status::kNoBridge;
    result.reason = fmt::format("gap beyond the rupture gap {}", fold.gap);
    result.quantities.rupture_gap = fold.gap;
    return result;
  }

  // Stable branch: d(δ1) falls from d_rupt at the fold. Safeguarded Newton on
  // d(δ1) − gap in [lo, hi]; an invalid profile (past the end of the family)
  // counts as d = −∞. The first guess uses d ≈ d_rupt − c (δ1 − δ*)².
  const double delta_max = family_end(params, impl_->options.delta1_max);
  Profile p;
  // One safeguarded Newton pass from `delta` on a fresh bracket. The coarse
  // pass stops once its steps are below kSwitchStep·δ1 and returns its best
  // estimate; the full-tolerance pass then starts from it on a new bracket,
  // so no coarse residual sign ever constrains the result.
  auto newton = [&](double delta, bool coarse) {
    const double step_tol = coarse ? kSwitchStep : impl_->options.gap_rel_tol;
    double lo = fold.delta1;
    double hi = delta_max;
    bool hi_known = false;
    for (int iteration = 0; iteration < 200; ++iteration) {
      p = impl_->integrate(params, delta, true, coarse);
      accumulate(result.stats, p.stats);
      const bool ok = p.status == Status::kOk && std::isfinite(p.dgap_ddelta1);
      const double residual = ok ? p.gap - gap : -std::numeric_limits<double>::infinity();
      // Converged when the δ1 correction Newton would make is below
      // step_tol·δ1, or the residual is at the integrator's noise floor.
      if (ok && (std::abs(residual) <= step_tol * delta * std::abs(p.dgap_ddelta1) ||
                 std::abs(residual) <= 1e-15 * (1.0 + std::abs(gap)))) {
        if (coarse && p.dgap_ddelta1 < 0.0) {
          const double next = delta - residual / p.dgap_ddelta1;
          if (next > fold.delta1 && next < delta_max) return next;
        }
        return delta;
      }
      if (residual > 0.0) {
        lo = delta;
      } else {
        hi = delta;
        hi_known = true;
      }
      if (hi - lo <= step_tol * hi) return delta;
      double next = ok && p.dgap_ddelta1 < 0.0 ? delta - residual / p.dgap_ddelta1 : -1.0;
      if (!(next > lo && next < hi)) {
        // Newton left the bracket: bisect, or expand towards δ1_max while the
        // upper end is still unexplored.
        next = hi_known ? 0.5 * (lo + hi)
                        : std::min(lo + 2.0 * (lo - fold.delta1) + 1e-3, 0.5 * (lo + delta_max));
      }
      if (!hi_known && delta_max - lo < 1e-9) return delta;
      delta = next;
    }
    return delta;
  };
  const double curvature = fold.gap_curvature < 0.0 ? -fold.gap_curvature : 1.0;
  double delta = fold.delta1 + std::sqrt(2.0 * std::max(fold.gap - gap, 0.0) / curvature);
  delta = std::min(delta, 0.5 * (fold.delta1 + delta_max));
  const bool has_coarse_pass = impl_->options.rel_tol < kCoarseTolerance;
  if (has_coarse_pass) delta = newton(delta, true);
  newton(delta, false);  // leaves p at full tolerance
  if (p.status != Status::kOk || std::abs(p.gap - gap) > 1e-9 * (1.0 + std::abs(gap))) {
    result.status = Status::kFillingAngleLimit;
    result.reason =
        fmt::format("gap {} is below the smallest gap of the stable branch for delta1 <= {} rad",
                    gap, delta_max);
    if (p.status == Status::kSolverFailure) {
      result.status = Status::kSolverFailure;
      result.reason = p.reason;
    }
    return result;
  }
  if (gap < 0.0) {
    // With an overlap, the contact line must lie outside the other sphere:
    // δ1 beyond the angle of the spheres' intersection circle on sphere 1.
    const double l = 1.0 + params.ratio + gap;
    const double cos_lens = (1.0 + l * l - params.ratio * params.ratio) / (2.0 * l);
    if (std::cos(p.quantities.delta1) >= cos_lens) {
      result.status = Status::kFillingAngleLimit;
      result.reason = "the contact line would lie inside the other sphere (overlap too deep)";
      return result;
    }
  }
  result.status = Status::kOk;
  result.quantities = p.quantities;
  result.quantities.rupture_gap = fold.gap;
  return result;
}

std::vector<FamilyPoint> BridgeSolver::family(const BridgeParams& params, int samples) {
  params.validate_imposed_suction();
  if (samples < kMinFamilySamples || samples > kMaxFamilySamples) {
    throw std::invalid_argument(range_error("samples", samples, "[2, 1e6]"));
  }
  const Rupture fold = rupture(params);
  std::vector<FamilyPoint> points;
  points.reserve(static_cast<std::size_t>(samples) + 1);
  // Sample up to the deepest overlap the solver accepts (or the family's end).
  double delta_max = family_end(params, impl_->options.delta1_max);
  if (fold.status == Status::kOk) {
    const BridgeResult deepest = solve(params, kGapMin, fold);
    if (deepest.status == Status::kOk) delta_max = deepest.quantities.delta1;
  }
  bool fold_added = fold.status != Status::kOk;
  for (int i = 1; i <= samples; ++i) {
    const double delta1 = delta_max * i / samples;
    if (!fold_added && delta1 >= fold.delta1) {
      FamilyPoint fp{impl_->integrate(params, fold.delta1, true), true};
      fp.profile.quantities.rupture_gap = fold.gap;
      points.push_back(fp);
      fold_added = true;
    }
    FamilyPoint fp{impl_->integrate(params, delta1, true),
                   fold.status == Status::kOk && delta1 >= fold.delta1};
    fp.profile.quantities.rupture_gap = fold.gap;
    points.push_back(fp);
  }
  return points;
}

}  // namespace bridge
