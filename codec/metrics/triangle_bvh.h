// Exact closest-point queries against a triangle soup, through Eigen's KdBVH
// and branch-and-bound minimization (BVMinimize).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <unsupported/Eigen/BVH>
#include <vector>

#include "meshwave/animation.h"

namespace meshwave::metrics {

// Closest point of triangle (a, b, c) to p (region test on the Voronoi regions
// of the vertices, edges and face).
Eigen::Vector3d ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                       const Eigen::Vector3d& c);

class TriangleBvh {
 public:
  // Triangles of `frame` of `animation`; degenerate triangles take part too
  // (their closest point is well defined).
  TriangleBvh(const Animation& animation, size_t frame);

  // Squared distance from p to the surface; `closest` receives the point.
  // `hint`, when given, holds a triangle likely to be near p (the answer for a
  // neighbouring query); it seeds the search and receives the closest triangle.
  double SquaredDistance(const Eigen::Vector3d& p, Eigen::Vector3d* closest = nullptr, int* hint = nullptr) const;

 private:
  std::vector<Eigen::Vector3d> corners_;  // 3 per triangle
  Eigen::KdBVH<double, 3, int> tree_;
};


}  // namespace meshwave::metrics
