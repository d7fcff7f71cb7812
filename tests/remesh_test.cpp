#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <set>

#include "meshwave/io.h"
#include "meshwave/metrics.h"
#include "meshwave/prepare.h"
#include "meshwave/procedural.h"
#include "meshwave/remesh.h"
#include "meshwave/topology.h"
#include "test_support.h"

namespace meshwave {
namespace {

// Checks the semiregular structure: counts per level, parent edges, valid barycentric maps.
void ExpectWellFormed(const SemiregularMesh& m, const Animation& input) {
  ASSERT_EQ(m.level_vertices.size(), m.levels + 1);
  ASSERT_EQ(m.level_triangles.size(), m.levels + 1);
  for (uint32_t j = 0; j < m.levels; ++j) {
    const TopologyStats s = ComputeTopology(m.level_vertices[j], m.level_triangles[j]);
    EXPECT_EQ(m.level_vertices[j + 1], m.level_vertices[j] + s.edges) << "level " << j;
    EXPECT_EQ(m.level_triangles[j + 1].size(), 4 * m.level_triangles[j].size()) << "level " << j;
    // Every new vertex of level j + 1 splits an edge of level j.
    std::set<std::pair<uint32_t, uint32_t>> edges;
    for (const Triangle& t : m.level_triangles[j])
      for (int k = 0; k < 3; ++k) edges.insert(std::minmax(t[k], t[(k + 1) % 3]));
    for (uint32_t v = m.level_vertices[j]; v < m.level_vertices[j + 1]; ++v) {
      const auto& e = m.parent_edge[v - m.level_vertices[0]];
      EXPECT_TRUE(edges.count(std::minmax(e[0], e[1]))) << "vertex " << v;
    }
  }
  ASSERT_EQ(m.source_triangle.size(), m.vertex_count());
  for (uint32_t v = 0; v < m.vertex_count(); ++v) {
    ASSERT_LT(m.source_triangle[v], input.triangles.size());
    const auto& b = m.source_bary[v];
    EXPECT_GE(std::min({b[0], b[1], b[2]}), 0.0f);
    EXPECT_NEAR(b[0] + b[1] + b[2], 1.0f, 1e-5f);
  }
  ASSERT_EQ(m.original_face.size(), input.vertex_count);
  for (uint32_t v = 0; v < input.vertex_count; ++v) {
    ASSERT_LT(m.original_face[v], m.finest().size()) << "input vertex " << v << " not located";
    const auto& b = m.original_bary[v];
    EXPECT_GE(std::min({b[0], b[1], b[2]}), -1e-6f);
    EXPECT_NEAR(b[0] + b[1] + b[2], 1.0f, 1e-5f);
  }
}

void ExpectSameTopology(const SemiregularMesh& m, const Animation& input) {
  const TopologyStats a = ComputeTopology(input.vertex_count, input.triangles);
  const TopologyStats b = ComputeTopology(m.vertex_count(), m.finest());
  EXPECT_EQ(b.components, a.components);
  EXPECT_EQ(b.boundary_loops, a.boundary_loops);
  EXPECT_EQ(b.genus, a.genus);
  EXPECT_EQ(b.non_manifold_edges, 0u);
  EXPECT_EQ(b.non_manifold_vertices, 0u);
}

TEST(AffineMotion, RecoversARigidMotionAndTheAverageIsFrameZero) {
  Animation a = MakeWavingTorus(24, 12, 1);
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d shift(0.3, -1.0, 2.0);
  a.positions.resize(a.positions.size() * 2);
  for (uint32_t v = 0; v < a.vertex_count; ++v) {
    Eigen::Vector3d p(a.vertex(0, v)[0], a.vertex(0, v)[1], a.vertex(0, v)[2]);
    Eigen::Vector3d q = r * p + shift;
    for (int k = 0; k < 3; ++k) a.frame(1)[3 * v + k] = float(q[k]);
  }
  MotionOptions options;
  options.regularization = 0;
  const AffineMotion m = EstimateAffineMotion(a, options);
  for (uint32_t v = 0; v < a.vertex_count; v += 37)
    for (int row = 0; row < 3; ++row) {
      for (int col = 0; col < 3; ++col) EXPECT_NEAR(m.at(1, v)[4 * row + col], r(row, col), 1e-4);
      EXPECT_NEAR(m.at(1, v)[4 * row + 3], shift[row], 1e-4);
    }
  const std::vector<float> average = AverageCompensatedFrame(a, m);
  for (size_t i = 0; i < average.size(); ++i) EXPECT_NEAR(average[i], a.positions[i], 1e-4);
}

TEST(Remesh, WithoutSimplificationReproducesTheInputExactly) {
  Animation a = MakeWavingTorus(16, 8, 4);
  RemeshOptions options;
  options.levels = 0;
  options.base_vertices = a.vertex_count;
  Result<Remeshed> r = RemeshAnimation(a, options);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->mesh.vertex_count(), a.vertex_count);
  Result<double> kg = KarniGotsmanError(a, ResampleOnInput(r->mesh, r->animation, a));
  ASSERT_TRUE(kg.ok());
  EXPECT_LT(*kg, 1e-4);
}

TEST(Remesh, TorusKeepsItsTopologyThroughTheLevels) {
  // Simplified down to the target (the default error bound stops early on this coarse torus).
  Animation a = MakeWavingTorus(48, 16, 3);
  RemeshOptions options;
  options.levels = 3;
  options.max_simplification_error = 0;
  Result<Remeshed> r = RemeshAnimation(a, options);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ExpectWellFormed(r->mesh, a);
  ExpectSameTopology(r->mesh, a);
  EXPECT_GE(r->mesh.level_vertices[0], 7u);  // a torus needs at least 7 vertices
  EXPECT_LT(r->mesh.level_vertices[0], a.vertex_count / 4);
}

TEST(Remesh, SmoothingKeepsTheStructureValid) {
  Animation a = MakeWavingTorus(48, 16, 3);
  RemeshOptions options;
  options.levels = 2;
  options.smoothing_iterations = 3;
  Result<Remeshed> r = RemeshAnimation(a, options);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ExpectWellFormed(r->mesh, a);
  ExpectSameTopology(r->mesh, a);
}

TEST(Remesh, SnappedInputVerticesResampleExactly) {
  Animation a = MakeWavingTorus(48, 16, 4);
  RemeshOptions options;
  options.levels = 2;
  RemeshReport report;
  Result<Remeshed> r = RemeshAnimation(a, options, &report);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ExpectWellFormed(r->mesh, a);
  ExpectSameTopology(r->mesh, a);
  const uint32_t movable = a.vertex_count - r->mesh.level_vertices[0];
  EXPECT_GT(report.snapped_vertices, movable / 2);
  EXPECT_LE(report.snapped_vertices, movable);
  // A snapped input vertex sits on a corner of its face, and that corner follows it in every frame.
  const Animation back = ResampleOnInput(r->mesh, r->animation, a);
  uint32_t exact = 0;
  for (uint32_t v = 0; v < a.vertex_count; ++v) {
    const auto& b = r->mesh.original_bary[v];
    if (!(b[0] == 1.f || b[1] == 1.f || b[2] == 1.f)) continue;
    for (size_t f = 0; f < a.frame_count(); ++f)
      for (int k = 0; k < 3; ++k) ASSERT_NEAR(back.vertex(f, v)[k], a.vertex(f, v)[k], 1e-5f) << "vertex " << v << " frame " << f;
    ++exact;
  }
  EXPECT_GE(exact, report.snapped_vertices);
  // Without snapping, resampling is not exact.
  options.snap_input_vertices = false;
  Result<Remeshed> plain = RemeshAnimation(a, options);
  ASSERT_TRUE(plain.ok());
  const Result<double> kg_snap = KarniGotsmanError(a, back);
  const Result<double> kg_plain = KarniGotsmanError(a, ResampleOnInput(plain->mesh, plain->animation, a));
  ASSERT_TRUE(kg_snap.ok() && kg_plain.ok());
  EXPECT_LT(*kg_snap, *kg_plain);
}

TEST(Remesh, DiscAndTwoComponents) {
  // A grid (one boundary loop) and a sphere, far apart, in one animation.
  Animation grid = MakeGrid(20, 20, 1, 1, 0, 2), sphere = MakeSphere(12, 24, 0.3, 2);
  Animation both = grid;
  both.vertex_count = grid.vertex_count + sphere.vertex_count;
  for (const Triangle& t : sphere.triangles)
    both.triangles.push_back({t[0] + grid.vertex_count, t[1] + grid.vertex_count, t[2] + grid.vertex_count});
  both.positions.clear();
  for (size_t f = 0; f < 2; ++f) {
    both.positions.insert(both.positions.end(), grid.frame(f), grid.frame(f) + grid.vertex_count * 3);
    for (uint32_t v = 0; v < sphere.vertex_count; ++v)
      for (int k = 0; k < 3; ++k) both.positions.push_back(sphere.vertex(f, v)[k] + (k == 0 ? 3.0f : 0.0f));
  }
  RemeshOptions options;
  options.levels = 2;
  RemeshReport report;
  Result<Remeshed> r = RemeshAnimation(both, options, &report);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->mesh.base_components, 2u);
  ExpectWellFormed(r->mesh, both);
  ExpectSameTopology(r->mesh, both);
}

