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
#include "prepared_stream.h"
#include "repeat_rows.h"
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
                                      DecodeInfo* info_out, bool single_gop, std::unique_ptr<PreparedStream>* keep) const {
  const auto start = std::chrono::steady_clock::now();
  DecodeInfo local;
  DecodeInfo& info = info_out ? *info_out : local;
  info = DecodeInfo();
  const size_t avail = options_.max_bytes ? size_t(std::min<uint64_t>(size, options_.max_bytes)) : size;
  // Stages: the container (framing and CRCs), the header chunks and what the
  // options ask of them (PrepareStream), then each GOP's synthesis and output.
  std::vector<ChunkRef> chunks;
  bool ended = false;
  MESHWAVE_RETURN_IF_ERROR(ReadContainer(data, avail, &chunks, &ended));
  auto p = std::make_unique<PreparedStream>();
  std::vector<const ChunkRef*> gops;
  MESHWAVE_RETURN_IF_ERROR(PrepareStream(data, chunks, options_, p.get(), &gops));
  info = p->info;
  info.complete = ended;
  Result<Animation> out = DecodeGops(*p, data, gops, on_frame, &info, single_gop, true, start);
  if (out.ok() && keep) *keep = std::move(p);
  return out;
}

Result<Animation> Decoder::DecodeNextGop(const PreparedStream& prep, const uint8_t* data, size_t size,
                                         const FrameCallback& on_frame, DecodeInfo* info) const {
  const auto start = std::chrono::steady_clock::now();
  // The bytes are a file header, one GOP_ and END_; the header chunks are p's.
  std::vector<ChunkRef> chunks;
  bool ended = false;
  MESHWAVE_RETURN_IF_ERROR(ReadContainer(data, size, &chunks, &ended));
  if (chunks.size() != 2 || chunks[0].type != kChunkGop || !chunks[0].complete || chunks[1].type != kChunkEnd)
    return Status(StatusCode::kInvalidArgument, "decode: not one GOP_ and END_");
  *info = prep.info;
  info->complete = ended;
  return DecodeGops(prep, data, {&chunks[0]}, &on_frame, info, true, false, start);
}

