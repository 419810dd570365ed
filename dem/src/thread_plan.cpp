// The thread plan of the particle pass: the team size, each thread's particle range and the
// cross pairs between ranges.

#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "dem/simulation.hpp"

namespace dem {

namespace {

// Particles per thread below which another thread gains nothing (measured on the dense
// bench packings: 1,000 spheres step as fast on 1 thread as on 2, 5,000 1.4x faster on 2), and
// a thread that waits at every step's barriers only adds the risk of waiting for a core.
constexpr std::size_t kParticlesPerThread = 2500;

}  // namespace

int Simulation::team_size() const {
  if (numerics_.threads > 0) return numerics_.threads;
  const auto useful = std::max<std::size_t>(1, particles_.size() / kParticlesPerThread);
  return static_cast<int>(std::min<std::size_t>(omp_get_max_threads(), useful));
}

void Simulation::plan_threads_(int threads) {
  const std::size_t n = particles_.size();
  const std::uint32_t* po = inter_.pair_offset.data();
  const std::uint32_t* second = inter_.second.data();
  // Contiguous particle ranges of about equal work, a particle costing about two pairs. The
  // cross pairs are computed before the barrier, shared evenly by the threads: so the work to
  // balance is each thread's sweep without them. Two passes: the ranges by total work,
  // then by work minus the cross pairs those ranges gave.
  std::vector<double> weight(n);
  for (std::size_t p = 0; p < n; ++p) weight[p] = static_cast<double>(po[p + 1] - po[p]) + 2.0;
  auto split = [&] {
    double total = 0.0;
    for (const double wp : weight) total += wp;
    thread_begin_.assign(threads + 1, static_cast<std::uint32_t>(n));
    thread_begin_[0] = 0;
    double sum = 0.0;
    std::size_t p = 0;
    for (int t = 1; t < threads; ++t) {
      const double target = total * t / threads;
      while (p < n && sum + weight[p] <= target) sum += weight[p++];
      thread_begin_[t] = static_cast<std::uint32_t>(p);
    }
  };
  auto find_cross = [&] {
    cross_pair_.clear();
    thread_cross_begin_.assign(threads + 1, 0);
    for (int t = 0; t < threads; ++t) {
      thread_cross_begin_[t] = cross_pair_.size();
      const std::uint32_t end = thread_begin_[t + 1];
      for (std::uint32_t k = po[thread_begin_[t]]; k < po[end]; ++k)
        if (second[k] >= end) cross_pair_.push_back(k);
    }
    thread_cross_begin_[threads] = cross_pair_.size();
  };
  split();
  if (threads > 1) {
    find_cross();
    for (const std::uint32_t k : cross_pair_) weight[inter_.first[k]] -= 1.0;
    split();
  }
  find_cross();
  cross_out_.resize(cross_pair_.size());
  // The cross pairs by the thread owning their second particle, in cross_pair_ order (a
  // counting sort): each thread adds its incoming contributions in the order of the pairs.
  thread_incoming_begin_.assign(threads + 1, 0);
  std::vector<std::uint32_t> owner(cross_pair_.size());
  for (std::size_t c = 0; c < cross_pair_.size(); ++c) {
    const std::uint32_t j = second[cross_pair_[c]];
    const auto t =
        static_cast<std::size_t>(std::upper_bound(thread_begin_.begin(), thread_begin_.end(), j) -
                                 thread_begin_.begin() - 1);
    owner[c] = static_cast<std::uint32_t>(t);
    ++thread_incoming_begin_[t + 1];
  }
  for (int t = 0; t < threads; ++t) thread_incoming_begin_[t + 1] += thread_incoming_begin_[t];
  incoming_cross_.resize(cross_pair_.size());
  std::vector<std::size_t> fill(thread_incoming_begin_.begin(), thread_incoming_begin_.end() - 1);
  for (std::size_t c = 0; c < cross_pair_.size(); ++c)
    incoming_cross_[fill[owner[c]]++] = static_cast<std::uint32_t>(c);
  planned_threads_ = threads;
}

}  // namespace dem
