// POLY (spec 4.9): the input's polygons, as groups of the triangles a decoder
// outputs on the input's connectivity, so that it can give the faces back.
#pragma once

#include <cstdint>

#include "../common/byte_io.h"
#include "meshwave/animation.h"
#include "meshwave/status.h"

namespace meshwave {

// Appends the POLY chunk to the stream's prefix (its header chunks, HEAD to
// PART) when the input (as read) has polygons: the output's triangles are
// those a decode of that prefix on the input's connectivity gives. *bytes: the
// chunk's size; *not_kept: polygons whose triangles the output does not hold
// each once (they come back as triangles).
Status AppendPolygonChunk(const Animation& input, ByteWriter* prefix, uint64_t* bytes, uint32_t* not_kept);

}  // namespace meshwave
