// The decoder's stages before the GOPs, shared by every mode: the container
// (file header, chunk framing, CRCs) and BASE (the base mesh and the hierarchy
// over it: 1-to-4 subdivision in modes 1-3, the vertex hierarchy in mode 4).
#pragma once

#include <cstdint>
#include <vector>

#include "../common/format.h"
#include "../common/hierarchy.h"
#include "../common/vertex_hierarchy.h"
#include "meshwave/decoder.h"
#include "attribute_chunk_parse.h"
#include "orig_chunk_parse.h"
#include "part_chunk_parse.h"

namespace meshwave {

// Reads the file header and the chunk directory of the first `avail` bytes:
// every complete chunk's CRC is checked; a chunk cut by the end of the bytes
// is listed as incomplete (a prefix). ended: a complete END_ was read.
Status ReadContainer(const uint8_t* data, size_t avail, std::vector<ChunkRef>* chunks, bool* ended);

struct BaseMesh {
  Hierarchy h;
  VertexHierarchy vh;                // mode 4: the stencils and the input order (vh.h is moved to h)
  std::vector<uint32_t> input_index;  // modes 1 and 4: Draco vertex k is input vertex input_index[k]
};

// BASE: counts checked against the limits before anything is allocated, the
// Draco connectivity, and the hierarchy HEAD asks for. Mode 4 derives the
// triangles of the levels between its base and its finest only with
// `between_levels` (a decode whose output is one of them).
Status ParseBase(const ChunkRef& c, const uint8_t* data, const SequenceHeader& head, const DecodeLimits& limits,
                 bool between_levels, BaseMesh* out);

// The chunks after BASE: ORIG and ATTR (parsed when the caller wants the
// original connectivity), TOC_ (checked against the GOPs) and the GOP_ chunks,
// in order; any of them out of place or repeated is an error.
struct StreamChunks {
  OrigData orig;
  bool has_orig = false;
  AttributeData attributes;
  bool has_attributes = false;
  PartData part_table;
  bool has_parts = false;
  const ChunkRef* polygons = nullptr;  // POLY (spec 4.9), read once the output's triangles are known
  std::vector<const ChunkRef*> gops;
};
Status ReadChunksBeforeGops(const std::vector<ChunkRef>& chunks, const uint8_t* data, const SequenceHeader& head,
                            const BaseMesh& base, bool remeshed, const DecodeOptions& opt, StreamChunks* out);

// A GOP_ header read from chunk c (header_size bytes): its segments fill the
// chunk (when complete), it starts at expected_first, and only the last GOP
// of the sequence is short.
Status CheckGopHeader(const ChunkRef& c, const SequenceHeader& head, uint64_t expected_first, const GopHeader& g,
                      size_t header_size);

}  // namespace meshwave
