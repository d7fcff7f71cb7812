#include "stages.h"

#include <algorithm>
#include <cstring>
#include <string>
#include <unordered_map>

#include "../common/byte_io.h"
#include "../common/edge_map.h"
#include "../common/vertex_order.h"
#include "draco_connectivity.h"

namespace meshwave {

Status ReadContainer(const uint8_t* data, size_t avail, std::vector<ChunkRef>* chunks, bool* ended) {
  ByteReader r(data, avail);
  chunks->clear();
  *ended = false;
  if (avail < 12) return Status(StatusCode::kParseError, "stream: shorter than the file header (needs more data)");
  if (std::memcmp(data, kMagic.data(), kMagic.size()) != 0) return Status(StatusCode::kParseError, "stream: not a .mwv file (bad magic)");
  r.Skip(8);
  uint16_t version, flags;
  r.U16(&version);
  r.U16(&flags);
  if (version != kFormatVersion)
    return r.Error("file header.version", "version " + std::to_string(version) + " is not supported (this decoder reads " +
                                              std::to_string(kFormatVersion) + ")");
  if (flags != 0) return r.Error("file header.flags", "reserved bits set");

  // Chunk directory.
  while (r.remaining() > 0 && !*ended) {
    const size_t at = r.offset();
    uint32_t type, length;
    if (!r.U32(&type) || !r.U32(&length)) break;  // cut inside a chunk header: stop (prefix)
    const bool complete = uint64_t(length) + 4 <= r.remaining();
    ChunkRef c{type, r.offset(), complete ? length : std::min<size_t>(length, r.remaining()), complete, length};
    if (complete) {
      uint8_t t[4];
      for (int i = 0; i < 4; ++i) t[i] = uint8_t(type >> (8 * i));
      const uint32_t crc = Crc32c(r.cursor(), length, Crc32c(t, 4));
      r.Skip(length);
      uint32_t stored = 0;
      r.U32(&stored);
      if (crc != stored) {
        ByteReader at_reader(data, avail, 0);
        at_reader.Skip(at);
        return at_reader.Error("chunk " + FourCCName(type) + ".crc", "CRC-32C mismatch (corrupt data)");
      }
    } else {
      r.Skip(r.remaining());
    }
    if (type == kChunkEnd && complete) {
      if (length != 0) return r.Error("chunk END_.length", "must be 0");
      *ended = true;
    }
    chunks->push_back(c);
  }
  if (*ended && r.remaining() > 0) return r.Error("stream", std::to_string(r.remaining()) + " bytes after END_");
  return Status::Ok();
}

Status ParseBase(const ChunkRef& c, const uint8_t* data, const SequenceHeader& head, const DecodeLimits& limits,
                 bool between_levels, BaseMesh* out) {
  const bool vertex_mode = head.mode == CodecMode::kVertexHierarchy;
  Hierarchy& h = out->h;
  VertexHierarchy& vh = out->vh;
  {
    ByteReader br(data + c.offset, c.size, c.offset);
    uint32_t vcount, tcount;
    uint8_t bflags;
    if (!br.U32(&vcount) || !br.U32(&tcount) || !br.U8(&bflags)) return br.Error("BASE", "truncated");
    if (bflags & ~3u) return br.Error("BASE.flags", "reserved bits set");
    if ((bflags & 3) == 2) return br.Error("BASE.flags", "a vertex order (bit 1) without vertex indices (bit 0)");
    if (vcount == 0) return br.Error("BASE.vertex_count", "0");
    if (vcount > limits.max_vertices)
      return Status(StatusCode::kLimitExceeded, "BASE.vertex_count " + std::to_string(vcount) + " at byte " + std::to_string(br.offset()) +
                                                    ": above the vertex limit " + std::to_string(limits.max_vertices));
    if (tcount == 0 || tcount > 4 * uint64_t(vcount) + 16) return br.Error("BASE.triangle_count", "implausible for the vertex count");
    if (bool(bflags & 1) != (head.mode == CodecMode::kTemporal ? bool(bflags & 1) : vertex_mode))
      return br.Error("BASE.flags", vertex_mode ? "mode 4 needs vertex indices" : "vertex indices only in modes 1 and 4");
    // Bit 1: the indices follow the Draco mesh as a vertex-order stream (3, vertex_order.h).
    const bool order_stream = bflags & 2;
    uint32_t draco_size = uint32_t(std::min<size_t>(br.remaining(), UINT32_MAX));
    if (order_stream && (!br.U32(&draco_size) || draco_size > br.remaining()))
      return br.Error("BASE.draco_size", "missing or past the chunk");
    const uint8_t* draco = br.cursor();
    const size_t order_offset = br.offset() + draco_size;
    Result<DecodedConnectivity> conn =
        DecodeConnectivity(draco, draco_size, vcount, tcount, (bflags & 1) && !order_stream, "BASE.draco");
    if (!conn.ok()) return conn.status();
    // The remesher's base mesh has every vertex in a triangle: isolated vertices are the input's (3).
    if (conn->draco_points < vcount && head.mode != CodecMode::kTemporal && !vertex_mode)
      return Status(StatusCode::kParseError, "BASE.draco: " + std::to_string(vcount - conn->draco_points) +
                                                 " isolated vertices (in no triangle): only modes 1 and 4 have them");
    if (order_stream)
      MESHWAVE_RETURN_IF_ERROR(DecodeVertexOrder(draco + draco_size, br.remaining() - draco_size, order_offset, conn->triangles,
                                                 vcount, "BASE.vertex_order", &conn->original_index));
    if (vertex_mode) {
      // The simplification holds each vertex's faces and every level's triangles.
      const uint64_t need = uint64_t(vcount) * 64 + uint64_t(tcount) * 12 * 6;
      if (need > limits.max_memory_bytes)
        return Status(StatusCode::kLimitExceeded, "BASE: the vertex hierarchy of " + std::to_string(vcount) +
                                                      " vertices needs about " + std::to_string(need) +
                                                      " bytes, above the memory limit");
      MESHWAVE_RETURN_IF_ERROR(
          BuildVertexHierarchy(vcount, conn->triangles, head.spatial_levels, 0, &vh, "HEAD.spatial_levels", between_levels));
      h = std::move(vh.h);
    }
    if (!vertex_mode) {
      std::unordered_map<uint64_t, int> edges;
      for (const Triangle& t : conn->triangles)
        for (int k = 0; k < 3; ++k) edges[EdgeKey(t[size_t(k)], t[size_t((k + 1) % 3)])] = 1;
      std::vector<uint64_t> counts;
      if (!LevelCounts(vcount, edges.size(), tcount, head.spatial_levels, limits.max_vertices, &counts))
        return Status(StatusCode::kLimitExceeded, "BASE: the finest level has more vertices than the limit");
      h = BuildHierarchy(vcount, conn->triangles, head.spatial_levels);
    }
    out->input_index = std::move(conn->original_index);
  }
  return Status::Ok();
}

Status ReadChunksBeforeGops(const std::vector<ChunkRef>& chunks, const uint8_t* data, const SequenceHeader& head,
                            const BaseMesh& base, bool remeshed, const DecodeOptions& opt, StreamChunks* out) {
  const Hierarchy& h = base.h;
  OrigData& orig = out->orig;
  bool& has_orig = out->has_orig;
  bool has_toc = false;
  std::vector<uint64_t> toc;
  std::vector<const ChunkRef*>& gop_chunks = out->gops;
  const uint32_t mesh_vertices = head.mode == CodecMode::kVertexHierarchy ? h.vertex_count() : h.base_count();
  for (size_t i = 2; i < chunks.size(); ++i) {
    const ChunkRef& c = chunks[i];
    if (c.type == kChunkOrig && c.complete && !has_orig && !out->has_attributes && !out->has_parts && !out->polygons &&
        !has_toc && gop_chunks.empty()) {
      if (opt.original_connectivity) {
        // Modes 1 and 4: BASE is the prepared mesh; its triangles in input numbering.
        std::vector<Triangle> input_mesh;
        if (!remeshed) {
          input_mesh = h.level_triangles[h.levels];
          for (Triangle& t : input_mesh)
            for (uint32_t& x : t) {
              const uint32_t draco = base.vh.vertex_of.empty() ? x : base.vh.vertex_of[x];
              x = draco < base.input_index.size() ? base.input_index[draco] : 0;
            }
        }
        MESHWAVE_RETURN_IF_ERROR(ParseOrig(c, data, head.frame_count, h.levels, mesh_vertices,
                                           uint32_t(h.level_triangles[0].size()), !remeshed,
                                           opt.limits.max_vertices, input_mesh, &orig));
      }
      has_orig = true;
    } else if (c.type == kChunkAttr && c.complete && !out->has_attributes && !out->has_parts && !out->polygons && !has_toc &&
               gop_chunks.empty()) {
      if (opt.original_connectivity)
        MESHWAVE_RETURN_IF_ERROR(ParseAttributeChunk(data + c.offset, c.size, c.offset, head.input_vertex_count, opt.limits,
                                                     &out->attributes));
      out->has_attributes = true;
    } else if (c.type == kChunkPart && c.complete && !out->has_parts && !out->polygons && !has_toc && gop_chunks.empty()) {
      if (opt.original_connectivity)
        MESHWAVE_RETURN_IF_ERROR(ParsePartChunk(data + c.offset, c.size, c.offset, head.input_vertex_count, &out->part_table));
      out->has_parts = true;
    } else if (c.type == kChunkPoly && c.complete && !out->polygons && !has_toc && gop_chunks.empty()) {
      out->polygons = &c;
    } else if (c.type == kChunkToc && c.complete && gop_chunks.empty() && !has_toc) {
      ByteReader tr(data + c.offset, c.size, c.offset);
      MESHWAVE_RETURN_IF_ERROR(ReadToc(&tr, head.gop_count(), &toc));
      has_toc = true;
    } else if (c.type == kChunkGop) {
      // With a TOC, every GOP must sit where it says, a GOP cut by the end of
      // the bytes too: its header's length is there, and one that disagrees
      // with the TOC (which its CRC vouches for) is corrupt, not cut.
      if (has_toc) MESHWAVE_RETURN_IF_ERROR(CheckTocGopSize(toc, gop_chunks.size(), c.length, c.offset - 8));
      gop_chunks.push_back(&c);
    } else if (c.type == kChunkSegment && c.complete) {
      ByteReader r(data + c.offset, c.size, c.offset);
      uint64_t first = 0, count = 0, total = 0;
      const bool ok = r.Varint(&first) && r.Varint(&count) && r.Varint(&total);
      return Status(StatusCode::kInvalidData,
                    "chunk SEGM at byte " + std::to_string(c.offset - 8) + ": this stream is one segment of a segment-parallel encode" +
                        (ok ? " (GOPs " + std::to_string(first) + ".." + std::to_string(first + count - 1) + " of " +
                                  std::to_string(total) + ")"
                            : std::string()) +
                        "; join the segments with meshwave concat");
    } else if (c.complete && (c.type == kChunkToc || c.type == kChunkOrig || c.type == kChunkAttr || c.type == kChunkPart ||
                              c.type == kChunkPoly ||
                              c.type == kChunkHead ||
                              c.type == kChunkBase)) {
      return Status(StatusCode::kParseError, "chunk " + FourCCName(c.type) + " at byte " + std::to_string(c.offset - 8) +
                                                 ": out of place or repeated");
    }
  }
  return Status::Ok();
}

Status CheckGopHeader(const ChunkRef& c, const SequenceHeader& head, uint64_t expected_first, const GopHeader& g,
                      size_t header_size) {
  if (c.complete) {
    uint64_t segments = 0;
    for (const GopPass& p : g.passes) segments += p.size;
    if (segments != c.size - header_size)
      return Status(StatusCode::kParseError, "GOP_.pass.size at byte " + std::to_string(c.offset) + ": the segments take " +
                                                 std::to_string(segments) + " bytes, the chunk holds " +
                                                 std::to_string(c.size - header_size));
  }
  if (g.first_frame != expected_first)
    return Status(StatusCode::kParseError, "GOP_.first_frame " + std::to_string(g.first_frame) + " at byte " +
                                               std::to_string(c.offset) + ": expected " + std::to_string(expected_first));
  if (uint64_t(g.first_frame) + g.frame_count > head.frame_count)
    return Status(StatusCode::kParseError, "GOP_.frame_count at byte " + std::to_string(c.offset) + ": beyond HEAD.frame_count");
  if (g.frame_count != head.gop_size && uint64_t(g.first_frame) + g.frame_count != head.frame_count)
    return Status(StatusCode::kParseError, "GOP_.frame_count at byte " + std::to_string(c.offset) + ": only the last GOP may be short");
  return Status::Ok();
}

}  // namespace meshwave