struct SharedRemeshCase {
  const char* path;
  double max_rms_percent, max_kg_percent;  // measured with the defaults, with margin
};
void PrintTo(const SharedRemeshCase& c, std::ostream* os) { *os << c.path; }

class SharedRemesh : public ::testing::TestWithParam<SharedRemeshCase> {};

TEST_P(SharedRemesh, DefaultRemeshIsWellFormedAndWithinBounds) {
  MESHWAVE_REQUIRE_DATA();
  const SharedRemeshCase& c = GetParam();
  Result<Animation> input = ReadAnimation(test::DataPath(c.path));
  ASSERT_TRUE(input.ok()) << input.status().ToString();
  Result<Animation> prepared = PrepareAnimation(*input);
  ASSERT_TRUE(prepared.ok()) << prepared.status().ToString();
  Result<Remeshed> r = RemeshAnimation(*prepared);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ExpectWellFormed(r->mesh, *prepared);
  ExpectSameTopology(r->mesh, *prepared);
  AnimationErrorOptions eo;
  eo.sampling.samples_per_triangle = 1;
  eo.frame_step = 16;
  Result<AnimationError> surface = CompareAnimations(*input, r->animation, eo);
  ASSERT_TRUE(surface.ok());
  EXPECT_LT(*surface->rms_percent_diag, c.max_rms_percent);
  Result<double> kg = KarniGotsmanError(*input, Unweld(ResampleOnInput(r->mesh, r->animation, *prepared)));
  ASSERT_TRUE(kg.ok());
  EXPECT_LT(*kg, c.max_kg_percent);
}

