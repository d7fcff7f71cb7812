// The peers meshwave has to beat on the user's own mesh (DESIGN.md 3), decoded
// for real: positions quantized to `bits` per axis over the sequence's box,
// previous-frame deltas (frame 0 as is), connectivity stored once.
#pragma once

#include <cstdint>
#include <string>

#include "meshwave/animation.h"

namespace peers {

enum class DeltaCoder {
  kZstd,          // zigzag deltas, byte planes per axis, zstd -19 (long window)
  kMeshopt,       // meshoptimizer's vertex codec on each frame's deltas, index codec once
  kMeshoptZstd,   // the same, then zstd -19 over the whole file
};
std::string Name(DeltaCoder c);

struct PeerResult {
  uint64_t bytes = 0;
  double encode_s = 0, decode_s = 0;
};

// Encodes `a`, decodes the bytes back into `decoded` (same vertices and
// triangles as `a`). False with a message on stderr if a library fails.
bool RunDeltaPeer(const meshwave::Animation& a, int bits, DeltaCoder coder, PeerResult* r, meshwave::Animation* decoded);

}  // namespace peers
