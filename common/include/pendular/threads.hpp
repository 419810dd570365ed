#pragma once
// The thread counts every front end accepts (the bridgegen and dem command lines, scene files,
// the libraries' options, the Python module): 0 (all cores, or the front end's automatic
// count) to kMaxThreads.

namespace pendular {

/// OpenMP crashes or runs out of memory creating far more threads than any machine has.
inline constexpr int kMaxThreads = 1024;

}  // namespace pendular
