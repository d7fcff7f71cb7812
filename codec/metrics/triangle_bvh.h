// Exact closest-point queries against a triangle soup through a bounding-box
// hierarchy (median splits, leaves of up to 4 triangles), searched depth first,
// nearer child first, with no allocation per query.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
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
  struct Node {
    Eigen::AlignedBox3d box;
    uint32_t first = 0, count = 0;  // leaf: triangles order_[first, first + count)
    uint32_t left = 0, right = 0;   // inner node (count == 0): children
  };
  uint32_t Build(uint32_t first, uint32_t count, const std::vector<Eigen::Vector3d>& centroids);

  std::vector<Eigen::Vector3d> corners_;  // 3 per triangle
  std::vector<uint32_t> order_;           // triangle indices, grouped by leaf
  std::vector<Node> nodes_;               // nodes_[0] is the root
};


}  // namespace meshwave::metrics
