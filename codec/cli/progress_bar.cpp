#include "progress_bar.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace meshwave::cli {

ProgressBar::ProgressBar(std::string label)
    : label_(std::move(label)), enabled_(::isatty(STDERR_FILENO) == 1), last_(std::chrono::steady_clock::now()) {}

ProgressBar::~ProgressBar() {
  if (drawn_) std::fprintf(stderr, "\r\033[K");
}

ProgressCallback ProgressBar::callback() {
  return [this](double fraction) {
    Update(fraction);
    return true;
  };
}

void ProgressBar::Update(double fraction) {
  if (!enabled_) return;
  auto now = std::chrono::steady_clock::now();
  if (fraction < 1.0 && now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  constexpr int kWidth = 30;
  const int filled = int(std::clamp(fraction, 0.0, 1.0) * kWidth);
  std::fprintf(stderr, "\r%s [%.*s%*s] %3d%%", label_.c_str(), filled, "##############################",
               kWidth - filled, "", int(fraction * 100));
  std::fflush(stderr);
  drawn_ = true;
}

}  // namespace meshwave::cli
