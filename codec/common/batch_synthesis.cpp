#include "batch_synthesis.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <vector>

#include "huge_pages.h"
#include "parallel.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#elif defined(__wasm_simd128__)
#include <wasm_simd128.h>
#endif

namespace meshwave {
namespace {

constexpr uint32_t B = kSynthesisLanes;

// Vectors of the lanes (GCC and Clang vector extensions: element-wise IEEE
// operations, lowered to whatever SIMD the target has, or to scalar code).
typedef float VF __attribute__((vector_size(B * sizeof(float))));
typedef int32_t VI __attribute__((vector_size(B * sizeof(int32_t))));
typedef float VH __attribute__((vector_size(4 * sizeof(float))));
typedef double VD4 __attribute__((vector_size(4 * sizeof(double))));

// The lanes of vertex v: component d of lane l at p[(3 v + d) * B + l].
inline VF Load(const float* p) {
  VF v;
  std::memcpy(&v, p, sizeof(v));
  return v;
}
inline void Store(float* p, VF v) { std::memcpy(p, &v, sizeof(v)); }
inline VF Splat(float x) { return VF{} + x; }
// Square roots in place, four floats or two doubles at a time: one
// instruction where the target has SIMD (the same correctly rounded values).
#if defined(__SSE2__)
inline void Sqrt4(float* x) { _mm_storeu_ps(x, _mm_sqrt_ps(_mm_loadu_ps(x))); }
inline void Sqrt2(double* x) { _mm_storeu_pd(x, _mm_sqrt_pd(_mm_loadu_pd(x))); }
#elif defined(__wasm_simd128__)
inline void Sqrt4(float* x) { wasm_v128_store(x, wasm_f32x4_sqrt(wasm_v128_load(x))); }
inline void Sqrt2(double* x) { wasm_v128_store(x, wasm_f64x2_sqrt(wasm_v128_load(x))); }
#else
inline void Sqrt4(float* x) {
  for (int l = 0; l < 4; ++l) x[l] = std::sqrt(x[l]);
}
inline void Sqrt2(double* x) {
  for (int l = 0; l < 2; ++l) x[l] = std::sqrt(x[l]);
}
#endif
static_assert(B % 4 == 0, "lanes in whole 128-bit vectors");
inline VF Sqrt(VF x) {
  float a[B];
  std::memcpy(a, &x, sizeof(a));
  for (uint32_t l = 0; l < B; l += 4) Sqrt4(a + l);
  std::memcpy(&x, a, sizeof(a));
  return x;
}
inline VD4 Sqrt(VD4 x) {
  double a[4];
  std::memcpy(a, &x, sizeof(a));
  Sqrt2(a), Sqrt2(a + 2);
  std::memcpy(&x, a, sizeof(a));
  return x;
}
// Four lanes from memory, widened to double; four doubles narrowed to memory.
inline VD4 Widen(const float* p) {
  VH v;
  std::memcpy(&v, p, sizeof(v));
  return __builtin_convertvector(v, VD4);
}
inline void Narrow(VD4 v, float* p) {
  const VH h = __builtin_convertvector(v, VH);
  std::memcpy(p, &h, sizeof(h));
}
struct V3 {
  VF x, y, z;
};
inline V3 LoadVertex(const float* p, uint32_t v) {
  const float* q = p + size_t(v) * 3 * B;
  return {Load(q), Load(q + B), Load(q + 2 * B)};
}
inline void StoreVertex(float* p, uint32_t v, const V3& a) {
  float* q = p + size_t(v) * 3 * B;
  Store(q, a.x), Store(q + B, a.y), Store(q + 2 * B, a.z);
}

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_THREAD__)
// An AVX2 version of the synthesis where the CPU has it (no FMA: the same
// roundings), chosen at load time; the frames are inlined into it. Not under
// ThreadSanitizer: its instrumented resolver would run before the runtime is
// up and crash the program at load.
#define MESHWAVE_LANE_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define MESHWAVE_LANE_CLONES
#endif

// wavelet_detail::FanFrame of new vertex i in every lane: f = (n, t, b).
// `offsets` and `turns` are scratch (the fan's offsets from its centroid, the
// cos and sin of its turns).
__attribute__((always_inline)) inline void FanFrames(const Stencils& s, uint32_t i, const float* p, V3 f[3],
                                                     std::vector<float>* offsets, std::vector<double>* turns) {
  const uint32_t b = s.fan_begin[i], e = s.fan_begin[i + 1], count = e - b;
  offsets->resize(size_t(count) * 3 * B);  // as the lanes of vertices 0 .. count - 1
  float* o = offsets->data();
  V3 c{};
  for (uint32_t k = b; k < e; ++k) {
    const V3 x = LoadVertex(p, s.fan[k]);
    c.x += x.x, c.y += x.y, c.z += x.z;
  }
  const float inv = 1.f / float(count);
  c.x *= inv, c.y *= inv, c.z *= inv;
  for (uint32_t k = 0; k < count; ++k) {
    const V3 x = LoadVertex(p, s.fan[b + k]);
    StoreVertex(o, k, {x.x - c.x, x.y - c.y, x.z - c.z});
  }
  // Normal of the fan polygon.
  V3 n{};
  for (uint32_t k = 0; k < count; ++k) {
    const V3 a = LoadVertex(o, k);
    const V3 q = LoadVertex(o, k + 1 < count ? k + 1 : 0);
    n.x += a.y * q.z - a.z * q.y;
    n.y += a.z * q.x - a.x * q.z;
    n.z += a.x * q.y - a.y * q.x;
  }
  // OrthonormalFrame towards r_0; `ok` clears the lanes of its special cases.
  const V3 edge = LoadVertex(o, 0);
  const VF nl = Sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
  const VF el = Sqrt(edge.x * edge.x + edge.y * edge.y + edge.z * edge.z);
  n.x /= nl, n.y /= nl, n.z /= nl;
  const VF en = edge.x * n.x + edge.y * n.y + edge.z * n.z;
  V3 t{edge.x - en * n.x, edge.y - en * n.y, edge.z - en * n.z};
  const VF tl = Sqrt(t.x * t.x + t.y * t.y + t.z * t.z);
  t.x /= tl, t.y /= tl, t.z /= tl;
  const VF max = Splat(FLT_MAX);
  VI ok = (nl > 1e-30f) & (el > 1e-30f) & (nl <= max) & (el <= max) & (tl > Splat(1e-6f) * el);
  V3 u{n.y * t.z - n.z * t.y, n.z * t.x - n.x * t.z, n.x * t.y - n.y * t.x};
  // The tangent from every fan vertex, turned back by its place in the fan.
  // In two loops (fewer live registers): the in-plane offsets in float, then
  // their turned sum in double. The turns come first: a call in the loop would
  // spill every vector register.
  turns->resize(size_t(count) * 2);
  for (uint32_t k = 0; k < count; ++k) wavelet_detail::FanTurn(k, count, &(*turns)[2 * k], &(*turns)[2 * k + 1]);
  for (uint32_t k = 0; k < count; ++k) {
    V3 y = LoadVertex(o, k);
    const VF du = y.x * t.x + y.y * t.y + y.z * t.z;
    const VF dw = y.x * u.x + y.y * u.y + y.z * u.z;
    y.x = du, y.y = dw;
    StoreVertex(o, k, y);
  }
  // Their turned sum in double, four lanes at a time (a vector of four doubles
  // is one AVX register).
  float tu[6][B], turned[3][B];
  Store(tu[0], t.x), Store(tu[1], t.y), Store(tu[2], t.z), Store(tu[3], u.x), Store(tu[4], u.y), Store(tu[5], u.z);
  int32_t turned_ok[B];
  for (uint32_t h = 0; h < B; h += 4) {
    VD4 zx{}, zy{};
    for (uint32_t k = 0; k < count; ++k) {
      const double cs = (*turns)[2 * k], sn = (*turns)[2 * k + 1];
      const VD4 du = Widen(o + size_t(k) * 3 * B + h), dw = Widen(o + (size_t(k) * 3 + 1) * B + h);
      zx += du * cs + dw * sn;
      zy += dw * cs - du * sn;
    }
    const VD4 zl = Sqrt(zx * zx + zy * zy);
    for (uint32_t d = 0; d < 3; ++d) Narrow((zx * Widen(tu[d] + h) + zy * Widen(tu[3 + d] + h)) / zl, turned[d] + h);
    const auto positive = zl > 0;
    for (uint32_t j = 0; j < 4; ++j) turned_ok[h + j] = int32_t(positive[j]);
  }
  VI ok_turn;
  std::memcpy(&ok_turn, turned_ok, sizeof(ok_turn));
  ok &= ok_turn;
  t = {Load(turned[0]), Load(turned[1]), Load(turned[2])};
  f[0] = n, f[1] = t;
  f[2] = {n.y * t.z - n.z * t.y, n.z * t.x - n.x * t.z, n.x * t.y - n.y * t.x};
  // A special case in any step: that lane's frame from the one-row code.
  for (uint32_t l = 0; l < B; ++l) {
    if (ok[l]) continue;
    float one[9];
    wavelet_detail::FanFrame(s, i, p + l, one, B);
    for (int k = 0; k < 3; ++k) f[k].x[l] = one[3 * k], f[k].y[l] = one[3 * k + 1], f[k].z[l] = one[3 * k + 2];
  }
}

MESHWAVE_LANE_CLONES void SynthesizeLanes(const SpatialTransform& t, float* p, uint32_t top,
                                          std::vector<float>* offsets, std::vector<double>* turns) {
  const Hierarchy& h = *t.hierarchy;
  const Stencils& s = t.stencils;
  const uint32_t base = h.base_count();
  for (uint32_t level = 1; level <= top; ++level) {
    const uint32_t first = h.level_vertices[level - 1], last = h.level_vertices[level];
    if (t.local_frames) {
      for (uint32_t v = first; v < last; ++v) {
        V3 f[3];
        if (v - base >= s.fan_first) {
          FanFrames(s, v - base, p, f, offsets, turns);
        } else {
          const VF one = Splat(1.f), zero{};
          f[0] = {one, zero, zero}, f[1] = {zero, one, zero}, f[2] = {zero, zero, one};
        }
        const V3 c = LoadVertex(p, v);
        StoreVertex(p, v, {c.x * f[0].x + c.y * f[1].x + c.z * f[2].x, c.x * f[0].y + c.y * f[1].y + c.z * f[2].y,
                           c.x * f[0].z + c.y * f[1].z + c.z * f[2].z});
      }
    }
    for (uint32_t v = first; v < last; ++v) {
      const V3 x = LoadVertex(p, v);
      for (uint32_t k = s.begin[v - base]; k < s.begin[v - base + 1]; ++k) {
        V3 y = LoadVertex(p, s.index[k]);
        const float u = s.update[k];
        y.x -= u * x.x, y.y -= u * x.y, y.z -= u * x.z;
        StoreVertex(p, s.index[k], y);
      }
    }
    for (uint32_t v = first; v < last; ++v) {
      V3 pred{};
      for (uint32_t k = s.begin[v - base]; k < s.begin[v - base + 1]; ++k) {
        const V3 y = LoadVertex(p, s.index[k]);
        const float w = s.weight[k];
        pred.x += w * y.x, pred.y += w * y.y, pred.z += w * y.z;
      }
      V3 x = LoadVertex(p, v);
      x.x += pred.x, x.y += pred.y, x.z += pred.z;
      StoreVertex(p, v, x);
    }
  }
}

}  // namespace

