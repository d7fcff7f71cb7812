// ATTR (spec 4.7): the input's static vertex attributes and texture, checked
// against the input's vertex count and the limits before anything is decoded.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "meshwave/animation.h"
#include "meshwave/decoder.h"

namespace meshwave {

struct AttributeData {
  std::vector<VertexAttribute> attributes;
  TextureImage texture;
};

// `offset`: the payload's position in the file (for messages); `vertex_count`:
// the input's vertices as read (ORIG's unweld count, else HEAD's).
Status ParseAttributeChunk(const uint8_t* payload, size_t size, size_t offset, uint32_t vertex_count,
                           const DecodeLimits& limits, AttributeData* out);

}  // namespace meshwave
