// The fast profile integrator: DOP853 on the state and the integrals together
// (fixed-size arrays, no allocation), the end on sphere 2 located on the step.

#include <fmt/format.h>

#include <algorithm>
#include <array>

#include "dop853.hpp"
#include "profile_integration.hpp"

namespace bridge::detail {

namespace {

// State and integrals in one array: n state components, then kIntegrals.
template <int N>
struct Equations {
  static constexpr int kState = N - kIntegrals;
  static constexpr bool kWithDerivative = kState == kStateSize + kVariational;
  ProfileEquation eq;

  bool operator()(double /*sigma*/, const std::array<double, N>& u,
                  std::array<double, N>& du) const noexcept {
    return profile_derivatives(eq, u.data(), kWithDerivative, du.data(), du.data() + kState);
  }
  // Event: the end condition g0, and its rate dg0/dσ = φ' + y'/sqrt(r² − y²).
  double value(const std::array<double, N>& u) const noexcept {
    return end_condition(eq, u[1], u[2]);
  }
  // Where y ≥ r, end_condition clamps asin at π/2 and so is flat in y.
  double rate(const std::array<double, N>& u, const std::array<double, N>& du) const noexcept {
    const double r2_minus_y2 = eq.ratio * eq.ratio - u[1] * u[1];
    return r2_minus_y2 > 0.0 ? du[2] + du[1] / std::sqrt(r2_minus_y2) : du[2];
  }
};

template <int N>
ProfileRun run_dop853(const Dop853<N>& stepper, const ProfileEquation& eq,
                      const ProfileStart& start) {
  using Eq = Equations<N>;
  Eq equations{eq};
  std::array<double, N> u{};
  std::copy_n(start.state.begin(), Eq::kState, u.begin());

  ProfileRun out;
  const double force_scale = std::max(std::abs(start.force), 1e-300);
  auto observe = [&](double /*sigma*/, const std::array<double, N>& v) noexcept {
    out.force_drift = std::max(
        out.force_drift, std::abs(first_integral(eq, v[1], v[2]) - start.force) / force_scale);
    return v[1] >= kCollapseRadius;  // below: pinched off
  };
  const Dop853Result r = stepper.integrate(equations, equations, observe, 0.0, start.sigma_max, u);
  out.sigma = r.t;
  out.steps = r.steps;
  out.rhs_evals = r.rhs_evals;
  std::copy_n(u.begin(), Eq::kState, out.state.begin());
  std::copy_n(u.begin() + Eq::kState, kIntegrals, out.integrals.begin());
  switch (r.stop) {
    case Dop853Stop::kEvent:
      out.force_drift = std::max(
          out.force_drift, std::abs(first_integral(eq, u[1], u[2]) - start.force) / force_scale);
      out.stop = ProfileStop::kContact;
      break;
    case Dop853Stop::kObserverStop:
      out.stop = ProfileStop::kPinchOff;
      break;
    case Dop853Stop::kEndTime:
      out.stop = ProfileStop::kTooLong;
      break;
    case Dop853Stop::kStepLimit:
    case Dop853Stop::kStepUnderflow:
    case Dop853Stop::kRhsFailure:
    case Dop853Stop::kEventNotLocated:
      // Steps that keep failing on y ≤ 0 mean the profile runs into the axis:
      // φ' = s + cos φ/y blows up, and the steps collapse well before y
      // reaches kCollapseRadius, so the test is looser than that radius.
      if (r.stop != Dop853Stop::kEventNotLocated && u[1] < 1e-6) {
        out.stop = ProfileStop::kPinchOff;
      } else {
        out.stop = ProfileStop::kFailure;
        out.reason = fmt::format("DOP853: {} at sigma = {:f} after {} steps", to_string(r.stop),
                                 r.t, r.steps);
      }
      break;
  }
  return out;
}

class Dop853ProfileIntegrator final : public ProfileIntegrator {
 public:
  explicit Dop853ProfileIntegrator(const SolverOptions& options)
      : plain_({options.rel_tol, options.abs_tol, options.max_steps}),
        variational_({options.rel_tol, options.abs_tol, options.max_steps}) {}

  ProfileRun run(const ProfileEquation& eq, const ProfileStart& start) override {
    return start.with_derivative ? run_dop853(variational_, eq, start)
                                 : run_dop853(plain_, eq, start);
  }

 private:
  Dop853<kStateSize + kIntegrals> plain_;
  Dop853<kStateSize + kVariational + kIntegrals> variational_;
};

}  // namespace

std::unique_ptr<ProfileIntegrator> make_dop853_integrator(const SolverOptions& options) {
  return std::make_unique<Dop853ProfileIntegrator>(options);
}

}  // namespace bridge::detail
