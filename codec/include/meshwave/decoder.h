// Decoding .mwv streams. The decoder depends on the standard library and Draco
// only, and treats every byte as hostile: counts and lengths are checked
// against the bytes present and against the caller's limits, and errors are
// returned as values naming the syntax element and byte offset.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "meshwave/animation.h"
#include "meshwave/status.h"

namespace meshwave {

struct DecodeLimits {
  uint64_t max_vertices = uint64_t(1) << 24;   // per output frame, at the finest level decoded
  uint64_t max_frames = uint64_t(1) << 20;
  uint64_t max_memory_bytes = uint64_t(8) << 30;  // decoded positions and working buffers
};

// The limits a decoder applies: max_memory_bytes at most half the address
// space (a 32-bit target such as WebAssembly cannot hold more), so that every
// size checked against it fits a size_t.
DecodeLimits EffectiveLimits(DecodeLimits limits);

struct DecodeOptions {
  // Output on the input's connectivity (needs the stream's ORIG chunk) rather
  // than the semiregular mesh.
  bool original_connectivity = false;
  uint32_t first_frame = 0;
  uint32_t frame_count = 0;     // 0: to the end
  int lod = -1;                 // level of the hierarchy (semiregular, or mode iv's); -1 or past the finest: the finest
  uint32_t temporal_level = 0;  // k: every 2^k-th frame (the temporal low band at level k)
  uint64_t max_bytes = 0;       // decode only this prefix of the stream (0: all)
  DecodeLimits limits;
  int threads = 0;  // 0: all cores
  // The large buffers (a GOP's rows, the decoded frames) on transparent huge
  // pages where the system offers them: a process's first decode is faster
  // (fewer page faults), at up to 2 MB more memory per buffer, and the rows
  // take fresh memory instead of reusing what the process freed. Off: plain
  // heap memory (the encoder's own decodes of its candidates).
  bool huge_pages = true;
};

// Where a decode's time went, in seconds. headers: the container and the header
// chunks (BASE's connectivity and hierarchy, ORIG, ATTR). The others are summed
// over the GOPs (overlapping when GOPs are decoded side by side): the zerotree
// blocks (with modes 1-3's inverse spatial transform, which runs row by row
// with them), the inverse temporal lifting, mode 4's inverse spatial transform,
// and the output frames (the frame callback included).
struct DecodeStages {
  double headers = 0, coefficients = 0, temporal = 0, spatial = 0, output = 0;
};

struct DecodeInfo {
  int mode = 0;
  uint32_t frames_in_stream = 0;
  double frame_rate = 0;  // of the stream (HEAD), frames per second
  uint32_t input_vertex_count = 0;
  uint32_t base_vertices = 0;
  uint32_t levels = 0;
  std::vector<uint32_t> level_vertices;
  bool has_original_connectivity = false;
  // Bytes of the stream the decode depended on: headers, the GOP headers and the
  // segments of the bands and frames decoded (with random access to segments).
  uint64_t bytes_read = 0;
  uint32_t gops_decoded = 0;
  bool complete = false;  // the stream ended with END_ (false: a prefix, more data would follow)
  uint32_t output_vertices = 0;  // per output frame (set before the first frame is delivered)
  double seconds = 0;
  DecodeStages stages;
};

// Receives each decoded frame in order: its index among the output frames and
// vertex_count * 3 positions, valid during the call. Returning false stops the decode.
using FrameCallback = std::function<bool(uint32_t frame, const float* positions)>;

struct PreparedStream;  // the decoder's state before the GOPs (decoder/prepared_stream.h)
struct ChunkRef;

class Decoder {
 public:
  explicit Decoder(DecodeOptions options = {}) : options_(std::move(options)) {
    options_.limits = EffectiveLimits(options_.limits);
  }
  Result<Animation> Decode(const uint8_t* data, size_t size, DecodeInfo* info = nullptr) const;
  Result<Animation> Decode(const std::vector<uint8_t>& bytes, DecodeInfo* info = nullptr) const {
    return Decode(bytes.data(), bytes.size(), info);
  }
  // The header chunks only (HEAD, BASE and its hierarchy, ORIG, ATTR), checked
  // as a decode with these options checks them, and no GOP: fills everything
  // of `info` that is known before the first frame (mode, counts, levels,
  // output_vertices, has_original_connectivity).
  Status Inspect(const uint8_t* data, size_t size, DecodeInfo* info) const;
  // Frame by frame, GOP after GOP (each on `threads` workers; the callback runs
  // on the calling thread), without holding the whole sequence: the returned
  // animation has the connectivity, counts and timing but no positions.
  Result<Animation> DecodeFrames(const uint8_t* data, size_t size, const FrameCallback& on_frame,
                                 DecodeInfo* info = nullptr) const;

