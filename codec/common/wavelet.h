// Lifting wavelets of the codec: temporal (along vertex trajectories, over the
// frames of a GOP) and spatial (over the semiregular hierarchy, in each
// vertex's local frame). The inverse transforms live in common (the decoder
// needs them); the forward ones are in the encoder and share these definitions.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "hierarchy.h"

namespace meshwave {

using TemporalFilter = TemporalWavelet;

// One lifting step over a signal of rows: odd rows (predict) or even rows
// (update) get weight_left * left neighbour + weight_right * right neighbour,
// with whole-sample symmetric extension at both ends. Then a scale of the even
// and odd rows after the last step.
struct LiftingStep {
  bool update;  // false: odd rows from even neighbours; true: even rows from odd neighbours
  float left, right;
};
struct LiftingScheme {
  std::vector<LiftingStep> steps;
  float even_scale = 1, odd_scale = 1;
};
const LiftingScheme& TemporalScheme(TemporalFilter filter);

// Band layout of a GOP of n frames after `levels` levels: band 0 is the low
// band L_N, then H_N ... H_1. Levels stop early when a band gets to 1 frame.
struct TemporalBands {
  uint32_t levels = 0;              // levels actually applied
  std::vector<uint32_t> first;      // first row of each band in the transformed GOP
  std::vector<uint32_t> count;      // rows per band
  std::vector<uint32_t> band_of_row;
  std::vector<uint32_t> depth;      // temporal level of each band: L_N and H_N are N, H_1 is 1
};
TemporalBands MakeTemporalBands(uint32_t frames, uint32_t levels);

// rows: n rows of `width` floats, in band layout on input, frames on output.
// With stop_level k > 0, levels below k are not undone: the first
// ceil(n / 2^k) rows are the low band of level k (every 2^k-th frame, filtered).
void InverseTemporal(float* rows, uint32_t n, size_t width, TemporalFilter filter, uint32_t levels,
                     uint32_t stop_level = 0);
// The same on columns [c_begin, c_end) of rows `width` floats apart: every
// column is undone on its own, so column ranges can run on different threads.
void InverseTemporalColumns(float* rows, uint32_t n, size_t width, size_t c_begin, size_t c_end, TemporalFilter filter,
                            uint32_t levels, uint32_t stop_level = 0);

// Spatial wavelet over one frame of positions (x, y, z per vertex, all levels).
// With local frames, detail k of vertex v is stored as (normal, tangent,
// bitangent) components of a frame computed from the coarser level.
struct SpatialTransform {
  const Hierarchy* hierarchy = nullptr;
  Stencils stencils;
  bool local_frames = true;
};
SpatialTransform MakeSpatialTransform(const Hierarchy& h, SpatialFilter filter, bool local_frames);
// Reconstructs levels 1 .. max_level in place (vertices above max_level are ignored).
void InverseSpatial(const SpatialTransform& t, float* positions, uint32_t max_level);

// Shared by both directions.
namespace wavelet_detail {
// rows: n rows of `width` floats, `stride` floats apart.
void LiftRows(float* rows, uint32_t n, size_t stride, size_t width, const LiftingStep& step, float sign);
// Column blocks processed one at a time, so that a block of every row stays in cache.
constexpr size_t kTemporalBlock = 1024;
// Area-weighted (unnormalized) vertex normals of `triangles` for vertex_count vertices.
void VertexNormals(uint32_t vertex_count, const std::vector<Triangle>& triangles, const float* positions,
                   std::vector<float>* normals);
// n / |n| into `unit`, |n| the binary32 sqrt of x*x + y*y + z*z. Where that
// is not in [2^-40, 2^40] (a normal summed from cross products grows with the
// square of the edges, its squared length with the fourth power, which under-
// or overflows binary32 for edges beyond about 2^+-30 units), n is first
// scaled by 2^-e, e the exponent of its largest component, which is exact: the
// direction does not depend on the units. False when n is zero or not finite
// (format-spec 6).
constexpr float kUnitNormalMin = 0x1p-40f, kUnitNormalMax = 0x1p40f;
bool UnitNormal(const float n[3], float unit[3]);
// Orthonormal frame (normal, tangent, bitangent) from a normal direction and an
// edge: the edge minus its normal part gives the tangent (any tangent when the
// edge is along the normal); the identity when either vanishes.
void OrthonormalFrame(const float normal[3], const float edge[3], float frame[9]);
// The frame of the vertex splitting (a, b): normal N_a + N_b, edge a -> b.
void LocalFrame(const float* normals, const float* positions, uint32_t a, uint32_t b, float frame[9]);
// The frame of new vertex i from its fan r_0 .. r_{K-1} (closed polygon): normal
// = sum of (r_j - c) x (r_{j+1} - c) around the centroid c; tangent: the sum
// over k of r_k - c in the normal's plane turned by -2 pi k / K, normalized;
// bitangent n x t (format-spec 6). Where the normal or that sum vanishes, the
// orthonormal frame towards r_0 (OrthonormalFrame). Component d of vertex v is
// positions[(3 v + d) * stride].
void FanFrame(const Stencils& s, uint32_t i, const float* positions, float frame[9], size_t stride = 1);
// cos and sin of 2 pi k / n (binary64, rounded to binary32).
void FanTurn(uint32_t k, uint32_t n, float* c, float* s);
// Every turn of a fan of n vertices from the table FanTurn reads: cos and sin
// of 2 pi k / n at [2 k] and [2 k + 1], k < n; null for an n past the table.
const float* FanTurns(uint32_t n);
// The local frame of new vertex v = V_0 + i of a vertex hierarchy (stencils
// with fans and an update step): from its fan, x, y, z below fan_first.
inline void DetailFrame(const Stencils& s, const float* positions, uint32_t i, float frame[9]) {
  if (i >= s.fan_first) return FanFrame(s, i, positions, frame);
  for (int k = 0; k < 9; ++k) frame[k] = (k % 4 == 0) ? 1.f : 0.f;
}
// Prediction of new vertex v (index i = v - V_0) from its stencil.
inline void Predict(const Stencils& s, uint32_t i, const float* positions, float pred[3]) {
  pred[0] = pred[1] = pred[2] = 0;
  for (uint32_t k = s.begin[i]; k < s.begin[i + 1]; ++k) {
    const float* y = positions + size_t(s.index[k]) * 3;
    const float w = s.weight[k];
    pred[0] += w * y[0], pred[1] += w * y[1], pred[2] += w * y[2];
  }
}
}  // namespace wavelet_detail

}  // namespace meshwave
