#include "sundials_check.hpp"

#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <stdexcept>

namespace bridge::detail {

std::string cvode_flag_name(int flag) {
  char* name = CVodeGetReturnFlagName(flag);  // malloc'ed by CVODES
  std::string result = name != nullptr ? name : "unknown flag";
  free(name);  // NOLINT(cppcoreguidelines-no-malloc): CVODES API contract
  return result;
}

void check_cvode(int flag, const char* call) {
  if (flag < 0) {
    throw std::runtime_error(std::string(call) + ": " + cvode_flag_name(flag) + " (" +
                             std::to_string(flag) + ")");
  }
}

SunContext::SunContext() {
  if (SUNContext_Create(nullptr, &context_) != 0 || context_ == nullptr) {
    throw std::runtime_error("SUNContext_Create failed");
  }
}
SunContext::~SunContext() {
  SUNContext_Free(&context_);
}

NVector::NVector(sunindextype length, SUNContext context)
    : vector_(N_VNew_Serial(length, context)) {
  if (vector_ == nullptr) throw std::runtime_error("N_VNew_Serial failed");
}
NVector::~NVector() {
  N_VDestroy(vector_);
}

NonlinearSolver::NonlinearSolver(SUNNonlinearSolver solver) : solver_(solver) {
  if (solver_ == nullptr) throw std::runtime_error("SUNNonlinSol creation failed");
}
NonlinearSolver::~NonlinearSolver() {
  SUNNonlinSolFree(solver_);
}

CvodeMemory::CvodeMemory(int method, SUNContext context) : memory_(CVodeCreate(method, context)) {
  if (memory_ == nullptr) throw std::runtime_error("CVodeCreate failed");
}
CvodeMemory::~CvodeMemory() {
  CVodeFree(&memory_);
}

}  // namespace bridge::detail