Result<Animation> Decoder::DecodeGops(const PreparedStream& prep, const uint8_t* data, const std::vector<const ChunkRef*>& gop_chunks,
                                      const FrameCallback* on_frame, DecodeInfo* info_out, bool single_gop, bool want_shape,
                                      std::chrono::steady_clock::time_point start) const {
  DecodeInfo& info = *info_out;
  const DecodeOptions& opt = options_;
  const SequenceHeader& head = prep.head;
  const Hierarchy& h = prep.base.h;
  const bool vertex_mode = prep.vertex_mode, spatial = prep.spatial, high_spatial = prep.high_spatial;
  const uint32_t lod = prep.lod, first = prep.first, last = prep.last, tlevel = prep.tlevel, stride = prep.stride;
  const uint32_t out_vertices = prep.out_vertices;
  const size_t width = prep.width;
  const std::vector<uint8_t>& levels = prep.levels;
  const OutputMap& output = *prep.output;
  const SpatialTransform& low_t = prep.low_t;
  const SpatialTransform& high_t = prep.high_t;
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
    MESHWAVE_RETURN_IF_ERROR(CheckGopHeader(*c, head, expected_first, job.header, job.header_size));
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
  const uint64_t rows_per_thread = uint64_t(head.gop_size) * 2 + (vertex_mode ? kSynthesisLanes : 0);  // + mode 4's lanes
  const uint64_t working = uint64_t(std::max<int>(1, opt.threads > 0 ? opt.threads : 2)) * rows_per_thread * uint64_t(width) * 4;
  if (bytes_out + working > opt.limits.max_memory_bytes)
    return Status(StatusCode::kLimitExceeded, "decode: output and buffers need " + std::to_string(bytes_out + working) +
                                                  " bytes, above the memory limit");

  Animation out;
  out.vertex_count = out_vertices;
  out.frame_rate = head.frame_rate / stride;
  out.frame_rate_known = head.frame_rate_known;
  out.start_time = head.start_time + double(first) / head.frame_rate;
  if (!on_frame) out.positions.assign(size_t(out_frame_count * out_vertices * 3), 0.f);  // below max_memory_bytes
  if (want_shape) {
    out.triangles = prep.triangles;
    out.attributes = prep.parts.attributes.attributes;
    out.texture = prep.parts.attributes.texture;
  }
  std::atomic<bool> stopped{false};
  std::atomic<uint64_t> bytes_used{0};
  std::mutex error_mutex;
  Status first_error;
  ParallelFor(jobs.size(), on_frame ? 1 : opt.threads, [&](size_t ji) {
    if (stopped) return;
    GopJob& j = jobs[ji];
    const uint32_t n = j.header.frame_count;
    const TemporalBands bands = MakeGopBands(n, head.temporal_levels, head.period);
    const uint32_t stop = GopStopLevel(bands, n, head.period, tlevel);
    // Rows needed: bands of depth > stop (the low band and the repeat band always).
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
      const bool needed = GopBandNeeded(bands, band, stop) && head.GroupBand(p.block % groups).lo <= lod;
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
    thread_local RepeatRows repeats;
    repeats.Begin(n, head.period);
    for (uint32_t row = 0; row < n; ++row) {
      const uint32_t band = bands.band_of_row[row];
      const bool high = band > 0;
      if (!GopBandNeeded(bands, band, stop)) continue;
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
          repeats.Coded(row, !sig.empty());
        }
      }
      if (spatial && !vertex_mode && !high) InverseSpatial(low_t, dst, lod);
      if (high && high_spatial) InverseSpatial(high_t, dst, lod);
    }
    InverseGopTemporal(rows.data(), n, width, head.temporal_filter, head.temporal_levels, head.period, stop);
    // Row i of the result is frame gf + i * 2^stop; keep every 2^(tlevel - stop)-th: (row, output frame).
    const uint32_t sub = 1u << (tlevel - stop);
    thread_local std::vector<std::pair<uint32_t, uint32_t>> out_rows;
    out_rows.clear();
    for (uint32_t i = 0, k = 0; i * (1u << stop) < n; i += sub, ++k)
      if (k < j.out_frames.size() && j.out_frames[k] != UINT32_MAX) out_rows.emplace_back(i, j.out_frames[k]);
    if (vertex_mode) repeats.Synthesize(out_rows, rows.data(), width, low_t, lod);  // spatial first, so undone last
    for (const auto& [i, frame] : out_rows) {
      float* src = rows.data() + size_t(i) * width;
      thread_local std::vector<float> frame_buffer;
      if (on_frame) frame_buffer.resize(size_t(out_vertices) * 3);
      float* frame_out = on_frame ? frame_buffer.data() : out.positions.data() + size_t(frame) * out_vertices * 3;
      output.Write(src, j.header.first_frame + i * (1u << stop), frame_out);
      if (on_frame && !(*on_frame)(frame, frame_out)) {
        stopped = true;
        return;
      }
    }
  });
  if (stopped) return Status(StatusCode::kCancelled, "decode: stopped by the frame callback");
  if (!first_error.ok()) return first_error;
  info.gops_decoded = uint32_t(jobs.size());
  info.bytes_read = prep.header_bytes + bytes_used;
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
      // Decode this GOP alone: the first with the header chunks (whose decoded
      // state is kept), every later one with that state, a file header and END_.
      std::vector<uint8_t> one(prefix_.begin(), prefix_.begin() + ptrdiff_t(prepared_ ? 12 : prefix_.size()));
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
      Result<Animation> shape = Status(StatusCode::kCancelled, "not run");
      if (prepared_) {
        shape = Decoder(o).DecodeNextGop(*prepared_, one.data(), one.size(), forward, &gi);
      } else {
        std::unique_ptr<PreparedStream> keep;
        shape = Decoder(o).DecodeImpl(one.data(), one.size(), &forward, &gi, true, &keep);
        prepared_ = std::move(keep);
      }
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
