// MAPS base-domain construction (Lee et al. 1998): QSlim half-edge collapses
// through OpenMesh's decimater on the average frame, with every removed vertex
// (and every point it carried) re-located by flattening the 1-ring.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "meshwave/animation.h"
#include "meshwave/status.h"

namespace meshwave::maps {

// Where an input vertex lies in the base domain: base face `face` (index into
// BaseDomain::faces) at barycentric `bary` of that face's corners.
struct DomainPoint {
  uint32_t face = 0;
  std::array<double, 3> bary{1, 0, 0};
};

struct BaseDomain {
  std::vector<uint32_t> vertices;       // input vertex of each base vertex
  std::vector<Triangle> faces;          // corners are base vertex indices
  std::vector<DomainPoint> points;      // one per input vertex
  std::vector<double> positions;        // xyz of each base vertex (average frame)
  uint32_t components = 0;
  uint32_t collapses = 0;
  uint32_t clamped_points = 0;  // relocations that fell outside the new fan and were clamped
};

struct MapsOptions {
  uint32_t target_vertices = 0;
  // Collapses whose quadric error (sum of squared distances to the planes of
  // the faces merged into the vertex) exceeds this are not made; 0: no bound.
  double max_quadric_error = 0;
  double max_normal_flip_degrees = 60;
  double min_aspect_ratio = 0.05;
};

// `positions`: xyz per vertex of the mesh to simplify (the average frame).
Result<BaseDomain> BuildBaseDomain(uint32_t vertex_count, const std::vector<Triangle>& triangles,
                                   const std::vector<float>& positions, const MapsOptions& options);

}  // namespace meshwave::maps
