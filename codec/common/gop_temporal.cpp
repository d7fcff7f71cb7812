#include "gop_temporal.h"

namespace meshwave {

TemporalBands MakeGopBands(uint32_t n, uint32_t levels, uint32_t period) {
  if (!HasRepeatBand(n, period)) return MakeTemporalBands(n, levels);
  TemporalBands b = MakeTemporalBands(period, levels);
  b.first.push_back(period);
  b.count.push_back(n - period);
  b.depth.push_back(0);
  b.band_of_row.resize(n, uint32_t(b.first.size() - 1));
  return b;
}

void InverseGopTemporal(float* rows, uint32_t n, size_t width, TemporalFilter filter, uint32_t levels, uint32_t period,
                        uint32_t stop_level) {
  if (!HasRepeatBand(n, period)) return InverseTemporal(rows, n, width, filter, levels, stop_level);
  InverseTemporal(rows, period, width, filter, levels, 0);
  for (uint32_t t = period; t < n; ++t) {
    float* x = rows + size_t(t) * width;
    const float* key = rows + size_t(t % period) * width;
    for (size_t c = 0; c < width; ++c) x[c] += key[c];
  }
}

}  // namespace meshwave
