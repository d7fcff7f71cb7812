// The semiregular hierarchy rebuilt from a base mesh: L levels of 1-to-4
// subdivision in a canonical order (the encoder's remesher uses the same one),
// the zerotree of its edges, and the prediction stencils of the spatial wavelets.
// Standard library only: the decoder builds this.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "meshwave/animation.h"
#include "meshwave/codec_types.h"

namespace meshwave {

struct Hierarchy {
  uint32_t levels = 0;
  std::vector<uint32_t> level_vertices;                // V_0 .. V_L (cumulative)
  std::vector<std::vector<Triangle>> level_triangles;  // F_0 .. F_L
  // For vertex v >= V_0: the coarser edge it splits, at parent_edge[v - V_0].
  std::vector<std::array<uint32_t, 2>> parent_edge;
  // Zerotree: the coefficient at v (level j >= 2) descends from the coefficient
  // of level j - 1 whose edge spawned v's edge (its halves, or the interior
  // edge parallel to it). Base vertices and level-1 vertices are roots.
  std::vector<uint32_t> tree_parent;  // UINT32_MAX for roots
  std::vector<uint32_t> child_begin;  // children of v: child_list[child_begin[v] .. child_begin[v + 1])
  std::vector<uint32_t> child_list;

  // Zerotree contexts: levels up to context_base share context level 0, finer
  // ones count from there (0 for the subdivision; mode 4 sets it, see
  // kVertexContextLevels).
  uint32_t context_base = 0;

  uint32_t vertex_count() const { return level_vertices.back(); }
  uint32_t base_count() const { return level_vertices[0]; }
  uint8_t LevelOf(uint32_t v) const {
    uint8_t j = 0;
    while (v >= level_vertices[j]) ++j;
    return j;
  }
};

// Subdivides `base_triangles` (over base_count vertices) `levels` times.
// Midpoints are numbered in order of first use, faces in order, edges of a face
// as (0,1), (1,2), (2,0); face [a, b, c] with midpoints ab, bc, ca becomes
// [a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca].
Hierarchy BuildHierarchy(uint32_t base_count, const std::vector<Triangle>& base_triangles, uint32_t levels);

// Fills child_begin / child_list from tree_parent.
void BuildChildLists(Hierarchy* h);

using SpatialFilter = SpatialWavelet;

// Prediction of each new vertex of level j from the vertices of level j - 1, as
// weights over vertex indices: stencil_begin[i] .. stencil_begin[i + 1] for the
// i-th new vertex (v = V_0 + i).
struct Stencils {
  std::vector<uint32_t> begin;
  std::vector<uint32_t> index;
  std::vector<float> weight;
  // Optional update step (empty: prediction only): coarse vertex index[k]
  // gets update[k] times the detail of the new vertex, in x, y, z.
  std::vector<float> update;
  // Optional fans (empty: frames from the parent edge): the 1-ring of new
  // vertex i in fan order, fan[fan_begin[i] .. fan_begin[i + 1]), whose
  // polygon gives its local frame (wavelet_detail::FanFrame).
  std::vector<uint32_t> fan_begin, fan;
  uint32_t fan_first = 0;  // new vertices before it keep x, y, z
};

// Butterfly: 1/2 (a + b) + 1/8 (c + d) - 1/16 (e + f + g + h), a missing wing
// replaced by its reflection (e = a + c - b); on a boundary edge the 4-point
// curve rule 9/16 (a + b) - 1/16 (a' + b') along the boundary. Loop: 3/8 (a + b)
// + 1/8 (c + d), 1/2 (a + b) on a boundary. Linear: 1/2 (a + b). Any edge whose
// neighbourhood is not manifold falls back to the midpoint.
Stencils BuildStencils(const Hierarchy& h, SpatialFilter filter);

}  // namespace meshwave
