// The input's vertex order in BASE (spec 3, flags bit 1): for each vertex k of
// the canonical (Draco) order, the input vertex it is, predicted from its
// latest-decoded neighbour and coded as a zigzag Exp-Golomb residual through
// the range coder. Cheaper than Draco carrying the index as a position
// attribute, which costs about 13 bits a vertex (bench/RESULTS-bits.md).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "meshwave/animation.h"
#include "meshwave/status.h"

namespace meshwave {

// For each canonical vertex, its largest neighbour below it (UINT32_MAX:
// none): the neighbour decoded last, whose input index + 1 predicts its own.
std::vector<uint32_t> LatestDecodedNeighbour(const std::vector<Triangle>& triangles, uint32_t n);

// input_index[k]: the input vertex of canonical vertex k (a permutation of
// 0..n-1); triangles: the canonical connectivity.
std::vector<uint8_t> EncodeVertexOrder(const std::vector<Triangle>& triangles, const std::vector<uint32_t>& input_index);

// Fails (naming `element` and `offset`) unless the bytes give a permutation of 0..n-1.
Status DecodeVertexOrder(const uint8_t* data, size_t size, size_t offset, const std::vector<Triangle>& triangles, uint32_t n,
                         const std::string& element, std::vector<uint32_t>* input_index);

}  // namespace meshwave
