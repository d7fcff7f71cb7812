// Mode 4 in the encoder: the vertex hierarchy of the connectivity the decoder
// will see (Draco's order), the map from the hierarchy's order to the
// encoder's vertices, and the spatial transform over it.
#pragma once

#include <cstdint>
#include <vector>

#include "../common/vertex_hierarchy.h"
#include "../common/wavelet.h"
#include "draco_connectivity_encoder.h"

namespace meshwave {

struct VertexModeSetup {
  VertexHierarchy vh;
  std::vector<uint32_t> old_of_new;  // hierarchy index -> encoder (prepared) vertex
  uint32_t level_split = 0;          // HEAD.level_split
};

// max_base: stop simplifying at this many vertices. finest_blocks: levels with
// a zerotree block of their own (the coarser ones share one).
Status BuildVertexMode(const EncodedConnectivity& base, uint32_t max_base, uint32_t finest_blocks, VertexModeSetup* out);


}  // namespace meshwave
