// The ATTR chunk's payload (spec 4.7): each static attribute of the input's
// vertices as a Draco point cloud in the input's vertex order (sequential
// encoding, quantized to `bits` per component over the attribute's box, or
// float32 as is with bits = 0), then the texture's file bytes when asked for.
#pragma once

#include <cstdint>
#include <vector>

#include "../common/byte_io.h"
#include "meshwave/animation.h"
#include "meshwave/status.h"

namespace meshwave {

struct AttributeChunkOptions {
  uint32_t bits = 16;
  bool texture = false;
};

// `input` holds the attributes for `vertex_count` input vertices. Empty when
// there is nothing to carry; texture_bytes: the texture image's bytes in it.
Result<std::vector<uint8_t>> EncodeAttributeChunk(const Animation& input, uint32_t vertex_count,
                                                  const AttributeChunkOptions& options, uint64_t* texture_bytes);

// Appends the ATTR chunk of `input` (its own vertices) to the stream's header
// chunks when there is something to carry; `bytes`: the chunk's, framing
// included; `texture_bytes`: the texture image's inside it.
Status AppendAttributeChunk(const Animation& input, const AttributeChunkOptions& options, ByteWriter* prefix,
                            uint64_t* bytes, uint64_t* texture_bytes);

}  // namespace meshwave
