// PART (spec 4.8): the input's parts (a glTF input's primitives, as vertex
// blocks in the input's order) and their materials.
#pragma once

#include <cstdint>
#include <vector>

#include "../common/byte_io.h"
#include "meshwave/animation.h"
#include "meshwave/status.h"

namespace meshwave {

// The chunk's payload; empty when there is nothing to carry (one part or none,
// and no material) or when the parts do not tile the input's vertices in order.
Result<std::vector<uint8_t>> EncodePartChunk(const Animation& input);

// Appends the PART chunk (if any) to the stream's prefix; *bytes: its size.
Status AppendPartChunk(const Animation& input, ByteWriter* prefix, uint64_t* bytes);

}  // namespace meshwave
