#include "batch_synthesis.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <vector>

#include "huge_pages.h"
#include "parallel.h"

namespace meshwave {
namespace {

constexpr uint32_t B = kSynthesisLanes;

// Vectors of the lanes (GCC and Clang vector extensions: element-wise IEEE
// operations, lowered to whatever SIMD the target has, or to scalar code).
typedef float VF __attribute__((vector_size(B * sizeof(float))));
typedef int32_t VI __attribute__((vector_size(B * sizeof(int32_t))));

// The lanes of vertex v: component d of lane l at p[(3 v + d) * B + l].
inline VF Load(const float* p) {
  VF v;
  std::memcpy(&v, p, sizeof(v));
  return v;
}
inline void Store(float* p, VF v) { std::memcpy(p, &v, sizeof(v)); }
inline VF Splat(float x) { return VF{} + x; }
// Square roots element by element: with -fno-math-errno the compiler makes
// each one SIMD instruction (vsqrtps on 256 bits in the AVX2 clone,
// two 128-bit ones elsewhere), the same correctly rounded values, and the
// vector stays in registers (a store of halves read back whole would stall
// store-to-load forwarding).
inline VF Sqrt(VF x) {
  VF r;
  for (uint32_t l = 0; l < B; ++l) r[l] = std::sqrt(x[l]);
  return r;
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

// Vertices whose frames are computed together (FanFramesChunk).
constexpr uint32_t kChunk = 16;

// wavelet_detail::FanFrame of new vertices i0 .. i0 + m - 1 (m <= kChunk) in
// every lane: f[j] = (n, t, b) of vertex i0 + j. `turns` is scratch (the cos
// and sin of the turns of fans too large for FanTurns' table). In steps over
// the whole chunk, each a loop over independent vertices: one vertex's frame
// is a chain of square roots and divisions, each waiting on the one before,
// and a step's loop lets the next vertices' work overlap them. The fans hold
// coarser vertices only, so the frames read no position that the chunk's
// vertices change.
__attribute__((always_inline)) inline void FanFramesChunk(const Stencils& s, uint32_t i0, uint32_t m, const float* p,
                                                          V3 (*f)[3], std::vector<float>* turns) {
  const uint32_t fb = s.fan_begin[i0];
  turns->resize(size_t(s.fan_begin[i0 + m] - fb) * 2);
  // The turns first, from their table (a call in a loop of vector code would
  // spill every register); a fan past the table's sizes gets them in scratch.
  const float* turn_of[kChunk];
  for (uint32_t j = 0; j < m; ++j) {
    const uint32_t b = s.fan_begin[i0 + j], count = s.fan_begin[i0 + j + 1] - b;
    turn_of[j] = wavelet_detail::FanTurns(count);
    if (turn_of[j]) continue;
    float* turn = turns->data() + 2 * size_t(b - fb);
    for (uint32_t k = 0; k < count; ++k) wavelet_detail::FanTurn(k, count, &turn[2 * k], &turn[2 * k + 1]);
    turn_of[j] = turn;
  }
  // The normal of the fan polygon around its centroid, and the offsets
  // weighted by the cos (C) and sin (S) of their places.
  V3 n[kChunk], cs_sum[kChunk], sn_sum[kChunk];
  for (uint32_t j = 0; j < m; ++j) {
    const uint32_t b = s.fan_begin[i0 + j], e = s.fan_begin[i0 + j + 1], count = e - b;
    V3 c{};
    for (uint32_t k = b; k < e; ++k) {
      const V3 x = LoadVertex(p, s.fan[k]);
      c.x += x.x, c.y += x.y, c.z += x.z;
    }
    const float inv = 1.f / float(count);
    c.x *= inv, c.y *= inv, c.z *= inv;
    const V3 r0 = LoadVertex(p, s.fan[b]);
    const V3 a0{r0.x - c.x, r0.y - c.y, r0.z - c.z};
    V3 q{}, cs{}, sn{};
    V3 a = a0;
    const float* turn = turn_of[j];
    for (uint32_t k = 0; k < count; ++k) {
      V3 r = a0;
      if (k + 1 < count) {
        const V3 x = LoadVertex(p, s.fan[b + k + 1]);
        r = {x.x - c.x, x.y - c.y, x.z - c.z};
      }
      q.x += a.y * r.z - a.z * r.y;
      q.y += a.z * r.x - a.x * r.z;
      q.z += a.x * r.y - a.y * r.x;
      const float ck = turn[2 * k], sk = turn[2 * k + 1];
      cs.x += ck * a.x, cs.y += ck * a.y, cs.z += ck * a.z;
      sn.x += sk * a.x, sn.y += sk * a.y, sn.z += sk * a.z;
      a = r;
    }
    n[j] = q, cs_sum[j] = cs, sn_sum[j] = sn;
  }
  // The unit normal, then the tangent T = P(C) - n x S; `ok` clears the lanes
  // whose normal or tangent vanishes (or is not finite): the one-row code
  // gives those the frame towards r_0.
  const VF max = Splat(FLT_MAX);
  for (uint32_t j = 0; j < m; ++j) {
    V3 nj = n[j];
    const V3 cj = cs_sum[j], sj = sn_sum[j];
    const VF nl = Sqrt(nj.x * nj.x + nj.y * nj.y + nj.z * nj.z);
    nj.x /= nl, nj.y /= nl, nj.z /= nl;
    const VF cn = cj.x * nj.x + cj.y * nj.y + cj.z * nj.z;
    V3 tj{(cj.x - cn * nj.x) - (nj.y * sj.z - nj.z * sj.y), (cj.y - cn * nj.y) - (nj.z * sj.x - nj.x * sj.z),
          (cj.z - cn * nj.z) - (nj.x * sj.y - nj.y * sj.x)};
    const VF tl = Sqrt(tj.x * tj.x + tj.y * tj.y + tj.z * tj.z);
    tj.x /= tl, tj.y /= tl, tj.z /= tl;
    const VI ok = (nl >= Splat(wavelet_detail::kUnitNormalMin)) & (nl <= Splat(wavelet_detail::kUnitNormalMax)) & (tl > 0) &
                  (tl <= max);
    f[j][0] = nj, f[j][1] = tj;
    f[j][2] = {nj.y * tj.z - nj.z * tj.y, nj.z * tj.x - nj.x * tj.z, nj.x * tj.y - nj.y * tj.x};
    // A special case: that lane's frame from the one-row code.
    for (uint32_t l = 0; l < B; ++l) {
      if (ok[l]) continue;
      float one[9];
      wavelet_detail::FanFrame(s, i0 + j, p + l, one, B);
      for (int k = 0; k < 3; ++k)
        f[j][k].x[l] = one[3 * k], f[j][k].y[l] = one[3 * k + 1], f[j][k].z[l] = one[3 * k + 2];
    }
  }
}

// Vertex v's detail from the frame f to x, y, z.
__attribute__((always_inline)) inline void ToXyz(float* p, uint32_t v, const V3 f[3]) {
  const V3 c = LoadVertex(p, v);
  StoreVertex(p, v, {c.x * f[0].x + c.y * f[1].x + c.z * f[2].x, c.x * f[0].y + c.y * f[1].y + c.z * f[2].y,
                     c.x * f[0].z + c.y * f[1].z + c.z * f[2].z});
}

MESHWAVE_LANE_CLONES void SynthesizeLanes(const SpatialTransform& t, float* p, uint32_t top,
                                          std::vector<float>* turns) {
  const Hierarchy& h = *t.hierarchy;
  const Stencils& s = t.stencils;
  const uint32_t base = h.base_count();
  for (uint32_t level = 1; level <= top; ++level) {
    const uint32_t first = h.level_vertices[level - 1], last = h.level_vertices[level];
    if (t.local_frames) {
      // Details in x, y, z below the first vertex with a fan frame.
      const uint32_t fan_start = uint32_t(std::clamp<uint64_t>(uint64_t(base) + s.fan_first, first, last));
      const VF one = Splat(1.f), zero{};
      const V3 identity[3] = {{one, zero, zero}, {zero, one, zero}, {zero, zero, one}};
      for (uint32_t v = first; v < fan_start; ++v) ToXyz(p, v, identity);
      for (uint32_t v0 = fan_start; v0 < last; v0 += kChunk) {
        const uint32_t m = std::min(kChunk, last - v0);
        V3 f[kChunk][3];
        FanFramesChunk(s, v0 - base, m, p, f, turns);
        for (uint32_t j = 0; j < m; ++j) ToXyz(p, v0 + j, f[j]);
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

// The lanes of 8 rows and back, 8 columns at a time through an 8 x 8
// transpose in registers: r[c][l] = r[l][c] on return.
inline void Transpose8(VF r[8]) {
  VF t[8], u[8];
  for (int k = 0; k < 8; k += 2) {
    t[k] = __builtin_shufflevector(r[k], r[k + 1], 0, 8, 1, 9, 4, 12, 5, 13);
    t[k + 1] = __builtin_shufflevector(r[k], r[k + 1], 2, 10, 3, 11, 6, 14, 7, 15);
  }
  for (int k = 0; k < 8; k += 4) {
    u[k] = __builtin_shufflevector(t[k], t[k + 2], 0, 1, 8, 9, 4, 5, 12, 13);
    u[k + 1] = __builtin_shufflevector(t[k], t[k + 2], 2, 3, 10, 11, 6, 7, 14, 15);
    u[k + 2] = __builtin_shufflevector(t[k + 1], t[k + 3], 0, 1, 8, 9, 4, 5, 12, 13);
    u[k + 3] = __builtin_shufflevector(t[k + 1], t[k + 3], 2, 3, 10, 11, 6, 7, 14, 15);
  }
  for (int k = 0; k < 4; ++k) {
    r[k] = __builtin_shufflevector(u[k], u[k + 4], 0, 1, 2, 3, 8, 9, 10, 11);
    r[k + 4] = __builtin_shufflevector(u[k], u[k + 4], 4, 5, 6, 7, 12, 13, 14, 15);
  }
}

// Column c of row l to q[c * B + l], for c < cols.
MESHWAVE_LANE_CLONES void ToLanes(float* const src[B], size_t cols, float* q) {
  size_t c = 0;
  for (; c + B <= cols; c += B) {
    VF r[B];
    for (uint32_t l = 0; l < B; ++l) r[l] = Load(src[l] + c);
    Transpose8(r);
    for (uint32_t k = 0; k < B; ++k) Store(q + (c + k) * B, r[k]);
  }
  for (; c < cols; ++c)
    for (uint32_t l = 0; l < B; ++l) q[c * B + l] = src[l][c];
}

// The inverse of ToLanes for rows l < used.
MESHWAVE_LANE_CLONES void FromLanes(const float* q, size_t cols, uint32_t used, float* const dst[B]) {
  size_t c = 0;
  for (; c + B <= cols; c += B) {
    VF r[B];
    for (uint32_t k = 0; k < B; ++k) r[k] = Load(q + (c + k) * B);
    Transpose8(r);
    for (uint32_t l = 0; l < used; ++l) Store(dst[l] + c, r[l]);
  }
  for (; c < cols; ++c)
    for (uint32_t l = 0; l < used; ++l) dst[l][c] = q[c * B + l];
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
    thread_local std::vector<float> turns;
    if (lanes.capacity() < cols * B) {  // on huge pages before the first touch (48 MB at 500,000 vertices)
      std::vector<float>().swap(lanes);
      lanes.reserve(cols * B);
      AdviseHugePages(lanes.data(), cols * B * sizeof(float));
      PrefaultPages(lanes.data(), cols * B * sizeof(float));  // below 2 MiB, 4 KiB pages: their faults in one call
    }
    lanes.resize(cols * B);
    const size_t r0 = batch * B;
    // A last batch of fewer rows repeats its last row in the spare lanes.
    float* src[B];
    const size_t used = std::min<size_t>(B, count - r0);
    for (uint32_t l = 0; l < B; ++l) src[l] = rows + size_t(row_ids[r0 + std::min<size_t>(l, used - 1)]) * width;
    float* q = lanes.data();
    ToLanes(src, cols, q);
    SynthesizeLanes(t, q, top, &turns);
    FromLanes(q, cols, uint32_t(used), src);
  });
}

}  // namespace meshwave
