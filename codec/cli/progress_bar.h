// Progress on stderr: a bar redrawn at most ~10 Hz when stderr is a terminal;
// otherwise (batch jobs, logs) one line every 10 s once a run is that long.
// With a total it shows units done, units per second and the time left.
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
  // What the fraction counts: e.g. 1047 "frames".
  void SetTotal(double total, std::string unit);

 private:
  std::string Text(double fraction) const;

  std::string label_;
  bool terminal_;
  bool drawn_ = false;
  double total_ = 0;
  std::string unit_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace meshwave::cli
