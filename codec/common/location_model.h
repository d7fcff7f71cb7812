// Shared model of the ORIG location stream (see encoder/location_coder.h).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "meshwave/animation.h"

#include "range_coder.h"
#include "wavelet.h"

namespace meshwave {

struct LocationModels {
  BitModel index_unary[34];
  BitModel located;
  BitModel same_face;
  BitModel face_unary[34];
  BitModel coord_unary[2][2][34];  // [same face][u or v]
};

struct UnweldModels {
  BitModel map_unary[34];
  BitModel first_unary[34];    // first corner's prepared vertex, delta from the last triangle's
  BitModel ring_unary[2][34];  // second and third corners: place in the first's sorted neighbours
  BitModel escape_unary[34];   // a corner that is no neighbour: delta from the first corner
  BitModel rank_unary[34];     // which input copy of a prepared vertex
};

// What the unweld table's triangles are coded against: the prepared mesh's
// sorted neighbour lists, and each prepared vertex's input copies (ascending).
struct UnweldContext {
  std::vector<uint32_t> nb_begin, nb;
  std::vector<uint32_t> copy_begin, copies;
};
inline UnweldContext MakeUnweldContext(uint32_t prepared_count, const std::vector<Triangle>& prepared_triangles,
                                       const std::vector<uint32_t>& input_to_vertex) {
  UnweldContext c;
  // Each vertex's neighbours: bucketed by vertex, then each short list sorted and made unique.
  auto each_edge = [&](auto&& f) {
    for (const Triangle& t : prepared_triangles)
      for (int k = 0; k < 3; ++k) {
        const uint32_t a = t[size_t(k)], b = t[size_t((k + 1) % 3)];
        if (a == b || a >= prepared_count || b >= prepared_count) continue;
        f(a, b), f(b, a);
      }
  };
  std::vector<uint32_t> start(size_t(prepared_count) + 1, 0);
  each_edge([&](uint32_t a, uint32_t) { ++start[a + 1]; });
  for (uint32_t p = 0; p < prepared_count; ++p) start[p + 1] += start[p];
  std::vector<uint32_t> all(start[prepared_count]), fill_nb(start.begin(), start.end() - 1);
  each_edge([&](uint32_t a, uint32_t b) { all[fill_nb[a]++] = b; });
  c.nb_begin.assign(size_t(prepared_count) + 1, 0);
  c.nb.reserve(all.size());
  for (uint32_t p = 0; p < prepared_count; ++p) {
    const auto first = all.begin() + std::ptrdiff_t(start[p]), last = all.begin() + std::ptrdiff_t(start[p + 1]);
    std::sort(first, last);
    c.nb.insert(c.nb.end(), first, std::unique(first, last));
    c.nb_begin[p + 1] = uint32_t(c.nb.size());
  }
  c.copy_begin.assign(size_t(prepared_count) + 1, 0);
  for (uint32_t p : input_to_vertex)
    if (p < prepared_count) ++c.copy_begin[p + 1];
  for (uint32_t p = 0; p < prepared_count; ++p) c.copy_begin[p + 1] += c.copy_begin[p];
  c.copies.resize(c.copy_begin[prepared_count]);
  std::vector<uint32_t> fill(c.copy_begin.begin(), c.copy_begin.end() - 1);
  for (uint32_t u = 0; u < input_to_vertex.size(); ++u)
    if (input_to_vertex[u] < prepared_count) c.copies[fill[input_to_vertex[u]]++] = u;
  return c;
}

// The reference of stream vertex k: its latest neighbour before it in stream
// order (the triangles are in stream numbering), else k - 1; UINT32_MAX for k = 0.
inline std::vector<uint32_t> LocationReferences(uint32_t vertex_count, const std::vector<Triangle>& triangles) {
  std::vector<uint32_t> ref(vertex_count, UINT32_MAX);
  for (const Triangle& t : triangles)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        const uint32_t x = t[size_t(a)], y = t[size_t(b)];
        if (y < x && (ref[x] == UINT32_MAX || y > ref[x])) ref[x] = y;
      }
  for (uint32_t k = 1; k < vertex_count; ++k)
    if (ref[k] == UINT32_MAX) ref[k] = k - 1;
  return ref;
}

