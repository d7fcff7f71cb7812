#include "gop_decode.h"

#include <algorithm>
#include <chrono>
#include <memory>
#include <mutex>
#include <string>
#include <utility>

#include "../common/gop_temporal.h"
#include "../common/huge_pages.h"
#include "../common/parallel.h"
#include "../common/zerotree.h"
#include "repeat_rows.h"

namespace meshwave {

namespace {

// Adds the time since the last lap to one stage.
class StageClock {
 public:
  void Lap(double* stage) {
    const auto now = std::chrono::steady_clock::now();
    *stage += std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

}  // namespace

Status DecodeGop(const PreparedStream& prep, const uint8_t* data, const GopJob& job, int threads,
                 const FrameCallback* on_frame, float* positions, uint64_t* used_out, DecodeStages* stages) {
  StageClock clock;
  const SequenceHeader& head = prep.head;
  const Hierarchy& h = prep.base.h;
  const size_t width = prep.width;
  const uint32_t lod = prep.lod, tlevel = prep.tlevel, n = job.header.frame_count;
  const TemporalBands bands = MakeGopBands(n, head.temporal_levels, head.period);
  const uint32_t stop = GopStopLevel(bands, n, head.period, tlevel);
  // Rows needed: bands of depth > stop (the low band and the repeat band always).
  // Left uninitialized here: each worker clears its rows before their blocks
  // fill them, so the clearing (and a fresh buffer's first touch) is shared too.
  thread_local HugeFloatBuffer row_buffer;
  thread_local size_t row_capacity = 0;
  if (row_capacity < size_t(n) * width) {
    row_buffer.reset();  // the old buffer freed first: never both at once
    row_buffer = AllocateHugeFloats(size_t(n) * width, prep.huge_pages);
    row_capacity = size_t(n) * width;
  }
  float* const rows = row_buffer.get();  // (a lambda naming row_buffer would get its worker's own)
  // Segment positions per block, in stream order, cut at the prefix.
  const ChunkRef& c = *job.chunk;
  std::vector<std::vector<PassSpan>> spans(job.header.top_plane.size());
  size_t pos = job.header_size;
  // Bytes this decode needs: the GOP header and the segments of the bands it
  // uses (with random access; a reader of a plain prefix fetches up to the last one).
  uint64_t used = pos;
  const uint32_t groups = head.level_groups();
  for (const GopPass& p : job.header.passes) {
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
  *used_out = used + 12;
  RepeatRows repeats;
  repeats.Begin(n, head.period);
  // Each row's blocks on one worker; the error of the lowest row wins.
  std::mutex error_mutex;
  Status first_error;
  uint32_t error_row = UINT32_MAX;
  ParallelFor(n, threads, [&](size_t r) {
    const uint32_t row = uint32_t(r);
    const uint32_t band = bands.band_of_row[row];
    const bool high = band > 0;
    float* dst = rows + size_t(row) * width;
    std::fill(dst, dst + width, 0.f);
    if (!GopBandNeeded(bands, band, stop)) return;
    float scale[kMaxVertexLevels + 1];
    for (uint32_t j = 0; j <= h.levels; ++j) scale[j] = head.step / head.weights[head.WeightIndex(high, bands.depth[band], j)];
    thread_local ZerotreeWorkspace ws;
    thread_local std::vector<uint32_t> sig;
    thread_local std::vector<float> val;
    bool any = false;
    for (int comp = 0; comp < 3; ++comp) {
      for (uint32_t g = 0; g < groups; ++g) {
        const LevelBand level_band = head.GroupBand(g);
        if (level_band.lo > lod) break;
        const uint32_t b = (row * 3 + uint32_t(comp)) * groups + g;
        Status st = DecodeZerotreeBlock(h, prep.levels, level_band, job.header.top_plane[b], spans[b], head.reconstruction_offset,
                                        &ws, &sig, &val);
        if (!st.ok()) {
          std::lock_guard<std::mutex> lock(error_mutex);
          if (row < error_row) {
            first_error = Status(st.code(), "GOP chunk at byte " + std::to_string(job.chunk->offset) + " (first frame " +
                                                std::to_string(job.header.first_frame) + "), row " + std::to_string(row) +
                                                ", component " + std::to_string(comp) + ", block " + std::to_string(b) +
                                                ": " + st.message());
            error_row = row;
          }
          return;
        }
        for (size_t i = 0; i < sig.size(); ++i) dst[size_t(sig[i]) * 3 + size_t(comp)] = val[i] * scale[prep.levels[sig[i]]];
        any |= !sig.empty();
      }
    }
    repeats.Coded(row, any);  // each row's own flag
    if (prep.spatial && !prep.vertex_mode && !high) InverseSpatial(prep.low_t, dst, lod);
    if (high && prep.high_spatial) InverseSpatial(prep.high_t, dst, lod);
  });
  if (!first_error.ok()) return first_error;
  clock.Lap(&stages->coefficients);
  InverseGopTemporal(rows, n, width, head.temporal_filter, head.temporal_levels, head.period, stop, threads);
  clock.Lap(&stages->temporal);
  // Row i of the result is frame gf + i * 2^stop; keep every 2^(tlevel - stop)-th: (row, output frame).
  const uint32_t sub = 1u << (tlevel - stop);
  std::vector<std::pair<uint32_t, uint32_t>> out_rows;
  for (uint32_t i = 0, k = 0; i * (1u << stop) < n; i += sub, ++k)
    if (k < job.out_frames.size() && job.out_frames[k] != UINT32_MAX) out_rows.emplace_back(i, job.out_frames[k]);
  if (prep.vertex_mode) repeats.Synthesize(out_rows, rows, width, prep.low_t, lod, threads);  // spatial first, so undone last
  clock.Lap(&stages->spatial);
  const OutputMap& output = *prep.output;
  const uint32_t gf = job.header.first_frame;
  const size_t frame_floats = size_t(prep.out_vertices) * 3;
  if (!on_frame) {
    ParallelFor(out_rows.size(), threads, [&](size_t k) {
      const auto& [i, frame] = out_rows[k];
      output.Write(rows + size_t(i) * width, gf + i * (1u << stop), positions + size_t(frame) * frame_floats);
    });
    clock.Lap(&stages->output);
    return Status::Ok();
  }
  thread_local std::vector<float> frame_buffer;
  frame_buffer.resize(frame_floats);
  for (const auto& [i, frame] : out_rows) {
    output.Write(rows + size_t(i) * width, gf + i * (1u << stop), frame_buffer.data());
    if (!(*on_frame)(frame, frame_buffer.data())) return Status(StatusCode::kCancelled, "decode: stopped by the frame callback");
  }
  clock.Lap(&stages->output);
  return Status::Ok();
}

}  // namespace meshwave
