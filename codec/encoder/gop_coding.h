// One GOP's transform and coding, and its truncation points: what the rate
// allocation needs (pass sizes, distortion drops, hulls) kept apart from the
// pass bytes, so that an encode can drop the bytes and code the GOP again
// when it is written (memory independent of the frame count).
#pragma once

#include <cstdint>
#include <vector>

#include "../common/format.h"
#include "../common/hierarchy.h"
#include "../common/wavelet.h"
#include "zerotree_encoder.h"

namespace meshwave {

// Truncation points of a block on the upper convex hull of its (rate, distortion drop) curve.
struct BlockHull {
  std::vector<uint32_t> passes;  // cumulative pass count at each hull point (first is 0)
  std::vector<double> slopes;    // slope of the segment ending at each hull point (index >= 1)
};

struct GopCode {
  uint32_t first_frame = 0, frame_count = 0;
  // Per row, component and level group. A block's `passes` may be cleared
  // (the bytes dropped); `sizes` keeps what the allocation needs.
  std::vector<CodedBlock> blocks;
  std::vector<std::vector<uint32_t>> sizes;   // per block and pass: bytes
  std::vector<BlockHull> hulls;
  std::vector<std::vector<uint32_t>> layers;  // per block and pass: quantized slope (0 = steepest)
  std::vector<int8_t> top_planes;             // per block, as the GOP header stores them
  bool has_bytes = true;
  // Pass bytes moved to a SpillFile: where, and how many passes per block.
  bool spilled = false;
  uint64_t spill_offset = 0, spill_size = 0;
  std::vector<uint32_t> spilled_passes;
  size_t byte_count() const;                  // pass bytes held
  void DropBytes();
  // Drops the passes past keep[b] (bytes and sizes stay consistent with the selection).
  void KeepOnly(const std::vector<uint32_t>& keep);
};

// What a pass adds to its GOP's pass table, on average (measured: about 1.5 bytes).
constexpr double kPassTableBytes = 1.5;

// Everything a GOP's coding depends on besides its frames.
struct GopCoder {
  const Hierarchy* h = nullptr;
  const SequenceHeader* head = nullptr;
  std::vector<uint8_t> vertex_levels;  // VertexLevels(*h)
  const SpatialTransform* low_transform = nullptr;
  const SpatialTransform* high_transform = nullptr;  // mode (iii)'s high bands, or null
  bool spatial_first = false;  // mode (iv): spatial step per frame before the temporal one
  bool spatial_low = false;    // mode (iii): spatial step on the temporal low band
  // rows: frame_count frames of the signal (vertex_count x 3), overwritten.
  GopCode Code(uint32_t first_frame, uint32_t frame_count, std::vector<float> rows) const;
};

// Passes kept per block at slope threshold lambda.
std::vector<uint32_t> KeepAt(const GopCode& g, double lambda);
// The GOP_ chunk's payload (needs the bytes of the kept passes).
std::vector<uint8_t> AssembleGop(const GopCode& g, const std::vector<uint32_t>& keep);
// Exact size of the GOP_ chunk, framing included (needs only the sizes).
uint64_t GopChunkBytes(const GopCode& g, const std::vector<uint32_t>& keep);
// The chunk's size with the pass table estimated as table_scale times its bound.
uint64_t GopBytesAt(const GopCode& g, const std::vector<uint32_t>& keep, double table_scale);
double RemainingDistortion(const GopCode& g, const std::vector<uint32_t>& keep);

}  // namespace meshwave
