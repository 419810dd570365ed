#include "bridgegen/progress_bar.hpp"

#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace bridge {

ProgressBar::ProgressBar(std::string label)
    : label_(std::move(label)),
      tty_(isatty(fileno(stderr)) != 0),
      start_(std::chrono::steady_clock::now()) {}

void ProgressBar::update(long done, long total) {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const int percent = static_cast<int>(100 * done / std::max(total, 1L));
  const bool redraw = tty_ ? elapsed - last_ >= 0.2 || done == total
                           : percent / 10 != last_percent_ / 10 || done == total;
  if (!redraw) return;
  last_ = elapsed;
  last_percent_ = percent;
  const double eta = done > 0 ? elapsed * static_cast<double>(total - done) / done : 0.0;
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(kWidth * done / std::max(total, 1L));
  fmt::print(stderr, "{}{} [{}{}] {:3d}% {}/{}  elapsed {:.0f}s  ETA {:.0f}s{}", tty_ ? "\r" : "",
             label_, std::string(filled, '#'), std::string(kWidth - filled, '.'), percent, done,
             total, elapsed, eta, tty_ ? (done == total ? "\n" : "") : "\n");
  std::fflush(stderr);
}

}  // namespace bridge
