#pragma once
// The entry points of a kernel set (interpolator_kernels.hpp) on its lane types: included by
// the kernel set's translation unit after its target pragma, which then instantiates
// Kernels<S> with `template struct`.

#include "interpolator_kernels.hpp"
#include "interpolator_lookups.hpp"

namespace tables::detail {

template <KernelSet S>
struct LanesOf;

#if defined(__SSE2__)
template <>
struct LanesOf<KernelSet::kSse2> {
  using type = lanes::LaneSet<lanes::Sse2, lanes::Sse2, lanes::Scalar>;
};
#else
template <>
struct LanesOf<KernelSet::kSse2> {
  using type = lanes::LaneSet<lanes::Scalar, lanes::Scalar, lanes::Scalar>;
};
#endif
#if defined(TABLES_TARGET_AVX2)
template <>
struct LanesOf<KernelSet::kAvx2> {
  using type = lanes::LaneSet<lanes::Avx2, lanes::Avx2, lanes::Avx2>;
};
#endif
#if defined(TABLES_TARGET_AVX512)
template <>
struct LanesOf<KernelSet::kAvx512> {
  using type = lanes::LaneSet<lanes::Avx2, lanes::Avx512, lanes::Avx512>;
};
#endif

template <KernelSet S>
[[gnu::noinline]] void Kernels<S>::prepare_pair(const LookupData& t, double r, double s,
                                                PairPoint& p) noexcept {
  kernels::prepare<typename LanesOf<S>::type>(t, r, s, p);
}

template <KernelSet S>
[[gnu::noinline]] LookupStatus Kernels<S>::force_rsd(const LookupData& t, double r, double s,
                                                     double d, double& f) noexcept {
  using Set = typename LanesOf<S>::type;
  PairPoint pair;
  kernels::prepare<Set>(t, r, s, pair);
  return kernels::force_at<Set>(t, pair, d, f);
}

template <KernelSet S>
[[gnu::noinline]] LookupStatus Kernels<S>::force_pair(const LookupData& t, const PairPoint& pair,
                                                      double d, double& f) noexcept {
  return kernels::force_at<typename LanesOf<S>::type>(t, pair, d, f);
}

template <KernelSet S>
[[gnu::noinline]] LookupStatus Kernels<S>::force_cell(const LookupData& t, const PairPoint& pair,
                                                      GapCell& cell, double d, double& f) noexcept {
  return kernels::cell_force<typename LanesOf<S>::type>(t, pair, cell, d, f);
}

template <KernelSet S>
[[gnu::noinline]] void Kernels<S>::force_cells(const LookupData& t, int n,
                                               const PairPoint* const* pairs, GapCell* const* cells,
                                               const double* d, double* f,
                                               LookupStatus* status) noexcept {
  kernels::cell_forces<typename LanesOf<S>::type>(t, n, pairs, cells, d, f, status);
}

template <KernelSet S>
[[gnu::noinline]] void Kernels<S>::force_points(const LookupData& t, int n, const double* r,
                                                const double* s, const double* d, double* f,
                                                LookupStatus* status) noexcept {
  kernels::force_rsd_batch<typename LanesOf<S>::type>(t, n, r, s, d, f, status);
}

template <KernelSet S>
[[gnu::noinline]] LookupStatus Kernels<S>::lookup_rsd(const LookupData& t, FieldMask held, double r,
                                                      double s, double d, FieldMask mask,
                                                      BridgeQuantities& out) noexcept {
  using Set = typename LanesOf<S>::type;
  PairPoint pair;
  kernels::prepare<Set>(t, r, s, pair);
  return kernels::lookup_at<Set>(t, held, pair, d, mask, out);
}

template <KernelSet S>
[[gnu::noinline]] void Kernels<S>::lookup_points(const LookupData& t, FieldMask held, int n,
                                                 const double* r, const double* s, const double* d,
                                                 FieldMask mask, BridgeQuantities* out,
                                                 LookupStatus* status) noexcept {
  kernels::lookup_rsd_batch<typename LanesOf<S>::type>(t, held, n, r, s, d, mask, out, status);
}

template <KernelSet S>
[[gnu::noinline]] LookupStatus Kernels<S>::lookup_pair(const LookupData& t, FieldMask held,
                                                       const PairPoint& pair, double d,
                                                       FieldMask mask,
                                                       BridgeQuantities& out) noexcept {
  return kernels::lookup_at<typename LanesOf<S>::type>(t, held, pair, d, mask, out);
}

template <KernelSet S>
double Kernels<S>::mapped_value(const AxisMap& m, double v) noexcept {
  return kernels::mapped<typename LanesOf<S>::type>(m, v);
}

template <KernelSet S>
int Kernels<S>::stencil_base(const AxisMap& m, double v) noexcept {
  return kernels::axis_coordinate<typename LanesOf<S>::type>(m, v).base;
}

}  // namespace tables::detail
