#pragma once
// A one-line progress bar with elapsed time and ETA on stderr, for long generations and batches
// (the CLIs, dem's table slices, the Python module): redrawn in place on a terminal, one line
// per 10 % otherwise, so that logs stay short.

#include <chrono>
#include <string>

namespace bridge {

class ProgressBar {
 public:
  explicit ProgressBar(std::string label);
  /// `done` of `total` units; call from one thread at a time (batch.hpp's ProgressCallback).
  void update(long done, long total);

 private:
  std::string label_;
  bool tty_;
  std::chrono::steady_clock::time_point start_;
  double last_ = -1.0;  // s, elapsed at the last redraw
  int last_percent_ = -100;
};

}  // namespace bridge
