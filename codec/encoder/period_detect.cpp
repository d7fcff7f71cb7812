#include "period_detect.h"

#include <algorithm>
#include <vector>

namespace meshwave {
namespace {

// Mean squared distances over the sampled vertices: between consecutive
// frames (motion) and, for period p, between frame t and key frame t mod p.
struct FrameDistances {
  const float* positions;
  uint32_t n, vertex_count, stride;

  double Distance2(uint32_t a, uint32_t b) const {
    const float* x = positions + size_t(a) * vertex_count * 3;
    const float* y = positions + size_t(b) * vertex_count * 3;
    double d = 0;
    for (uint32_t v = 0; v < vertex_count; v += stride)
      for (int k = 0; k < 3; ++k) {
        const double e = double(x[size_t(v) * 3 + size_t(k)]) - y[size_t(v) * 3 + size_t(k)];
        d += e * e;
      }
    return d;
  }
  double Motion() const {
    double m = 0;
    for (uint32_t t = 1; t < n; ++t) m += Distance2(t, t - 1);
    return m / double(n - 1);
  }
  // Whether the mean residual at period p is at most `limit`; stops as soon
  // as the sum passes it (a non-repeating sequence costs a frame or two per p).
  bool ResidualAtMost(uint32_t p, double limit) const {
    const double total = limit * double(n - p);
    double r = 0;
    for (uint32_t t = p; t < n && r <= total; ++t) r += Distance2(t, t % p);
    return r <= total;
  }
};

FrameDistances Distances(const float* positions, uint32_t n, uint32_t vertex_count) {
  return {positions, n, vertex_count, std::max<uint32_t>(1, vertex_count / kPeriodSampleVertices)};
}

}  // namespace

uint32_t DetectPeriod(const float* positions, uint32_t n, uint32_t vertex_count) {
  if (n < 2 || vertex_count == 0) return 0;
  const FrameDistances d = Distances(positions, n, vertex_count);
  const double motion = d.Motion();
  // A period leaves at least one whole repeat of the cycle.
  for (uint32_t p = 1; 2 * p <= n; ++p)
    if (d.ResidualAtMost(p, kPeriodTolerance * motion)) return p;
  return 0;
}

bool RepeatsWithPeriod(const float* positions, uint32_t n, uint32_t vertex_count, uint32_t period) {
  if (n <= period || vertex_count == 0) return true;  // no repeat band
  const FrameDistances d = Distances(positions, n, vertex_count);
  return d.ResidualAtMost(period, kPeriodTolerance * d.Motion());
}

uint32_t ChoosePeriod(const EncoderSettings& s, FrameSource& source) {
  if (s.period >= 0) return uint32_t(s.period);
  const size_t frames = source.frame_count();
  const uint32_t nv = source.shape().vertex_count;
  std::vector<float> gop(size_t(std::min<size_t>(frames, s.gop)) * nv * 3);
  uint32_t period = 0;
  // The first GOP proposes the period; every later GOP must repeat with it too
  // (read only for a period, one GOP at a time).
  for (size_t first = 0; first < frames; first += s.gop) {
    const uint32_t n = uint32_t(std::min<size_t>(frames - first, s.gop));
    if (!source.Read(first, n, gop.data()).ok()) return 0;
    if (first == 0) period = DetectPeriod(gop.data(), n, nv);
    else if (!RepeatsWithPeriod(gop.data(), n, nv, period)) return 0;
    if (period == 0) return 0;
  }
  return period;
}

}  // namespace meshwave
