// The encoder's setup steps that do not depend on the frames: settings checks,
// the sequence header and its weights, the canonical vertex order, the
// memory plan, the container around the GOPs, --quality's slope, and the
// --max-error search.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "../common/format.h"
#include "../common/hierarchy.h"
#include "allocation.h"
#include "meshwave/encoder.h"
#include "meshwave/frame_source.h"

namespace meshwave {

// Modes (ii), (iii): the remesh (motion, average frame, MAPS) and ORIG's
// corrections come from at most this many frames, spread over the sequence.
// One default GOP: the remesh's memory stays that of the GOPs.
constexpr size_t kRemeshSampleFrames = 128;

Status CheckSettings(const EncoderSettings& s, const std::vector<double>& targets);

// HEAD without its weights, from the prepared source (its period from the
// first GOP's frames, encoder/period_detect.h). level_split < 0: from the settings.
SequenceHeader MakeSequenceHeader(const EncoderSettings& s, FrameSource& prepared, uint32_t input_vertices,
                                  uint32_t levels, int level_split, double diagonal, const std::array<float, 3>& center);
// Weights: square roots of the synthesis gains (temporal bands of every GOP
// length the sequence has, times the spatial gains where a spatial step runs).
void SetWeights(const EncoderSettings& s, size_t frames, const std::vector<double>& spatial_gains, bool spatial,
                SequenceHeader* head);

// Canonical vertex -> the remesher's vertex, through parent edges (modes i-iii).
Status CanonicalOrder(const Hierarchy& old_h, const Hierarchy& h, const std::vector<uint32_t>& base_input_vertex,
                      std::vector<uint32_t>* old_of_new);

struct MemoryPlan {
  Status status = Status::Ok();
  uint32_t gops_in_flight = 1;
  uint64_t pass_byte_allowance = 0;  // pass bytes the GOPs may keep between coding and writing
  uint64_t estimate = 0;             // bytes, with gops_in_flight GOPs
};
MemoryPlan PlanMemory(const EncoderSettings& s, const Animation& shape, size_t frames, uint64_t source_bytes,
                      size_t remesh_frames, uint64_t budget);

// --quality's slope, in squared finest steps per byte (see EncoderSettings::quality).
double QualitySlope(double quality, uint32_t precision_bits);

// SEGM: this stream holds GOPs [first, first + count) of `total` (format-spec 1).
void WriteSegmentChunk(uint32_t first_gop, uint32_t gop_count, uint32_t total_gops, ByteWriter* out);
// prefix (up to and with SEGM), TOC_, the GOP_ chunks, END_.
std::vector<uint8_t> AssembleStream(const std::vector<uint8_t>& prefix, const std::vector<std::vector<uint8_t>>& gop_chunks);

// --max-error: bisection on the RMS surface distance measured on about 24
// frames, bracketed by the coefficient-domain estimate. Reads the prepared
// frames it compares against.
Result<std::vector<uint8_t>> FitMaxError(const EncoderSettings& s, FrameSource& prepared, size_t frames,
                                         const std::function<Selection(double)>& select_at,
                                         const std::function<Result<std::vector<uint8_t>>(const Selection&)>& assemble,
                                         const std::function<double(const Selection&)>& estimated_rms, Selection* chosen,
                                         EncodeReport* report);

}  // namespace meshwave
