#pragma once

#include "../decoder/draco_connectivity.h"

namespace meshwave {

struct EncodedConnectivity {
  std::vector<uint8_t> bytes;  // the Draco mesh
  // With indices: when order_stream, they are not in the Draco mesh but here
  // (EncodeVertexOrder, BASE flags bit 1), which costs about half. The stream
  // may be empty (a lone triangle's order is all predicted), so the flag, not
  // its size, says where the indices are.
  bool order_stream = false;
  std::vector<uint8_t> order;
  // The connectivity as the decoder will see it (Draco's order), and for each
  // decoded vertex the vertex of the input it is.
  DecodedConnectivity decoded;
  std::vector<uint32_t> input_vertex;
};

// The Draco mesh (edgebreaker, constant positions, or with_index: each
// vertex's index as its position's x, exact). `speed`: Draco's encoding and
// decoding speed option, 0-10; -1 is the encoder's choice (0 with indices, 3
// without; codec_bench's DracoConnectivity compares them).
Result<std::vector<uint8_t>> EncodeDraco(uint32_t vertex_count, const std::vector<Triangle>& triangles, bool with_index,
                                         int speed = -1);

// with_index: the stream carries the indices (BASE in modes 1 and 4), as a
// vertex-order stream beside a Draco mesh without them when both give the same
// canonical order (checked), else in the Draco mesh; otherwise the indices are
// found by a second encode that carries them, whose decoded faces must equal
// the first's (checked).
Result<EncodedConnectivity> EncodeConnectivity(uint32_t vertex_count, const std::vector<Triangle>& triangles,
                                               bool with_index);

}  // namespace meshwave
