// Mode 4's spatial synthesis of a GOP's output rows, after the temporal one.
// Under HEAD.period a row of the repeat band that decoded no coefficient
// equals its key frame before the spatial synthesis, so it is the key frame's
// output, copied once that one is synthesized (the same values; format-spec
// 6). The other rows are synthesized together (common/batch_synthesis.h).
#pragma once

#include <cstdint>
#include <cstring>
#include <utility>
#include <vector>

#include "../common/batch_synthesis.h"
#include "../common/gop_temporal.h"

namespace meshwave {

class RepeatRows {
 public:
  void Begin(uint32_t n, uint32_t period) {
    n_ = n, period_ = period;
    coded_.assign(n, 0);
  }
  void Coded(uint32_t row, bool any) { coded_[row] |= any; }
  // Synthesizes the rows out_rows[.].first of `rows` (width floats each, in
  // output order) to levels 1 .. lod of t, on `threads` workers.
  void Synthesize(const std::vector<std::pair<uint32_t, uint32_t>>& out_rows, float* rows, size_t width,
                  const SpatialTransform& t, uint32_t lod, int threads) {
    synthesized_.assign(n_, 0);
    synthesize_.clear(), copies_.clear();
    for (const auto& row : out_rows) {
      const uint32_t i = row.first, key = RepeatKey(n_, period_, i);
      if (key != UINT32_MAX && !coded_[i] && synthesized_[key]) copies_.emplace_back(i, key);
      else synthesize_.push_back(i);
      synthesized_[i] = 1;
    }
    InverseSpatialRows(t, rows, width, synthesize_.data(), synthesize_.size(), lod, threads);
    for (const auto& [to, from] : copies_) std::memcpy(rows + size_t(to) * width, rows + size_t(from) * width, width * sizeof(float));
  }

 private:
  uint32_t n_ = 0, period_ = 0;
  std::vector<uint8_t> coded_, synthesized_;
  std::vector<uint32_t> synthesize_;
  std::vector<std::pair<uint32_t, uint32_t>> copies_;
};

}  // namespace meshwave
