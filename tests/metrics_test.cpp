#include <gtest/gtest.h>

#include <cmath>

#include "../codec/metrics/triangle_bvh.h"
#include "meshwave/metrics.h"
#include "meshwave/procedural.h"

namespace meshwave {
namespace {

using Eigen::Vector3d;

TEST(ClosestPoint, CoversFaceEdgeAndVertexRegions) {
  const Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_TRUE(metrics::ClosestPointOnTriangle(Vector3d(0.2, 0.2, 5), a, b, c).isApprox(Vector3d(0.2, 0.2, 0)));
  EXPECT_TRUE(metrics::ClosestPointOnTriangle(Vector3d(-1, -1, 1), a, b, c).isApprox(a));
  EXPECT_TRUE(metrics::ClosestPointOnTriangle(Vector3d(3, -0.5, 0), a, b, c).isApprox(b));
  EXPECT_TRUE(metrics::ClosestPointOnTriangle(Vector3d(0.5, -2, 0), a, b, c).isApprox(Vector3d(0.5, 0, 0)));
  EXPECT_TRUE(metrics::ClosestPointOnTriangle(Vector3d(1, 1, 0), a, b, c).isApprox(Vector3d(0.5, 0.5, 0)));
  // Collinear triangle: nearest point on its longest edge.
  EXPECT_TRUE(metrics::ClosestPointOnTriangle(Vector3d(1, 1, 0), a, b, Vector3d(2, 0, 0)).isApprox(Vector3d(1, 0, 0)));
}

TEST(ClosestPoint, BvhMatchesBruteForce) {
  Animation s = MakeSphere(10, 14, 1.0, 1);
  metrics::TriangleBvh bvh(s, 0);
  for (int i = 0; i < 200; ++i) {
    Vector3d p(std::sin(i * 1.3) * 1.7, std::cos(i * 0.7) * 1.2, std::sin(i * 0.37) * 0.9);
    double brute = 1e300;
    for (const Triangle& t : s.triangles) {
      auto at = [&](uint32_t v) { return Vector3d(s.vertex(0, v)[0], s.vertex(0, v)[1], s.vertex(0, v)[2]); };
      brute = std::min(brute, (metrics::ClosestPointOnTriangle(p, at(t[0]), at(t[1]), at(t[2])) - p).squaredNorm());
    }
    EXPECT_NEAR(bvh.SquaredDistance(p), brute, 1e-12);
  }
}

TEST(SurfaceDistance, OffsetPlanesAreTheOffsetApart) {
  // Same xy extent, 0.25 apart: every sample is exactly 0.25 from the other plane.
  Animation lower = MakeGrid(10, 10, 2, 2, 0.0, 1), upper = MakeGrid(7, 5, 2, 2, 0.25, 1);
  SurfaceDistance d = FrameSurfaceDistance(lower, 0, upper, 0);
  EXPECT_NEAR(d.ref_to_test.rms, 0.25, 1e-6);
  EXPECT_NEAR(d.ref_to_test.max, 0.25, 1e-6);
  EXPECT_NEAR(d.test_to_ref.rms, 0.25, 1e-6);
  EXPECT_NEAR(d.rms(), 0.25, 1e-6);
  EXPECT_GT(d.ref_to_test.samples, lower.vertex_count);
}

TEST(SurfaceDistance, ConcentricSpheresDifferByTheRadii) {
  Animation inner = MakeSphere(48, 96, 1.0, 1), outer = MakeSphere(48, 96, 1.2, 1);
  SurfaceDistance d = FrameSurfaceDistance(inner, 0, outer, 0);
  // Up to the tessellation's sagitta (1 - cos(pi / 48) ~ 0.002 of the radius).
  EXPECT_NEAR(d.rms(), 0.2, 0.005);
  EXPECT_NEAR(d.max(), 0.2, 0.005);
}

TEST(SurfaceDistance, MissingPartShowsInOneDirectionOnly) {
  // Test covers only x in [0, 1] of the reference's [0, 2]: the reference's far corner is sqrt(1) away.
  Animation ref = MakeGrid(8, 8, 2, 1, 0, 1), test = MakeGrid(4, 8, 1, 1, 0, 1);
  SurfaceDistance d = FrameSurfaceDistance(ref, 0, test, 0);
  EXPECT_NEAR(d.ref_to_test.max, 1.0, 1e-6);
  EXPECT_GT(d.ref_to_test.rms, 0.3);
  EXPECT_LT(d.test_to_ref.max, 1e-9);
  EXPECT_DOUBLE_EQ(d.max(), d.ref_to_test.max);
}

// Applies p' = scale * (p - c_f) + c_f + shift to every frame (c_f = frame centroid).
Animation Transformed(const Animation& a, double scale, const Vector3d& shift) {
  Animation b = a;
  for (size_t f = 0; f < a.frame_count(); ++f) {
    Vector3d c(0, 0, 0);
    for (uint32_t v = 0; v < a.vertex_count; ++v) c += Vector3d(a.vertex(f, v)[0], a.vertex(f, v)[1], a.vertex(f, v)[2]);
    c /= double(a.vertex_count);
    for (uint32_t v = 0; v < a.vertex_count; ++v)
      for (int k = 0; k < 3; ++k) b.frame(f)[3 * v + k] = float(scale * (a.vertex(f, v)[k] - c[k]) + c[k] + shift[k]);
  }
  return b;
}

TEST(KarniGotsman, ScaledCopyAboutCentroidGivesTheScaleChange) {
  Animation a = MakeWavingTorus(16, 8, 6);
  Result<double> kg = KarniGotsmanError(a, Transformed(a, 1.02, Vector3d::Zero()));
  ASSERT_TRUE(kg.ok());
  EXPECT_NEAR(*kg, 2.0, 1e-4);
}

TEST(KarniGotsman, TranslatedCopyMatchesClosedForm) {
  Animation a = MakeWavingTorus(16, 8, 6);
  const Vector3d t(0.01, -0.02, 0.005);
  double den = 0;
  for (size_t f = 0; f < a.frame_count(); ++f) {
    Vector3d c(0, 0, 0);
    for (uint32_t v = 0; v < a.vertex_count; ++v) c += Vector3d(a.vertex(f, v)[0], a.vertex(f, v)[1], a.vertex(f, v)[2]);
    c /= double(a.vertex_count);
    for (uint32_t v = 0; v < a.vertex_count; ++v)
      den += (Vector3d(a.vertex(f, v)[0], a.vertex(f, v)[1], a.vertex(f, v)[2]) - c).squaredNorm();
  }
  const double expected = 100 * std::sqrt(double(a.frame_count() * a.vertex_count) * t.squaredNorm() / den);
  Result<double> kg = KarniGotsmanError(a, Transformed(a, 1.0, t));
  ASSERT_TRUE(kg.ok());
  EXPECT_NEAR(*kg, expected, 1e-3 * expected);
  EXPECT_FALSE(KarniGotsmanError(a, MakeWavingTorus(8, 8, 6)).ok());
}

TEST(Sted, RigidTranslationAndUniformScaleHaveNoSpatialError) {
  Animation a = MakeWavingTorus(16, 8, 6);
  Result<StedResult> moved = SpatioTemporalEdgeDifference(a, Transformed(a, 1.0, Vector3d(0.1, 0, 0)));
  ASSERT_TRUE(moved.ok());
  EXPECT_NEAR(moved->spatial, 0, 1e-5);
  EXPECT_NEAR(moved->temporal, 0, 1e-5);
  Result<StedResult> scaled = SpatioTemporalEdgeDifference(a, Transformed(a, 1.05, Vector3d::Zero()));
  ASSERT_TRUE(scaled.ok());
  EXPECT_NEAR(scaled->spatial, 0, 1e-5);
  EXPECT_GT(scaled->temporal, 1e-4);  // the motion itself is scaled
}

TEST(Sted, GrowsWithNoise) {
  Animation a = MakeWavingTorus(16, 8, 6);
  auto noisy = [&](double amp) {
    Animation b = a;
    for (size_t i = 0; i < b.positions.size(); ++i) b.positions[i] += float(amp * std::sin(double(i) * 12.9898));
    return *SpatioTemporalEdgeDifference(a, b);
  };
  StedResult small = noisy(1e-4), large = noisy(1e-3);
  EXPECT_GT(small.sted, 0);
  EXPECT_GT(large.sted, 5 * small.sted);
  EXPECT_GT(large.spatial, 0);
  EXPECT_GT(large.temporal, 0);
}

TEST(CompareAnimations, SelfComparisonIsZeroAndCountsFrames) {
  Animation a = MakeWavingTorus(16, 8, 5);
  AnimationErrorOptions options;
  int calls = 0;
  options.progress = [&calls](double) { return ++calls > 0; };
  Result<AnimationError> e = CompareAnimations(a, a, options);
  ASSERT_TRUE(e.ok());
  EXPECT_EQ(e->frames, 5u);
  EXPECT_EQ(calls, 5);
  EXPECT_LT(*e->rms_percent_diag, 1e-9);
  EXPECT_DOUBLE_EQ(*e->kg_percent, 0.0);
  EXPECT_DOUBLE_EQ(*e->sted, 0.0);
}

TEST(CompareAnimations, OffsetGridGivesOffsetInPercentOfDiagonal) {
  Animation a = MakeGrid(6, 6, 3, 4, 0, 3), b = MakeGrid(6, 6, 3, 4, 0.05, 3);
  Result<AnimationError> e = CompareAnimations(a, b);
  ASSERT_TRUE(e.ok());
  EXPECT_NEAR(e->diagonal, 5.0, 1e-9);
  EXPECT_NEAR(*e->rms_percent_diag, 1.0, 1e-5);
  EXPECT_NEAR(*e->hausdorff_percent_diag, 1.0, 1e-5);
}

TEST(CompareAnimations, CancelsWhenAsked) {
  Animation a = MakeWavingTorus(16, 8, 8);
  AnimationErrorOptions options;
  options.threads = 1;
  options.progress = [](double) { return false; };
  EXPECT_EQ(CompareAnimations(a, a, options).status().code(), StatusCode::kCancelled);
}

TEST(CompareAnimations, DifferentConnectivityGivesSurfaceMetricsOnly) {
  Animation a = MakeSphere(20, 30, 1.0, 2), b = MakeSphere(24, 36, 1.0, 2);
  Result<AnimationError> e = CompareAnimations(a, b);
  ASSERT_TRUE(e.ok());
  EXPECT_FALSE(e->kg_percent.has_value());
  EXPECT_FALSE(e->sted.has_value());
  EXPECT_LT(*e->rms_percent_diag, 0.5);
}

}  // namespace
}  // namespace meshwave
