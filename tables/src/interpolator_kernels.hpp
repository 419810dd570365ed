#pragma once
// The lookup kernels, once per instruction set (a kernel set), and what Interpolator calls:
// one entry point per public lookup, chosen at construction from the CPU.
//
// Each kernel set is its own translation unit (interpolator_sse2.cpp, interpolator_avx2.cpp,
// interpolator_avx512.cpp): it includes interpolator_kernel_deps.hpp, sets its target with
// `#pragma GCC target` and then includes interpolator_entries.hpp, which declares Kernels
// (this header) for that target and instantiates the kernels (interpolator_lookups.hpp,
// interpolator_gap_cell.hpp, on interpolator_lanes.hpp) for its lane types.
//   kSse2:   the x86-64 baseline (plain C++ elsewhere); 2 lanes, no FMA.
//   kAvx2:   AVX2 + FMA; 4 lanes.
//   kAvx512: AVX-512F: the kAvx2 kernels with the all-fields contraction, the exps and the
//            batched point and GapCell lookups on 8 lanes, the same operations per lane, so
//            the same bits as kAvx2.
// Inside an entry point everything is inlined: the two logs, the Lagrange weights, the d_rupt
// contraction and exp, the gap mapping, the stencil contraction and the exps.

#include <cstdint>

#include "interpolator_data.hpp"
#include "tables/field_mask.hpp"
#include "tables/fields.hpp"
#include "tables/interpolator.hpp"

namespace tables::detail {

enum class KernelSet : std::uint8_t { kSse2, kAvx2, kAvx512 };

/// The entry points of one kernel set (each the lookup of Interpolator of the same name).
template <KernelSet S>
struct Kernels {
  static void prepare_pair(const LookupData& t, double r, double s, PairPoint& p) noexcept;
  static LookupStatus force_rsd(const LookupData& t, double r, double s, double d,
                                double& f) noexcept;
  static LookupStatus force_pair(const LookupData& t, const PairPoint& pair, double d,
                                 double& f) noexcept;
  static LookupStatus force_cell(const LookupData& t, const PairPoint& pair, GapCell& cell,
                                 double d, double& f) noexcept;
  static void force_cells(const LookupData& t, int n, const PairPoint* const* pairs,
                          GapCell* const* cells, const double* d, double* f,
                          LookupStatus* status) noexcept;
  static void force_points(const LookupData& t, int n, const double* r, const double* s,
                           const double* d, double* f, LookupStatus* status) noexcept;
  static LookupStatus lookup_rsd(const LookupData& t, FieldMask held, double r, double s, double d,
                                 FieldMask mask, BridgeQuantities& out) noexcept;
  static void lookup_points(const LookupData& t, FieldMask held, int n, const double* r,
                            const double* s, const double* d, FieldMask mask, BridgeQuantities* out,
                            LookupStatus* status) noexcept;
  static LookupStatus lookup_pair(const LookupData& t, FieldMask held, const PairPoint& pair,
                                  double d, FieldMask mask, BridgeQuantities& out) noexcept;
  /// The mapped coordinate of an axis value and its stencil start, with this kernel set's log
  /// (for the constructor: it holds the nodes the lookups' stencils use).
  static double mapped_value(const AxisMap& m, double v) noexcept;
  static int stencil_base(const AxisMap& m, double v) noexcept;
};

extern template struct Kernels<KernelSet::kSse2>;
#if defined(__x86_64__)
extern template struct Kernels<KernelSet::kAvx2>;
extern template struct Kernels<KernelSet::kAvx512>;
#endif

}  // namespace tables::detail
