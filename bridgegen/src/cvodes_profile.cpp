// The reference profile integrator: CVODES (Adams with fixed-point iteration,
// the profile ODE is not stiff), quadratures for the integrals, and root-finding
// for the end on sphere 2 and for pinch-off.

#include <fmt/format.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <array>
#include <optional>
#include <stdexcept>

#include "profile_integration.hpp"
#include "sundials_check.hpp"

namespace bridge::detail {

namespace {

struct CallbackData {
  ProfileEquation equation;
  bool with_derivative = false;
  std::string last_error;
};

int profile_rhs(sunrealtype /*sigma*/, N_Vector u, N_Vector du, void* data) noexcept {
  const auto& d = *static_cast<const CallbackData*>(data);
  // Recoverable failure (y ≤ 0): CVODES retries with a smaller step.
  return profile_derivatives(d.equation, N_VGetArrayPointer(u), d.with_derivative,
                             N_VGetArrayPointer(du), nullptr)
             ? 0
             : 1;
}

int profile_quadratures(sunrealtype /*sigma*/, N_Vector u, N_Vector dq, void* data) noexcept {
  const auto& d = *static_cast<const CallbackData*>(data);
  std::array<double, kStateSize + kVariational> unused{};
  return profile_derivatives(d.equation, N_VGetArrayPointer(u), false, unused.data(),
                             N_VGetArrayPointer(dq))
             ? 0
             : 1;
}

int profile_roots(sunrealtype /*sigma*/, N_Vector u, sunrealtype* g, void* data) noexcept {
  const auto& d = *static_cast<const CallbackData*>(data);
  const double* s = N_VGetArrayPointer(u);
  g[0] = end_condition(d.equation, s[1], s[2]);
  g[1] = s[1] - kCollapseRadius;
  return 0;
}

void silent_error_handler(int /*code*/, const char* /*module*/, const char* function, char* msg,
                          void* data) noexcept {
  try {
    static_cast<CallbackData*>(data)->last_error = fmt::format("{}: {}", function, msg);
  } catch (...) {
    // Losing the message is better than letting an exception into CVODES.
  }
}

// One CVODES instance for one state size, re-initialised for every profile.
class CvodesInstance {
 public:
  CvodesInstance(int size, SUNContext context, CallbackData* data, const SolverOptions& options)
      : memory_(CVodeCreate(CV_ADAMS, context), "CVodeCreate"),
        state_(make_vector(size, context)),
        quadrature_(make_vector(kIntegrals, context)),
        nonlinear_(SUNNonlinSol_FixedPoint(state_.get(), 0, context), "SUNNonlinSol_FixedPoint") {
    void* mem = memory_.get();
    std::fill_n(state(), size, 1.0);
    std::fill_n(quadrature(), kIntegrals, 0.0);
    check_cvode(CVodeInit(mem, profile_rhs, 0.0, state_.get()), "CVodeInit");
    check_cvode(CVodeSetUserData(mem, data), "CVodeSetUserData");
    check_cvode(CVodeSetErrHandlerFn(mem, silent_error_handler, data), "CVodeSetErrHandlerFn");
    check_cvode(CVodeSStolerances(mem, options.rel_tol, options.abs_tol), "CVodeSStolerances");
    check_cvode(CVodeSetNonlinearSolver(mem, nonlinear_.get()), "CVodeSetNonlinearSolver");
    check_cvode(CVodeSetMaxNumSteps(mem, options.max_steps), "CVodeSetMaxNumSteps");
    check_cvode(CVodeSetMaxOrd(mem, options.max_order), "CVodeSetMaxOrd");
    check_cvode(CVodeQuadInit(mem, profile_quadratures, quadrature_.get()), "CVodeQuadInit");
    check_cvode(CVodeQuadSStolerances(mem, options.rel_tol, options.abs_tol),
                "CVodeQuadSStolerances");
    check_cvode(CVodeSetQuadErrCon(mem, SUNTRUE), "CVodeSetQuadErrCon");
    check_cvode(CVodeRootInit(mem, 2, profile_roots), "CVodeRootInit");
    std::array<int, 2> directions{+1, -1};
    check_cvode(CVodeSetRootDirection(mem, directions.data()), "CVodeSetRootDirection");
    check_cvode(CVodeSetNoInactiveRootWarn(mem), "CVodeSetNoInactiveRootWarn");
  }

