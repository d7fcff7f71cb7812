// The real animations in ../shared/data: every file loads with the counts its
// README gives, the glTF bakes match their rest pose and move as their clips say.
#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstring>
#include <set>

#include "meshwave/decoder.h"
#include "meshwave/encoder.h"
#include "meshwave/io.h"
#include "meshwave/metrics.h"
#include "meshwave/prepare.h"
#include "meshwave/topology.h"
#include "test_support.h"

namespace meshwave {
namespace {

using test::DataPath;

struct SequenceCase {
  const char* path;
  uint32_t vertices, triangles, frames, components, boundary_loops;
};

void PrintTo(const SequenceCase& c, std::ostream* os) { *os << c.path; }

class SharedSequences : public ::testing::TestWithParam<SequenceCase> {};

TEST_P(SharedSequences, LoadWithReadmeCounts) {
  MESHWAVE_REQUIRE_DATA();
  const SequenceCase& c = GetParam();
  Result<Animation> a = ReadAnimation(DataPath(c.path));
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  EXPECT_EQ(a->vertex_count, c.vertices);
  EXPECT_EQ(a->triangles.size(), c.triangles);
  EXPECT_EQ(a->frame_count(), c.frames);
  TopologyStats t = ComputeTopology(a->vertex_count, a->triangles);
  EXPECT_EQ(t.components, c.components);
  EXPECT_EQ(t.boundary_loops, c.boundary_loops);
  ValidationReport r = ValidateAnimation(*a);
  EXPECT_TRUE(r.ok());
  Result<Animation> p = PrepareAnimation(*a);
  ASSERT_TRUE(p.ok()) << p.status().ToString();
  TopologyStats tp = ComputeTopology(p->vertex_count, p->triangles);
  EXPECT_EQ(tp.non_manifold_edges, 0u);
  EXPECT_EQ(tp.non_manifold_vertices, 0u);
  EXPECT_TRUE(test::SameAnimation(Unweld(*p), *a));
}

INSTANTIATE_TEST_SUITE_P(
    Readme, SharedSequences,
    ::testing::Values(SequenceCase{"horse-gallop.pc2", 8431, 16843, 48, 1, 2},
                      SequenceCase{"samba.pc2", 9971, 19938, 175, 1, 0},
                      SequenceCase{"chickenCrossing.pc2", 3030, 5664, 400, 41, 31},
                      SequenceCase{"pcow.pc2", 2904, 5804, 204, 1, 0},
                      SequenceCase{"objseq/dolphin-md2", 324, 500, 59, 4, 8}),
    [](const auto& param_info) { return test::ParamName(param_info.param.path); });

TEST(SharedData, NonManifoldHorseIsReportedRepairedOrRejected) {
  MESHWAVE_REQUIRE_DATA();
  Result<Animation> a = ReadAnimation(DataPath("objseq/horse-md2-nonmanifold"));
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  EXPECT_EQ(a->vertex_count, 346u);
  EXPECT_EQ(a->frame_count(), 12u);
  ValidationReport r = ValidateAnimation(*a);
  EXPECT_EQ(r.non_manifold_edges, 3u);
  PrepareOptions reject;
  reject.non_manifold = NonManifoldPolicy::kReject;
  Result<Animation> rejected = PrepareAnimation(*a, reject);
  ASSERT_FALSE(rejected.ok());
  for (const auto& e : r.non_manifold_edge_list)
    EXPECT_NE(rejected.status().message().find(std::to_string(e[0]) + "-" + std::to_string(e[1])), std::string::npos)
        << rejected.status().message();
  PrepareReport rep;
  Result<Animation> repaired = PrepareAnimation(*a, {}, &rep);
  ASSERT_TRUE(repaired.ok()) << repaired.status().ToString();
  EXPECT_GT(rep.split_vertices, 0u);
  TopologyStats t = ComputeTopology(repaired->vertex_count, repaired->triangles);
  EXPECT_EQ(t.non_manifold_edges, 0u);
  EXPECT_EQ(t.non_manifold_vertices, 0u);
  EXPECT_TRUE(test::SameAnimation(Unweld(*repaired), *a));  // nothing lost
}

struct GltfCase {
  const char* path;
  uint32_t vertices;
  size_t parts;
};

void PrintTo(const GltfCase& c, std::ostream* os) { *os << c.path; }

class SharedGltf : public ::testing::TestWithParam<GltfCase> {};

TEST_P(SharedGltf, BakesWithReadmeCountsAndMoves) {
  MESHWAVE_REQUIRE_DATA();
  const GltfCase& c = GetParam();
  Result<Animation> a = ReadAnimation(DataPath(std::string("gltf/") + c.path));
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  EXPECT_EQ(a->vertex_count, c.vertices);
  EXPECT_EQ(a->parts.size(), c.parts);
  EXPECT_GE(a->frame_count(), 2u);
  EXPECT_TRUE(ValidateAnimation(*a).ok());
  // Every clip here moves its geometry.
  double moved = 0;
  for (size_t f = 1; f < a->frame_count(); ++f)
    for (uint32_t v = 0; v < a->vertex_count; ++v)
      for (int k = 0; k < 3; ++k) moved = std::max(moved, double(std::fabs(a->vertex(f, v)[k] - a->vertex(0, v)[k])));
  EXPECT_GT(moved, 0.01 * FrameBoundingBox(*a, 0).diagonal());
  Result<Animation> p = PrepareAnimation(*a);
  ASSERT_TRUE(p.ok()) << p.status().ToString();
  EXPECT_TRUE(test::SameAnimation(Unweld(*p), *a));
}

// What a user does first: encode with the defaults, decode onto their own mesh.
TEST_P(SharedGltf, EncodesWithDefaultsAndDecodesOntoItsMesh) {
  MESHWAVE_REQUIRE_DATA();
  Result<Animation> a = ReadAnimation(DataPath(std::string("gltf/") + GetParam().path));
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  Result<std::vector<uint8_t>> bytes = Encoder(EncoderSettings{}).Encode(*a);
  ASSERT_TRUE(bytes.ok()) << bytes.status().ToString();
  DecodeOptions o;
  o.original_connectivity = true;
  Result<Animation> dec = Decoder(o).Decode(*bytes);
  ASSERT_TRUE(dec.ok()) << dec.status().ToString();
  ASSERT_EQ(dec->vertex_count, a->vertex_count);
  ASSERT_EQ(dec->frame_count(), a->frame_count());
  EXPECT_TRUE(SameTriangleSet(dec->triangles, a->triangles));
  Result<double> kg = KarniGotsmanError(*a, *dec);
  ASSERT_TRUE(kg.ok()) << kg.status().ToString();
  EXPECT_LT(*kg, 0.05);
}

INSTANTIATE_TEST_SUITE_P(Readme, SharedGltf,
                         ::testing::Values(GltfCase{"CesiumMan.gltf", 3273, 1}, GltfCase{"Fox.glb", 1728, 1},
                                           GltfCase{"RobotExpressive.glb", 7214, 19},
                                           GltfCase{"AnimatedMorphSphere/AnimatedMorphSphere.gltf", 1876, 1},
                                           GltfCase{"AnimatedMorphCube/AnimatedMorphCube.gltf", 24, 1},
                                           GltfCase{"SimpleMorph/SimpleMorph.gltf", 3, 1},
                                           GltfCase{"MorphStressTest/MorphStressTest.gltf", 1528, 2},
                                           GltfCase{"SimpleSkin.gltf", 10, 1}),
                         [](const auto& param_info) {
                           std::string n = param_info.param.path;
                           n = n.substr(n.find_last_of('/') + 1);
                           return n.substr(0, n.find('.'));
                         });

// Independent reading of a float accessor (tightly packed or strided, no sparse) for the checks below.
std::vector<float> RawFloats(const tinygltf::Model& m, int accessor) {
  const tinygltf::Accessor& a = m.accessors[size_t(accessor)];
  const tinygltf::BufferView& view = m.bufferViews[size_t(a.bufferView)];
  const int comps = tinygltf::GetNumComponentsInType(uint32_t(a.type));
  const size_t stride = view.byteStride ? view.byteStride : size_t(comps) * 4;
  std::vector<float> out(a.count * size_t(comps));
  const unsigned char* base = m.buffers[size_t(view.buffer)].data.data() + view.byteOffset + a.byteOffset;
  for (size_t i = 0; i < a.count; ++i) std::memcpy(&out[i * size_t(comps)], base + i * stride, size_t(comps) * 4);
  return out;
}

tinygltf::Model LoadModel(const std::string& path) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warn;
  EXPECT_TRUE(loader.LoadASCIIFromFile(&model, &err, &warn, path)) << err;
  return model;
}

TEST(SharedGltfBake, MorphSphereFollowsItsWeightKeys) {
  MESHWAVE_REQUIRE_DATA();
  const std::string path = DataPath("gltf/AnimatedMorphSphere/AnimatedMorphSphere.gltf");
  tinygltf::Model m = LoadModel(path);
  const tinygltf::Primitive& prim = m.meshes[0].primitives[0];
  const std::vector<float> base = RawFloats(m, prim.attributes.at("POSITION"));
  const std::vector<float> d0 = RawFloats(m, prim.targets[0].at("POSITION"));
  const std::vector<float> d1 = RawFloats(m, prim.targets[1].at("POSITION"));
  const std::vector<float> times = RawFloats(m, m.animations[0].samplers[0].input);
  const std::vector<float> weights = RawFloats(m, m.animations[0].samplers[0].output);
  // The node places the mesh: rotation and scale, no parent.
  const tinygltf::Node& n = m.nodes[0];
  ASSERT_EQ(n.rotation.size(), 4u);
  const Eigen::Affine3d node = Eigen::Quaterniond(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]) *
                               Eigen::Scaling(n.scale[0], n.scale[1], n.scale[2]);
  // Bake at a rate that lands exactly on keys, so the expected shape is base + w . deltas of that key.
  ReadOptions opt;
  opt.gltf_fps = 1.0 / (double(times[1]) - double(times[0]));
  Result<Animation> a = ReadAnimation(path, opt);
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  ASSERT_GE(a->frame_count(), 100u);
  for (size_t key : {size_t(0), size_t(40), size_t(97)}) {
    const size_t frame = size_t(std::lround((times[key] - times[0]) * opt.gltf_fps));
    double worst = 0;
    for (uint32_t v = 0; v < a->vertex_count; ++v) {
      Eigen::Vector3d local;
      for (int k = 0; k < 3; ++k)
        local[k] = base[3 * v + k] + weights[2 * key] * d0[3 * v + k] + weights[2 * key + 1] * d1[3 * v + k];
      const Eigen::Vector3d expected = node * local;
      for (int k = 0; k < 3; ++k) worst = std::max(worst, std::fabs(expected[k] - a->vertex(frame, v)[k]));
    }
    EXPECT_LT(worst, 1e-4) << "key " << key << " (weights " << weights[2 * key] << ", " << weights[2 * key + 1] << ")";
  }
}

