#include "forward_transform.h"

#include <algorithm>
#include <cstring>
#include <random>

namespace meshwave {

void ForwardTemporal(float* rows, uint32_t n, size_t width, TemporalFilter filter, uint32_t levels) {
  const TemporalBands bands = MakeTemporalBands(n, levels);
  const LiftingScheme& s = TemporalScheme(filter);
  std::vector<float> tmp;
  for (size_t c0 = 0; c0 < width; c0 += wavelet_detail::kTemporalBlock) {
    const size_t w = std::min(wavelet_detail::kTemporalBlock, width - c0);
    float* block = rows + c0;
    uint32_t len = n;
    for (uint32_t k = 0; k < bands.levels; ++k) {
      for (const LiftingStep& step : s.steps) wavelet_detail::LiftRows(block, len, width, w, step, 1.f);
      const uint32_t lows = (len + 1) / 2;
      tmp.resize(size_t(len) * w);
      for (uint32_t i = 0; i < len; ++i) {
        const float scale = (i % 2 == 0) ? s.even_scale : s.odd_scale;
        const uint32_t dst = (i % 2 == 0) ? i / 2 : lows + i / 2;
        for (size_t c = 0; c < w; ++c) tmp[size_t(dst) * w + c] = block[size_t(i) * width + c] * scale;
      }
      for (uint32_t i = 0; i < len; ++i) std::memcpy(block + size_t(i) * width, tmp.data() + size_t(i) * w, w * sizeof(float));
      len = lows;
    }
  }
}

void ForwardGopTemporal(float* rows, uint32_t n, size_t width, TemporalFilter filter, uint32_t levels, uint32_t period) {
  if (!HasRepeatBand(n, period)) return ForwardTemporal(rows, n, width, filter, levels);
  for (uint32_t t = n; t-- > period;) {
    float* x = rows + size_t(t) * width;
    const float* key = rows + size_t(t % period) * width;
    for (size_t c = 0; c < width; ++c) x[c] -= key[c];
  }
  ForwardTemporal(rows, period, width, filter, levels);
}

namespace {

// The inverse of InverseSpatialWithUpdate, finest level first: details from
// the prediction, the coarser level updated, then the details turned into the
// frames of the updated coarser level.
void ForwardSpatialWithUpdate(const SpatialTransform& t, float* p) {
  const Hierarchy& h = *t.hierarchy;
  const Stencils& s = t.stencils;
  const uint32_t base = h.base_count();
  for (uint32_t level = h.levels; level >= 1; --level) {
    for (uint32_t v = h.level_vertices[level - 1]; v < h.level_vertices[level]; ++v) {
      float* x = p + size_t(v) * 3;
      float pred[3];
      wavelet_detail::Predict(s, v - base, p, pred);
      for (int k = 0; k < 3; ++k) x[k] -= pred[k];
    }
    for (uint32_t v = h.level_vertices[level]; v-- > h.level_vertices[level - 1];) {
      const float* x = p + size_t(v) * 3;
      for (uint32_t k = s.begin[v - base + 1]; k-- > s.begin[v - base];) {
        float* y = p + size_t(s.index[k]) * 3;
        for (int d = 0; d < 3; ++d) y[d] += s.update[k] * x[d];
      }
    }
    if (!t.local_frames) continue;
    for (uint32_t v = h.level_vertices[level - 1]; v < h.level_vertices[level]; ++v) {
      float* x = p + size_t(v) * 3;
      float f[9];
      wavelet_detail::DetailFrame(s, p, v - base, f);
      const float d[3] = {x[0], x[1], x[2]};
      for (int k = 0; k < 3; ++k) x[k] = d[0] * f[3 * k] + d[1] * f[3 * k + 1] + d[2] * f[3 * k + 2];
    }
  }
}

}  // namespace

void ForwardSpatial(const SpatialTransform& t, float* p) {
  if (!t.stencils.update.empty()) return ForwardSpatialWithUpdate(t, p);
  const Hierarchy& h = *t.hierarchy;
  const uint32_t base = h.base_count();
  std::vector<float> normals;
  // Prediction only (no update): coarser levels keep their values, so every
  // level is predicted from the original positions, as the decoder will.
  for (uint32_t level = h.levels; level >= 1; --level) {
    if (t.local_frames) wavelet_detail::VertexNormals(h.level_vertices[level - 1], h.level_triangles[level - 1], p, &normals);
    for (uint32_t v = h.level_vertices[level - 1]; v < h.level_vertices[level]; ++v) {
      float* x = p + size_t(v) * 3;
      const uint32_t i = v - base;
      float pred[3];
      wavelet_detail::Predict(t.stencils, i, p, pred);
      const float d[3] = {x[0] - pred[0], x[1] - pred[1], x[2] - pred[2]};
      if (t.local_frames) {
        const auto [a, b] = h.parent_edge[i];
        float f[9];
        wavelet_detail::LocalFrame(normals.data(), p, a, b, f);
        for (int k = 0; k < 3; ++k) x[k] = d[0] * f[3 * k] + d[1] * f[3 * k + 1] + d[2] * f[3 * k + 2];
      } else {
        for (int k = 0; k < 3; ++k) x[k] = d[k];
      }
    }
  }
}

std::vector<double> TemporalBandGains(uint32_t n, TemporalFilter filter, uint32_t levels, uint32_t period) {
  const TemporalBands bands = MakeGopBands(n, levels, period);
  std::vector<double> gains(bands.first.size(), 0.0);
  std::vector<float> signal(n);
  for (uint32_t r = 0; r < n; ++r) {
    std::fill(signal.begin(), signal.end(), 0.f);
    signal[r] = 1.f;
    InverseGopTemporal(signal.data(), n, 1, filter, levels, period, 0);
    double e = 0;
    for (float x : signal) e += double(x) * x;
    gains[bands.band_of_row[r]] += e / bands.count[bands.band_of_row[r]];
  }
  return gains;
}

std::vector<double> SpatialLevelGains(const Hierarchy& h, SpatialFilter filter) {
  return SpatialLevelGains(MakeSpatialTransform(h, filter, false));
}

std::vector<double> SpatialLevelGains(const SpatialTransform& local) {
  SpatialTransform t = local;
  t.local_frames = false;
  const Hierarchy& h = *t.hierarchy;
  std::vector<double> gains(h.levels + 1, 1.0);
  std::mt19937 rng(12345);
  std::vector<float> p(size_t(h.vertex_count()) * 3);
  for (uint32_t j = 0; j <= h.levels; ++j) {
    std::fill(p.begin(), p.end(), 0.f);
    const uint32_t first = j == 0 ? 0 : h.level_vertices[j - 1];
    double in = 0;
    for (size_t i = size_t(first) * 3; i < size_t(h.level_vertices[j]) * 3; ++i) {
      p[i] = (rng() & 1) ? 1.f : -1.f;
      in += 1;
    }
    InverseSpatial(t, p.data(), h.levels);
    double out = 0;
    for (float x : p) out += double(x) * x;
    gains[j] = in > 0 ? out / in : 1.0;
  }
  return gains;
}

}  // namespace meshwave
