#include "progress_bar.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace meshwave::cli {

ProgressBar::ProgressBar(std::string label)
    : label_(std::move(label)), terminal_(::isatty(STDERR_FILENO) == 1), start_(std::chrono::steady_clock::now()), last_(start_) {}

ProgressBar::~ProgressBar() {
  if (drawn_ && terminal_) std::fprintf(stderr, "\r\033[K");
}

ProgressCallback ProgressBar::callback() {
  return [this](double fraction) {
    Update(fraction);
    return true;
  };
}

void ProgressBar::SetTotal(double total, std::string unit) {
  total_ = total;
  unit_ = std::move(unit);
}

std::string ProgressBar::Text(double fraction) const {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  char buf[160];
  if (total_ > 0 && fraction > 0 && elapsed > 0) {
    const double done = fraction * total_;
    std::snprintf(buf, sizeof buf, " %.0f/%.0f %s, %.1f %s/s, %.0f s left", done, total_, unit_.c_str(), done / elapsed,
                  unit_.c_str(), elapsed * (1 - fraction) / fraction);
    return buf;
  }
  return "";
}

void ProgressBar::Update(double fraction) {
  fraction = std::clamp(fraction, 0.0, 1.0);
  auto now = std::chrono::steady_clock::now();
  if (!terminal_) {
    // Logs: a line every 10 s, after the first 10 s.
    if (now - start_ < std::chrono::seconds(10) || now - last_ < std::chrono::seconds(10)) return;
    last_ = now;
    std::fprintf(stderr, "%s: %3d%%%s\n", label_.c_str(), int(fraction * 100), Text(fraction).c_str());
    drawn_ = true;
    return;
  }
  if (fraction < 1.0 && now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  constexpr int kWidth = 30;
  const int filled = int(fraction * kWidth);
  std::fprintf(stderr, "\r%s [%.*s%*s] %3d%%%s\033[K", label_.c_str(), filled, "##############################", kWidth - filled,
               "", int(fraction * 100), Text(fraction).c_str());
  std::fflush(stderr);
  drawn_ = true;
}

}  // namespace meshwave::cli
