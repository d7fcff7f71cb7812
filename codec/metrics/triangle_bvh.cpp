#include "triangle_bvh.h"

#include <algorithm>
#include <limits>
#include <numeric>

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
  std::vector<int> ids(n);
  std::vector<Eigen::AlignedBox3d> boxes(n);
  const float* p = animation.frame(frame);
  for (size_t t = 0; t < n; ++t) {
    ids[t] = int(t);
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = animation.triangles[t][k];
      corners_[3 * t + k] = Eigen::Vector3d(p[3 * v], p[3 * v + 1], p[3 * v + 2]);
      boxes[t].extend(corners_[3 * t + k]);
    }
  }
  tree_.init(ids.begin(), ids.end(), boxes.begin(), boxes.end());
}

namespace {
// Branch and bound for BVMinimize. Volumes that cannot beat the best distance
// found so far (including a seeded one) report infinity so they are never queued.
struct ClosestMinimizer {
  using Scalar = double;
  const std::vector<Eigen::Vector3d>& corners;
  Eigen::Vector3d query;
  Eigen::Vector3d best;
  double best_d = std::numeric_limits<double>::infinity();
  int best_triangle = -1;
  double minimumOnVolume(const Eigen::AlignedBox3d& box) const {
    double d = box.squaredExteriorDistance(query);
    return d < best_d ? d : std::numeric_limits<double>::infinity();
  }
  double minimumOnObject(int t) {
    Eigen::Vector3d q = ClosestPointOnTriangle(query, corners[3 * size_t(t)], corners[3 * size_t(t) + 1],
                                               corners[3 * size_t(t) + 2]);
    double d = (q - query).squaredNorm();
    if (d < best_d) best_d = d, best = q, best_triangle = t;
    return d;
  }
};
}  // namespace

double TriangleBvh::SquaredDistance(const Eigen::Vector3d& p, Eigen::Vector3d* closest, int* hint) const {
  ClosestMinimizer m{corners_, p, p};
  if (hint && *hint >= 0 && size_t(*hint) < corners_.size() / 3) m.minimumOnObject(*hint);
  if (!corners_.empty()) Eigen::BVMinimize(tree_, m);
  if (closest) *closest = m.best;
  if (hint) *hint = m.best_triangle;
  return m.best_d;
}

}  // namespace meshwave::metrics
