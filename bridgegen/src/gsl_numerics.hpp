#pragma once
// GSL's one-dimensional root finding, minimisation and fixed Gauss-Legendre quadrature for the
// analytic references: one RAII owner per GSL handle kind, every GSL return code checked by
// gsl_check, and C++ callables passed to GSL through a noexcept trampoline (an exception thrown
// by the callable is held and rethrown after the GSL call returns, never thrown through C).
// GSL's default error handler aborts the process; it is switched off before any GSL call here,
// so that the return codes reach gsl_check. Private to bridgegen_analytic.

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_math.h>
#include <gsl/gsl_min.h>
#include <gsl/gsl_roots.h>

#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <stdexcept>
#include <type_traits>

namespace bridge::detail {

/// A GSL call that returned an error code.
struct GslError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Throws GslError "<call>: <gsl_strerror> (GSL error <status>)" unless status is GSL_SUCCESS.
void gsl_check(int status, const char* call);

/// Switches GSL's abort-on-error handler off, once per process (thread-safe).
void gsl_use_return_codes();

/// A C++ callable seen by GSL as a gsl_function. Exceptions from the callable are caught in the
/// trampoline: it returns NaN (which GSL's solvers report as GSL_EBADFUNC) and rethrow() throws
/// the caught exception once control is back in C++.
template <class F>
class GslFunction {
 public:
  explicit GslFunction(F& f) : f_(f) {
    function_.function = &GslFunction::call_;
    function_.params = this;
  }
  GslFunction(const GslFunction&) = delete;
  GslFunction& operator=(const GslFunction&) = delete;
  gsl_function* get() { return &function_; }
  /// Rethrows the exception the callable threw, if any.
  void rethrow() const {
    if (error_) std::rethrow_exception(error_);
  }

 private:
  static double call_(double x, void* params) noexcept {
    auto* self = static_cast<GslFunction*>(params);
    try {
      return self->f_(x);
    } catch (...) {
      if (!self->error_) self->error_ = std::current_exception();
      return std::numeric_limits<double>::quiet_NaN();
    }
  }

  F& f_;
  gsl_function function_{};
  std::exception_ptr error_;
};

/// Owner of a gsl_root_fsolver (Brent's bracketing method).
class RootSolver {
 public:
  RootSolver();
  gsl_root_fsolver* get() const { return solver_.get(); }

 private:
  struct Free {
    void operator()(gsl_root_fsolver* s) const { gsl_root_fsolver_free(s); }
  };
  std::unique_ptr<gsl_root_fsolver, Free> solver_;
};

/// Owner of a gsl_min_fminimizer (Brent's minimisation).
class Minimizer {
 public:
  Minimizer();
  gsl_min_fminimizer* get() const { return minimizer_.get(); }

 private:
  struct Free {
    void operator()(gsl_min_fminimizer* m) const { gsl_min_fminimizer_free(m); }
  };
  std::unique_ptr<gsl_min_fminimizer, Free> minimizer_;
};

/// Owner of a gsl_integration_glfixed_table (nodes and weights of n-point Gauss-Legendre).
class GaussLegendreTable {
 public:
  explicit GaussLegendreTable(std::size_t points);
  const gsl_integration_glfixed_table* get() const { return table_.get(); }

