#pragma once
// The one RAII owner of SUNDIALS objects and the one helper that checks their return codes.
// Private to bridgegen_core.

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_nonlinearsolver.h>

#include <string>
#include <string_view>

namespace bridge::detail {

/// Throws std::runtime_error "<call>: <CV_FLAG_NAME> (<flag>)[: <detail>]" when flag < 0 (the
/// failures of every CVODES call).
void check_cvode(int flag, std::string_view call, std::string_view detail = {});
/// Name of a CVODE return flag ("CV_TOO_MUCH_WORK", ...).
std::string cvode_flag_name(int flag);

/// Owns one SUNDIALS object: `Free` releases it (a destructor cannot report a failure, and
/// SUNDIALS' free functions have none for a valid object). Built from the creating call's
/// result, which must not be null.
template <class Handle, void (*Free)(Handle&)>
class SundialsHandle {
 public:
  SundialsHandle(Handle handle, std::string_view creator);
  ~SundialsHandle() {
    if (handle_ != nullptr) Free(handle_);
  }
  SundialsHandle(const SundialsHandle&) = delete;
  SundialsHandle& operator=(const SundialsHandle&) = delete;
  Handle get() const { return handle_; }

 private:
  Handle handle_;
};

/// Throws std::runtime_error "<creator> failed" (a null handle: out of memory).
[[noreturn]] void throw_creation_failed(std::string_view creator);

template <class Handle, void (*Free)(Handle&)>
SundialsHandle<Handle, Free>::SundialsHandle(Handle handle, std::string_view creator)
    : handle_(handle) {
  if (handle_ == nullptr) throw_creation_failed(creator);
}

inline void free_context(SUNContext& context) {
  SUNContext_Free(&context);
}
inline void free_vector(N_Vector& vector) {
  N_VDestroy(vector);
}
inline void free_nonlinear_solver(SUNNonlinearSolver& solver) {
  SUNNonlinSolFree(solver);
}
inline void free_cvode_memory(void*& memory) {
  CVodeFree(&memory);
}

using SunContext = SundialsHandle<SUNContext, free_context>;
using NVector = SundialsHandle<N_Vector, free_vector>;
using NonlinearSolver = SundialsHandle<SUNNonlinearSolver, free_nonlinear_solver>;
using CvodeMemory = SundialsHandle<void*, free_cvode_memory>;

/// A new SUNDIALS context, its creation code checked.
SunContext make_context();
/// A serial vector of `length` components.
NVector make_vector(sunindextype length, SUNContext context);

}  // namespace bridge::detail
