// The input's parts and their materials (PART, spec 4.8): carried by the
// stream, handed out on the input's own mesh with its triangles grouped by
// part, written back to glTF as one primitive per part; hostile PART bytes rejected.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <random>
#include <set>

#include "../codec/encoder/part_chunk.h"
#include "../fuzz/repair_crc.h"
#include "meshwave/decoder.h"
#include "meshwave/encoder.h"
#include "meshwave/io.h"
#include "meshwave/meshwave_c.h"
#include "meshwave/procedural.h"
#include "test_support.h"

namespace meshwave {
namespace {

EncoderSettings Settings(EncodeMode mode) {
  EncoderSettings s;
  s.mode = mode;
  s.auto_mode = false;
  s.gop = 4;
  s.rate_bpvf = 8;
  s.vertex_base_vertices = 24;
  s.remesh.levels = 1;
  return s;
}

DecodeOptions Original(int lod = -1) {
  DecodeOptions o;
  o.original_connectivity = true;
  o.lod = lod;
  o.threads = 1;
  return o;
}

// Triangles as a set, each turned to start at its least corner (its orientation kept).
std::multiset<Triangle> TriangleSet(const std::vector<Triangle>& t) {
  std::multiset<Triangle> out;
  for (Triangle x : t) {
    while (x[0] > x[1] || x[0] > x[2]) x = {x[1], x[2], x[0]};
    out.insert(x);
  }
  return out;
}

// The parts of `out` are those of `in` (vertex blocks, materials), and each
// part's triangle range holds the triangles whose vertices are its own.
void ExpectSameParts(const Animation& in, const Animation& out) {
  EXPECT_EQ(out.materials, in.materials);
  ASSERT_EQ(out.parts.size(), in.parts.size());
  EXPECT_TRUE(TriangleSet(out.triangles) == TriangleSet(in.triangles));
  uint32_t triangles = 0;
  for (size_t k = 0; k < in.parts.size(); ++k) {
    const InputPart &a = in.parts[k], &b = out.parts[k];
    EXPECT_EQ(b.first_vertex, a.first_vertex) << k;
    EXPECT_EQ(b.vertex_count, a.vertex_count) << k;
    EXPECT_EQ(b.material, a.material) << k;
    EXPECT_EQ(b.first_triangle, triangles) << k;
    EXPECT_EQ(b.triangle_count, a.triangle_count) << k;
    for (uint32_t t = b.first_triangle; t < b.first_triangle + b.triangle_count && t < out.triangles.size(); ++t)
      for (uint32_t v : out.triangles[t]) ASSERT_TRUE(v >= b.first_vertex && v < b.first_vertex + b.vertex_count) << k;
    triangles += b.triangle_count;
  }
}

TEST(Parts, EveryModeHandsThemOutOnTheInputsMesh) {
  const Animation input = MakeTorusParts(4);
  ASSERT_EQ(input.parts.size(), 4u);
  EXPECT_EQ(input.parts[2].material, -1);  // a part without a material
  for (EncodeMode mode : {EncodeMode::kTemporal, EncodeMode::kSpatioTemporal, EncodeMode::kVertexHierarchy}) {
    SCOPED_TRACE(int(mode));
    Result<std::vector<uint8_t>> bytes = Encoder(Settings(mode)).Encode(input);
    ASSERT_TRUE(bytes.ok()) << bytes.status().ToString();
    ASSERT_TRUE(test::FindChunk(*bytes, "PART"));
    Result<Animation> out = Decoder(Original()).Decode(*bytes);
    ASSERT_TRUE(out.ok()) << out.status().ToString();
    ExpectSameParts(input, *out);
    // The stream decoder's mesh carries them too.
    StreamDecoder sd(Original());
    ASSERT_TRUE(sd.Push(bytes->data(), bytes->size(), [](uint32_t, const float*) { return true; }).ok());
    ASSERT_NE(sd.shape(), nullptr);
    ExpectSameParts(input, *sd.shape());
  }
}

TEST(Parts, OnlyOnTheInputsOwnMeshAtTheFinestLevel) {
  const Animation input = MakeTorusParts(3);
  Result<std::vector<uint8_t>> bytes = Encoder(Settings(EncodeMode::kVertexHierarchy)).Encode(input);
  ASSERT_TRUE(bytes.ok());
  Result<Animation> coarse = Decoder(Original(0)).Decode(*bytes);
  ASSERT_TRUE(coarse.ok());
  EXPECT_TRUE(coarse->parts.empty());
  EXPECT_TRUE(coarse->materials.empty());
  Result<Animation> hierarchy = Decoder(DecodeOptions()).Decode(*bytes);
  ASSERT_TRUE(hierarchy.ok());
  EXPECT_TRUE(hierarchy->parts.empty());
  // One part and no material: nothing to carry. No original connectivity: no PART.
  EXPECT_FALSE(test::FindChunk(*Encoder(Settings(EncodeMode::kVertexHierarchy)).Encode(MakeWavingTorus(16, 8, 12)), "PART"));
  EncoderSettings none = Settings(EncodeMode::kSpatioTemporal);
  none.original_connectivity = false;
  EXPECT_FALSE(test::FindChunk(*Encoder(none).Encode(input), "PART"));
}

TEST(Parts, GltfOutputKeepsEachPartsMaterial) {
  const Animation input = MakeTorusParts(3);
  Result<std::vector<uint8_t>> bytes = Encoder(Settings(EncodeMode::kVertexHierarchy)).Encode(input);
  ASSERT_TRUE(bytes.ok());
  Result<Animation> out = Decoder(Original()).Decode(*bytes);
  ASSERT_TRUE(out.ok());
  test::TempDir dir;
  for (const char* name : {"p.glb", "p.gltf"}) {
    SCOPED_TRACE(name);
    ASSERT_TRUE(WriteAnimation(*out, dir.path(name)).ok());
    Result<Animation> back = ReadAnimation(dir.path(name));
    ASSERT_TRUE(back.ok()) << back.status().ToString();
    EXPECT_TRUE(back->triangles == out->triangles);
    ExpectSameParts(input, *back);
  }
}

TEST(Parts, CApiHandsThemOut) {
  const Animation input = MakeTorusParts(3);
  Result<std::vector<uint8_t>> bytes = Encoder(Settings(EncodeMode::kVertexHierarchy)).Encode(input);
  ASSERT_TRUE(bytes.ok());
  mw_decoder_options options;
  mw_decoder_options_init(&options);
  options.original_connectivity = 1;
  mw_decoder* d = mw_decoder_create(&options);
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(mw_decoder_part_count(d), 0u);  // before the first GOP
  ASSERT_EQ(mw_decoder_push(d, bytes->data(), bytes->size(), [](void*, uint32_t, const float*, uint32_t) { return 1; }, nullptr),
            MW_OK)
      << mw_decoder_error_message(d);
  ASSERT_EQ(mw_decoder_part_count(d), 3u);
  ASSERT_EQ(mw_decoder_material_count(d), 2u);
  std::vector<uint32_t> triangles(size_t(mw_decoder_triangle_count(d)) * 3);
  ASSERT_EQ(mw_decoder_triangles(d, triangles.data()), MW_OK);
  for (uint32_t k = 0; k < 3; ++k) {
    mw_part p;
    const char* name = mw_decoder_part(d, k, &p);
    ASSERT_NE(name, nullptr);
    EXPECT_EQ(std::string(name), input.parts[k].name);
    EXPECT_EQ(p.first_vertex, input.parts[k].first_vertex);
    EXPECT_EQ(p.vertex_count, input.parts[k].vertex_count);
    EXPECT_EQ(p.triangle_count, input.parts[k].triangle_count);
    EXPECT_EQ(p.material, input.parts[k].material);
    for (uint32_t i = p.first_triangle * 3; i < (p.first_triangle + p.triangle_count) * 3; ++i)
      EXPECT_TRUE(triangles[i] >= p.first_vertex && triangles[i] < p.first_vertex + p.vertex_count);
  }
  mw_material m;
  ASSERT_NE(mw_decoder_material(d, 1, &m), nullptr);
  EXPECT_EQ(std::string(mw_decoder_material(d, 1, nullptr)), "blue");
  EXPECT_EQ(m.base_color[2], input.materials[1].base_color[2]);
  EXPECT_EQ(m.alpha_mode, 2u);
  EXPECT_EQ(m.double_sided, 1u);
  EXPECT_EQ(mw_decoder_part(d, 3, nullptr), nullptr);
  EXPECT_EQ(mw_decoder_material(d, 2, nullptr), nullptr);
  mw_decoder_destroy(d);
}

// Forged fields give errors naming the element; every prefix and flips inside
// PART behind a repaired CRC give an error or parts that tile the vertices.
TEST(Parts, HostilePartBytes) {
  const Animation input = MakeTorusParts(3);
  Result<std::vector<uint8_t>> full = Encoder(Settings(EncodeMode::kVertexHierarchy)).Encode(input);
  ASSERT_TRUE(full.ok());
  size_t at = 0;
  uint32_t length = 0;
  ASSERT_TRUE(test::FindChunk(*full, "PART", &at, &length));
  const size_t payload = at + 8;
  DecodeOptions o = Original();
  o.limits.max_memory_bytes = 64 << 20;
  auto check = [&](const std::vector<uint8_t>& b) {
    Result<Animation> a = Decoder(o).Decode(b);
    if (!a.ok()) {
      EXPECT_FALSE(a.status().message().empty());
      return;
    }
    uint32_t next = 0, triangles = 0;
    for (const InputPart& p : a->parts) {
      EXPECT_EQ(p.first_vertex, next);
      EXPECT_LT(p.material, int(a->materials.size()));
      EXPECT_EQ(p.first_triangle, triangles);
      next += p.vertex_count, triangles += p.triangle_count;
    }
    if (!a->parts.empty()) {
      EXPECT_EQ(next, a->vertex_count);
      EXPECT_EQ(triangles, a->triangles.size());
    }
  };
  for (size_t n = 0; n <= payload + length + 16; ++n) check(std::vector<uint8_t>(full->begin(), full->begin() + ptrdiff_t(n)));
  std::mt19937 rng(43);
  for (int i = 0; i < 400; ++i) {
    std::vector<uint8_t> b = *full;
    for (int k = 0, flips = 1 + int(rng() % 3); k < flips; ++k) b[payload + rng() % length] ^= uint8_t(1u << (rng() % 8));
    RepairChunkCrcs(&b);
    check(b);
  }
  // Field by field: the material count first, then the first material's name length (a u8).
  auto forged = [&](size_t offset, uint8_t value) {
    std::vector<uint8_t> b = *full;
    b[payload + offset] = value;
    RepairChunkCrcs(&b);
    Result<Animation> a = Decoder(o).Decode(b);
    return a.ok() ? std::string() : a.status().message();
  };
  EXPECT_NE(forged(0, 0x7f).find("PART.material_count"), std::string::npos);
  EXPECT_NE(forged(1, 0xff).find("PART.material[0]"), std::string::npos);
  // Parts that leave the input's last vertex out (the chunk of a mesh one vertex shorter).
  Animation shorter = EmptyLike(input);
  shorter.vertex_count = input.vertex_count - 1;
  shorter.parts.back().vertex_count -= 1;
  Result<std::vector<uint8_t>> part = EncodePartChunk(shorter);
  ASSERT_TRUE(part.ok() && !part->empty());
  std::vector<uint8_t> b(full->begin(), full->begin() + ptrdiff_t(payload));
  b.insert(b.end(), part->begin(), part->end());
  b.insert(b.end(), 4, 0);  // the CRC, repaired below
  b.insert(b.end(), full->begin() + ptrdiff_t(payload + length + 4), full->end());
  const uint32_t size = uint32_t(part->size());
  std::memcpy(b.data() + at + 4, &size, 4);
  RepairChunkCrcs(&b);
  Result<Animation> short_parts = Decoder(o).Decode(b);
  ASSERT_FALSE(short_parts.ok());
  EXPECT_NE(short_parts.status().message().find("the parts hold " + std::to_string(input.vertex_count - 1)), std::string::npos)
      << short_parts.status().message();
}

// RobotExpressive: 19 primitives over 3 materials, through the codec and back to glTF.
TEST(Parts, SharedGltfAssetKeepsItsMaterialsThroughTheCodec) {
  MESHWAVE_REQUIRE_DATA();
  ReadOptions ro;
  ro.gltf_clip = "all";
  Result<Animation> input = ReadAnimation(test::DataPath("gltf/RobotExpressive.glb"), ro);
  ASSERT_TRUE(input.ok()) << input.status().ToString();
  EncoderSettings s = Settings(EncodeMode::kVertexHierarchy);
  s.gop = 128;
  s.rate_bpvf = 2;
  s.vertex_base_vertices = 300;
  s.remesh.levels = 3;
  Result<std::vector<uint8_t>> bytes = Encoder(s).Encode(*input);
  ASSERT_TRUE(bytes.ok()) << bytes.status().ToString();
  Result<Animation> out = Decoder(Original()).Decode(*bytes);
  ASSERT_TRUE(out.ok()) << out.status().ToString();
  ASSERT_EQ(out->materials.size(), 3u);
  ExpectSameParts(*input, *out);
  test::TempDir dir;
  ASSERT_TRUE(WriteAnimation(*out, dir.path("r.glb")).ok());
  Result<Animation> back = ReadAnimation(dir.path("r.glb"));
  ASSERT_TRUE(back.ok());
  ExpectSameParts(*input, *back);
}

}  // namespace
}  // namespace meshwave
