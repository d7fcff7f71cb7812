// Forward lifting transforms (the inverses are in common/wavelet.h).
#pragma once

#include "../common/gop_temporal.h"
#include "../common/wavelet.h"

namespace meshwave {

// rows: n frames of `width` floats, replaced by the band layout of MakeTemporalBands.
void ForwardTemporal(float* rows, uint32_t n, size_t width, TemporalFilter filter, uint32_t levels);
// The same for a GOP under HEAD.period (common/gop_temporal.h): the repeat
// band's residuals first, against the key frames as they are, then the wavelet
// over the key cycle. Band layout of MakeGopBands.
void ForwardGopTemporal(float* rows, uint32_t n, size_t width, TemporalFilter filter, uint32_t levels, uint32_t period);
// One frame of positions (all levels) replaced by base positions and details.
void ForwardSpatial(const SpatialTransform& t, float* positions);

// Energy of the synthesis (inverse) basis functions, per coefficient: for the
// temporal bands of a GOP of n frames (one value per band of MakeGopBands: a
// key frame's error comes back in each of its repeats),
// and for the spatial levels 0..L of a hierarchy (random-sign fields, fixed seed).
std::vector<double> TemporalBandGains(uint32_t n, TemporalFilter filter, uint32_t levels, uint32_t period = 0);
std::vector<double> SpatialLevelGains(const Hierarchy& h, SpatialFilter filter);
// The same for any transform, measured in the global frame (t.local_frames is ignored).
std::vector<double> SpatialLevelGains(const SpatialTransform& t);

}  // namespace meshwave
