#include "gsl_numerics.hpp"

#include <mutex>
#include <string>

namespace bridge::detail {

void gsl_check(int status, const char* call) {
  if (status == GSL_SUCCESS) return;
  throw GslError(std::string(call) + ": " + gsl_strerror(status) + " (GSL error " +
                 std::to_string(status) + ")");
}

void gsl_use_return_codes() {
  static std::once_flag once;
  std::call_once(once, [] { gsl_set_error_handler_off(); });
}

RootSolver::RootSolver() : solver_(nullptr) {
  gsl_use_return_codes();
  solver_.reset(gsl_root_fsolver_alloc(gsl_root_fsolver_brent));
  if (!solver_) gsl_check(GSL_ENOMEM, "gsl_root_fsolver_alloc");
}

Minimizer::Minimizer() : minimizer_(nullptr) {
  gsl_use_return_codes();
  minimizer_.reset(gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent));
  if (!minimizer_) gsl_check(GSL_ENOMEM, "gsl_min_fminimizer_alloc");
}

GaussLegendreTable::GaussLegendreTable(std::size_t points) : table_(nullptr) {
  gsl_use_return_codes();
  table_.reset(gsl_integration_glfixed_table_alloc(points));
  if (!table_) gsl_check(GSL_ENOMEM, "gsl_integration_glfixed_table_alloc");
}

}  // namespace bridge::detail
