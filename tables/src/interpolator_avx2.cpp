// The kAvx2 kernel set (interpolator_kernels.hpp): AVX2 + FMA.
#include "interpolator_kernel_deps.hpp"

#if defined(__x86_64__)
#pragma GCC push_options
#pragma GCC target("avx2,fma")
#define TABLES_TARGET_AVX2 1  // the lane types of this target (interpolator_lanes.hpp)
#include "interpolator_entries.hpp"

template struct tables::detail::Kernels<tables::detail::KernelSet::kAvx2>;
#pragma GCC pop_options
#endif
