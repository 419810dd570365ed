// The kSse2 kernel set (interpolator_kernels.hpp): the x86-64 baseline, plain C++ elsewhere.
#include "interpolator_entries.hpp"
#include "interpolator_kernel_deps.hpp"

template struct tables::detail::Kernels<tables::detail::KernelSet::kSse2>;