// The face of level `level` holding a point of base face `face` at (u, v) / 2^bits,
// and the point's barycentric coordinates in it.
inline uint32_t Locate(uint32_t face, uint32_t u, uint32_t v, uint32_t bits, uint32_t level, double b[3]) {
  const double one = std::ldexp(1.0, int(bits));
  b[1] = u / one, b[2] = v / one, b[0] = 1 - b[1] - b[2];
  for (uint32_t j = 0; j < level; ++j) {
    uint32_t child;
    double n[3];
    if (b[0] >= 0.5) child = 0, n[0] = 2 * b[0] - 1, n[1] = 2 * b[1], n[2] = 2 * b[2];
    else if (b[1] >= 0.5) child = 1, n[0] = 2 * b[0], n[1] = 2 * b[1] - 1, n[2] = 2 * b[2];
    else if (b[2] >= 0.5) child = 2, n[0] = 2 * b[0], n[1] = 2 * b[1], n[2] = 2 * b[2] - 1;
    else child = 3, n[0] = 1 - 2 * b[2], n[1] = 1 - 2 * b[0], n[2] = 1 - 2 * b[1];
    face = 4 * face + child;
    b[0] = n[0], b[1] = n[1], b[2] = n[2];
  }
  return face;
}

// Exp-Golomb binarization with adaptive unary prefix: x + 1 has n + 1 bits;
// n is sent in unary, then the n low bits of x + 1 directly.
inline void EncodeExpGolomb(RangeEncoder& rc, BitModel* unary, uint64_t x) {
  const uint64_t y = x + 1;
  int n = 0;
  while ((y >> (n + 1)) != 0) ++n;
  for (int i = 0; i < n; ++i) rc.Encode(unary[i < 33 ? i : 33], 1);
  rc.Encode(unary[n < 33 ? n : 33], 0);
  for (int i = n - 1; i >= 0; --i) rc.EncodeDirect(int((y >> i) & 1));
}
// Returns false when the prefix is longer than 40 (no valid stream has that).
inline bool DecodeExpGolomb(RangeDecoder& rc, BitModel* unary, uint64_t* x) {
  int n = 0;
  while (rc.Decode(unary[n < 33 ? n : 33])) {
    if (++n > 40) return false;
  }
  uint64_t y = 1;
  for (int i = 0; i < n; ++i) y = (y << 1) | uint64_t(rc.DecodeDirect());
  *x = y - 1;
  return true;
}
// Length of x's Exp-Golomb code, in bits.
inline uint32_t ExpGolombBits(uint64_t x) {
  uint32_t n = 0;
  while (((x + 1) >> (n + 1)) != 0) ++n;
  return 2 * n + 1;
}
inline uint64_t ZigZag(int64_t v) { return v < 0 ? (uint64_t(-(v + 1)) << 1) | 1 : uint64_t(v) << 1; }
inline int64_t UnZigZag(uint64_t z) { return (z & 1) ? -int64_t(z >> 1) - 1 : int64_t(z >> 1); }

}  // namespace meshwave

namespace meshwave {

// Static corrections of the map (ORIG flags bit 2): each input vertex's mean
// offset from the resampled surface, in a frame of the output mesh itself:
// the area-weighted vertex normal, the tangent towards the vertex's reference
// neighbour (the corner after it in the first triangle that holds it), and
// their cross product.
inline std::vector<uint32_t> CorrectionNeighbors(uint32_t n, const std::vector<Triangle>& tris) {
  std::vector<uint32_t> nb(n, UINT32_MAX);
  for (const Triangle& t : tris)
    for (int c = 0; c < 3; ++c)
      if (nb[t[size_t(c)]] == UINT32_MAX) nb[t[size_t(c)]] = t[size_t((c + 1) % 3)];
  return nb;
}

// Frames (9 floats each: normal, tangent, bitangent) of every vertex of a mesh
// with positions p (vertex_count * 3), built like the spatial wavelet's local frames.
inline void CorrectionFrames(uint32_t n, const std::vector<Triangle>& tris, const std::vector<uint32_t>& nb, const float* p,
                             std::vector<float>* frames) {
  std::vector<float> normals;
  wavelet_detail::VertexNormals(n, tris, p, &normals);
  frames->resize(size_t(n) * 9);
  for (uint32_t k = 0; k < n; ++k) {
    float e[3] = {0, 0, 0};
    if (nb[k] != UINT32_MAX)
      for (int d = 0; d < 3; ++d) e[d] = p[size_t(nb[k]) * 3 + size_t(d)] - p[size_t(k) * 3 + size_t(d)];
    wavelet_detail::OrthonormalFrame(normals.data() + size_t(k) * 3, e, frames->data() + size_t(k) * 9);
  }
}

struct CorrectionModels {
  BitModel unary[3][34];
};

}  // namespace meshwave
