// Mode 4's spatial synthesis of a GOP's output rows under HEAD.period: a row
// of the repeat band that decoded no coefficient equals its key frame before
// the spatial synthesis, so it is the key frame's output, copied once that
// one is synthesized (the same values; format-spec 6).
#pragma once

#include <cstdint>
#include <vector>

#include "../common/gop_temporal.h"

namespace meshwave {

class RepeatRows {
 public:
  void Begin(uint32_t n, uint32_t period) {
    n_ = n, period_ = period;
    coded_.assign(n, 0);
    synthesized_.assign(n, 0);
  }
  void Coded(uint32_t row, bool any) { coded_[row] |= any; }
  // Output row i (in output order): the row it is copied from once the rows
  // to synthesize are done, or UINT32_MAX when row i is synthesized itself.
  uint32_t Source(uint32_t i) {
    const uint32_t key = RepeatKey(n_, period_, i);
    const uint32_t source = key != UINT32_MAX && !coded_[i] && synthesized_[key] ? key : UINT32_MAX;
    synthesized_[i] = 1;
    return source;
  }

 private:
  uint32_t n_ = 0, period_ = 0;
  std::vector<uint8_t> coded_, synthesized_;
};

}  // namespace meshwave
