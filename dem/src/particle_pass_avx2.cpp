// The particle pass compiled for AVX2: 4 contacts per instruction, every Lane4 operation inlined
// (always_inline, contact_lanes.hpp). The target pragma covers this one function: the headers
// above it, the pass template included, stay baseline code, so that no out-of-line AVX2 copy of
// an inline function can replace the baseline one at link time. No FMA (the engine is built with
// -ffp-contract=off, and the kernels use none): the bits of the baseline pass (tested).

#include "dem/contact_lanes.hpp"
#include "dem/simulation.hpp"
#include "particle_pass_range.hpp"

namespace dem {

#if defined(__x86_64__) && !defined(__AVX__)
#pragma GCC push_options
#pragma GCC target("avx2")
void Simulation::advance_range_avx2_(Pass pass, const PassRange& range, double& max_d2,
                                     CapillaryCounters& events) {
  advance_range_lanes_<lanes::Lane4>(pass, range, max_d2, events);
}
#pragma GCC pop_options
#else
// Built for AVX already (or not x86-64): the baseline pass has 4 lanes (2 without x86-64's
// AVX), the widest below AVX-512F.
void Simulation::advance_range_avx2_(Pass pass, const PassRange& range, double& max_d2,
                                     CapillaryCounters& events) {
  advance_range_baseline_(pass, range, max_d2, events);
}
#endif

}  // namespace dem
