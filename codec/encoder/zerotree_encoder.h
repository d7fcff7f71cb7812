// Encoder side of the embedded zerotree coder (common/zerotree.h).
#pragma once

#include <cstdint>
#include <vector>

#include "../common/zerotree.h"

namespace meshwave {

struct CodedBlock {
  int top_plane = -1;                        // -1: every coefficient quantizes to 0
  std::vector<std::vector<uint8_t>> passes;  // one segment per plane, top first
  // Squared error removed by each pass, in squared quantizer steps, with the
  // decoder's reconstruction (same offset).
  std::vector<double> distortion_drop;
  double initial_distortion = 0;  // sum of squared coefficients (no pass decoded)
};

// coefficients: vertex_count values in units of the quantizer step (signed);
// those of the levels in `band` are coded, planes top .. min_plane (>= 0).
CodedBlock EncodeZerotreeBlock(const Hierarchy& h, const std::vector<uint8_t>& levels, LevelBand band,
                               const float* coefficients, float reconstruction_offset, int min_plane = 0);

}  // namespace meshwave
