#pragma once
// Memory a run needs, estimated from the scene's numbers before anything is allocated, and the
// memory the process can get: a scene that cannot fit is refused at once instead of swapping or
// being killed after minutes of allocation.

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

namespace dem {

/// Peak bytes of a run: per sphere (particle arrays, Verlet references, cell grid, output
/// temporaries), per listed sphere pair (ids and state, twice during a list rebuild, the
/// search's candidate; the bridge lookup caches of a wet run), plus fixed bytes (the program,
/// a wet run's table).
struct MemoryEstimate {
  std::uint64_t spheres = 0;
  double pairs_per_sphere = 0.0;  ///< listed pairs per sphere in a dense packing
  std::uint64_t bytes_per_sphere = 0;
  std::uint64_t bytes_per_pair = 0;
  std::uint64_t fixed_bytes = 0;
  double total() const {
    return static_cast<double>(spheres) * (static_cast<double>(bytes_per_sphere) +
                                           pairs_per_sphere * static_cast<double>(bytes_per_pair)) +
           static_cast<double>(fixed_bytes);
  }
};

/// Listed pairs per sphere of a dense packing (solid fraction 0.64, 6 contacts per sphere)
/// whose pairs are listed up to a gap of `reach` mean diameters: half of the 6 contacts plus
/// the centres in the shell between D and D (1 + reach) at the packing's number density.
double listed_pairs_per_sphere(double reach);

/// The estimate for `spheres` spheres listed up to `reach` (skin plus interaction margin, in
/// mean diameters); `wet`: bridge lookup caches per pair; `extra_bytes`: e.g. the table.
MemoryEstimate estimate_memory(std::uint64_t spheres, double reach, bool wet,
                               std::uint64_t extra_bytes = 0);

/// Memory this process can still get: MemAvailable of /proc/meminfo, lowered to what the
/// cgroup limit (v2 memory.max, v1 memory.limit_in_bytes) or RLIMIT_AS leaves, when tighter.
struct AvailableMemory {
  double bytes = 0.0;
  std::string source;  ///< which limit it is, for messages
};
std::optional<AvailableMemory> available_memory();

/// A scene that does not fit in the available memory; what() gives both amounts.
class MemoryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Throws MemoryError when `estimate` exceeds the available memory (nothing is checked when the
/// available memory cannot be read). `what` names the run in the message.
void check_memory(const MemoryEstimate& estimate, const std::string& what);

}  // namespace dem
