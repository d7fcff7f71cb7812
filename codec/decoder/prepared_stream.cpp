#include "prepared_stream.h"

#include <algorithm>
#include <string>
#include <utility>

#include "../common/byte_io.h"
#include "../common/polygons.h"
#include "../common/zerotree.h"

namespace meshwave {

Status PrepareStream(const uint8_t* data, const std::vector<ChunkRef>& chunks, const DecodeOptions& opt, PreparedStream* p,
                     std::vector<const ChunkRef*>* gops) {
  DecodeInfo& info = p->info;
  if (opt.threads < 0)
    return Status(StatusCode::kInvalidArgument,
                  "decode: threads must be 0 (every core) or a number of threads, is " + std::to_string(opt.threads));
  if (chunks.empty() || chunks[0].type != kChunkHead || !chunks[0].complete)
    return Status(StatusCode::kParseError, "stream: the first chunk must be a complete HEAD (needs more data?)");
  SequenceHeader& head = p->head;
  {
    ByteReader hr(data + chunks[0].offset, chunks[0].size, chunks[0].offset);
    MESHWAVE_RETURN_IF_ERROR(ReadSequenceHeader(&hr, &head));
  }
  if (head.frame_count > opt.limits.max_frames)
    return Status(StatusCode::kLimitExceeded, "HEAD.frame_count " + std::to_string(head.frame_count) + " above the frame limit");
  if (chunks.size() < 2 || chunks[1].type != kChunkBase || !chunks[1].complete)
    return Status(StatusCode::kParseError, "stream: a complete BASE chunk must follow HEAD (needs more data?)");
  p->huge_pages = opt.huge_pages;
  info.mode = int(head.mode);
  info.frames_in_stream = head.frame_count;
  info.frame_rate = head.frame_rate;
  info.input_vertex_count = head.input_vertex_count;

  // BASE.
  const bool vertex_mode = head.mode == CodecMode::kVertexHierarchy;
  p->vertex_mode = vertex_mode;
  BaseMesh& base = p->base;
  // The output is one level of the hierarchy: the finest unless `lod` names a coarser one.
  const bool between_levels = opt.lod >= 0 && uint32_t(opt.lod) < head.spatial_levels;
  MESHWAVE_RETURN_IF_ERROR(ParseBase(chunks[1], data, head, opt.limits, between_levels, &base));
  const Hierarchy& h = base.h;
  const VertexHierarchy& vh = base.vh;
  const std::vector<uint32_t>& base_input_index = base.input_index;  // modes 1, 4: Draco vertex k is input vertex base_input_index[k]
  info.base_vertices = h.base_count();
  info.levels = h.levels;
  info.level_vertices = h.level_vertices;

  // ORIG, ATTR and the GOPs. Modes 1 and 4 code the input mesh itself (BASE), 2 and 3 a remesh.
  const bool remeshed = head.mode != CodecMode::kTemporal && !vertex_mode;
  const uint32_t mesh_vertices = vertex_mode ? h.vertex_count() : h.base_count();
  StreamChunks& parts = p->parts;
  MESHWAVE_RETURN_IF_ERROR(ReadChunksBeforeGops(chunks, data, head, base, remeshed, opt, &parts));
  *gops = std::move(parts.gops);
  parts.gops.clear();
  const OrigData& orig = parts.orig;
  info.has_original_connectivity = !remeshed ? !base_input_index.empty() : parts.has_orig;
  if (opt.original_connectivity && !info.has_original_connectivity) {
    // A prefix that ends inside ORIG is short, not a stream encoded without it.
    for (size_t i = 2; i < chunks.size(); ++i)
      if (chunks[i].type == kChunkOrig && !chunks[i].complete)
        return Status(StatusCode::kParseError, "ORIG at byte " + std::to_string(chunks[i].offset - 8) +
                                                   ": the stream was cut inside the original connectivity (needs more data)");
    return Status(StatusCode::kInvalidArgument, "decode: the stream has no original connectivity (encoded without it)");
  }
  // Vertices of the prepared mesh, and of the output on the input's connectivity.
  const uint32_t prepared_count = orig.has_map ? orig.vertex_count : mesh_vertices;
  if (opt.original_connectivity) {
    const uint32_t n = orig.has_unweld ? uint32_t(orig.input_to_vertex.size()) : prepared_count;
    if (n != head.input_vertex_count)
      return Status(StatusCode::kParseError, "ORIG: " + std::to_string(n) + " input vertices, HEAD.input_vertex_count says " +
                                                 std::to_string(head.input_vertex_count));
  }

  // What to decode.
  const uint32_t lod = opt.lod < 0 ? h.levels : uint32_t(std::min<int>(opt.lod, int(h.levels)));
  p->lod = lod;
  p->first = opt.first_frame;
  if (p->first >= head.frame_count)
    return Status(StatusCode::kInvalidArgument, "decode: first frame " + std::to_string(p->first) + " is past the stream's " +
                                                    std::to_string(head.frame_count) + " frames (0-" +
                                                    std::to_string(head.frame_count - 1) + ")");
  p->last = opt.frame_count ? uint32_t(std::min<uint64_t>(head.frame_count, uint64_t(p->first) + opt.frame_count))
                            : head.frame_count;
  p->tlevel = std::min<uint32_t>(opt.temporal_level, 30);
  p->stride = 1u << p->tlevel;
  const uint32_t nv_lod = h.level_vertices[lod];
  p->nv = h.vertex_count();
  p->width = size_t(p->nv) * 3;
  // Modes 1 and 4 on the input's connectivity: hierarchy vertex -> output
  // vertex. Below mode 4's finest level: that level's vertices, in input order.
  std::vector<uint32_t> out_index;
  const bool partial_mesh = vertex_mode && lod < h.levels;
  if (opt.original_connectivity && !base_input_index.empty()) {
    out_index.resize(nv_lod);
    for (uint32_t v = 0; v < nv_lod; ++v) out_index[v] = base_input_index[vertex_mode ? vh.vertex_of[v] : v];
    if (partial_mesh) {
      std::vector<std::pair<uint32_t, uint32_t>> by_input;
      for (uint32_t v = 0; v < nv_lod; ++v) by_input.emplace_back(out_index[v], v);
      std::sort(by_input.begin(), by_input.end());
      for (uint32_t r = 0; r < nv_lod; ++r) out_index[by_input[r].second] = r;
    }
  }
  const bool unweld = opt.original_connectivity && orig.has_unweld && !partial_mesh;
  p->out_vertices = opt.original_connectivity && !partial_mesh ? head.input_vertex_count : nv_lod;
  info.output_vertices = p->out_vertices;

  // The output's triangles; the input's static attributes belong to its own
  // vertices: the finest level on its connectivity.
  if (opt.original_connectivity) {
    if (unweld) {
      p->triangles = orig.input_triangles;
    } else if (!out_index.empty()) {
      p->triangles = h.level_triangles[lod];
      for (Triangle& t : p->triangles)
        for (uint32_t& x : t) x = out_index[x];
    } else {
      p->triangles = orig.triangles;
    }
  } else {
    p->triangles = h.level_triangles[lod];
  }
  if (!opt.original_connectivity || partial_mesh) parts.attributes = AttributeData(), parts.part_table = PartData();
  // The input's parts: its triangles grouped by part, each part's range set.
  GroupTrianglesByPart(&p->triangles, &parts.part_table.parts);
  // The input's polygons, on its own mesh (spec 4.9): the triangles face by face.
  if (parts.polygons && opt.original_connectivity && !partial_mesh) {
    const ChunkRef& c = *parts.polygons;
    MESHWAVE_RETURN_IF_ERROR(DecodePolygons(data + c.offset, c.size, c.offset, &p->triangles, &p->polygon_corners));
  }
  parts.polygons = nullptr;  // it points into the bytes

  p->levels = VertexLevels(h);
  p->output = std::make_unique<OutputMap>(head, h, lod, opt.original_connectivity, orig, std::move(out_index), unweld,
                                          prepared_count);
  p->spatial = head.mode == CodecMode::kSpatioTemporal || vertex_mode;
  // Mode 4's stencils move into the transform (nothing else reads them): a copy
  // would be fresh memory, a page fault per 4 KiB on a process's first decode.
  p->low_t = vertex_mode ? SpatialTransform{&h, std::move(base.vh.stencils), !head.global_frame_low_band}
                         : MakeSpatialTransform(h, head.spatial_filter, !head.global_frame_low_band);
  // Mode 3's high bands only (mode 4's hierarchy has no parent edges to build stencils from).
  p->high_spatial = head.mode == CodecMode::kSpatioTemporal && head.spatial_high_bands;
  if (p->high_spatial) p->high_t = MakeSpatialTransform(h, head.spatial_filter, false);

  p->header_bytes = 12 + chunks[0].size + 12 + chunks[1].size + 12;
  for (size_t i = 2; i < chunks.size(); ++i)
    if ((chunks[i].type == kChunkOrig || chunks[i].type == kChunkAttr || chunks[i].type == kChunkPart ||
         chunks[i].type == kChunkPoly) && chunks[i].complete &&
        opt.original_connectivity)
      p->header_bytes += chunks[i].size + 12;
  return Status::Ok();
}

}  // namespace meshwave