 private:
  struct Free {
    void operator()(gsl_integration_glfixed_table* t) const {
      gsl_integration_glfixed_table_free(t);
    }
  };
  std::unique_ptr<gsl_integration_glfixed_table, Free> table_;
};

/// Tolerances of a one-dimensional search: converged when the bracket is narrower than
/// abs_tol + rel_tol·min(|lo|, |hi|) (gsl_root_test_interval, gsl_min_test_interval).
struct SearchTolerance {
  double abs_tol = 0.0;
  /// A few ulps: an absolute tolerance below the spacing of doubles near the root cannot be
  /// met, and Brent's methods stop shrinking the bracket there.
  double rel_tol = 4.0 * std::numeric_limits<double>::epsilon();
  int max_iterations = 200;
};

/// Root of f on [lo, hi], f(lo) and f(hi) of opposite signs or zero, by Brent's method
/// (gsl_root_fsolver_brent). Throws GslError when GSL refuses the bracket, meets a non-finite
/// value or does not converge in max_iterations.
template <class F>
double find_root(F&& f, double lo, double hi, const SearchTolerance& tol) {
  const double f_lo = f(lo);
  const double f_hi = f(hi);
  if (f_lo == 0.0) return lo;
  if (f_hi == 0.0) return hi;
  gsl_use_return_codes();
  RootSolver solver;
  GslFunction function(f);
  const int set = gsl_root_fsolver_set(solver.get(), function.get(), lo, hi);
  function.rethrow();
  gsl_check(set, "gsl_root_fsolver_set");
  for (int i = 0; i < tol.max_iterations; ++i) {
    const int status = gsl_root_fsolver_iterate(solver.get());
    function.rethrow();
    gsl_check(status, "gsl_root_fsolver_iterate");
    const double a = gsl_root_fsolver_x_lower(solver.get());
    const double b = gsl_root_fsolver_x_upper(solver.get());
    const int test = gsl_root_test_interval(a, b, tol.abs_tol, tol.rel_tol);
    if (test == GSL_SUCCESS) return gsl_root_fsolver_root(solver.get());
    if (test != GSL_CONTINUE) gsl_check(test, "gsl_root_test_interval");
  }
  gsl_check(GSL_EMAXITER, "gsl_root_fsolver_iterate");
  return gsl_root_fsolver_root(solver.get());
}

/// Position and value of a maximum.
struct Maximum {
  double x = 0.0;
  double value = 0.0;
};

/// Maximum of f on (lo, hi) from an interior guess with f(guess) > f(lo), f(hi), by Brent's
/// minimisation of −f (gsl_min_fminimizer_brent). Returns the guess itself when GSL finds that
/// the three points do not bracket a maximum (GSL_EINVAL: the scan's peak is at a flat top);
/// throws GslError on any other error.
template <class F>
Maximum find_maximum(F&& f, double lo, double guess, double hi, const SearchTolerance& tol) {
  gsl_use_return_codes();
  auto negated = [&f](double x) { return -f(x); };
  Minimizer minimizer;
  GslFunction function(negated);
  const double f_guess = f(guess);
  const int set = gsl_min_fminimizer_set_with_values(minimizer.get(), function.get(), guess,
                                                     -f_guess, lo, -f(lo), hi, -f(hi));
  function.rethrow();
  if (set == GSL_EINVAL) return {guess, f_guess};
  gsl_check(set, "gsl_min_fminimizer_set_with_values");
  for (int i = 0; i < tol.max_iterations; ++i) {
    const int status = gsl_min_fminimizer_iterate(minimizer.get());
    function.rethrow();
    gsl_check(status, "gsl_min_fminimizer_iterate");
    const double a = gsl_min_fminimizer_x_lower(minimizer.get());
    const double b = gsl_min_fminimizer_x_upper(minimizer.get());
    const int test = gsl_min_test_interval(a, b, tol.abs_tol, tol.rel_tol);
    if (test == GSL_SUCCESS) break;
    if (test != GSL_CONTINUE) gsl_check(test, "gsl_min_test_interval");
    if (i + 1 == tol.max_iterations) gsl_check(GSL_EMAXITER, "gsl_min_fminimizer_iterate");
  }
  return {gsl_min_fminimizer_x_minimum(minimizer.get()),
          -gsl_min_fminimizer_f_minimum(minimizer.get())};
}

/// ∫_a^b f by the fixed rule of `table` (gsl_integration_glfixed, which has no error code).
template <class F>
double integrate_fixed(F&& f, double a, double b, const GaussLegendreTable& table) {
  GslFunction function(f);
  const double value = gsl_integration_glfixed(function.get(), a, b, table.get());
  function.rethrow();
  return value;
}

}  // namespace bridge::detail