TEST(SharedGltfBake, CesiumManRestPoseIsTheBindPoseAndTheWalkLoops) {
  MESHWAVE_REQUIRE_DATA();
  const std::string path = DataPath("gltf/CesiumMan.gltf");
  tinygltf::Model m = LoadModel(path);
  const std::vector<float> rest = RawFloats(m, m.meshes[0].primitives[0].attributes.at("POSITION"));
  // The skeleton hangs under node 0 (a Z-up to Y-up matrix); the inverse bind
  // matrices undo the joints but not node 0, so the bind pose appears as M0 * POSITION.
  const tinygltf::Node& root = m.nodes[0];
  ASSERT_EQ(root.matrix.size(), 16u);
  std::vector<float> bind(rest.size());
  for (size_t v = 0; v < rest.size() / 3; ++v)
    for (size_t r = 0; r < 3; ++r) {
      double s = root.matrix[12 + r];
      for (size_t c = 0; c < 3; ++c) s += root.matrix[4 * c + r] * rest[3 * v + c];
      bind[3 * v + r] = float(s);
    }
  ReadOptions opt;
  opt.gltf_clip = "none";
  Result<Animation> still = ReadAnimation(path, opt);
  ASSERT_TRUE(still.ok()) << still.status().ToString();
  ASSERT_EQ(still->frame_count(), 1u);
  double worst = 0;
  for (size_t i = 0; i < bind.size(); ++i) worst = std::max(worst, double(std::fabs(bind[i] - still->positions[i])));
  EXPECT_LT(worst, 1e-5);  // includes the vertices whose stored weights do not sum to 1

  Result<Animation> a = ReadAnimation(path);
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  EXPECT_EQ(a->frame_count(), 61u);  // 2 s at 30 fps, both ends included
  auto frame = [&](size_t f) {
    Animation one = *a;
    one.positions.assign(a->frame(f), a->frame(f) + rest.size());
    return one;
  };
  const double diag = FrameBoundingBox(*still, 0).diagonal();
  // The walk cycle loops (last frame = first) and the legs move in between.
  EXPECT_LT(FrameSurfaceDistance(frame(0), 0, frame(60), 0).rms() / diag, 1e-4);
  EXPECT_GT(FrameSurfaceDistance(frame(0), 0, frame(15), 0).rms() / diag, 0.01);
}

