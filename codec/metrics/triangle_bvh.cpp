#include "triangle_bvh.h"

#include <algorithm>
#include <limits>
#include <numeric>
#include <vector>

namespace meshwave::metrics {

Eigen::Vector3d ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                       const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double denom = d1 - d3;
    return denom > 0 ? Eigen::Vector3d(a + (d1 / denom) * ab) : a;
  }
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double denom = d2 - d6;
    return denom > 0 ? Eigen::Vector3d(a + (d2 / denom) * ac) : a;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double denom = (d4 - d3) + (d5 - d6);
    return denom > 0 ? Eigen::Vector3d(b + ((d4 - d3) / denom) * (c - b)) : b;
  }
  const double sum = va + vb + vc;
  if (!(sum > 0)) {
    // Degenerate (collinear) triangle: the closest point lies on one of its edges.
    Eigen::Vector3d best = a;
    double best_d = (p - a).squaredNorm();
    const Eigen::Vector3d ends[3][2] = {{a, b}, {b, c}, {c, a}};
    for (const auto& e : ends) {
      Eigen::Vector3d d = e[1] - e[0];
      double len2 = d.squaredNorm();
      double s = len2 > 0 ? std::clamp((p - e[0]).dot(d) / len2, 0.0, 1.0) : 0.0;
      Eigen::Vector3d q = e[0] + s * d;
      if ((p - q).squaredNorm() < best_d) best_d = (p - q).squaredNorm(), best = q;
    }
    return best;
  }
  const double v = vb / sum, w = vc / sum;
  return a + v * ab + w * ac;
}

TriangleBvh::TriangleBvh(const Animation& animation, size_t frame) {
  const size_t n = animation.triangles.size();
  corners_.resize(3 * n);
  std::vector<Eigen::Vector3d> centroids(n);
  const float* p = animation.frame(frame);
  for (size_t t = 0; t < n; ++t) {
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = animation.triangles[t][k];
      corners_[3 * t + k] = Eigen::Vector3d(p[3 * v], p[3 * v + 1], p[3 * v + 2]);
    }
    centroids[t] = (corners_[3 * t] + corners_[3 * t + 1] + corners_[3 * t + 2]) / 3.0;
  }
  order_.resize(n);
  std::iota(order_.begin(), order_.end(), 0u);
  nodes_.reserve(n / 2 + 1);
  if (n > 0) Build(0, uint32_t(n), centroids);
}

uint32_t TriangleBvh::Build(uint32_t first, uint32_t count, const std::vector<Eigen::Vector3d>& centroids) {
  constexpr uint32_t kLeafTriangles = 4;
  const uint32_t index = uint32_t(nodes_.size());
  nodes_.emplace_back();
  Eigen::AlignedBox3d box, centre_box;
  for (uint32_t i = first; i < first + count; ++i) {
    const uint32_t t = order_[i];
    for (int k = 0; k < 3; ++k) box.extend(corners_[3 * t + k]);
    centre_box.extend(centroids[t]);
  }
  nodes_[index].box = box;
  if (count <= kLeafTriangles) {
    nodes_[index].first = first;
    nodes_[index].count = count;
    return index;
  }
  int axis = 0;
  centre_box.sizes().maxCoeff(&axis);
  const uint32_t half = count / 2;
  std::nth_element(order_.begin() + first, order_.begin() + first + half, order_.begin() + first + count,
                   [&](uint32_t a, uint32_t b) { return centroids[a][axis] < centroids[b][axis]; });
  const uint32_t left = Build(first, half, centroids);
  const uint32_t right = Build(first + half, count - half, centroids);
  nodes_[index].left = left;
  nodes_[index].right = right;
  return index;
}

double TriangleBvh::SquaredDistance(const Eigen::Vector3d& p, Eigen::Vector3d* closest, int* hint) const {
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector3d best_point = p;
  int best_triangle = -1;
  auto test = [&](uint32_t t) {
    const Eigen::Vector3d q = ClosestPointOnTriangle(p, corners_[3 * t], corners_[3 * t + 1], corners_[3 * t + 2]);
    const double d = (q - p).squaredNorm();
    if (d < best) best = d, best_point = q, best_triangle = int(t);
  };
  if (hint && *hint >= 0 && size_t(*hint) < order_.size()) test(uint32_t(*hint));
  if (!nodes_.empty()) {
    uint32_t stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& node = nodes_[stack[--top]];
      if (node.box.squaredExteriorDistance(p) >= best) continue;
      if (node.count > 0) {
        for (uint32_t i = node.first; i < node.first + node.count; ++i) test(order_[i]);
        continue;
      }
      // Push the farther child first so the nearer one is searched first.
      const double dl = nodes_[node.left].box.squaredExteriorDistance(p);
      const double dr = nodes_[node.right].box.squaredExteriorDistance(p);
      if (top + 2 > 128) continue;  // unreachable: depth is about log2(triangles / 4)
      if (dl < dr) stack[top++] = node.right, stack[top++] = node.left;
      else stack[top++] = node.left, stack[top++] = node.right;
    }
  }
  if (closest) *closest = best_point;
  if (hint) *hint = best_triangle;
  return best;
}

}  // namespace meshwave::metrics
