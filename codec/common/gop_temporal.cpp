#include "gop_temporal.h"

#include <algorithm>

#include "parallel.h"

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
                        uint32_t stop_level, int threads) {
  // Columns are independent: ranges of whole cache blocks on the workers.
  const size_t block = wavelet_detail::kTemporalBlock, blocks = (width + block - 1) / block;
  ParallelFor(blocks, threads, [&](size_t b) {
    const size_t c0 = b * block, c1 = std::min(width, c0 + block);
    if (!HasRepeatBand(n, period)) return InverseTemporalColumns(rows, n, width, c0, c1, filter, levels, stop_level);
    InverseTemporalColumns(rows, period, width, c0, c1, filter, levels, 0);
    for (uint32_t t = period; t < n; ++t) {
      float* x = rows + size_t(t) * width;
      const float* key = rows + size_t(t % period) * width;
      for (size_t c = c0; c < c1; ++c) x[c] += key[c];
    }
  });
}

}  // namespace meshwave
