// PART (spec 4.8): the input's parts and their materials, checked against the
// input's vertex count.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "meshwave/animation.h"
#include "meshwave/status.h"

namespace meshwave {

struct PartData {
  std::vector<InputPart> parts;  // vertex blocks tiling the input's vertices (no triangle ranges yet)
  std::vector<Material> materials;
};

// `offset`: the payload's position in the file (for messages); `vertex_count`:
// the input's vertices as read (HEAD.input_vertex_count).
Status ParsePartChunk(const uint8_t* payload, size_t size, size_t offset, uint32_t vertex_count, PartData* out);

// Sorts `triangles` by the part of their first vertex (keeping their order
// within a part) and sets each part's triangle range.
void GroupTrianglesByPart(std::vector<Triangle>* triangles, std::vector<InputPart>* parts);

}  // namespace meshwave
