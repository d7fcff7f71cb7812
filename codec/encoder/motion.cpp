// Affine motion estimation per vertex and frame, and the motion-compensated average frame.
#include <Eigen/Dense>
#include <algorithm>

#include "../common/edge_map.h"
#include "../common/parallel.h"
#include "meshwave/remesh.h"

namespace meshwave {
AffineMotion EstimateAffineMotion(const Animation& a, const MotionOptions& options) {
  AffineMotion m;
  m.vertex_count = a.vertex_count;
  m.frame_count = a.frame_count();
  m.matrices.assign(m.frame_count * a.vertex_count * 12, 0.0);
  const auto hoods = VertexRings(a.vertex_count, a.triangles, std::max(1, options.rings));
  ParallelFor(a.vertex_count, options.threads, [&](size_t vi) {
    const uint32_t v = uint32_t(vi);
    const std::vector<uint32_t>& n = hoods[v];
    const Eigen::Vector3d c(a.vertex(0, v)[0], a.vertex(0, v)[1], a.vertex(0, v)[2]);
    // Normal equations of min sum |A [p0 - c; 1] - pt|^2 + lambda |L - I|^2, shared by all frames.
    Eigen::Matrix4d normal = Eigen::Matrix4d::Zero();
    Eigen::MatrixXd rows(n.size(), 4);
    double spread = 0;
    for (size_t i = 0; i < n.size(); ++i) {
      Eigen::Vector3d p(a.vertex(0, n[i])[0], a.vertex(0, n[i])[1], a.vertex(0, n[i])[2]);
      rows.row(long(i)) << (p - c).transpose(), 1.0;
      spread += (p - c).squaredNorm();
    }
    normal = rows.transpose() * rows;
    const double lambda = options.regularization * std::max(spread, 1e-30);
    normal.topLeftCorner<3, 3>() += lambda * Eigen::Matrix3d::Identity();
    const Eigen::LDLT<Eigen::Matrix4d> solver(normal);
    Eigen::MatrixXd targets(n.size(), 3);
    for (size_t t = 0; t < m.frame_count; ++t) {
      for (size_t i = 0; i < n.size(); ++i)
        targets.row(long(i)) << a.vertex(t, n[i])[0], a.vertex(t, n[i])[1], a.vertex(t, n[i])[2];
      Eigen::Matrix<double, 4, 3> rhs = rows.transpose() * targets;
      rhs.topRows<3>() += lambda * Eigen::Matrix3d::Identity();
      Eigen::Matrix<double, 4, 3> x = solver.solve(rhs);  // x^T = [L | translation] in centred coordinates
      double* out = m.matrices.data() + (t * a.vertex_count + v) * 12;
      for (int r = 0; r < 3; ++r) {
        // Undo the centring: A p = L (p - c) + d  =>  A = [L | d - L c].
        double shift = x(3, r);
        for (int k = 0; k < 3; ++k) {
          out[4 * r + k] = x(k, r);
          shift -= x(k, r) * c[k];
        }
        out[4 * r + 3] = shift;
      }
    }
  });
  return m;
}

std::vector<float> AverageCompensatedFrame(const Animation& a, const AffineMotion& motion) {
  // A vertex may not move farther back than the reach of its 1-ring: the fit of
  // a flat neighbourhood leaves the normal direction nearly free, and a plain
  // inverse would throw such vertices far away (measured on horse-gallop: 279 %
  // of the diagonal).
  std::vector<double> reach(a.vertex_count, 0.0);
  for (const Triangle& t : a.triangles)
    for (int k = 0; k < 3; ++k) {
      const uint32_t u = t[k], w = t[(k + 1) % 3];
      double d2 = 0;
      for (int c = 0; c < 3; ++c) d2 += (double(a.vertex(0, u)[c]) - a.vertex(0, w)[c]) * (double(a.vertex(0, u)[c]) - a.vertex(0, w)[c]);
      reach[u] = std::max(reach[u], std::sqrt(d2));
      reach[w] = std::max(reach[w], std::sqrt(d2));
    }
  constexpr double kMinSingularRatio = 0.25;  // singular values below this share of the largest are raised to it
  std::vector<double> sum(size_t(a.vertex_count) * 3, 0.0);
  for (size_t t = 0; t < a.frame_count(); ++t)
    for (uint32_t v = 0; v < a.vertex_count; ++v) {
      const double* m = motion.at(t, v);
      Eigen::Matrix3d linear;
      Eigen::Vector3d shift;
      for (int r = 0; r < 3; ++r) {
        for (int k = 0; k < 3; ++k) linear(r, k) = m[4 * r + k];
        shift[r] = m[4 * r + 3];
      }
      const Eigen::Vector3d p(a.vertex(t, v)[0], a.vertex(t, v)[1], a.vertex(t, v)[2]);
      const Eigen::Vector3d rest(a.vertex(0, v)[0], a.vertex(0, v)[1], a.vertex(0, v)[2]);
      Eigen::JacobiSVD<Eigen::Matrix3d> svd(linear, Eigen::ComputeFullU | Eigen::ComputeFullV);
      Eigen::Vector3d sigma = svd.singularValues();
      Eigen::Vector3d back = rest;
      if (sigma[0] > 0) {
        for (int k = 0; k < 3; ++k) sigma[k] = 1.0 / std::max(sigma[k], kMinSingularRatio * sigma[0]);
        back = svd.matrixV() * sigma.asDiagonal() * svd.matrixU().transpose() * (p - shift);
        const double off = (back - rest).norm();
        if (off > reach[v] && off > 0) back = rest + (back - rest) * (reach[v] / off);
      }
      for (int k = 0; k < 3; ++k) sum[3 * v + k] += back[k];
    }
  std::vector<float> out(sum.size());
  const double frames = double(std::max<size_t>(a.frame_count(), 1));
  for (size_t i = 0; i < sum.size(); ++i) out[i] = float(sum[i] / frames);
  return out;
}

}  // namespace meshwave
