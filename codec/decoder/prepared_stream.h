// The decoder's state before the GOPs, for one set of options: HEAD, BASE and
// its hierarchy, ORIG, ATTR, and what the options ask of them (the level, the
// frames, the output's vertices and triangles, the output map, the inverse
// spatial transforms). A one-shot decode builds it once; the streaming decoder
// builds it with the first GOP and keeps it for every later one.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "../common/format.h"
#include "../common/wavelet.h"
#include "meshwave/decoder.h"
#include "output_map.h"
#include "stages.h"

namespace meshwave {

struct PreparedStream {
  PreparedStream() = default;
  // The output map and the transforms point into it: it stays where it is built.
  PreparedStream(const PreparedStream&) = delete;
  PreparedStream& operator=(const PreparedStream&) = delete;

  SequenceHeader head;
  BaseMesh base;
  StreamChunks parts;  // ORIG and ATTR; its gops are not kept (they point into the bytes)
  bool vertex_mode = false;
  uint32_t lod = 0, first = 0, last = 0, tlevel = 0, stride = 1;
  uint32_t nv = 0, out_vertices = 0;
  size_t width = 0;                  // floats per synthesized row
  std::vector<Triangle> triangles;   // of the output
  std::vector<uint32_t> polygon_corners;  // with POLY: each output face's corners (Animation::polygon_corners)
  std::vector<uint8_t> levels;       // level of each hierarchy vertex
  std::unique_ptr<OutputMap> output;
  SpatialTransform low_t, high_t;
  bool spatial = false, high_spatial = false;
  bool huge_pages = true;            // DecodeOptions::huge_pages
  uint64_t header_bytes = 0;         // file header, HEAD, BASE and, when read, ORIG and ATTR, framing included
  DecodeInfo info;                   // what is known before the GOPs
};

// chunks: ReadContainer's directory of `data`. Fills `p` (freshly constructed)
// and the GOP_ chunks in stream order.
Status PrepareStream(const uint8_t* data, const std::vector<ChunkRef>& chunks, const DecodeOptions& opt, PreparedStream* p,
                     std::vector<const ChunkRef*>* gops);

}  // namespace meshwave
