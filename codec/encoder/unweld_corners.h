// The unweld table by corners (format-spec 4, ORIG flags bit 2): the input's
// vertex list restored without coding its triangles again. The output's
// triangles are the prepared mesh's, in the order the decoder holds them
// (BASE's), each corner the input copy the input's own triangle used there.
#pragma once

#include <cstdint>
#include <vector>

#include "meshwave/animation.h"

namespace meshwave {

// canonical: the prepared mesh as the decoder builds it (prepared numbering).
// Empty when the input's triangles are not exactly the canonical ones, with
// the same orientation (say, triangles preparation dropped or split): then the
// per-triangle table (EncodeUnweld) applies, which also keeps their order.
std::vector<uint8_t> EncodeUnweldByCorners(const std::vector<uint32_t>& input_to_vertex,
                                           const std::vector<Triangle>& input_triangles, uint32_t prepared_count,
                                           const std::vector<Triangle>& canonical);

}  // namespace meshwave
