// The ORIG chunk of the semiregular modes: the input's connectivity and each
// input vertex's location on the remeshed surface, with static corrections.
#pragma once

#include <cstdint>
#include <vector>

#include "../common/byte_io.h"
#include "../common/hierarchy.h"
#include "meshwave/animation.h"
#include "meshwave/frame_source.h"
#include "meshwave/status.h"
#include "meshwave/remesh.h"
#include "draco_connectivity_encoder.h"

namespace meshwave {

// old_mesh / old_h: the remesher's numbering; new_h and new_of_old: the
// canonical (Draco base) numbering the GOPs use. positions: the resampled
// animation in the new numbering, centred like centred_input; both hold the
// frames of `prepared` (a sample of the sequence), which the corrections
// average over. The trajectories of vertices the map does not reach are read
// whole from all_frames, centred on `center`.
// map_mesh: EncodeConnectivity of prepared's triangles without indices (the map's Draco mesh).
Status BuildOrigChunk(const Animation& prepared, const EncodedConnectivity& map_mesh, const SemiregularMesh& old_mesh, const Hierarchy& old_h,
                      const std::vector<uint32_t>& new_of_old, const Hierarchy& new_h, uint32_t location_bits,
                      const std::vector<float>& centred_input, const std::vector<float>& positions, float correction_step,
                      FrameSource* all_frames, const std::array<float, 3>& center, ByteWriter* out);

}  // namespace meshwave
