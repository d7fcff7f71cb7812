// The map from input vertices to the semiregular surface (ORIG chunk): each
// vertex as a base face and barycentric coordinates in it, quantized to
// 2^-bits, range-coded against the previous vertex in stream order, after
// the vertex's index in the input.
#pragma once

#include <cstdint>
#include <vector>

#include "../common/range_coder.h"
#include "meshwave/animation.h"

namespace meshwave {

struct SurfaceLocation {
  bool located = false;
  uint32_t base_face = 0;
  uint32_t u = 0, v = 0;  // barycentric coordinates of corners 1 and 2, times 2^bits
};

// input_index[k]: the input vertex that stream vertex k is (a permutation).
// Both are predicted from the reference vertex of k (LocationReferences).
std::vector<uint8_t> EncodeLocations(const std::vector<uint32_t>& input_index, const std::vector<SurfaceLocation>& locations,
                                     const std::vector<uint32_t>& reference);

// The input's vertex list when preparation changed it: each input vertex's
// prepared vertex, then the input's triangles (input numbering), each coded
// through the prepared mesh: its first corner's prepared vertex, the others
// as neighbours of it, and which input copy each corner is.
std::vector<uint8_t> EncodeUnweld(const std::vector<uint32_t>& input_to_vertex, const std::vector<Triangle>& input_triangles,
                                  uint32_t prepared_count, const std::vector<Triangle>& prepared_triangles);

}  // namespace meshwave
