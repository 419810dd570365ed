#include "dem/memory_check.hpp"

#include <fmt/format.h>
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "dem/model.hpp"
#include "dem/simulation.hpp"

namespace dem {

namespace {
constexpr double kDenseSolidFraction = 0.64;  // random close packing
constexpr double kContactsPerSphere = 6.0;    // isostatic frictionless packing, an upper value
// The program, its libraries, thread stacks and the table of a dry run.
constexpr std::uint64_t kFixedBytes = std::uint64_t{64} << 20;

// `key` of a "key value" file (meminfo-style, value with an optional " kB"); nullopt if absent.
std::optional<double> read_key(const char* path, const std::string& key, double unit) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.compare(0, key.size(), key) != 0) continue;
    std::istringstream values(line.substr(key.size()));
    double v = 0.0;
    if (values >> v) return v * unit;
  }
  return std::nullopt;
}

// A file holding one number ("max" or unreadable: nullopt).
std::optional<double> read_number(const char* path) {
  std::ifstream in(path);
  double v = 0.0;
  if (in >> v) return v;
  return std::nullopt;
}

std::string gigabytes(double bytes) {
  return fmt::format("{:.3g} GB", bytes * 1e-9);
}
}  // namespace

double listed_pairs_per_sphere(double reach) {
  const double shell = 8.0 * kDenseSolidFraction * (std::pow(1.0 + reach, 3) - 1.0);
  return 0.5 * (kContactsPerSphere + shell);
}

MemoryEstimate estimate_memory(std::uint64_t spheres, double reach, bool wet,
                               std::uint64_t extra_bytes) {
  MemoryEstimate e;
  e.spheres = spheres;
  e.pairs_per_sphere = listed_pairs_per_sphere(reach);
  // Particles (5 vectors, 3 scalars), the Verlet reference position, 1/m and 1/I, the cell grid
  // (cell of, sorted ids, about one cell start), the list offsets and the search's end marker,
  // and the output temporaries (contact counts, measurement scratch).
  e.bytes_per_sphere = 5 * sizeof(Vec3) + 3 * sizeof(double) + sizeof(Vec3) + 2 * sizeof(double) +
                       3 * sizeof(std::uint32_t) + 3 * sizeof(std::uint32_t) + 4 * sizeof(double);
  // Ids and state, held twice while a rebuild makes the new lists; the search's candidate entry.
  std::uint64_t pair = 2 * (2 * sizeof(std::uint32_t) + sizeof(PairState)) + sizeof(std::uint32_t);
  if (wet) pair += 2 * (sizeof(tables::PairPoint) + sizeof(tables::GapCell));
  e.bytes_per_pair = pair;
  e.fixed_bytes = kFixedBytes + extra_bytes;
  return e;
}

std::optional<AvailableMemory> available_memory() {
  std::optional<AvailableMemory> best;
  auto consider = [&best](std::optional<double> bytes, std::string source) {
    if (bytes && (!best || *bytes < best->bytes))
      best = AvailableMemory{std::max(0.0, *bytes), std::move(source)};
  };
  consider(read_key("/proc/meminfo", "MemAvailable:", 1024.0), "MemAvailable in /proc/meminfo");
  const auto v2_max = read_number("/sys/fs/cgroup/memory.max");
  const auto v2_now = read_number("/sys/fs/cgroup/memory.current");
  if (v2_max && v2_now) consider(*v2_max - *v2_now, "the cgroup's memory.max");
  const auto v1_max = read_number("/sys/fs/cgroup/memory/memory.limit_in_bytes");
  const auto v1_now = read_number("/sys/fs/cgroup/memory/memory.usage_in_bytes");
  if (v1_max && v1_now && *v1_max < 1e18)
    consider(*v1_max - *v1_now, "the cgroup's memory.limit_in_bytes");
  rlimit limit{};
  if (::getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY) {
    const auto used = read_key("/proc/self/status", "VmSize:", 1024.0);
    consider(static_cast<double>(limit.rlim_cur) - used.value_or(0.0),
             "the address-space limit (ulimit -v)");
  }
  return best;
}

void check_memory(const MemoryEstimate& estimate, const std::string& what) {
  const std::optional<AvailableMemory> available = available_memory();
  if (!available || estimate.total() <= available->bytes) return;
  throw MemoryError(fmt::format(
      "{} needs about {} of memory ({} spheres at {} B each, {:.2f} listed pairs per sphere at "
      "{} B each, and {:.0f} MiB), more than the {} available ({}): lower sample.count, or "
      "override the check (dem run --ignore-memory-check)",
      what, gigabytes(estimate.total()), estimate.spheres, estimate.bytes_per_sphere,
      estimate.pairs_per_sphere, estimate.bytes_per_pair,
      static_cast<double>(estimate.fixed_bytes) / (1 << 20), gigabytes(available->bytes),
      available->source));
}

}  // namespace dem
