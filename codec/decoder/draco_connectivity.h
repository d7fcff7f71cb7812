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
  uint32_t draco_points = 0;  // the first draco_points vertices; the rest are isolated
  std::vector<Triangle> triangles;
  std::vector<uint32_t> original_index;  // when the stream carries indices
};

// `expect_vertices` / `expect_triangles`: the counts the container declares.
// Draco drops the points no triangle uses, so the mesh may have fewer points
// (at least one): canonical vertices from its point count up to
// expect_vertices are the isolated ones, in no triangle. More points, or
// another triangle count, is an error. `with_index`: read x of each position
// as an index; the indices must be distinct and below expect_vertices, and the
// isolated vertices get the indices no point carries, in increasing order.
Result<DecodedConnectivity> DecodeConnectivity(const uint8_t* data, size_t size, uint32_t expect_vertices,
                                               uint32_t expect_triangles, bool with_index, const char* element);

}  // namespace meshwave
