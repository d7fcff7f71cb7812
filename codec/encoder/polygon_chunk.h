// POLY (spec 4.9): the input's polygons, as groups of the triangles a decoder
// outputs on the input's connectivity, so that it can give the faces back.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "../common/byte_io.h"
#include "meshwave/animation.h"
#include "meshwave/status.h"

namespace meshwave {

// Appends the POLY chunk to the stream's prefix (its header chunks, HEAD to
// PART) when the input (as read) has polygons. `out`: the triangles a decode
// of that prefix on the input's connectivity gives (CheckHeaderChunks).
// *bytes: the chunk's size. Polygons whose triangles the output does not
// hold each once come back as triangles, with a line in *warnings.
Status AppendPolygonChunk(const Animation& input, const std::vector<Triangle>& out, ByteWriter* prefix, uint64_t* bytes,
                          std::vector<std::string>* warnings);

}  // namespace meshwave
