// Symmetric surface-to-surface distance, sampled as MESH/Metro do.
#include <cmath>

#include "meshwave/metrics.h"
#include "triangle_bvh.h"

namespace meshwave {
namespace {

// Deterministic area-uniform samples: triangle t gets its share of `count`
// from the cumulative area (stratified), placed inside it along the R2
// low-discrepancy sequence folded onto the triangle.
void SampleSurface(const Animation& a, size_t frame, const SurfaceSamplingOptions& options,
                   std::vector<Eigen::Vector3d>* samples) {
  samples->clear();
  const float* p = a.frame(frame);
  auto at = [p](uint32_t v) { return Eigen::Vector3d(p[3 * v], p[3 * v + 1], p[3 * v + 2]); };
  if (options.include_vertices) {
    std::vector<uint8_t> used(a.vertex_count, 0);
    for (const Triangle& t : a.triangles)
      for (uint32_t v : t) used[v] = 1;
    for (uint32_t v = 0; v < a.vertex_count; ++v)
      if (used[v]) samples->push_back(at(v));
  }
  const size_t n = a.triangles.size();
  std::vector<double> area(n);
  double total = 0;
  for (size_t t = 0; t < n; ++t) {
    const Triangle& tri = a.triangles[t];
    area[t] = 0.5 * (at(tri[1]) - at(tri[0])).cross(at(tri[2]) - at(tri[0])).norm();
    total += area[t];
  }
  const double count = std::max(0.0, options.samples_per_triangle * double(n));
  if (!(total > 0) || count == 0) return;
  constexpr double kAlpha1 = 0.7548776662466927, kAlpha2 = 0.5698402909980532;  // R2 sequence
  double cumulative = 0;
  uint64_t emitted = 0, serial = 0;
  for (size_t t = 0; t < n; ++t) {
    cumulative += area[t];
    const uint64_t upto = uint64_t(std::floor(cumulative / total * count + 0.5));
    const Triangle& tri = a.triangles[t];
    const Eigen::Vector3d o = at(tri[0]), e1 = at(tri[1]) - o, e2 = at(tri[2]) - o;
    for (; emitted < upto; ++emitted, ++serial) {
      double u = std::fmod(0.5 + kAlpha1 * double(serial + 1), 1.0);
      double v = std::fmod(0.5 + kAlpha2 * double(serial + 1), 1.0);
      if (u + v > 1) u = 1 - u, v = 1 - v;
      samples->push_back(o + u * e1 + v * e2);
    }
  }
}

OneSidedDistance Measure(const std::vector<Eigen::Vector3d>& samples, const metrics::TriangleBvh& bvh) {
  OneSidedDistance d;
  double sum = 0, sum2 = 0;
  int hint = -1;  // consecutive samples are close together: seed each query with the last answer
  for (const Eigen::Vector3d& s : samples) {
    double dist2 = bvh.SquaredDistance(s, nullptr, &hint);
    double dist = std::sqrt(dist2);
    sum += dist;
    sum2 += dist2;
    d.max = std::max(d.max, dist);
  }
  d.samples = samples.size();
  if (!samples.empty()) {
    d.mean = sum / double(samples.size());
    d.rms = std::sqrt(sum2 / double(samples.size()));
  }
  return d;
}

}  // namespace

double SurfaceDistance::rms() const { return std::max(ref_to_test.rms, test_to_ref.rms); }
double SurfaceDistance::max() const { return std::max(ref_to_test.max, test_to_ref.max); }

SurfaceDistance FrameSurfaceDistance(const Animation& ref, size_t ref_frame, const Animation& test, size_t test_frame,
                                     const SurfaceSamplingOptions& options) {
  SurfaceDistance result;
  std::vector<Eigen::Vector3d> samples;
  metrics::TriangleBvh test_bvh(test, test_frame), ref_bvh(ref, ref_frame);
  SampleSurface(ref, ref_frame, options, &samples);
  result.ref_to_test = Measure(samples, test_bvh);
  SampleSurface(test, test_frame, options, &samples);
  result.test_to_ref = Measure(samples, ref_bvh);
  return result;
}

}  // namespace meshwave
