// The temporal structure of one GOP (format-spec/README.md section 6.1). Without
// a period, the lifting wavelet over its n frames (MakeTemporalBands). With
// HEAD.period P and n > P, the GOP is a key cycle and its repeats: the wavelet
// runs over the first P frames only, and one more band, the repeat band, holds
// frame t minus key frame t mod P for each t in [P, n), in frame order. A loop
// baked more than once, or a walk cycle exported twice, then costs about one
// cycle: the repeats are near zero.
#pragma once

#include <cstddef>
#include <cstdint>

#include "wavelet.h"

namespace meshwave {

// Whether a GOP of n frames has a repeat band under `period` (0 = none).
inline bool HasRepeatBand(uint32_t n, uint32_t period) { return period > 0 && n > period; }

// The key frame of row t once synthesized (a frame of the repeat band), or UINT32_MAX.
inline uint32_t RepeatKey(uint32_t n, uint32_t period, uint32_t t) {
  return HasRepeatBand(n, period) && t >= period && t < n ? t % period : UINT32_MAX;
}

// Band layout: the key cycle's bands (MakeTemporalBands of P frames), then the
// repeat band, which is a high band of depth 0 (its weight index is (1, 0, j)).
// Without a repeat band, MakeTemporalBands(n, levels).
TemporalBands MakeGopBands(uint32_t n, uint32_t levels, uint32_t period);

// The temporal level a decoder stops at for every 2^k-th frame: with a repeat
// band every row is undone (level 0) and the frames are taken from the result.
inline uint32_t GopStopLevel(const TemporalBands& bands, uint32_t n, uint32_t period, uint32_t k) {
  if (HasRepeatBand(n, period)) return 0;
  return k < bands.levels ? k : bands.levels;
}

// Whether the rows of `band` are needed to stop at level `stop`.
inline bool GopBandNeeded(const TemporalBands& bands, uint32_t band, uint32_t stop) {
  return band == 0 || bands.depth[band] == 0 || bands.depth[band] > stop;
}

// rows: n rows of `width` floats in band layout, frames on output (the rows of
// every 2^stop-th frame first, as InverseTemporal leaves them). With a repeat
// band every row is undone whatever stop_level is (GopStopLevel gives 0).
// threads: workers over ranges of columns (the same values on any number).
void InverseGopTemporal(float* rows, uint32_t n, size_t width, TemporalFilter filter, uint32_t levels, uint32_t period,
                        uint32_t stop_level, int threads = 1);

}  // namespace meshwave
