// A progress bar on stderr, drawn only when stderr is a terminal, at most ~10 Hz.
#pragma once

#include <chrono>
#include <string>

#include "meshwave/progress.h"

namespace meshwave::cli {

class ProgressBar {
 public:
  explicit ProgressBar(std::string label);
  ~ProgressBar();
  // A callback for the library; never cancels.
  ProgressCallback callback();
  void Update(double fraction);

 private:
  std::string label_;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace meshwave::cli