TEST(SharedGltfBake, WeldingCesiumManSeamsGivesOneClosedSurface) {
  MESHWAVE_REQUIRE_DATA();
  Result<Animation> a = ReadAnimation(DataPath("gltf/CesiumMan.gltf"));
  ASSERT_TRUE(a.ok());
  Result<Animation> p = PrepareAnimation(*a);
  ASSERT_TRUE(p.ok());
  TopologyStats t = ComputeTopology(p->vertex_count, p->triangles);
  EXPECT_LT(p->vertex_count, a->vertex_count);
  EXPECT_EQ(t.components, 1u);
  EXPECT_EQ(t.boundary_loops, 0u);
  EXPECT_EQ(t.non_manifold_vertices, 0u);
}

TEST(SharedGltfBake, ClipSelectionByNameAndAll) {
  MESHWAVE_REQUIRE_DATA();
  ReadOptions opt;
  opt.gltf_clip = "Walk";
  Result<Animation> walk = ReadAnimation(DataPath("gltf/Fox.glb"), opt);
  ASSERT_TRUE(walk.ok()) << walk.status().ToString();
  opt.gltf_clip = "1";
  Result<Animation> by_index = ReadAnimation(DataPath("gltf/Fox.glb"), opt);
  ASSERT_TRUE(by_index.ok());
  EXPECT_TRUE(test::SameAnimation(*walk, *by_index));
  opt.gltf_clip = "Survey";
  Result<Animation> survey = ReadAnimation(DataPath("gltf/Fox.glb"), opt);
  ASSERT_TRUE(survey.ok());
  EXPECT_NE(survey->frame_count(), walk->frame_count());
  opt.gltf_clip = "Moonwalk";
  Status missing = ReadAnimation(DataPath("gltf/Fox.glb"), opt).status();
  EXPECT_EQ(missing.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(missing.message().find("Survey"), std::string::npos) << missing.message();
  opt.gltf_clip = "all";
  EXPECT_TRUE(ReadAnimation(DataPath("gltf/RobotExpressive.glb"), opt).ok());
}

// RobotExpressive: 19 primitives over 3 materials (Grey, Main, Black).
TEST(SharedGltfBake, PartsKeepTheirMaterialsThroughTheGltfWriter) {
  MESHWAVE_REQUIRE_DATA();
  ReadOptions opt;
  opt.gltf_clip = "all";
  Result<Animation> in = ReadAnimation(DataPath("gltf/RobotExpressive.glb"), opt);
  ASSERT_TRUE(in.ok()) << in.status().ToString();
  ASSERT_EQ(in->parts.size(), 19u);
  ASSERT_EQ(in->materials.size(), 3u);
  EXPECT_EQ(in->materials[0].name, "Grey");
  EXPECT_NEAR(in->materials[1].base_color[0], 0.5903, 1e-4);  // Main
  std::set<int> used;
  for (const InputPart& p : in->parts) used.insert(p.material);
  EXPECT_EQ(used, (std::set<int>{0, 1, 2}));
  test::TempDir dir;
  ASSERT_TRUE(WriteAnimation(*in, dir.path("r.glb")).ok());
  Result<Animation> back = ReadAnimation(dir.path("r.glb"));
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  ASSERT_EQ(back->vertex_count, in->vertex_count);
  ASSERT_EQ(back->frame_count(), in->frame_count());
  EXPECT_EQ(back->triangles, in->triangles);
  EXPECT_EQ(back->materials, in->materials);
  ASSERT_EQ(back->parts.size(), in->parts.size());
  for (size_t k = 0; k < in->parts.size(); ++k) {
    EXPECT_EQ(back->parts[k].first_vertex, in->parts[k].first_vertex) << k;
    EXPECT_EQ(back->parts[k].vertex_count, in->parts[k].vertex_count) << k;
    EXPECT_EQ(back->parts[k].triangle_count, in->parts[k].triangle_count) << k;
    EXPECT_EQ(back->parts[k].material, in->parts[k].material) << k;
  }
  double worst = 0;
  for (size_t i = 0; i < in->positions.size(); ++i) worst = std::max(worst, double(std::fabs(back->positions[i] - in->positions[i])));
  EXPECT_LT(worst, 1e-4);
}

// The shared glTF characters as OBJ sequences, as a user converts them: the
// robot's parts and materials and CesiumMan's UVs come back from the files.
TEST(SharedGltfBake, ObjSequencesKeepPartsMaterialsAndUvs) {
  MESHWAVE_REQUIRE_DATA();
  ReadOptions opt;
  opt.gltf_clip = "0";
  Result<Animation> robot = ReadAnimation(DataPath("gltf/RobotExpressive.glb"), opt);
  ASSERT_TRUE(robot.ok()) << robot.status().ToString();
  robot->positions.resize(size_t(robot->vertex_count) * 3 * 4);  // four frames are enough
  test::TempDir dir;
  ASSERT_TRUE(WriteAnimation(*robot, dir.path("robot/")).ok());
  Result<Animation> back = ReadAnimation(dir.path("robot"));
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->positions, robot->positions);
  EXPECT_EQ(back->triangles, robot->triangles);
  ASSERT_EQ(back->parts.size(), 19u);
  for (size_t k = 0; k < robot->parts.size(); ++k) {
    EXPECT_EQ(back->parts[k].name, robot->parts[k].name) << k;
    EXPECT_EQ(back->parts[k].first_vertex, robot->parts[k].first_vertex) << k;
    EXPECT_EQ(back->parts[k].material, robot->parts[k].material) << k;
  }
  ASSERT_EQ(back->materials.size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(back->materials[k].name, robot->materials[k].name);
    EXPECT_EQ(back->materials[k].base_color, robot->materials[k].base_color);
    EXPECT_EQ(back->materials[k].metallic, robot->materials[k].metallic);
    EXPECT_EQ(back->materials[k].roughness, robot->materials[k].roughness);
  }

  Result<Animation> cesium = ReadAnimation(DataPath("gltf/CesiumMan.gltf"));
  ASSERT_TRUE(cesium.ok()) << cesium.status().ToString();
  cesium->positions.resize(size_t(cesium->vertex_count) * 3 * 4);
  ASSERT_TRUE(WriteAnimation(*cesium, dir.path("cesium/")).ok());
  Result<Animation> man = ReadAnimation(dir.path("cesium"));
  ASSERT_TRUE(man.ok()) << man.status().ToString();
  ASSERT_EQ(man->vertex_count, cesium->vertex_count);
  ASSERT_EQ(man->attributes.size(), 1u);
  EXPECT_EQ(man->attributes[0].name, "TEXCOORD_0");
  // The same (position in every frame, UV) vertices: the multiset of each vertex's key.
  auto keys = [](const Animation& a, const std::vector<float>& uv) {
    std::vector<std::vector<float>> k(a.vertex_count);
    for (uint32_t v = 0; v < a.vertex_count; ++v) {
      for (size_t f = 0; f < a.frame_count(); ++f) k[v].insert(k[v].end(), a.vertex(f, v), a.vertex(f, v) + 3);
      k[v].push_back(std::round(uv[2 * v] * 1e6f)), k[v].push_back(std::round(uv[2 * v + 1] * 1e6f));
    }
    std::sort(k.begin(), k.end());
    return k;
  };
  const VertexAttribute* uv = nullptr;
  for (const VertexAttribute& at : cesium->attributes)
    if (at.name == "TEXCOORD_0") uv = &at;
  ASSERT_NE(uv, nullptr);
  EXPECT_EQ(keys(*man, man->attributes[0].values), keys(*cesium, uv->values));
}

}  // namespace
}  // namespace meshwave
