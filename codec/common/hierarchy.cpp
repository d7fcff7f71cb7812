#include "hierarchy.h"

#include <unordered_map>

#include "edge_map.h"

namespace meshwave {

Hierarchy BuildHierarchy(uint32_t base_count, const std::vector<Triangle>& base_triangles, uint32_t levels) {
  Hierarchy h;
  h.levels = levels;
  h.level_vertices.push_back(base_count);
  h.level_triangles.push_back(base_triangles);
  uint32_t next_vertex = base_count;
  // Midpoint of every edge of the previous level, for the zerotree links.
  std::vector<std::unordered_map<uint64_t, uint32_t>> midpoints(levels);
  for (uint32_t level = 0; level < levels; ++level) {
    const std::vector<Triangle>& faces = h.level_triangles.back();
    std::unordered_map<uint64_t, uint32_t>& mid = midpoints[level];
    mid.reserve(faces.size() * 2);
    std::vector<Triangle> next;
    next.reserve(faces.size() * 4);
    auto midpoint = [&](uint32_t a, uint32_t b) {
      auto [it, fresh] = mid.emplace(EdgeKey(a, b), next_vertex);
      if (fresh) {
        h.parent_edge.push_back({a, b});
        ++next_vertex;
      }
      return it->second;
    };
    for (const Triangle& f : faces) {
      const uint32_t ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
      next.push_back({f[0], ab, ca});
      next.push_back({ab, f[1], bc});
      next.push_back({ca, bc, f[2]});
      next.push_back({ab, bc, ca});
    }
    h.level_vertices.push_back(next_vertex);
    h.level_triangles.push_back(std::move(next));
  }

  // Zerotree parents: a vertex of level j >= 2 splits an edge (x, y) of level j - 1.
  // If one end is older than level j - 1, (x, y) is half of the edge split by
  // the other end; otherwise both ends are level j - 1 midpoints of edges
  // (p, r) and (q, r) sharing r, and (x, y) is parallel to (p, q).
  const uint32_t n = next_vertex;
  h.tree_parent.assign(n, UINT32_MAX);
  for (uint32_t level = 2; level <= levels; ++level) {
    const uint32_t first_prev = h.level_vertices[level - 2];  // first vertex of level - 1
    for (uint32_t v = h.level_vertices[level - 1]; v < h.level_vertices[level]; ++v) {
      const auto [x, y] = h.parent_edge[v - base_count];
      if (x < first_prev) {
        h.tree_parent[v] = y;
      } else if (y < first_prev) {
        h.tree_parent[v] = x;
      } else {
        const auto ex = h.parent_edge[x - base_count], ey = h.parent_edge[y - base_count];
        uint32_t shared = UINT32_MAX;
        for (uint32_t a : ex)
          for (uint32_t b : ey)
            if (a == b) shared = a;
        if (shared == UINT32_MAX) continue;  // cannot happen in a subdivision; stays a root
        const uint32_t p = ex[0] == shared ? ex[1] : ex[0], q = ey[0] == shared ? ey[1] : ey[0];
        auto it = midpoints[level - 2].find(EdgeKey(p, q));
        if (it != midpoints[level - 2].end()) h.tree_parent[v] = it->second;
      }
    }
  }
  BuildChildLists(&h);
  return h;
}

void BuildChildLists(Hierarchy* hp) {
  Hierarchy& h = *hp;
  const uint32_t n = uint32_t(h.tree_parent.size());
  h.child_begin.assign(n + 1, 0);
  for (uint32_t v = 0; v < n; ++v)
    if (h.tree_parent[v] != UINT32_MAX) ++h.child_begin[h.tree_parent[v] + 1];
  for (uint32_t v = 0; v < n; ++v) h.child_begin[v + 1] += h.child_begin[v];
  h.child_list.resize(h.child_begin[n]);
  std::vector<uint32_t> fill(h.child_begin.begin(), h.child_begin.end() - 1);
  for (uint32_t v = 0; v < n; ++v)
    if (h.tree_parent[v] != UINT32_MAX) h.child_list[fill[h.tree_parent[v]]++] = v;
}

namespace {

// The faces of one level around each edge: the opposite corner of each use.
struct EdgeOpposites {
  std::unordered_map<uint64_t, std::array<uint32_t, 3>> map;  // up to 2 opposites, [2] = count (3 = too many)
  void Add(uint32_t a, uint32_t b, uint32_t c) {
    auto& e = map.try_emplace(EdgeKey(a, b), std::array<uint32_t, 3>{UINT32_MAX, UINT32_MAX, 0}).first->second;
    if (e[2] < 2) e[e[2]] = c;
    e[2] = std::min<uint32_t>(e[2] + 1, 3);
  }
  const std::array<uint32_t, 3>* Find(uint32_t a, uint32_t b) const {
    auto it = map.find(EdgeKey(a, b));
    return it == map.end() ? nullptr : &it->second;
  }
  // The corner opposite (a, b) other than `not_this`, or UINT32_MAX.
  uint32_t Other(uint32_t a, uint32_t b, uint32_t not_this) const {
    const auto* e = Find(a, b);
    if (!e || (*e)[2] != 2) return UINT32_MAX;
    return (*e)[0] == not_this ? (*e)[1] : (*e)[0];
  }
};

}  // namespace

Stencils BuildStencils(const Hierarchy& h, SpatialFilter filter) {
  Stencils s;
  const uint32_t base = h.base_count();
  s.begin.push_back(0);
  std::vector<std::pair<uint32_t, float>> terms;
  auto add = [&](uint32_t v, float w) {
    for (auto& t : terms)
      if (t.first == v) {
        t.second += w;
        return;
      }
    terms.emplace_back(v, w);
  };
  for (uint32_t level = 1; level <= h.levels; ++level) {
    EdgeOpposites ops;
    std::unordered_map<uint32_t, std::vector<uint32_t>> boundary_neighbors;
    if (filter != SpatialFilter::kLinear) {
      for (const Triangle& t : h.level_triangles[level - 1])
        for (int k = 0; k < 3; ++k) ops.Add(t[k], t[(k + 1) % 3], t[(k + 2) % 3]);
      for (const auto& [key, e] : ops.map)
        if (e[2] == 1) {
          const uint32_t a = uint32_t(key >> 32), b = uint32_t(key & 0xFFFFFFFFu);
          boundary_neighbors[a].push_back(b);
          boundary_neighbors[b].push_back(a);
        }
    }
    auto other_boundary_neighbor = [&](uint32_t a, uint32_t b) {
      auto it = boundary_neighbors.find(a);
      if (it == boundary_neighbors.end() || it->second.size() != 2) return UINT32_MAX;
      return it->second[0] == b ? it->second[1] : it->second[0];
    };
    for (uint32_t v = h.level_vertices[level - 1]; v < h.level_vertices[level]; ++v) {
      const auto [a, b] = h.parent_edge[v - base];
      terms.clear();
      const auto* e = filter == SpatialFilter::kLinear ? nullptr : ops.Find(a, b);
      if (e && (*e)[2] == 2) {
        const uint32_t c = (*e)[0], d = (*e)[1];
        if (filter == SpatialFilter::kLoop) {
          add(a, 3.f / 8), add(b, 3.f / 8), add(c, 1.f / 8), add(d, 1.f / 8);
        } else {
          add(a, 0.5f), add(b, 0.5f), add(c, 1.f / 8), add(d, 1.f / 8);
          // Wings: across (a, c), (b, c), (a, d), (b, d).
          const uint32_t wings[4][3] = {{a, c, b}, {b, c, a}, {a, d, b}, {b, d, a}};
          for (const auto& w : wings) {
            const uint32_t x = ops.Other(w[0], w[1], w[2]);
            if (x != UINT32_MAX) {
              add(x, -1.f / 16);
            } else {  // reflection of the far corner through the edge: w0 + w1 - w2
              add(w[0], -1.f / 16), add(w[1], -1.f / 16), add(w[2], 1.f / 16);
            }
          }
        }
      } else if (e && (*e)[2] == 1 && filter == SpatialFilter::kButterfly) {
        const uint32_t a2 = other_boundary_neighbor(a, b), b2 = other_boundary_neighbor(b, a);
        if (a2 != UINT32_MAX && b2 != UINT32_MAX && a2 != b && b2 != a) {
          add(a, 9.f / 16), add(b, 9.f / 16), add(a2, -1.f / 16), add(b2, -1.f / 16);
        } else {
          add(a, 0.5f), add(b, 0.5f);
        }
      } else {
        add(a, 0.5f), add(b, 0.5f);
      }
      for (const auto& t : terms) {
        if (t.second == 0) continue;
        s.index.push_back(t.first);
        s.weight.push_back(t.second);
      }
      s.begin.push_back(uint32_t(s.index.size()));
    }
  }
  return s;
}

}  // namespace meshwave
