// The particle pass compiled for AVX-512F (and AVX2): 8 contacts per instruction, every Lane8
// operation inlined (always_inline, contact_lanes.hpp). As in particle_pass_avx2.cpp, the target
// pragma covers this one function, and the results are the bits of the baseline pass (tested).

#include "dem/contact_lanes.hpp"
#include "dem/simulation.hpp"
#include "particle_pass_range.hpp"

namespace dem {

#if defined(__x86_64__)
#if !defined(__AVX512F__)
#pragma GCC push_options
#pragma GCC target("avx512f,avx2")
#endif
void Simulation::advance_range_avx512_(Pass pass, const PassRange& range, double& max_d2,
                                       CapillaryCounters& events) {
  advance_range_lanes_<lanes::Lane8>(pass, range, max_d2, events);
}
#if !defined(__AVX512F__)
#pragma GCC pop_options
#endif
#else
// Not x86-64: the baseline pass.
void Simulation::advance_range_avx512_(Pass pass, const PassRange& range, double& max_d2,
                                       CapillaryCounters& events) {
  advance_range_baseline_(pass, range, max_d2, events);
}
#endif

}  // namespace dem
