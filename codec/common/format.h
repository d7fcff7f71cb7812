// The .mwv container: syntax shared by the encoder (writing) and the decoder
// (parsing). format-spec/README.md is the normative description.
//
//   file   = magic (8 bytes) version (u16) flags (u16, 0) chunk*
//   chunk  = type (4 ASCII bytes) length (u32) payload (length bytes) crc (u32)
//   crc    = CRC-32C of type and payload
//
// Chunks, in this order: HEAD, BASE, ORIG (optional), TOC_ (optional), GOP_
// (one per GOP, in frame order), END_. Unknown chunk types are skipped.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "byte_io.h"
#include "hierarchy.h"
#include "wavelet.h"
#include "zerotree.h"

namespace meshwave {

constexpr std::array<uint8_t, 8> kMagic = {0x8A, 'M', 'W', 'V', 0x0D, 0x0A, 0x1A, 0x0A};
constexpr uint16_t kFormatVersion = 2;

constexpr uint32_t FourCC(const char (&s)[5]) {
  return uint32_t(uint8_t(s[0])) | uint32_t(uint8_t(s[1])) << 8 | uint32_t(uint8_t(s[2])) << 16 |
         uint32_t(uint8_t(s[3])) << 24;
}
constexpr uint32_t kChunkHead = FourCC("HEAD");
constexpr uint32_t kChunkBase = FourCC("BASE");
constexpr uint32_t kChunkOrig = FourCC("ORIG");
constexpr uint32_t kChunkAttr = FourCC("ATTR");  // the input's static vertex attributes and texture (spec 4.7)
constexpr uint32_t kChunkPart = FourCC("PART");  // the input's parts and their materials (spec 4.8)
constexpr uint32_t kChunkPoly = FourCC("POLY");  // the input's polygons (spec 4.9)
constexpr uint32_t kChunkToc = FourCC("TOC_");
constexpr uint32_t kChunkGop = FourCC("GOP_");
constexpr uint32_t kChunkEnd = FourCC("END_");
// A segment of a segment-parallel encode (not decodable alone; meshwave concat joins them).
constexpr uint32_t kChunkSegment = FourCC("SEGM");
std::string FourCCName(uint32_t type);

using CodecMode = EncodeMode;

struct SequenceHeader {
  CodecMode mode = CodecMode::kSpatioTemporal;
  TemporalFilter temporal_filter = TemporalFilter::kLeGall53;
  SpatialFilter spatial_filter = SpatialFilter::kButterfly;
  bool spatial_high_bands = false;
  bool global_frame_low_band = false;  // low-band details in x, y, z rather than the local frame
  bool frame_rate_known = false;
  uint8_t temporal_levels = 4;
  uint8_t spatial_levels = 3;
  // Levels 0..level_split are coded together, one block per band row and
  // component; every finer level has blocks of its own, so that a decoder of
  // a coarser level of detail skips them. spatial_levels: one block spans all.
  uint8_t level_split = 0;
  uint16_t gop_size = 16;
  uint32_t frame_count = 0;
  uint32_t input_vertex_count = 0;  // vertices of the (welded) input animation
  double frame_rate = 30;
  double start_time = 0;
  float step = 1;                    // quantizer step, in position units
  std::array<float, 3> center{0, 0, 0};  // added back to every decoded position
  float reconstruction_offset = 0.5f;
  // Frames repeat with this period (flags bit 3; 0 = no period): a GOP of more
  // than `period` frames is its key cycle and a repeat band (common/gop_temporal.h).
  uint16_t period = 0;
  // Coefficient of band kind b (0 = low band of temporal depth d, 1 = high band
  // of depth d) at spatial level j is stored multiplied by
  // weight[(b * (temporal_levels + 1) + d) * (spatial_levels + 1) + j].
  std::vector<float> weights;

  size_t WeightIndex(bool high, uint32_t depth, uint32_t level) const {
    return ((high ? 1u : 0u) * (temporal_levels + 1u) + depth) * (spatial_levels + 1u) + level;
  }
  size_t weight_count() const { return size_t(2) * (temporal_levels + 1u) * (spatial_levels + 1u); }
  // Blocks per band row and component, and the levels of each.
  uint32_t level_groups() const { return uint32_t(spatial_levels) - level_split + 1; }
  uint32_t gop_count() const { return uint32_t((uint64_t(frame_count) + gop_size - 1) / gop_size); }
  LevelBand GroupBand(uint32_t g) const {
    return g == 0 ? LevelBand{0, level_split} : LevelBand{level_split + g, level_split + g};
  }
};

void WriteSequenceHeader(const SequenceHeader& h, ByteWriter* w);
Status ReadSequenceHeader(ByteReader* r, SequenceHeader* h);

// Appends a chunk (type, length, payload, CRC) to `out`.
void WriteChunk(uint32_t type, const std::vector<uint8_t>& payload, ByteWriter* out);

// Per GOP: which frames; for each block (band row r, component k, level
// group g, block index (3 r + k) G + g with G = level_groups()) its top plane
// and the passes kept, each with its size and its layer (a quantized
// rate-distortion slope, non-decreasing along a block's passes). The segments
// follow in stream order: by layer, then block, then pass. The table is one
// range-coded segment (format-spec/README.md, 5.2).
struct GopPass {
  uint32_t block;
  uint32_t size;
};
struct GopPassEntry {
  uint32_t layer;
  uint32_t size;
};
struct GopHeader {
  uint32_t first_frame = 0;
  uint32_t frame_count = 0;
  std::vector<int8_t> top_plane;                         // per block, -1 = empty
  std::vector<std::vector<GopPassEntry>> block_passes;   // per block, in pass order
  std::vector<GopPass> passes;                           // stream order (derived)
};
constexpr uint32_t kMaxLayer = 1u << 20;
void WriteGopHeader(const GopHeader& g, ByteWriter* w);
// Stream order of the passes of block_passes.
std::vector<GopPass> GopStreamOrder(const std::vector<std::vector<GopPassEntry>>& block_passes);
// Bytes of a GOP_ header for these passes, from above: every value costs its
// Exp-Golomb length, as if no model adapted (the range coder does better).
uint64_t GopHeaderBound(uint32_t first_frame, uint32_t frame_count, const std::vector<int8_t>& top_plane,
                        const std::vector<std::vector<GopPassEntry>>& block_passes);

// TOC_: the size of every GOP_ chunk (framing included), in order; the first
// starts right after TOC_. Lets a reader fetch the GOPs of a frame range alone.
void WriteToc(const std::vector<uint64_t>& gop_chunk_sizes, ByteWriter* w);
Status ReadToc(ByteReader* r, uint32_t expected_gops, std::vector<uint64_t>* gop_chunk_sizes);
// Whether GOP `gop`'s chunk, at `chunk_offset` with `declared_length` payload
// bytes in its header, is the size TOC_ gives it; checked on the header alone,
// so that a damaged length in a chunk cut by the end of the bytes is corrupt,
// not a prefix (4.5).
Status CheckTocGopSize(const std::vector<uint64_t>& gop_chunk_sizes, size_t gop, uint64_t declared_length,
                       uint64_t chunk_offset);
// `max_frames`: the GOP size from HEAD; block counts are checked against it,
// with `level_groups` blocks per band row and component. The segments' sizes
// are not checked against the chunk (a prefix may cut it): the caller does.
Status ReadGopHeader(ByteReader* r, uint32_t max_frames, uint32_t level_groups, GopHeader* g);

}  // namespace meshwave
