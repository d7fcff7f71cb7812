#pragma once

#include "../decoder/draco_connectivity.h"

namespace meshwave {

struct EncodedConnectivity {
  std::vector<uint8_t> bytes;
  // The connectivity as the decoder will see it (Draco's order), and for each
  // decoded vertex the vertex of the input it is.
  DecodedConnectivity decoded;
  std::vector<uint32_t> input_vertex;
};

// with_index: the stream itself carries the indices (for the ORIG chunk);
// otherwise the indices are found by a second encode that carries them, whose
// decoded faces must equal the first's (checked).
Result<EncodedConnectivity> EncodeConnectivity(uint32_t vertex_count, const std::vector<Triangle>& triangles,
                                               bool with_index);

}  // namespace meshwave
