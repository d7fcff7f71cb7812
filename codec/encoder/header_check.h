// The encoder's check of its own header chunks: the decoder's header stage
// run on them as written, so that a stream whose headers a decoder would
// refuse, or read as another mesh, fails its encode instead of reaching a user.
#pragma once

#include <cstdint>
#include <vector>

#include "meshwave/animation.h"
#include "meshwave/status.h"

namespace meshwave {

// `prefix`: the stream's file header and header chunks (HEAD to PART). Runs
// PrepareStream on them as a decode at the finest level would, on the input's
// connectivity when `original_connectivity`, and checks what it gives: then
// the input's vertex count and triangles (`input`, as read), otherwise the
// `coded_vertices` the encoder transforms. *output_triangles: the decoder's
// output triangles (what POLY groups into the input's polygons).
Status CheckHeaderChunks(const std::vector<uint8_t>& prefix, const Animation& input, bool original_connectivity,
                         uint32_t coded_vertices, std::vector<Triangle>* output_triangles);

}  // namespace meshwave
