#include <gtest/gtest.h>

#include "meshwave/procedural.h"
#include "meshwave/topology.h"

namespace meshwave {
namespace {

TEST(Topology, TorusHasGenusOne) {
  Animation a = MakeWavingTorus(16, 8, 2);
  TopologyStats t = ComputeTopology(a.vertex_count, a.triangles);
  EXPECT_EQ(t.components, 1u);
  EXPECT_EQ(t.boundary_loops, 0u);
  EXPECT_EQ(t.euler_characteristic, 0);
  EXPECT_EQ(t.genus, 1);
  EXPECT_EQ(t.edges, 3u * 16 * 8);
}

TEST(Topology, SphereAndGrid) {
  Animation s = MakeSphere(8, 12, 1.0);
  TopologyStats ts = ComputeTopology(s.vertex_count, s.triangles);
  EXPECT_EQ(ts.euler_characteristic, 2);
  EXPECT_EQ(ts.genus, 0);
  EXPECT_EQ(ts.boundary_loops, 0u);
  Animation g = MakeGrid(5, 4, 1, 1, 0);
  TopologyStats tg = ComputeTopology(g.vertex_count, g.triangles);
  EXPECT_EQ(tg.boundary_loops, 1u);
  EXPECT_EQ(tg.boundary_edges, 2u * (5 + 4));
  EXPECT_EQ(tg.genus, 0);
}

TEST(Topology, HolesAndComponents) {
  Animation a = MakeWavingTorus(16, 8, 2);
  a.triangles.erase(a.triangles.begin() + 10);
  a.triangles.erase(a.triangles.begin() + 40);
  TopologyStats t = ComputeTopology(a.vertex_count, a.triangles);
  EXPECT_EQ(t.boundary_loops, 2u);
  EXPECT_EQ(t.genus, 1);
  // A second, disjoint copy: two components.
  const uint32_t n = a.vertex_count;
  const size_t tri = a.triangles.size();
  for (size_t i = 0; i < tri; ++i)
    a.triangles.push_back({a.triangles[i][0] + n, a.triangles[i][1] + n, a.triangles[i][2] + n});
  t = ComputeTopology(2 * n, a.triangles);
  EXPECT_EQ(t.components, 2u);
  EXPECT_EQ(t.boundary_loops, 4u);
  EXPECT_EQ(t.genus, 2);
  uint32_t count = 0;
  std::vector<uint32_t> labels = TriangleComponents(2 * n, a.triangles, &count);
  EXPECT_EQ(count, 2u);
  EXPECT_EQ(labels.front(), 0u);
  EXPECT_EQ(labels.back(), 1u);
}

TEST(Topology, CountsIsolatedVertices) {
  Animation g = MakeGrid(2, 2, 1, 1, 0);
  TopologyStats t = ComputeTopology(g.vertex_count + 3, g.triangles);
  EXPECT_EQ(t.isolated_vertices, 3u);
  EXPECT_EQ(t.vertices, g.vertex_count);
}

TEST(SameTriangleSet, IgnoresOrderAndRotationNotOrientation) {
  const std::vector<Triangle> a = {{0, 1, 2}, {2, 1, 3}};
  EXPECT_TRUE(SameTriangleSet(a, {{1, 3, 2}, {2, 0, 1}}));
  EXPECT_FALSE(SameTriangleSet(a, {{0, 2, 1}, {2, 1, 3}}));  // one triangle flipped
  EXPECT_FALSE(SameTriangleSet(a, {{0, 1, 2}}));
  EXPECT_FALSE(SameTriangleSet(a, {{0, 1, 2}, {0, 1, 2}}));
}

}  // namespace
}  // namespace meshwave
