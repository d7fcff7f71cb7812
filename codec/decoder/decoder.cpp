// One-shot decoder: container, HEAD, BASE (Draco), ORIG, GOPs in parallel.
#include "meshwave/decoder.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <cstdint>
#include <mutex>

#include "../common/byte_io.h"
#include "../common/format.h"
#include "../common/hierarchy.h"
#include "../common/vertex_hierarchy.h"
#include "../common/location_model.h"
#include "../common/parallel.h"
#include "../common/wavelet.h"
#include "../common/zerotree.h"
#include "../common/edge_map.h"
#include "draco_connectivity.h"
#include "orig_chunk_parse.h"
#include "output_map.h"
#include "stages.h"

namespace meshwave {

Result<Animation> Decoder::Decode(const uint8_t* data, size_t size, DecodeInfo* info) const {
  return DecodeImpl(data, size, nullptr, info, false);
}

Result<Animation> Decoder::DecodeFrames(const uint8_t* data, size_t size, const FrameCallback& on_frame,
                                        DecodeInfo* info) const {
  return DecodeImpl(data, size, &on_frame, info, false);
}

Result<Animation> Decoder::DecodeImpl(const uint8_t* data, size_t size, const FrameCallback* on_frame,
                                      DecodeInfo* info_out, bool single_gop) const {
  const auto start = std::chrono::steady_clock::now();
  DecodeInfo local;
  DecodeInfo& info = info_out ? *info_out : local;
  info = DecodeInfo();
  const DecodeOptions& opt = options_;
  const size_t avail = opt.max_bytes ? size_t(std::min<uint64_t>(size, opt.max_bytes)) : size;
  // Stages: the container (framing and CRCs), HEAD, BASE (the hierarchy),
  // the chunks before the GOPs, then each GOP's synthesis and output.
  std::vector<ChunkRef> chunks;
  bool ended = false;
  MESHWAVE_RETURN_IF_ERROR(ReadContainer(data, avail, &chunks, &ended));
  info.complete = ended;
  if (chunks.empty() || chunks[0].type != kChunkHead || !chunks[0].complete)
    return Status(StatusCode::kParseError, "stream: the first chunk must be a complete HEAD (needs more data?)");
  SequenceHeader head;
  {
    ByteReader hr(data + chunks[0].offset, chunks[0].size, chunks[0].offset);
    MESHWAVE_RETURN_IF_ERROR(ReadSequenceHeader(&hr, &head));
  }
  if (head.frame_count > opt.limits.max_frames)
    return Status(StatusCode::kLimitExceeded, "HEAD.frame_count " + std::to_string(head.frame_count) + " above the frame limit");
  if (chunks.size() < 2 || chunks[1].type != kChunkBase || !chunks[1].complete)
    return Status(StatusCode::kParseError, "stream: a complete BASE chunk must follow HEAD (needs more data?)");
  info.mode = int(head.mode);
  info.frames_in_stream = head.frame_count;
  info.input_vertex_count = head.input_vertex_count;

  // BASE.
  const bool vertex_mode = head.mode == CodecMode::kVertexHierarchy;
  BaseMesh base;
  MESHWAVE_RETURN_IF_ERROR(ParseBase(chunks[1], data, head, opt.limits, &base));
  const Hierarchy& h = base.h;
  const VertexHierarchy& vh = base.vh;
  const std::vector<uint32_t>& base_input_index = base.input_index;  // modes 1, 4: Draco vertex k is input vertex base_input_index[k]
  info.base_vertices = h.base_count();
  info.levels = h.levels;
  info.level_vertices = h.level_vertices;

  // ORIG and the GOPs. Modes 1 and 4 code the input mesh itself (BASE), 2 and 3 a remesh.
  const bool remeshed = head.mode != CodecMode::kTemporal && !vertex_mode;
  const uint32_t mesh_vertices = vertex_mode ? h.vertex_count() : h.base_count();
  StreamChunks parts;
  MESHWAVE_RETURN_IF_ERROR(ReadChunksBeforeGops(chunks, data, head, base, remeshed, opt, &parts));
  const OrigData& orig = parts.orig;
  const bool has_orig = parts.has_orig;
  const std::vector<const ChunkRef*>& gop_chunks = parts.gops;
  info.has_original_connectivity = !remeshed ? !base_input_index.empty() : has_orig;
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
  const uint32_t first = opt.first_frame;
  if (first >= head.frame_count) return Status(StatusCode::kInvalidArgument, "decode: first frame beyond the stream's frames");
  const uint32_t last = opt.frame_count ? uint32_t(std::min<uint64_t>(head.frame_count, uint64_t(first) + opt.frame_count))
                                        : head.frame_count;
  const uint32_t tlevel = std::min<uint32_t>(opt.temporal_level, 30);
  const uint32_t stride = 1u << tlevel;
  const uint32_t nv_lod = h.level_vertices[lod];
  const uint32_t nv = h.vertex_count();
  const size_t width = size_t(nv) * 3;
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
  const uint32_t out_vertices = opt.original_connectivity && !partial_mesh ? head.input_vertex_count : nv_lod;
  info.output_vertices = out_vertices;
  // Output frames: every stride-th frame of [first, last) measured from each GOP's start.
  struct GopJob {
    const ChunkRef* chunk;
    GopHeader header;
    size_t header_size;                // bytes of the GOP header; the segments follow
    std::vector<uint32_t> out_frames;  // output frame index of each kept row
  };
  std::vector<GopJob> jobs;
  // A streaming decode hands one GOP at a time: the tiling starts at its first frame.
  uint64_t expected_first = 0;
  if (single_gop && !gop_chunks.empty()) {
    ByteReader gr(data + gop_chunks[0]->offset, gop_chunks[0]->size, gop_chunks[0]->offset);
    uint64_t f;
    if (gr.Varint(&f)) expected_first = f;
    if (expected_first % head.gop_size != 0)
      return gr.Error("GOP_.first_frame", "not a multiple of HEAD.gop_size");
  }
  for (const ChunkRef* c : gop_chunks) {
    ByteReader gr(data + c->offset, c->size, c->offset);
    GopJob job{c, {}, 0, {}};
    Status st = ReadGopHeader(&gr, head.gop_size, head.level_groups(), &job.header);
    if (!st.ok()) {
      if (!c->complete) break;  // cut by the prefix inside the GOP header
      return st;
    }
    job.header_size = gr.position();
    if (c->complete) {
      uint64_t segments = 0;
      for (const GopPass& p : job.header.passes) segments += p.size;
      if (segments != c->size - job.header_size)
        return Status(StatusCode::kParseError, "GOP_.pass.size at byte " + std::to_string(c->offset) + ": the segments take " +
                                                   std::to_string(segments) + " bytes, the chunk holds " +
                                                   std::to_string(c->size - job.header_size));
    }
    if (job.header.first_frame != expected_first)
      return Status(StatusCode::kParseError, "GOP_.first_frame " + std::to_string(job.header.first_frame) + " at byte " +
                                                 std::to_string(c->offset) + ": expected " + std::to_string(expected_first));
    if (uint64_t(job.header.first_frame) + job.header.frame_count > head.frame_count)
      return Status(StatusCode::kParseError, "GOP_.frame_count at byte " + std::to_string(c->offset) + ": beyond HEAD.frame_count");
    if (job.header.frame_count != head.gop_size && uint64_t(job.header.first_frame) + job.header.frame_count != head.frame_count)
      return Status(StatusCode::kParseError, "GOP_.frame_count at byte " + std::to_string(c->offset) + ": only the last GOP may be short");
    expected_first += job.header.frame_count;
    const uint32_t gf = job.header.first_frame, gl = gf + job.header.frame_count;
    if (gl <= first || gf >= last) continue;
    jobs.push_back(std::move(job));
  }
  uint64_t out_frame_count = 0;
  for (GopJob& j : jobs) {
    const uint32_t gf = j.header.first_frame;
    for (uint32_t f = gf; f < gf + j.header.frame_count; f += stride)
      if (f >= first && f < last) j.out_frames.push_back(uint32_t(out_frame_count++));
      else j.out_frames.push_back(UINT32_MAX);
  }
  if (out_frame_count == 0) return Status(StatusCode::kParseError, "decode: no GOP of the requested frames is in the stream (needs more data?)");
  const uint64_t bytes_out = out_frame_count * out_vertices * 12;
  const uint64_t working = uint64_t(std::max<int>(1, opt.threads > 0 ? opt.threads : 2)) * head.gop_size * uint64_t(width) * 4 * 2;
  if (bytes_out + working > opt.limits.max_memory_bytes)
    return Status(StatusCode::kLimitExceeded, "decode: output and buffers need " + std::to_string(bytes_out + working) +
                                                  " bytes, above the memory limit");

  Animation out;
  out.vertex_count = out_vertices;
  out.frame_rate = head.frame_rate / stride;
  out.frame_rate_known = head.frame_rate_known;
  out.start_time = head.start_time + double(first) / head.frame_rate;
  if (!on_frame) out.positions.assign(size_t(out_frame_count * out_vertices * 3), 0.f);  // below max_memory_bytes
  std::atomic<bool> stopped{false};
  if (opt.original_connectivity) {
    if (unweld) {
      out.triangles = orig.input_triangles;
    } else if (!out_index.empty()) {
      out.triangles = h.level_triangles[lod];
      for (Triangle& t : out.triangles)
        for (uint32_t& x : t) x = out_index[x];
    } else {
      out.triangles = orig.triangles;
    }
  } else {
    out.triangles = h.level_triangles[lod];
  }
  // The input's static attributes belong to its own vertices: the finest level on its connectivity.
  if (opt.original_connectivity && !partial_mesh) {
    out.attributes = std::move(parts.attributes.attributes);
    out.texture = std::move(parts.attributes.texture);
  }

  const std::vector<uint8_t> levels = VertexLevels(h);
  const OutputMap output(head, h, lod, opt.original_connectivity, orig, std::move(out_index), unweld, prepared_count);
  const bool spatial = head.mode == CodecMode::kSpatioTemporal || vertex_mode;
  const SpatialTransform low_t = vertex_mode ? SpatialTransform{&h, vh.stencils, !head.global_frame_low_band}
                                             : MakeSpatialTransform(h, head.spatial_filter, !head.global_frame_low_band);
  // Mode 3's high bands only (mode 4's hierarchy has no parent edges to build stencils from).
  const bool high_spatial = head.mode == CodecMode::kSpatioTemporal && head.spatial_high_bands;
  const SpatialTransform high_t = high_spatial ? MakeSpatialTransform(h, head.spatial_filter, false) : SpatialTransform{};
  std::atomic<uint64_t> bytes_used{0};
  std::mutex error_mutex;
  Status first_error;
  ParallelFor(jobs.size(), on_frame ? 1 : opt.threads, [&](size_t ji) {
    if (stopped) return;
    GopJob& j = jobs[ji];
    const uint32_t n = j.header.frame_count;
    const TemporalBands bands = MakeTemporalBands(n, head.temporal_levels);
    const uint32_t stop = std::min(tlevel, bands.levels);
    // Rows needed: bands of depth > stop (the low band always).
    thread_local std::vector<float> rows;
    rows.assign(size_t(n) * width, 0.f);
    // Segment positions per block, in stream order, cut at the prefix.
    const ChunkRef& c = *j.chunk;
    std::vector<std::vector<PassSpan>> spans(j.header.top_plane.size());
    size_t pos = j.header_size;
    // Bytes this decode needs: the GOP header and the segments of the bands it
    // uses (with random access; a reader of a plain prefix fetches up to the last one).
    uint64_t used = pos;
    const uint32_t groups = head.level_groups();
    for (const GopPass& p : j.header.passes) {
      if (pos + p.size > c.size) break;  // the prefix ends inside this segment
      const uint32_t row = p.block / (3 * groups);
      const uint32_t band = bands.band_of_row[row];
      const bool needed = (band == 0 || bands.depth[band] > stop) && head.GroupBand(p.block % groups).lo <= lod;
      if (needed) {
        spans[p.block].push_back({data + c.offset + pos, p.size});
        used += p.size;
      }
      pos += p.size;
    }
    bytes_used += used + 12;
    thread_local ZerotreeWorkspace ws;
    thread_local std::vector<uint32_t> sig;
    thread_local std::vector<float> val;
    for (uint32_t row = 0; row < n; ++row) {
      const uint32_t band = bands.band_of_row[row];
      const bool high = band > 0;
      if (high && bands.depth[band] <= stop) continue;
      float* dst = rows.data() + size_t(row) * width;
      float scale[kMaxVertexLevels + 1];
      for (uint32_t j2 = 0; j2 <= h.levels; ++j2) scale[j2] = head.step / head.weights[head.WeightIndex(high, bands.depth[band], j2)];
      for (int comp = 0; comp < 3; ++comp) {
        for (uint32_t g = 0; g < groups; ++g) {
          const LevelBand level_band = head.GroupBand(g);
          if (level_band.lo > lod) break;
          const uint32_t b = (row * 3 + uint32_t(comp)) * groups + g;
          Status st = DecodeZerotreeBlock(h, levels, level_band, j.header.top_plane[b], spans[b], head.reconstruction_offset,
                                          &ws, &sig, &val);
          if (!st.ok()) {
            std::lock_guard<std::mutex> lock(error_mutex);
            if (first_error.ok()) first_error = st;
            return;
          }
          for (size_t i = 0; i < sig.size(); ++i) dst[size_t(sig[i]) * 3 + size_t(comp)] = val[i] * scale[levels[sig[i]]];
        }
      }
      if (spatial && !vertex_mode && !high) InverseSpatial(low_t, dst, lod);
      if (high && high_spatial) InverseSpatial(high_t, dst, lod);
    }
    InverseTemporal(rows.data(), n, width, head.temporal_filter, head.temporal_levels, stop);
    // Row i of the result is frame gf + i * 2^stop; keep every 2^(tlevel - stop)-th.
    const uint32_t sub = 1u << (tlevel - stop);
    uint32_t k = 0;
    for (uint32_t i = 0; i * (1u << stop) < n; i += sub, ++k) {
      if (k >= j.out_frames.size() || j.out_frames[k] == UINT32_MAX) continue;
      float* src = rows.data() + size_t(i) * width;
      if (vertex_mode) InverseSpatial(low_t, src, lod);  // mode 4 was spatial first
      thread_local std::vector<float> frame_buffer;
      if (on_frame) frame_buffer.resize(size_t(out_vertices) * 3);
      float* frame_out = on_frame ? frame_buffer.data() : out.positions.data() + size_t(j.out_frames[k]) * out_vertices * 3;
      output.Write(src, j.header.first_frame + i * (1u << stop), frame_out);
      if (on_frame && !(*on_frame)(j.out_frames[k], frame_out)) {
        stopped = true;
        return;
      }
    }
  });
  if (stopped) return Status(StatusCode::kCancelled, "decode: stopped by the frame callback");
  if (!first_error.ok()) return first_error;
  info.gops_decoded = uint32_t(jobs.size());
  info.bytes_read = 12 + chunks[0].size + 12 + chunks[1].size + 12;  // file header, HEAD, BASE
  for (size_t i = 2; i < chunks.size(); ++i)
    if (chunks[i].type == kChunkOrig && opt.original_connectivity) info.bytes_read += chunks[i].size + 12;
  info.bytes_read += bytes_used;
  info.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

// ---- Streaming ----

DecodeLimits EffectiveLimits(DecodeLimits limits) {
  limits.max_memory_bytes = std::min<uint64_t>(limits.max_memory_bytes, uint64_t(SIZE_MAX / 2));
  return limits;
}

StreamDecoder::StreamDecoder(DecodeOptions options) : options_(std::move(options)) {
  options_.limits = EffectiveLimits(options_.limits);
}

Status StreamDecoder::Fail(Status s) {
  error_ = s;
  return s;
}

Status StreamDecoder::Push(const uint8_t* data, size_t size, const FrameCallback& on_frame) {
  if (!error_.ok()) return error_;
  if (ended_) {
    if (size > 0) return Fail(Status(StatusCode::kParseError, "stream: bytes after END_ at byte " + std::to_string(consumed_)));
    return Status::Ok();
  }
  buffer_.insert(buffer_.end(), data, data + size);
  if (!header_done_) {
    if (buffer_.size() < 12) return Status::Ok();
    if (std::memcmp(buffer_.data(), kMagic.data(), kMagic.size()) != 0)
      return Fail(Status(StatusCode::kParseError, "stream: not a .mwv file (bad magic)"));
    ByteReader r(buffer_.data(), 12);
    r.Skip(8);
    uint16_t version, flags;
    r.U16(&version);
    r.U16(&flags);
    if (version != kFormatVersion) return Fail(r.Error("file header.version", "version " + std::to_string(version) + " is not supported"));
    if (flags != 0) return Fail(r.Error("file header.flags", "reserved bits set"));
    prefix_.assign(buffer_.begin(), buffer_.begin() + 12);
    buffer_.erase(buffer_.begin(), buffer_.begin() + 12);
    consumed_ = 12;
    header_done_ = true;
  }
  for (;;) {
    if (buffer_.size() < 8) return Status::Ok();
    uint32_t type, length;
    std::memcpy(&type, buffer_.data(), 4);
    std::memcpy(&length, buffer_.data() + 4, 4);
    // A chunk is held whole before it is decoded: bound what a length may ask for.
    if (uint64_t(length) + 12 > options_.limits.max_memory_bytes)
      return Fail(Status(StatusCode::kLimitExceeded, "chunk " + FourCCName(type) + " at byte " + std::to_string(consumed_) +
                                                         ": length above the memory limit"));
    if (buffer_.size() < size_t(length) + 12) return Status::Ok();  // needs more input
    const uint32_t crc = Crc32c(buffer_.data() + 8, length, Crc32c(buffer_.data(), 4));
    uint32_t stored;
    std::memcpy(&stored, buffer_.data() + 8 + length, 4);
    if (crc != stored)
      return Fail(Status(StatusCode::kParseError, "chunk " + FourCCName(type) + ".crc at byte " + std::to_string(consumed_) +
                                                      ": CRC-32C mismatch (corrupt data)"));
    const size_t total = size_t(length) + 12;
    const bool first_chunks = chunks_seen_ < 2;
    if (first_chunks && type != (chunks_seen_ == 0 ? kChunkHead : kChunkBase))
      return Fail(Status(StatusCode::kParseError, std::string("stream: ") + (chunks_seen_ == 0 ? "HEAD" : "BASE") +
                                                      " expected at byte " + std::to_string(consumed_)));
    if (type == kChunkSegment)
      return Fail(Status(StatusCode::kInvalidData, "chunk SEGM at byte " + std::to_string(consumed_) +
                                                       ": this stream is one segment of a segment-parallel encode; join the segments with meshwave concat"));
    if (type == kChunkHead || type == kChunkBase || type == kChunkOrig || type == kChunkAttr) {
      if ((type == kChunkOrig || type == kChunkAttr) && gops_ > 0)
        return Fail(Status(StatusCode::kParseError, "stream: " + FourCCName(type) + " after a GOP at byte " + std::to_string(consumed_)));
      if (!first_chunks && type != kChunkOrig && type != kChunkAttr)
        return Fail(Status(StatusCode::kParseError, "stream: a second " + FourCCName(type) + " at byte " + std::to_string(consumed_)));
      prefix_.insert(prefix_.end(), buffer_.begin(), buffer_.begin() + ptrdiff_t(total));
    } else if (type == kChunkGop) {
      // Decode this GOP alone: the prefix chunks, the GOP, an END_.
      std::vector<uint8_t> one(prefix_);
      one.insert(one.end(), buffer_.begin(), buffer_.begin() + ptrdiff_t(total));
      ByteWriter end;
      WriteChunk(kChunkEnd, {}, &end);
      one.insert(one.end(), end.bytes().begin(), end.bytes().end());
      DecodeOptions o = options_;
      o.first_frame = 0;
      o.frame_count = 0;
      o.max_bytes = 0;
      o.threads = 1;
      DecodeInfo gi;
      bool stop = false;
      uint32_t frames = 0;
      const FrameCallback forward = [&](uint32_t k, const float* p) {
        ++frames;
        vertex_count_ = gi.output_vertices;
        if (!on_frame(next_frame_ + k, p)) {
          stop = true;
          return false;
        }
        return true;
      };
      Result<Animation> shape = Decoder(o).DecodeImpl(one.data(), one.size(), &forward, &gi, true);
      if (stop) return Fail(Status(StatusCode::kCancelled, "decode: stopped by the frame callback"));
      if (!shape.ok()) return Fail(shape.status());
      if (!have_shape_) {
        shape_ = std::move(*shape);
        have_shape_ = true;
        levels_ = gi.levels;
      }
      next_frame_ += frames;
      ++gops_;
    } else if (type == kChunkEnd) {
      if (length != 0) return Fail(Status(StatusCode::kParseError, "chunk END_.length at byte " + std::to_string(consumed_) + ": must be 0"));
      ended_ = true;
    }
    ++chunks_seen_;
    consumed_ += total;
    buffer_.erase(buffer_.begin(), buffer_.begin() + ptrdiff_t(total));
    if (ended_) {
      if (!buffer_.empty()) return Fail(Status(StatusCode::kParseError, "stream: bytes after END_ at byte " + std::to_string(consumed_)));
      return Status::Ok();
    }
  }
}

Status StreamDecoder::Finish() const {
  if (!error_.ok()) return error_;
  if (!ended_) return Status(StatusCode::kParseError, "stream: ended before END_ (needs more data)");
  return Status::Ok();
}

}  // namespace meshwave
