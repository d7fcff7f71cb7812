#include "wavelet.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>

namespace meshwave {

const LiftingScheme& TemporalScheme(TemporalFilter filter) {
  static const LiftingScheme haar{{{false, -1.f, 0.f}, {true, 0.f, 0.5f}}, 1.f, 1.f};
  static const LiftingScheme legall{{{false, -0.5f, -0.5f}, {true, 0.25f, 0.25f}}, 1.f, 1.f};
  // CDF 9/7 as in JPEG 2000's irreversible path (ISO/IEC 15444-1 Annex F).
  constexpr float kAlpha = -1.586134342f, kBeta = -0.052980118f, kGamma = 0.882911075f, kDelta = 0.443506852f;
  constexpr float kK = 1.230174105f;
  static const LiftingScheme cdf97{{{false, kAlpha, kAlpha}, {true, kBeta, kBeta}, {false, kGamma, kGamma}, {true, kDelta, kDelta}},
                                   1.f / kK, kK};
  switch (filter) {
    case TemporalFilter::kHaar: return haar;
    case TemporalFilter::kLeGall53: return legall;
    default: return cdf97;
  }
}

TemporalBands MakeTemporalBands(uint32_t frames, uint32_t levels) {
  TemporalBands b;
  std::vector<uint32_t> high_counts;
  uint32_t n = frames;
  while (b.levels < levels && n > 1) {
    high_counts.push_back(n / 2);
    n = (n + 1) / 2;
    ++b.levels;
  }
  b.first.push_back(0);
  b.count.push_back(n);
  b.depth.push_back(b.levels);
  uint32_t row = n;
  for (uint32_t k = b.levels; k-- > 0;) {
    b.first.push_back(row);
    b.count.push_back(high_counts[k]);
    b.depth.push_back(k + 1);
    row += high_counts[k];
  }
  b.band_of_row.resize(frames);
  for (uint32_t i = 0; i < b.first.size(); ++i)
    for (uint32_t r = 0; r < b.count[i]; ++r) b.band_of_row[b.first[i] + r] = i;
  return b;
}

// An AVX2 version of the temporal lifting where the CPU has it (no FMA: the
// same roundings), chosen at load time, as in batch_synthesis.cpp.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_THREAD__)
#define MESHWAVE_ROW_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define MESHWAVE_ROW_CLONES
#endif

namespace wavelet_detail {

MESHWAVE_ROW_CLONES void LiftRows(float* rows, uint32_t n, size_t stride, size_t width, const LiftingStep& step,
                                  float sign) {
  if (n < 2) return;
  auto reflect = [n](int64_t i) -> uint32_t {
    if (i < 0) return uint32_t(-i);
    if (i >= int64_t(n)) return uint32_t(2 * int64_t(n) - 2 - i);
    return uint32_t(i);
  };
  const float wl = sign * step.left, wr = sign * step.right;
  for (uint32_t i = step.update ? 0 : 1; i < n; i += 2) {
    float* x = rows + size_t(i) * stride;
    const float* l = rows + size_t(reflect(int64_t(i) - 1)) * stride;
    const float* r = rows + size_t(reflect(int64_t(i) + 1)) * stride;
    for (size_t k = 0; k < width; ++k) x[k] += wl * l[k] + wr * r[k];
  }
}

void VertexNormals(uint32_t vertex_count, const std::vector<Triangle>& triangles, const float* p, std::vector<float>* normals) {
  normals->assign(size_t(vertex_count) * 3, 0.f);
  float* n = normals->data();
  for (const Triangle& t : triangles) {
    const float* a = p + size_t(t[0]) * 3;
    const float* b = p + size_t(t[1]) * 3;
    const float* c = p + size_t(t[2]) * 3;
    const float u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const float v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const float cr[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    for (uint32_t k : t)
      for (int d = 0; d < 3; ++d) n[size_t(k) * 3 + d] += cr[d];
  }
}

void LocalFrame(const float* normals, const float* p, uint32_t a, uint32_t b, float f[9]) {
  float n[3], e[3];
  for (int d = 0; d < 3; ++d) {
    n[d] = normals[size_t(a) * 3 + d] + normals[size_t(b) * 3 + d];
    e[d] = p[size_t(b) * 3 + d] - p[size_t(a) * 3 + d];
  }
  OrthonormalFrame(n, e, f);
}

bool UnitNormal(const float n[3], float unit[3]) {
  const float nl = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (nl >= kUnitNormalMin && nl <= kUnitNormalMax) {
    for (int d = 0; d < 3; ++d) unit[d] = n[d] / nl;
    return true;
  }
  if (!std::isfinite(n[0]) || !std::isfinite(n[1]) || !std::isfinite(n[2])) return false;
  const float m = std::max({std::fabs(n[0]), std::fabs(n[1]), std::fabs(n[2])});
  if (m == 0) return false;
  const int e = std::ilogb(m);
  const float s[3] = {std::ldexp(n[0], -e), std::ldexp(n[1], -e), std::ldexp(n[2], -e)};
  const float sl = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
  for (int d = 0; d < 3; ++d) unit[d] = s[d] / sl;
  return true;
}

void OrthonormalFrame(const float normal[3], const float e[3], float f[9]) {
  float n[3];
  const float el = std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
  if (!UnitNormal(normal, n) || !(el > 1e-30f) || !std::isfinite(el)) {
    const float identity[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    std::memcpy(f, identity, sizeof(identity));
    return;
  }
  const float en = e[0] * n[0] + e[1] * n[1] + e[2] * n[2];
  float t[3] = {e[0] - en * n[0], e[1] - en * n[1], e[2] - en * n[2]};
  float tl = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
  if (!(tl > 1e-6f * el)) {  // edge along the normal: any tangent
    const int axis = std::fabs(n[0]) < std::fabs(n[1]) ? (std::fabs(n[0]) < std::fabs(n[2]) ? 0 : 2)
                                                       : (std::fabs(n[1]) < std::fabs(n[2]) ? 1 : 2);
    float ax[3] = {0, 0, 0};
    ax[axis] = 1;
    t[0] = n[1] * ax[2] - n[2] * ax[1], t[1] = n[2] * ax[0] - n[0] * ax[2], t[2] = n[0] * ax[1] - n[1] * ax[0];
    tl = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
  }
  for (float& x : t) x /= tl;
  const float u[3] = {n[1] * t[2] - n[2] * t[1], n[2] * t[0] - n[0] * t[2], n[0] * t[1] - n[1] * t[0]};
  for (int d = 0; d < 3; ++d) f[d] = n[d], f[3 + d] = t[d], f[6 + d] = u[d];
}

namespace {

// cos and sin of 2 pi k / n, from a table for the fan sizes a vertex hierarchy
// has (the values std::cos and std::sin give in binary64, rounded to binary32,
// computed once).
constexpr uint32_t kFanTable = 64;
struct FanTurnTable {
  float turn[kFanTable][2 * kFanTable];  // of n: cos, sin of each k, interleaved
  FanTurnTable() {
    for (uint32_t n = 1; n < kFanTable; ++n)
      for (uint32_t k = 0; k < n; ++k) {
        const double a = 6.283185307179586 * double(k) / double(n);
        turn[n][2 * k] = float(std::cos(a)), turn[n][2 * k + 1] = float(std::sin(a));
      }
  }
};

}  // namespace

const float* FanTurns(uint32_t n) {
  static const FanTurnTable table;
  return n > 0 && n < kFanTable ? table.turn[n] : nullptr;
}

void FanTurn(uint32_t k, uint32_t n, float* c, float* s) {
  if (const float* t = FanTurns(n)) {
    *c = t[2 * k], *s = t[2 * k + 1];
    return;
  }
  const double a = 6.283185307179586 * double(k) / double(n);
  *c = float(std::cos(a)), *s = float(std::sin(a));
}

void FanFrame(const Stencils& s, uint32_t i, const float* p, float frame[9], size_t stride) {
  const uint32_t b = s.fan_begin[i], e = s.fan_begin[i + 1], k_count = e - b;
  auto at = [&](uint32_t k, int d) { return p[(size_t(s.fan[k]) * 3 + size_t(d)) * stride]; };
  float c[3] = {0, 0, 0};
  for (uint32_t k = b; k < e; ++k)
    for (int d = 0; d < 3; ++d) c[d] += at(k, d);
  const float inv = 1.f / float(k_count);
  for (float& x : c) x *= inv;
  // The normal of the fan polygon, and the fan's offsets weighted by the cos
  // and sin of their places (2 pi k / K): C = sum cos * (r_k - c), S = sum
  // sin * (r_k - c).
  float n[3] = {0, 0, 0}, cs_sum[3] = {0, 0, 0}, sn_sum[3] = {0, 0, 0};
  for (uint32_t k = b; k < e; ++k) {
    const uint32_t l = k + 1 < e ? k + 1 : b;
    const float a[3] = {at(k, 0) - c[0], at(k, 1) - c[1], at(k, 2) - c[2]};
    const float q[3] = {at(l, 0) - c[0], at(l, 1) - c[1], at(l, 2) - c[2]};
    n[0] += a[1] * q[2] - a[2] * q[1], n[1] += a[2] * q[0] - a[0] * q[2], n[2] += a[0] * q[1] - a[1] * q[0];
    float cs, sn;
    FanTurn(k - b, k_count, &cs, &sn);
    for (int d = 0; d < 3; ++d) cs_sum[d] += cs * a[d], sn_sum[d] += sn * a[d];
  }
  // Tangent from every fan vertex: r_k's offset in the plane of n turned back
  // by its place, summed, T = P(C) - n x S (P: the part orthogonal to n).
  // Measured against the direction to r_0 alone (horse at 2 / 4 bpvf, KG %):
  // 0.267 / 0.089 against 0.280 / 0.095 (unit directions instead of offsets:
  // 0.272 / 0.091).
  float nn[3];
  if (UnitNormal(n, nn)) {
    const float cn = cs_sum[0] * nn[0] + cs_sum[1] * nn[1] + cs_sum[2] * nn[2];
    float t[3] = {(cs_sum[0] - cn * nn[0]) - (nn[1] * sn_sum[2] - nn[2] * sn_sum[1]),
                  (cs_sum[1] - cn * nn[1]) - (nn[2] * sn_sum[0] - nn[0] * sn_sum[2]),
                  (cs_sum[2] - cn * nn[2]) - (nn[0] * sn_sum[1] - nn[1] * sn_sum[0])};
    const float tl = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
    if (tl > 0 && tl <= FLT_MAX) {
      for (float& x : t) x /= tl;
      for (int d = 0; d < 3; ++d) frame[d] = nn[d], frame[3 + d] = t[d];
      frame[6] = nn[1] * t[2] - nn[2] * t[1], frame[7] = nn[2] * t[0] - nn[0] * t[2], frame[8] = nn[0] * t[1] - nn[1] * t[0];
      return;
    }
  }
  // No normal, or the turned offsets cancel: the frame towards r_0.
  const float edge[3] = {at(b, 0) - c[0], at(b, 1) - c[1], at(b, 2) - c[2]};
  OrthonormalFrame(n, edge, frame);
}

}  // namespace wavelet_detail

void InverseTemporal(float* rows, uint32_t n, size_t width, TemporalFilter filter, uint32_t levels, uint32_t stop_level) {
  InverseTemporalColumns(rows, n, width, 0, width, filter, levels, stop_level);
}

MESHWAVE_ROW_CLONES void InverseTemporalColumns(float* rows, uint32_t n, size_t width, size_t c_begin, size_t c_end,
                                                TemporalFilter filter, uint32_t levels, uint32_t stop_level) {
  const TemporalBands bands = MakeTemporalBands(n, levels);
  const LiftingScheme& s = TemporalScheme(filter);
  thread_local std::vector<float> tmp;
  // Level k works on the first lengths[k] rows.
  std::vector<uint32_t> lengths{n};
  for (uint32_t k = 0; k < bands.levels; ++k) lengths.push_back((lengths.back() + 1) / 2);
  for (size_t c0 = c_begin; c0 < c_end; c0 += wavelet_detail::kTemporalBlock) {
    const size_t w = std::min(wavelet_detail::kTemporalBlock, c_end - c0);
    float* block = rows + c0;
    for (uint32_t k = bands.levels; k-- > stop_level;) {
      const uint32_t len = lengths[k], lows = lengths[k + 1];
      // Interleave: rows [0, lows) are even, [lows, len) odd.
      tmp.resize(size_t(len) * w);
      for (uint32_t i = 0; i < len; ++i) std::memcpy(tmp.data() + size_t(i) * w, block + size_t(i) * width, w * sizeof(float));
      // The interleave and the lifting steps (last step first) in one sweep
      // down the rows: at time T row T is interleaved and the j-th step
      // undone (j from 0) lifts row T - 1 - j, which reads its neighbours as
      // the steps before left them and before the steps after change them.
      // The same operations on the same values as one pass per step
      // (LiftRows), with a few rows live instead of the whole block.
      const uint32_t steps = uint32_t(s.steps.size());
      for (uint32_t time = 0; time < len + steps; ++time) {
        if (time < len) {
          const uint32_t i = time, src = (i % 2 == 0) ? i / 2 : lows + i / 2;
          const float scale = 1.f / ((i % 2 == 0) ? s.even_scale : s.odd_scale);
          float* dst = block + size_t(i) * width;
          const float* from = tmp.data() + size_t(src) * w;
          if (scale != 1.f)
            for (size_t c = 0; c < w; ++c) dst[c] = from[c] * scale;
          else
            std::memcpy(dst, from, w * sizeof(float));
        }
        if (len < 2) continue;
        for (uint32_t j = 0; j < steps && j < time; ++j) {
          const uint32_t i = time - 1 - j;
          const LiftingStep& st = s.steps[steps - 1 - j];
          if (i >= len || (i % 2 == 0) != st.update) continue;
          const uint32_t l = i == 0 ? 1 : i - 1, r = i + 1 < len ? i + 1 : 2 * len - 2 - (i + 1);
          float* x = block + size_t(i) * width;
          const float* xl = block + size_t(l) * width;
          const float* xr = block + size_t(r) * width;
          const float wl = -1.f * st.left, wr = -1.f * st.right;
          for (size_t c = 0; c < w; ++c) x[c] += wl * xl[c] + wr * xr[c];
        }
      }
    }
  }
}

SpatialTransform MakeSpatialTransform(const Hierarchy& h, SpatialFilter filter, bool local_frames) {
  SpatialTransform t;
  t.hierarchy = &h;
  t.stencils = BuildStencils(h, filter);
  t.local_frames = local_frames;
  return t;
}

namespace {

// With an update step (a vertex hierarchy): per level, details to x, y, z
// (fan frames on the updated coarser level), the update undone, then the
// prediction added.
void InverseSpatialWithUpdate(const SpatialTransform& t, float* p, uint32_t max_level) {
  const Hierarchy& h = *t.hierarchy;
  const Stencils& s = t.stencils;
  const uint32_t base = h.base_count();
  for (uint32_t level = 1; level <= std::min(max_level, h.levels); ++level) {
    for (uint32_t v = h.level_vertices[level - 1]; v < h.level_vertices[level]; ++v) {
      float* x = p + size_t(v) * 3;
      if (t.local_frames) {
        float f[9];
        wavelet_detail::DetailFrame(s, p, v - base, f);
        const float c[3] = {x[0], x[1], x[2]};
        for (int k = 0; k < 3; ++k) x[k] = c[0] * f[k] + c[1] * f[3 + k] + c[2] * f[6 + k];
      }
    }
    for (uint32_t v = h.level_vertices[level - 1]; v < h.level_vertices[level]; ++v) {
      const float* x = p + size_t(v) * 3;
      for (uint32_t k = s.begin[v - base]; k < s.begin[v - base + 1]; ++k) {
        float* y = p + size_t(s.index[k]) * 3;
        for (int d = 0; d < 3; ++d) y[d] -= s.update[k] * x[d];
      }
    }
    for (uint32_t v = h.level_vertices[level - 1]; v < h.level_vertices[level]; ++v) {
      float* x = p + size_t(v) * 3;
      float pred[3];
      wavelet_detail::Predict(s, v - base, p, pred);
      for (int k = 0; k < 3; ++k) x[k] += pred[k];
    }
  }
}

}  // namespace

void InverseSpatial(const SpatialTransform& t, float* p, uint32_t max_level) {
  if (!t.stencils.update.empty()) return InverseSpatialWithUpdate(t, p, max_level);
  const Hierarchy& h = *t.hierarchy;
  const uint32_t base = h.base_count();
  std::vector<float> normals;
  for (uint32_t level = 1; level <= std::min(max_level, h.levels); ++level) {
    if (t.local_frames) wavelet_detail::VertexNormals(h.level_vertices[level - 1], h.level_triangles[level - 1], p, &normals);
    for (uint32_t v = h.level_vertices[level - 1]; v < h.level_vertices[level]; ++v) {
      float* x = p + size_t(v) * 3;
      float d[3] = {x[0], x[1], x[2]};
      if (t.local_frames) {
        const auto [a, b] = h.parent_edge[v - base];
        float f[9];
        wavelet_detail::LocalFrame(normals.data(), p, a, b, f);
        for (int k = 0; k < 3; ++k) d[k] = x[0] * f[k] + x[1] * f[3 + k] + x[2] * f[6 + k];
      }
      float pred[3];
      wavelet_detail::Predict(t.stencils, v - base, p, pred);
      for (int k = 0; k < 3; ++k) x[k] = d[k] + pred[k];
    }
  }
}

}  // namespace meshwave
