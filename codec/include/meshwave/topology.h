// Combinatorial statistics of a triangle mesh: components, boundary loops,
// genus, non-manifold elements.
#pragma once

#include <cstdint>
#include <vector>

#include "meshwave/animation.h"

namespace meshwave {

struct TopologyStats {
  uint32_t vertices = 0;         // referenced by at least one triangle
  uint32_t isolated_vertices = 0;
  uint32_t edges = 0;
  uint32_t triangles = 0;
  uint32_t components = 0;       // connected through shared vertices
  uint32_t boundary_edges = 0;
  uint32_t boundary_loops = 0;
  uint32_t non_manifold_edges = 0;
  uint32_t non_manifold_vertices = 0;
  int64_t euler_characteristic = 0;
  // Sum over components of (2 - chi - boundary loops) / 2; meaningful for manifolds.
  int64_t genus = 0;
};

TopologyStats ComputeTopology(uint32_t vertex_count, const std::vector<Triangle>& triangles);

// Whether a and b hold the same oriented triangles, in any order and rotation
// (encoders such as Draco reorder faces and their corners).
bool SameTriangleSet(const std::vector<Triangle>& a, const std::vector<Triangle>& b);

// Component label of each triangle, 0-based, in order of first appearance.
std::vector<uint32_t> TriangleComponents(uint32_t vertex_count, const std::vector<Triangle>& triangles,
                                         uint32_t* component_count);

}  // namespace meshwave
