// Mode 4's spatial synthesis of a GOP's output rows under HEAD.period: a row
// of the repeat band that decoded no coefficient equals its key frame before
// the spatial synthesis, so it is the key frame's output, copied once that
// one is synthesized (the same values; format-spec 6).
#pragma once

#include <cstdint>
#include <cstring>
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
  // Row i of `rows` (width floats each) to positions: synthesize(row) or a copy.
  template <class Synthesize>
  void Output(uint32_t i, float* rows, size_t width, Synthesize synthesize) {
    const uint32_t key = RepeatKey(n_, period_, i);
    if (key != UINT32_MAX && !coded_[i] && synthesized_[key])
      std::memcpy(rows + size_t(i) * width, rows + size_t(key) * width, width * sizeof(float));
    else
      synthesize(rows + size_t(i) * width);
    synthesized_[i] = 1;
  }

 private:
  uint32_t n_ = 0, period_ = 0;
  std::vector<uint8_t> coded_, synthesized_;
};

}  // namespace meshwave