INSTANTIATE_TEST_SUITE_P(Data, SharedRemesh,
                         // Issue targets: RMS 0.02 %, KG 0.05 % (chickenCrossing 0.1 %).
                         ::testing::Values(SharedRemeshCase{"horse-gallop.pc2", 0.012, 0.05},
                                           SharedRemeshCase{"samba.pc2", 0.008, 0.02},
                                           SharedRemeshCase{"chickenCrossing.pc2", 0.025, 0.05},
                                           SharedRemeshCase{"pcow.pc2", 0.02, 0.05},
                                           SharedRemeshCase{"objseq/dolphin-md2", 0.3, 1.5}),
                         [](const auto& param_info) { return test::ParamName(param_info.param.path); });

// The remesh does not depend on the units: pcow (its first 40 frames) scaled
// by 1e-12 to 1e12 keeps the same base (587 vertices when this was written)
// and the same error. The simplification bound was on OpenMesh's
// area-weighted quadric error in squared units, and the face normals of
// binary32 overflowed past 1e9 units: the base grew with the units, to no
// simplification at all at 1000 times the size.
TEST(SharedRemesh, TheRemeshDoesNotDependOnTheUnits) {
  MESHWAVE_REQUIRE_DATA();
  Result<Animation> input = ReadAnimation(test::DataPath("pcow.pc2"));
  ASSERT_TRUE(input.ok()) << input.status().ToString();
  input->positions.resize(size_t(input->vertex_count) * 3 * 40);
  uint32_t base = 0;
  double rms = 0;
  for (double scale : {1.0, 1e-12, 1e-3, 1e3, 1e12}) {
    Animation a = *input;
    for (float& x : a.positions) x = float(double(x) * scale);
    Result<Remeshed> r = RemeshAnimation(a);
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    const uint32_t got = r->mesh.level_vertices[0];
    AnimationErrorOptions eo;
    eo.sampling.samples_per_triangle = 1;
    eo.frame_step = 8;
    Result<AnimationError> e = CompareAnimations(a, r->animation, eo);
    ASSERT_TRUE(e.ok());
    const double got_rms = *e->rms_percent_diag;
    std::printf("pcow x %g: %u base vertices, RMS %.5f %% of the diagonal\n", scale, got, got_rms);
    if (scale == 1.0) {
      base = got, rms = got_rms;
      continue;
    }
    EXPECT_EQ(got, base) << "x " << scale;
    EXPECT_NEAR(got_rms, rms, 0.01 * rms) << "x " << scale;
  }
}

TEST(SharedRemeshTracking, SurfaceTrackingBeatsAffineOnHorse) {
  MESHWAVE_REQUIRE_DATA();
  Result<Animation> input = ReadAnimation(test::DataPath("horse-gallop.pc2"));
  ASSERT_TRUE(input.ok());
  RemeshOptions options;
  options.levels = 3;
  auto rms = [&](Tracking tracking) {
    options.tracking = tracking;
    Result<Remeshed> r = RemeshAnimation(*input, options);
    EXPECT_TRUE(r.ok());
    AnimationErrorOptions eo;
    eo.sampling.samples_per_triangle = 1;
    eo.frame_step = 8;
    return *CompareAnimations(*input, r->animation, eo)->rms_percent_diag;
  };
  const double surface = rms(Tracking::kSurface), affine = rms(Tracking::kAffine);
  EXPECT_LT(surface, affine);
}

}  // namespace
}  // namespace meshwave
