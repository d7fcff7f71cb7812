// HEAD.period for an encode: the shortest period at which the first GOP's
// frames repeat (common/gop_temporal.h), when every later GOP longer than it
// repeats with it too; else 0.
//
// Frame t repeats frame t - P when the mean squared distance between frame t
// and key frame t mod P, over t in [P, n), is at most kPeriodTolerance times
// the mean squared distance between consecutive frames (both on up to
// kPeriodSampleVertices vertices spread over the mesh). On the shared
// sequences (first 128 frames) the ratio is 1.4e-8 for horse-gallop at
// P = 24 (its 48 frames are one gallop cycle twice) and above 100 for every
// P on samba, pcow and chickenCrossing, so the tolerance sits far from both.
#pragma once

#include <cstdint>

#include "meshwave/encoder.h"
#include "meshwave/frame_source.h"

namespace meshwave {

constexpr double kPeriodTolerance = 0.01;
constexpr uint32_t kPeriodSampleVertices = 4096;

// settings.period: -1 detects, 0 is none, P > 0 is used as it is. Detection
// reads the first GOP, and the later ones only when it found a period. A frame
// the source fails to read gives 0 (the GOPs' own read reports the error).
uint32_t ChoosePeriod(const EncoderSettings& settings, FrameSource& source);

// The detection alone over frames [0, n) of `positions` (n * vertex_count * 3 floats).
uint32_t DetectPeriod(const float* positions, uint32_t n, uint32_t vertex_count);
// Whether frames [0, n) repeat with `period` by the same test (true when n <= period).
bool RepeatsWithPeriod(const float* positions, uint32_t n, uint32_t vertex_count, uint32_t period);

}  // namespace meshwave
