// Undirected edges of a triangle list, with the triangles around each.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "meshwave/animation.h"

namespace meshwave {

inline uint64_t EdgeKey(uint32_t a, uint32_t b) {
  if (a > b) std::swap(a, b);
  return (uint64_t(a) << 32) | b;
}

struct EdgeUse {
  uint32_t triangle;
  bool forward;  // the triangle traverses the edge from the smaller to the larger index
};

// For every undirected edge, the triangles that use it (triangles with a
// repeated index are skipped).
std::unordered_map<uint64_t, std::vector<EdgeUse>> BuildEdgeMap(const std::vector<Triangle>& triangles);

// An edge is manifold when exactly two triangles use it in opposite directions,
// or one triangle uses it (boundary).
bool IsManifoldEdge(const std::vector<EdgeUse>& uses);

inline bool HasRepeatedIndex(const Triangle& t) { return t[0] == t[1] || t[1] == t[2] || t[0] == t[2]; }

// Union-find with path halving.
class DisjointSets {
 public:
  explicit DisjointSets(size_t n) : parent_(n) {
    for (size_t i = 0; i < n; ++i) parent_[i] = uint32_t(i);
  }
  uint32_t Find(uint32_t x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  void Union(uint32_t a, uint32_t b) {
    a = Find(a);
    b = Find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<uint32_t> parent_;
};

// Non-manifold vertices: the triangles around the vertex form more than one fan
// when connected only across manifold edges. Returns, per vertex, the fan label
// of each incident triangle corner (corner = 3 * triangle + k), or
// UINT32_MAX for corners of skipped triangles; fan_count[v] is the number of fans.
void VertexFans(uint32_t vertex_count, const std::vector<Triangle>& triangles,
                const std::unordered_map<uint64_t, std::vector<EdgeUse>>& edges,
                std::vector<uint32_t>* corner_fan, std::vector<uint32_t>* fan_count);

// For every vertex: itself, then the vertices within `rings` edges of it, in
// breadth-first order (triangles with a repeated index count as edges too).
std::vector<std::vector<uint32_t>> VertexRings(uint32_t vertex_count, const std::vector<Triangle>& triangles, int rings);

}  // namespace meshwave
