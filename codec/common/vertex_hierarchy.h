// Mode 4: a vertex hierarchy over the input's own connectivity, derived from
// the triangles alone so that the decoder rebuilds it from BASE and it costs
// no bits (DESIGN.md 1b, format-spec/README.md section 8).
//
// Each round removes an independent set of vertices by half-edge collapses
// (v into a neighbour u), in a fixed order: vertices by (valence, index), each
// removable when its faces form one manifold fan, it is not next to a vertex
// removed in this round, and some neighbour passes the link condition (only
// the two fan neighbours of u, one on a boundary edge, are common to both
// rings; no face would be duplicated). A boundary vertex collapses only along
// the boundary. The target is the valid neighbour of least valence (then least
// index). Rings of removed vertices hold only vertices that survive the round,
// so every level is a triangle mesh of input vertices and the decoder can
// predict each removed vertex from the decoded coarser level.
//
// The result fills a Hierarchy in coarse-to-fine vertex order: the base
// (vertices left after the last round, by index), then level 1 (removed in the
// last round) ... level L (removed in the first round), each in removal order.
// Per removed vertex: its prediction stencil (mean of its 1-ring; on a
// boundary, mean of its two boundary neighbours) with update weights, its fan
// (the whole ring, for its local frame) and tree_parent = the fan's finest
// vertex (zerotree; level-1 vertices are roots like the base). parent_edge
// stays empty: no edge is split. Standard library only.
#pragma once

#include <cstdint>
#include <vector>

#include "hierarchy.h"
#include "meshwave/status.h"

namespace meshwave {

struct VertexHierarchy {
  Hierarchy h;
  Stencils stencils;                // prediction of vertex V_0 + i from level-(j-1) vertices
  std::vector<uint32_t> vertex_of;  // hierarchy index -> index in the input triangles' numbering
};

// Finest levels that keep zerotree contexts of their own; coarser ones share
// one (Hierarchy::context_base, set by BuildVertexHierarchy). Measured on
// horse at 2 / 4 bpvf, KG %: 6 levels 0.290 / 0.107, 3: 0.289 / 0.105,
// 1: 0.2865 / 0.1037, 0 (every level shares one): 0.2862 / 0.1036. Each block
// learns its models from nothing, so fewer contexts learn faster.
constexpr uint32_t kVertexContextLevels = 0;

// Details of levels 1 .. kVertexGlobalFrameLevels stay in x, y, z: their fans
// span the coarse base, whose decoded geometry turns a local frame too much
// (horse at 4 bpvf, KG %: local frames everywhere 0.1007, x, y, z on levels
// 1-2 0.0948, 1-3 0.0954, 1-4 0.0963, 1-6 0.1065; samba at 2: 0.1246 against
// 0.1237 for levels 1-3; pcow at 6: 0.1574 against 0.1567).
constexpr uint32_t kVertexGlobalFrameLevels = 2;

// Highest number of levels a stream may ask for (HEAD.spatial_levels in mode 4).
constexpr uint32_t kMaxVertexLevels = 32;

// `levels` for BuildVertexHierarchy: let the simplification choose (the encoder).
constexpr uint32_t kChooseVertexLevels = UINT32_MAX;

// Runs exactly `levels` rounds (0 is none; fewer possible rounds is an error
// naming `element`), or, with kChooseVertexLevels, rounds until at most
// `max_base` vertices are left, a round removes under 1 % of them, or
// kMaxVertexLevels rounds are done. Without `between_triangles`, the levels
// strictly between the base and the finest get no triangles (level_triangles[j]
// empty): a decode that outputs the finest level needs none of them, and
// copying every level's faces took a fifth of the hierarchy's time on a
// 500,000-vertex mesh.
Status BuildVertexHierarchy(uint32_t vertex_count, const std::vector<Triangle>& triangles, uint32_t levels,
                            uint32_t max_base, VertexHierarchy* out, const char* element = "HEAD.spatial_levels",
                            bool between_triangles = true);

}  // namespace meshwave
