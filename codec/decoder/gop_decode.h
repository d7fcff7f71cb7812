// One GOP's decode, the stage every mode plugs its synthesis into: the GOP's
// segments cut at the prefix, its zerotree blocks, the inverse transforms of
// the mode, and its output frames. A GOP can run on several workers: its rows'
// blocks, the temporal lifting's columns, mode 4's batches of rows and the
// output frames are each independent, so any number of workers gives the same
// values.
#pragma once

#include <cstdint>
#include <vector>

#include "../common/format.h"
#include "meshwave/decoder.h"
#include "prepared_stream.h"

namespace meshwave {

struct GopJob {
  const ChunkRef* chunk;
  GopHeader header;
  size_t header_size;                // bytes of the GOP header; the segments follow
  std::vector<uint32_t> out_frames;  // output frame index of each kept row (UINT32_MAX: not output)
};

// Decodes job's GOP of `data` with the state of `prep`. Without on_frame each
// output frame is written to positions + frame * out_vertices * 3; with it,
// frames are handed to on_frame in order (a false return gives kCancelled).
// *used: the bytes of the chunk this decode needed; *stages: its time per
// stage (DecodeStages, headers left alone).
Status DecodeGop(const PreparedStream& prep, const uint8_t* data, const GopJob& job, int threads,
                 const FrameCallback* on_frame, float* positions, uint64_t* used, DecodeStages* stages);

}  // namespace meshwave
