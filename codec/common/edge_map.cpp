#include "edge_map.h"

#include <algorithm>
#include <limits>

namespace meshwave {

std::unordered_map<uint64_t, std::vector<EdgeUse>> BuildEdgeMap(const std::vector<Triangle>& triangles) {
  std::unordered_map<uint64_t, std::vector<EdgeUse>> edges;
  edges.reserve(triangles.size() * 2);
  for (uint32_t t = 0; t < triangles.size(); ++t) {
    const Triangle& tri = triangles[t];
    if (HasRepeatedIndex(tri)) continue;
    for (int k = 0; k < 3; ++k) {
      uint32_t a = tri[k], b = tri[(k + 1) % 3];
      edges[EdgeKey(a, b)].push_back({t, a < b});
    }
  }
  return edges;
}

bool IsManifoldEdge(const std::vector<EdgeUse>& uses) {
  if (uses.size() == 1) return true;
  return uses.size() == 2 && uses[0].forward != uses[1].forward;
}

void VertexFans(uint32_t vertex_count, const std::vector<Triangle>& triangles,
                const std::unordered_map<uint64_t, std::vector<EdgeUse>>& edges,
                std::vector<uint32_t>* corner_fan, std::vector<uint32_t>* fan_count) {
  const uint32_t kNone = std::numeric_limits<uint32_t>::max();
  // Corners are joined when their triangles share a manifold edge at the vertex.
  DisjointSets sets(triangles.size() * 3);
  auto corner_of = [&](uint32_t t, uint32_t v) -> uint32_t {
    for (uint32_t k = 0; k < 3; ++k)
      if (triangles[t][k] == v) return 3 * t + k;
    return kNone;
  };
  for (const auto& [key, uses] : edges) {
    if (uses.size() != 2 || !IsManifoldEdge(uses)) continue;
    uint32_t a = uint32_t(key >> 32), b = uint32_t(key & 0xffffffffu);
    for (uint32_t v : {a, b}) sets.Union(corner_of(uses[0].triangle, v), corner_of(uses[1].triangle, v));
  }
  corner_fan->assign(triangles.size() * 3, kNone);
  fan_count->assign(vertex_count, 0);
  // Label fans per vertex in order of first corner.
  std::unordered_map<uint32_t, uint32_t> root_label;
  root_label.reserve(triangles.size() * 3);
  for (uint32_t t = 0; t < triangles.size(); ++t) {
    if (HasRepeatedIndex(triangles[t])) continue;
    for (uint32_t k = 0; k < 3; ++k) {
      uint32_t c = 3 * t + k;
      uint32_t root = sets.Find(c);
      auto it = root_label.find(root);
      if (it == root_label.end()) it = root_label.emplace(root, (*fan_count)[triangles[t][k]]++).first;
      (*corner_fan)[c] = it->second;
    }
  }
}

std::vector<std::vector<uint32_t>> VertexRings(uint32_t vertex_count, const std::vector<Triangle>& triangles, int rings) {
  std::vector<std::vector<uint32_t>> adjacent(vertex_count);
  for (const Triangle& t : triangles)
    for (int k = 0; k < 3; ++k) {
      adjacent[t[k]].push_back(t[(k + 1) % 3]);
      adjacent[t[k]].push_back(t[(k + 2) % 3]);
    }
  for (auto& n : adjacent) {
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
  }
  std::vector<std::vector<uint32_t>> out(vertex_count);
  std::vector<uint32_t> mark(vertex_count, UINT32_MAX);
  std::vector<uint32_t> frontier, next;
  for (uint32_t v = 0; v < vertex_count; ++v) {
    frontier.assign(1, v);
    out[v].push_back(v);
    mark[v] = v;
    for (int r = 0; r < rings; ++r) {
      next.clear();
      for (uint32_t u : frontier)
        for (uint32_t w : adjacent[u])
          if (mark[w] != v) mark[w] = v, next.push_back(w), out[v].push_back(w);
      frontier.swap(next);
    }
  }
  return out;
}

}  // namespace meshwave
