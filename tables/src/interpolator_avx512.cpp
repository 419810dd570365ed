// The kAvx512 kernel set (interpolator_kernels.hpp): AVX-512F on top of AVX2 + FMA.
#include "interpolator_kernel_deps.hpp"

#if defined(__x86_64__)
#pragma GCC push_options
#pragma GCC target("avx2,fma,avx512f")
// GCC 12's AVX-512 intrinsics warn on their own _mm512_undefined_*() (GCC bug 105593).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#define TABLES_TARGET_AVX512 1  // the lane types of this target (interpolator_lanes.hpp)
#include "interpolator_entries.hpp"

template struct tables::detail::Kernels<tables::detail::KernelSet::kAvx512>;
#pragma GCC diagnostic pop
#pragma GCC pop_options
#endif