void InverseSpatialRows(const SpatialTransform& t, float* rows, size_t width, const uint32_t* row_ids, size_t count,
                        uint32_t max_level, int threads) {
  if (t.stencils.update.empty()) {
    ParallelFor(count, threads, [&](size_t r) { InverseSpatial(t, rows + size_t(row_ids[r]) * width, max_level); });
    return;
  }
  const Hierarchy& h = *t.hierarchy;
  const uint32_t top = std::min(max_level, h.levels);
  if (top == 0 || count == 0) return;
  const size_t cols = std::min(width, size_t(h.level_vertices[top]) * 3);
  // Batches of B rows, each on one worker with its own lanes.
  ParallelFor((count + B - 1) / B, threads, [&](size_t batch) {
    thread_local std::vector<float> lanes;
    thread_local std::vector<float> offsets;
    thread_local std::vector<double> turns;
    if (lanes.capacity() < cols * B) {  // on huge pages before the first touch (48 MB at 500,000 vertices)
      std::vector<float>().swap(lanes);
      lanes.reserve(cols * B);
      AdviseHugePages(lanes.data(), cols * B * sizeof(float));
    }
    lanes.resize(cols * B);
    const size_t r0 = batch * B;
    // A last batch of fewer rows repeats its last row in the spare lanes.
    float* src[B];
    const size_t used = std::min<size_t>(B, count - r0);
    for (uint32_t l = 0; l < B; ++l) src[l] = rows + size_t(row_ids[r0 + std::min<size_t>(l, used - 1)]) * width;
    float* q = lanes.data();
    for (size_t c = 0; c < cols; ++c)
      for (uint32_t l = 0; l < B; ++l) q[c * B + l] = src[l][c];
    SynthesizeLanes(t, q, top, &offsets, &turns);
    for (size_t c = 0; c < cols; ++c)
      for (uint32_t l = 0; l < used; ++l) src[l][c] = q[c * B + l];
  });
}

}  // namespace meshwave
