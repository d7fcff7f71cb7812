#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "meshwave/prepare.h"
#include "meshwave/procedural.h"
#include "meshwave/topology.h"
#include "test_support.h"

namespace meshwave {
namespace {

// Two frames of a mesh given by frame-0 positions; frame 1 is frame 0 shifted by (1, 2, 3).
Animation TwoFrames(const std::vector<float>& p, const std::vector<Triangle>& t) {
  Animation a;
  a.vertex_count = uint32_t(p.size() / 3);
  a.triangles = t;
  a.positions = p;
  for (size_t i = 0; i < p.size(); ++i) a.positions.push_back(p[i] + float(1 + i % 3));
  return a;
}

TEST(Validate, ReportsFatalProblemsWithFrameAndElement) {
  Animation a = MakeWavingTorus(8, 4, 3);
  a.positions[(2 * a.vertex_count + 5) * 3 + 1] = std::numeric_limits<float>::quiet_NaN();
  ValidationReport r = ValidateAnimation(a);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.errors[0].find("frame 2 vertex 5: coordinate y is NaN"), std::string::npos) << r.errors[0];

  Animation b = MakeWavingTorus(8, 4, 3);
  b.triangles[7][2] = 999;
  r = ValidateAnimation(b);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.errors[0].find("triangle 7: vertex index 999"), std::string::npos) << r.errors[0];

  Animation single = MakeWavingTorus(8, 4, 1);
  EXPECT_FALSE(ValidateAnimation(single).ok());
  EXPECT_FALSE(ValidateAnimation(Animation()).ok());
  Result<Animation> p = PrepareAnimation(single);
  EXPECT_EQ(p.status().code(), StatusCode::kInvalidData);
}

TEST(Validate, DegenerateTrianglesAreReportedNotFatal) {
  // Triangle 1 is collinear, triangle 2 repeats an index.
  Animation a = TwoFrames({0, 0, 0, 1, 0, 0, 0, 1, 0, 2, 0, 0}, {{0, 1, 2}, {0, 1, 3}, {1, 1, 2}});
  ValidationReport r = ValidateAnimation(a);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.degenerate_triangles, 2u);
  EXPECT_EQ(r.repeated_index_triangles, 1u);
  PrepareReport rep;
  Result<Animation> p = PrepareAnimation(a, {}, &rep);
  ASSERT_TRUE(p.ok()) << p.status().ToString();
  EXPECT_EQ(rep.dropped_triangles, 1u);
  EXPECT_EQ(p->triangles.size(), 2u);
  EXPECT_EQ(p->input_triangles.size(), 3u);  // nothing lost from the input record
}

TEST(Weld, MergesOnlyVerticesThatCoincideInEveryFrame) {
  // Two triangles sharing an edge through duplicated vertices 3 = 1 and 4 = 2;
  // vertex 5 equals vertex 0 in frame 0 only.
  Animation a;
  a.vertex_count = 6;
  a.triangles = {{0, 1, 2}, {3, 5, 4}};
  std::vector<float> f0 = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 0, 0, 0, 1, 0, 0, 0, 0};
  std::vector<float> f1 = f0;
  f1[15] = 1;  // vertex 5 moves to (1, 1, 0) in frame 1
  a.positions = f0;
  a.positions.insert(a.positions.end(), f1.begin(), f1.end());
  PrepareReport rep;
  Result<Animation> p = PrepareAnimation(a, {}, &rep);
  ASSERT_TRUE(p.ok()) << p.status().ToString();
  EXPECT_EQ(rep.welded_vertices, 2u);
  EXPECT_EQ(p->vertex_count, 4u);
  EXPECT_EQ(p->input_to_vertex[3], p->input_to_vertex[1]);
  EXPECT_EQ(p->input_to_vertex[4], p->input_to_vertex[2]);
  EXPECT_NE(p->input_to_vertex[5], p->input_to_vertex[0]);
  TopologyStats t = ComputeTopology(p->vertex_count, p->triangles);
  EXPECT_EQ(t.components, 1u);
  EXPECT_TRUE(test::SameAnimation(Unweld(*p), a));
}

TEST(NonManifold, SplitsABowtieVertex) {
  // Two triangles touching only at vertex 0.
  Animation a = TwoFrames({0, 0, 0, 1, 0, 0, 1, 1, 0, -1, 0, 0, -1, -1, 0}, {{0, 1, 2}, {0, 3, 4}});
  ValidationReport r = ValidateAnimation(a);
  EXPECT_EQ(r.non_manifold_vertices, 1u);
  EXPECT_EQ(r.non_manifold_vertex_list, std::vector<uint32_t>{0});
  PrepareReport rep;
  Result<Animation> p = PrepareAnimation(a, {}, &rep);
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(rep.split_vertices, 1u);
  EXPECT_EQ(p->vertex_count, 6u);
  TopologyStats t = ComputeTopology(p->vertex_count, p->triangles);
  EXPECT_EQ(t.non_manifold_vertices, 0u);
  EXPECT_EQ(t.components, 2u);
  EXPECT_TRUE(test::SameAnimation(Unweld(*p), a));
}

TEST(NonManifold, SplitsOrRejectsAFin) {
  // Three triangles on edge 0-1.
  Animation a = TwoFrames({0, 0, 0, 1, 0, 0, 0.5f, 1, 0, 0.5f, -1, 0, 0.5f, 0, 1},
                          {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}});
  ValidationReport r = ValidateAnimation(a);
  EXPECT_EQ(r.non_manifold_edges, 1u);
  ASSERT_EQ(r.non_manifold_edge_list.size(), 1u);
  EXPECT_EQ(r.non_manifold_edge_list[0], (std::array<uint32_t, 2>{0, 1}));
  PrepareOptions reject;
  reject.non_manifold = NonManifoldPolicy::kReject;
  Result<Animation> rejected = PrepareAnimation(a, reject);
  ASSERT_FALSE(rejected.ok());
  EXPECT_NE(rejected.status().message().find("0-1"), std::string::npos) << rejected.status().message();
  Result<Animation> split = PrepareAnimation(a);
  ASSERT_TRUE(split.ok()) << split.status().ToString();
  TopologyStats t = ComputeTopology(split->vertex_count, split->triangles);
  EXPECT_EQ(t.non_manifold_edges, 0u);
  EXPECT_EQ(t.non_manifold_vertices, 0u);
  EXPECT_TRUE(test::SameAnimation(Unweld(*split), a));
}

}  // namespace
}  // namespace meshwave
