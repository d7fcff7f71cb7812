// Connectivity through Draco's edgebreaker. Draco renumbers vertices; the
// order in which it decodes them is the canonical order of the stream. A
// stream may carry each vertex's original index as its position (x = index),
// so that the decoder can restore the input's vertex order.
#pragma once

#include <cstdint>
#include <vector>

#include "meshwave/animation.h"
#include "meshwave/status.h"

namespace meshwave {

struct DecodedConnectivity {
  uint32_t vertex_count = 0;
  std::vector<Triangle> triangles;
  std::vector<uint32_t> original_index;  // when the stream carries indices
};

// `expect_vertices` / `expect_triangles`: the counts the container declares;
// anything else is an error. `with_index`: read x of each position as an index
// and check that they form a permutation.
Result<DecodedConnectivity> DecodeConnectivity(const uint8_t* data, size_t size, uint32_t expect_vertices,
                                               uint32_t expect_triangles, bool with_index, const char* element);

}  // namespace meshwave
