// Test and benchmark fixture: an octahedron subdivided `levels` times (the
// codec's canonical hierarchy), every new vertex pushed onto the unit sphere,
// optionally with Gaussian noise of standard deviation `noise`.
#pragma once

#include <cmath>
#include <random>
#include <vector>

#include "../codec/common/hierarchy.h"

namespace meshwave::test {

struct SphereHierarchy {
  Hierarchy h;
  std::vector<float> p;  // xyz per vertex
};

inline SphereHierarchy Octasphere(uint32_t levels, float noise = 0.f) {
  SphereHierarchy s;
  const std::vector<Triangle> t = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  s.h = BuildHierarchy(6, t, levels);
  s.p.resize(size_t(s.h.vertex_count()) * 3);
  const float base[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (size_t v = 0; v < 6; ++v)
    for (size_t d = 0; d < 3; ++d) s.p[v * 3 + d] = base[v][d];
  std::mt19937 rng(5);
  std::normal_distribution<float> gauss(0.f, noise > 0 ? noise : 1.f);
  for (uint32_t v = 6; v < s.h.vertex_count(); ++v) {
    const auto e = s.h.parent_edge[v - 6];
    float q[3], n = 0;
    for (size_t d = 0; d < 3; ++d) q[d] = (s.p[size_t(e[0]) * 3 + d] + s.p[size_t(e[1]) * 3 + d]) / 2, n += q[d] * q[d];
    for (size_t d = 0; d < 3; ++d) s.p[size_t(v) * 3 + d] = q[d] / std::sqrt(n) + (noise > 0 ? gauss(rng) : 0.f);
  }
  return s;
}

}  // namespace meshwave::test