 private:
  friend class StreamDecoder;
  // keep: when set, receives the state built before the GOPs (for the next GOPs of a stream).
  Result<Animation> DecodeImpl(const uint8_t* data, size_t size, const FrameCallback* on_frame, DecodeInfo* info,
                               bool single_gop, std::unique_ptr<PreparedStream>* keep = nullptr) const;
  // data: a file header, one GOP_ and END_, decoded with the header chunks of `p`.
  Result<Animation> DecodeNextGop(const PreparedStream& p, const uint8_t* data, size_t size, const FrameCallback& on_frame,
                                  DecodeInfo* info) const;
  Result<Animation> DecodeGops(const PreparedStream& p, const uint8_t* data, const std::vector<const ChunkRef*>& gops,
                               const FrameCallback* on_frame, DecodeInfo* info, bool single_gop, bool want_shape,
                               std::chrono::steady_clock::time_point start) const;
  DecodeOptions options_;
};

// Push-style decoding: the caller hands bytes as they arrive, in pieces of any
// size; every frame that becomes decodable is passed to the callback at once,
// in order. State is bounded by one chunk (one GOP) plus the header chunks.
// Push returns OK when it needs more input, an error when the bytes are corrupt
// (sticky: later calls return it again). Options: lod, temporal_level,
// original_connectivity and limits apply; frame ranges and byte budgets do not.
class StreamDecoder {
 public:
  explicit StreamDecoder(DecodeOptions options = {});
  Status Push(const uint8_t* data, size_t size, const FrameCallback& on_frame);
  // OK once END_ has been read; "needs more data" before.
  Status Finish() const;
  bool ended() const { return ended_; }
  uint32_t frames_delivered() const { return next_frame_; }
  // Vertices per delivered frame (0 before the first frame).
  uint32_t vertex_count() const { return vertex_count_; }
  uint32_t gops_decoded() const { return gops_; }
  // Spatial levels of the stream's hierarchy (lod 0 .. levels), after the first GOP.
  uint32_t levels() const { return levels_; }
  // Connectivity and counts of the output (no positions), after the first GOP.
  const Animation* shape() const { return have_shape_ ? &shape_ : nullptr; }
  size_t buffered_bytes() const { return buffer_.size() + prefix_.size(); }

 private:
  Status Fail(Status s);
  Status ReadStreamToc(const uint8_t* payload, uint32_t length);
  DecodeOptions options_;
  std::vector<uint8_t> buffer_;  // bytes of the chunk being received
  std::vector<uint8_t> prefix_;  // file header, HEAD, BASE, ORIG
  bool header_done_ = false, ended_ = false, have_shape_ = false;
  uint32_t chunks_seen_ = 0, gops_ = 0, next_frame_ = 0, vertex_count_ = 0, levels_ = 0;
  uint64_t consumed_ = 0;
  Status error_;
  Animation shape_;
  std::shared_ptr<const PreparedStream> prepared_;  // the header chunks, decoded with the first GOP
  std::vector<uint64_t> toc_;                       // TOC_'s GOP chunk sizes, when the stream has one
};

}  // namespace meshwave
