#include "period_detect.h"

#include <algorithm>
#include <vector>

namespace meshwave {

uint32_t DetectPeriod(const float* positions, uint32_t n, uint32_t vertex_count) {
  if (n < 2 || vertex_count == 0) return 0;
  const uint32_t stride = std::max<uint32_t>(1, vertex_count / kPeriodSampleVertices);
  auto distance2 = [&](uint32_t a, uint32_t b) {
    const float* x = positions + size_t(a) * vertex_count * 3;
    const float* y = positions + size_t(b) * vertex_count * 3;
    double d = 0;
    for (uint32_t v = 0; v < vertex_count; v += stride)
      for (int k = 0; k < 3; ++k) {
        const double e = double(x[size_t(v) * 3 + size_t(k)]) - y[size_t(v) * 3 + size_t(k)];
        d += e * e;
      }
    return d;
  };
  double motion = 0;
  for (uint32_t t = 1; t < n; ++t) motion += distance2(t, t - 1);
  motion /= double(n - 1);
  // A period leaves at least one whole repeat of the cycle.
  for (uint32_t p = 1; 2 * p <= n; ++p) {
    double residual = 0;
    for (uint32_t t = p; t < n; ++t) residual += distance2(t, t % p);
    residual /= double(n - p);
    if (residual <= kPeriodTolerance * motion) return p;
  }
  return 0;
}

uint32_t ChoosePeriod(const EncoderSettings& s, FrameSource& source) {
  if (s.period >= 0) return uint32_t(s.period);
  const uint32_t n = uint32_t(std::min<size_t>(source.frame_count(), s.gop));
  const uint32_t nv = source.shape().vertex_count;
  std::vector<float> frames(size_t(n) * nv * 3);
  if (!source.Read(0, n, frames.data()).ok()) return 0;
  return DetectPeriod(frames.data(), n, nv);
}

}  // namespace meshwave
