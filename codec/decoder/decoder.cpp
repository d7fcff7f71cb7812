// One-shot decoder: the container, the header chunks (PrepareStream), then
// the GOPs (decoder/gop_decode.cpp), one at a time on every worker or side by
// side; and the streaming decoder, which hands them over a GOP at a time.
#include "meshwave/decoder.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>
#include <cstdint>
#include <mutex>
#include <thread>

#include "../common/batch_synthesis.h"
#include "../common/byte_io.h"
#include "../common/format.h"
#include "../common/huge_pages.h"
#include "../common/parallel.h"
#include "gop_decode.h"
#include "prepared_stream.h"
#include "stages.h"

namespace meshwave {

Result<Animation> Decoder::Decode(const uint8_t* data, size_t size, DecodeInfo* info) const {
  return DecodeImpl(data, size, nullptr, info, false);
}

Result<Animation> Decoder::DecodeFrames(const uint8_t* data, size_t size, const FrameCallback& on_frame,
                                        DecodeInfo* info) const {
  return DecodeImpl(data, size, &on_frame, info, false);
}

namespace {

// The stages every decode starts with: the container of the first
// opt.max_bytes bytes (all when 0), with framing and CRCs, then the header
// chunks and what the options ask of them. *chunks holds what *gops points to.
Status ReadHeaderChunks(const uint8_t* data, size_t size, const DecodeOptions& opt, std::vector<ChunkRef>* chunks,
                        PreparedStream* p, std::vector<const ChunkRef*>* gops) {
  const size_t avail = opt.max_bytes ? size_t(std::min<uint64_t>(size, opt.max_bytes)) : size;
  bool ended = false;
  MESHWAVE_RETURN_IF_ERROR(ReadContainer(data, avail, chunks, &ended));
  MESHWAVE_RETURN_IF_ERROR(PrepareStream(data, *chunks, opt, p, gops));
  p->info.complete = ended;
  return Status::Ok();
}

}  // namespace

Status Decoder::Inspect(const uint8_t* data, size_t size, DecodeInfo* info) const {
  std::vector<ChunkRef> chunks;
  PreparedStream p;
  std::vector<const ChunkRef*> gops;
  MESHWAVE_RETURN_IF_ERROR(ReadHeaderChunks(data, size, options_, &chunks, &p, &gops));
  *info = p.info;
  return Status::Ok();
}

Result<Animation> Decoder::DecodeImpl(const uint8_t* data, size_t size, const FrameCallback* on_frame,
                                      DecodeInfo* info_out, bool single_gop, std::unique_ptr<PreparedStream>* keep) const {
  const auto start = std::chrono::steady_clock::now();
  DecodeInfo local;
  DecodeInfo& info = info_out ? *info_out : local;
  info = DecodeInfo();
  // Stages: the container and the header chunks, then each GOP's synthesis and output.
  std::vector<ChunkRef> chunks;
  auto p = std::make_unique<PreparedStream>();
  std::vector<const ChunkRef*> gops;
  MESHWAVE_RETURN_IF_ERROR(ReadHeaderChunks(data, size, options_, &chunks, p.get(), &gops));
  info = p->info;
  info.stages.headers = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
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
  const uint32_t first = prep.first, last = prep.last, stride = prep.stride;
  const uint32_t out_vertices = prep.out_vertices;
  const size_t width = prep.width;
  // Output frames: every stride-th frame of [first, last) measured from each GOP's start.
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
  // GOPs side by side when there are enough of them for the workers; else one
  // at a time, each on every worker (always so with a callback: frames in order).
  const int workers = int(opt.threads > 0 ? unsigned(opt.threads) : std::max(1u, std::thread::hardware_concurrency()));
  const bool gops_side_by_side = !on_frame && jobs.size() >= 2 * size_t(workers);
  // Rows of a GOP in flight (and its scratch), plus mode 4's lanes per worker.
  const uint64_t gop_rows = uint64_t(head.gop_size) * 2, lanes = prep.vertex_mode ? kSynthesisLanes : 0;
  const uint64_t working = (gops_side_by_side ? uint64_t(workers) * (gop_rows + lanes) : gop_rows + uint64_t(workers) * lanes) *
                           uint64_t(width) * 4;
  if (bytes_out + working > opt.limits.max_memory_bytes)
    return Status(StatusCode::kLimitExceeded, "decode: output and buffers need " + std::to_string(bytes_out + working) +
                                                  " bytes, above the memory limit (decode fewer frames, or frame by frame)");

  Animation out;
  out.vertex_count = out_vertices;
  out.frame_rate = head.frame_rate / stride;
  out.frame_rate_known = head.frame_rate_known;
  out.start_time = head.start_time + double(first) / head.frame_rate;
  if (!on_frame) {  // below max_memory_bytes; huge pages asked for before the first touch
    const size_t count = size_t(out_frame_count * out_vertices * 3);
    out.positions.reserve(count);
    if (opt.huge_pages) AdviseHugePages(out.positions.data(), count * sizeof(float));
    out.positions.assign(count, 0.f);
  }
  if (want_shape) {
    out.triangles = prep.triangles;
    out.polygon_corners = prep.polygon_corners;
    out.attributes = prep.parts.attributes.attributes;
    out.texture = prep.parts.attributes.texture;
    out.parts = prep.parts.part_table.parts;
    out.materials = prep.parts.part_table.materials;
  }
  std::atomic<bool> stopped{false};
  std::atomic<uint64_t> bytes_used{0};
  std::mutex merge_mutex;
  Status first_error;
  size_t error_job = SIZE_MAX;
  ParallelFor(jobs.size(), gops_side_by_side ? workers : 1, [&](size_t ji) {
    if (stopped) return;
    uint64_t used = 0;
    DecodeStages stages;
    const Status st = DecodeGop(prep, data, jobs[ji], gops_side_by_side ? 1 : workers, on_frame,
                                on_frame ? nullptr : out.positions.data(), &used, &stages);
    bytes_used += used;
    std::lock_guard<std::mutex> lock(merge_mutex);
    DecodeStages& all = info.stages;
    all.coefficients += stages.coefficients, all.temporal += stages.temporal, all.spatial += stages.spatial;
    all.output += stages.output;
    if (st.code() == StatusCode::kCancelled) {
      stopped = true;
    } else if (!st.ok()) {
      if (ji < error_job) first_error = st, error_job = ji;  // side by side: the first GOP's error, whatever the timing
      if (!gops_side_by_side) stopped = true;
    }
  });
  if (!first_error.ok()) return first_error;
  if (stopped) return Status(StatusCode::kCancelled, "decode: stopped by the frame callback");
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
    // With a TOC, a GOP's length must be the TOC's: checked before its bytes
    // arrive, so that a corrupt length is an error, not a wait for more input.
    if (type == kChunkGop && !toc_.empty()) {
      Status st = CheckTocGopSize(toc_, gops_, length, consumed_);
      if (!st.ok()) return Fail(st);
    }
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
    if (type == kChunkHead || type == kChunkBase || type == kChunkOrig || type == kChunkAttr || type == kChunkPart ||
        type == kChunkPoly) {
      if ((type == kChunkOrig || type == kChunkAttr || type == kChunkPart || type == kChunkPoly) && gops_ > 0)
        return Fail(Status(StatusCode::kParseError, "stream: " + FourCCName(type) + " after a GOP at byte " + std::to_string(consumed_)));
      if (!first_chunks && type != kChunkOrig && type != kChunkAttr && type != kChunkPart && type != kChunkPoly)
        return Fail(Status(StatusCode::kParseError, "stream: a second " + FourCCName(type) + " at byte " + std::to_string(consumed_)));
      prefix_.insert(prefix_.end(), buffer_.begin(), buffer_.begin() + ptrdiff_t(total));
    } else if (type == kChunkToc) {
      if (gops_ > 0 || !toc_.empty())
        return Fail(Status(StatusCode::kParseError, "chunk TOC_ at byte " + std::to_string(consumed_) + ": out of place or repeated"));
      Status st = ReadStreamToc(buffer_.data() + 8, length);
      if (!st.ok()) return Fail(st);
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

Status StreamDecoder::ReadStreamToc(const uint8_t* payload, uint32_t length) {
  // HEAD is the first chunk of prefix_ (after the 12-byte file header): it gives the GOP count.
  uint32_t head_length;
  std::memcpy(&head_length, prefix_.data() + 16, 4);
  ByteReader hr(prefix_.data() + 20, head_length, 20);
  SequenceHeader head;
  MESHWAVE_RETURN_IF_ERROR(ReadSequenceHeader(&hr, &head));
  ByteReader tr(payload, length, consumed_ + 8);
  return ReadToc(&tr, head.gop_count(), &toc_);
}

Status StreamDecoder::Finish() const {
  if (!error_.ok()) return error_;
  if (!ended_) return Status(StatusCode::kParseError, "stream: ended before END_ (needs more data)");
  return Status::Ok();
}

}  // namespace meshwave