  void* memory() const { return memory_.get(); }
  double* state() const { return N_VGetArrayPointer(state_.get()); }
  N_Vector state_vector() const { return state_.get(); }
  double* quadrature() const { return N_VGetArrayPointer(quadrature_.get()); }
  N_Vector quadrature_vector() const { return quadrature_.get(); }

 private:
  CvodeMemory memory_;
  NVector state_;
  NVector quadrature_;
  NonlinearSolver nonlinear_;
};

class CvodesProfileIntegrator final : public ProfileIntegrator {
 public:
  explicit CvodesProfileIntegrator(const SolverOptions& options) : options_(options) {}

  ProfileRun run(const ProfileEquation& eq, const ProfileStart& start) override {
    ProfileRun out;
    data_.equation = eq;
    data_.with_derivative = start.with_derivative;
    data_.last_error.clear();
    const int size = start.with_derivative ? kStateSize + kVariational : kStateSize;
    auto& slot = start.with_derivative ? variational_ : plain_;
    if (!slot) slot.emplace(size, context_.get(), &data_, options_);
    CvodesInstance& cv = *slot;
    void* mem = cv.memory();
    double* u = cv.state();
    std::copy_n(start.state.begin(), size, u);
    std::fill_n(cv.quadrature(), kIntegrals, 0.0);
    try {
      check_cvode(CVodeReInit(mem, 0.0, cv.state_vector()), "CVodeReInit");
      check_cvode(CVodeQuadReInit(mem, cv.quadrature_vector()), "CVodeQuadReInit");
      check_cvode(CVodeSetStopTime(mem, start.sigma_max), "CVodeSetStopTime");
      const double force_scale = std::max(std::abs(start.force), 1e-300);
      double sigma = 0.0;
      int flag = CV_SUCCESS;
      while (true) {
        flag = CVode(mem, start.sigma_max, cv.state_vector(), &sigma, CV_ONE_STEP);
        if (flag < 0) break;
        out.force_drift = std::max(
            out.force_drift, std::abs(first_integral(eq, u[1], u[2]) - start.force) / force_scale);
        if (flag == CV_ROOT_RETURN || flag == CV_TSTOP_RETURN) break;
      }
      check_cvode(CVodeGetNumSteps(mem, &out.steps), "CVodeGetNumSteps");
      check_cvode(CVodeGetNumRhsEvals(mem, &out.rhs_evals), "CVodeGetNumRhsEvals");
      out.sigma = sigma;
      std::copy_n(u, size, out.state.begin());
      check_cvode(flag, "CVode", data_.last_error);
      if (flag == CV_TSTOP_RETURN) {
        out.stop = ProfileStop::kTooLong;
        return out;
      }
      std::array<int, 2> roots{};
      check_cvode(CVodeGetRootInfo(mem, roots.data()), "CVodeGetRootInfo");
      if (roots[1] != 0) {
        out.stop = ProfileStop::kPinchOff;
        return out;
      }
      double sigma_q = 0.0;
      check_cvode(CVodeGetQuad(mem, &sigma_q, cv.quadrature_vector()), "CVodeGetQuad");
    } catch (const std::runtime_error& e) {
      // A failed profile is a result (ProfileStop::kFailure with its reason), not an exception.
      out.reason = e.what();
      return out;
    }
    std::copy_n(cv.quadrature(), kIntegrals, out.integrals.begin());
    out.stop = ProfileStop::kContact;
    return out;
  }

 private:
  SolverOptions options_;
  SunContext context_ = make_context();
  CallbackData data_;
  std::optional<CvodesInstance> plain_;        // state (x, y, φ)
  std::optional<CvodesInstance> variational_;  // plus ∂/∂δ1
};

}  // namespace

std::unique_ptr<ProfileIntegrator> make_cvodes_integrator(const SolverOptions& options) {
  return std::make_unique<CvodesProfileIntegrator>(options);
}

}  // namespace bridge::detail
