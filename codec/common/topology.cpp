#include "meshwave/topology.h"

#include <algorithm>

#include <map>

#include "edge_map.h"

namespace meshwave {

std::vector<uint32_t> TriangleComponents(uint32_t vertex_count, const std::vector<Triangle>& triangles,
                                         uint32_t* component_count) {
  DisjointSets sets(vertex_count);
  for (const Triangle& t : triangles) {
    sets.Union(t[0], t[1]);
    sets.Union(t[1], t[2]);
  }
  std::vector<uint32_t> label_of_root(vertex_count, UINT32_MAX);
  std::vector<uint32_t> labels(triangles.size());
  uint32_t count = 0;
  for (size_t i = 0; i < triangles.size(); ++i) {
    uint32_t root = sets.Find(triangles[i][0]);
    if (label_of_root[root] == UINT32_MAX) label_of_root[root] = count++;
    labels[i] = label_of_root[root];
  }
  if (component_count) *component_count = count;
  return labels;
}

TopologyStats ComputeTopology(uint32_t vertex_count, const std::vector<Triangle>& triangles) {
  TopologyStats s;
  s.triangles = uint32_t(triangles.size());
  const auto edges = BuildEdgeMap(triangles);
  s.edges = uint32_t(edges.size());

  std::vector<uint8_t> used(vertex_count, 0);
  for (const Triangle& t : triangles)
    for (uint32_t v : t) used[v] = 1;
  for (uint32_t v = 0; v < vertex_count; ++v) {
    if (used[v]) ++s.vertices;
    else ++s.isolated_vertices;
  }

  std::vector<uint32_t> tri_component = TriangleComponents(vertex_count, triangles, &s.components);

  // Boundary loops: boundary edges joined at shared vertices.
  DisjointSets boundary(vertex_count);
  std::vector<uint8_t> on_boundary(vertex_count, 0);
  for (const auto& [key, uses] : edges) {
    if (!IsManifoldEdge(uses)) ++s.non_manifold_edges;
    if (uses.size() != 1) continue;
    ++s.boundary_edges;
    uint32_t a = uint32_t(key >> 32), b = uint32_t(key & 0xffffffffu);
    boundary.Union(a, b);
    on_boundary[a] = on_boundary[b] = 1;
  }
  std::vector<uint32_t> vertex_component(vertex_count, UINT32_MAX);
  for (size_t i = 0; i < triangles.size(); ++i)
    for (uint32_t v : triangles[i]) vertex_component[v] = tri_component[i];
  std::vector<int64_t> loops_per_component(s.components, 0);
  for (uint32_t v = 0; v < vertex_count; ++v) {
    if (on_boundary[v] && boundary.Find(v) == v) {
      ++s.boundary_loops;
      ++loops_per_component[vertex_component[v]];
    }
  }

  std::vector<uint32_t> corner_fan, fan_count;
  VertexFans(vertex_count, triangles, edges, &corner_fan, &fan_count);
  for (uint32_t v = 0; v < vertex_count; ++v)
    if (fan_count[v] > 1) ++s.non_manifold_vertices;

  // Euler characteristic per component: V - E + F.
  std::vector<int64_t> chi(s.components, 0);
  for (uint32_t v = 0; v < vertex_count; ++v)
    if (used[v]) ++chi[vertex_component[v]];
  for (const auto& [key, uses] : edges) {
    if (!uses.empty()) --chi[tri_component[uses[0].triangle]];
  }
  for (size_t i = 0; i < triangles.size(); ++i)
    if (!HasRepeatedIndex(triangles[i])) ++chi[tri_component[i]];
  for (uint32_t c = 0; c < s.components; ++c) {
    s.euler_characteristic += chi[c];
    s.genus += (2 - chi[c] - loops_per_component[c]) / 2;
  }
  return s;
}

bool SameTriangleSet(const std::vector<Triangle>& a, const std::vector<Triangle>& b) {
  if (a.size() != b.size()) return false;
  auto canonical = [](std::vector<Triangle> ts) {
    for (Triangle& t : ts)
      while (t[0] != std::min({t[0], t[1], t[2]})) std::rotate(t.begin(), t.begin() + 1, t.end());
    std::sort(ts.begin(), ts.end());
    return ts;
  };
  return canonical(a) == canonical(b);
}

}  // namespace meshwave
