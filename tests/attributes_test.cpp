// The input's static vertex attributes and texture (ATTR, spec 4.7): read from
// glTF, carried by the stream, restored on the input's own vertices (seams
// included), written back to glTF; hostile ATTR bytes rejected.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include "../fuzz/repair_crc.h"
#include "meshwave/decoder.h"
#include "meshwave/encoder.h"
#include "meshwave/io.h"
#include "meshwave/meshwave_c.h"
#include "meshwave/procedural.h"
#include "meshwave/topology.h"
#include "test_support.h"

namespace meshwave {
namespace {

Animation Torus() { return MakeTexturedTorus(16, 8, 9); }

EncoderSettings Settings(EncodeMode mode, uint32_t bits) {
  EncoderSettings s;
  s.mode = mode;
  s.auto_mode = false;
  s.gop = 4;
  s.rate_bpvf = 32;
  s.vertex_base_vertices = 24;
  s.attribute_bits = bits;
  return s;
}

DecodeOptions Original(int lod = -1) {
  DecodeOptions o;
  o.original_connectivity = true;
  o.lod = lod;
  o.threads = 1;
  return o;
}

// Largest difference between two attribute lists with the same names and sizes.
double MaxError(const std::vector<VertexAttribute>& a, const std::vector<VertexAttribute>& b) {
  EXPECT_EQ(a.size(), b.size());
  double e = 0;
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    EXPECT_EQ(a[i].name, b[i].name);
    EXPECT_EQ(a[i].components, b[i].components);
    EXPECT_EQ(a[i].values.size(), b[i].values.size());
    for (size_t k = 0; k < std::min(a[i].values.size(), b[i].values.size()); ++k)
      e = std::max(e, double(std::fabs(a[i].values[k] - b[i].values[k])));
  }
  return e;
}

bool HasChunk(const std::vector<uint8_t>& b, const char* type) { return test::FindChunk(b, type); }

TEST(Attributes, Float32ComeBackExactlyInEveryMode) {
  const Animation input = Torus();
  for (EncodeMode mode : {EncodeMode::kVertexHierarchy, EncodeMode::kTemporal}) {
    Result<std::vector<uint8_t>> bytes = Encoder(Settings(mode, 0)).Encode(input);
    ASSERT_TRUE(bytes.ok()) << bytes.status().ToString();
    ASSERT_TRUE(HasChunk(*bytes, "ATTR"));
    Result<Animation> out = Decoder(Original()).Decode(*bytes);
    ASSERT_TRUE(out.ok()) << out.status().ToString();
    ASSERT_EQ(out->vertex_count, input.vertex_count);
    ASSERT_EQ(out->attributes.size(), 2u);
    EXPECT_EQ(out->attributes, input.attributes);  // bit for bit, in the input's vertex order
  }
}

TEST(Attributes, QuantizedWithinHalfAStep) {
  const Animation input = Torus();
  for (uint32_t bits : {8u, 12u, 16u}) {
    Result<std::vector<uint8_t>> bytes = Encoder(Settings(EncodeMode::kVertexHierarchy, bits)).Encode(input);
    ASSERT_TRUE(bytes.ok()) << bytes.status().ToString();
    Result<Animation> out = Decoder(Original()).Decode(*bytes);
    ASSERT_TRUE(out.ok()) << out.status().ToString();
    // Every attribute spans [0, 1): Draco's step is 1 / (2^bits - 1) at most.
    EXPECT_LE(MaxError(out->attributes, input.attributes), 0.5 / double((1u << bits) - 1) + 1e-6) << bits << " bits";
  }
}

TEST(Attributes, OnlyOnTheInputsOwnVerticesAtTheFinestLevel) {
  const Animation input = Torus();
  Result<std::vector<uint8_t>> bytes = Encoder(Settings(EncodeMode::kVertexHierarchy, 16)).Encode(input);
  ASSERT_TRUE(bytes.ok());
  Result<Animation> coarse = Decoder(Original(1)).Decode(*bytes);
  ASSERT_TRUE(coarse.ok()) << coarse.status().ToString();
  EXPECT_LT(coarse->vertex_count, input.vertex_count);
  EXPECT_TRUE(coarse->attributes.empty());
  DecodeOptions semiregular;
  Result<Animation> hierarchy = Decoder(semiregular).Decode(*bytes);
  ASSERT_TRUE(hierarchy.ok());
  EXPECT_TRUE(hierarchy->attributes.empty());
  EncoderSettings without = Settings(EncodeMode::kVertexHierarchy, 16);
  without.original_connectivity = false;
  without.mode = EncodeMode::kSpatioTemporal;
  without.remesh.levels = 1;
  Result<std::vector<uint8_t>> none = Encoder(without).Encode(input);
  ASSERT_TRUE(none.ok()) << none.status().ToString();
  EXPECT_FALSE(HasChunk(*none, "ATTR"));
}

TEST(Attributes, StreamDecoderAndCApiHandThemOut) {
  const Animation input = Torus();
  Result<std::vector<uint8_t>> bytes = Encoder(Settings(EncodeMode::kVertexHierarchy, 0)).Encode(input);
  ASSERT_TRUE(bytes.ok());
  mw_decoder_options o;
  mw_decoder_options_init(&o);
  o.original_connectivity = 1;
  mw_decoder* d = mw_decoder_create(&o);
  ASSERT_NE(d, nullptr);
  size_t frames = 0;
  for (size_t at = 0; at < bytes->size(); at += 97) {
    const size_t n = std::min<size_t>(97, bytes->size() - at);
    ASSERT_EQ(mw_decoder_push(d, bytes->data() + at, n, [](void* u, uint32_t, const float*, uint32_t) {
      ++*static_cast<size_t*>(u);
      return 1;
    }, &frames), MW_OK) << mw_decoder_error_message(d);
  }
  EXPECT_EQ(mw_decoder_finish(d), MW_OK);
  EXPECT_EQ(frames, input.frame_count());
  ASSERT_EQ(mw_decoder_attribute_count(d), 2u);
  for (uint32_t i = 0; i < 2; ++i) {
    uint32_t components = 0;
    const char* name = mw_decoder_attribute_name(d, i, &components);
    ASSERT_NE(name, nullptr);
    EXPECT_EQ(std::string(name), input.attributes[i].name);
    EXPECT_EQ(components, input.attributes[i].components);
    std::vector<float> values(size_t(mw_decoder_vertex_count(d)) * components);
    ASSERT_EQ(mw_decoder_attribute_values(d, i, values.data()), MW_OK);
    EXPECT_EQ(values, input.attributes[i].values);
  }
  EXPECT_EQ(mw_decoder_attribute_name(d, 2, nullptr), nullptr);
  EXPECT_EQ(mw_decoder_texture_size(d), 0u);
  EXPECT_STREQ(mw_decoder_texture_mime_type(d), "");
  mw_decoder_destroy(d);
}

// CesiumMan: UV seams (3273 vertices as read, 2338 once welded) and a JPEG.
TEST(Attributes, TexturedGltfRoundTripsThroughTheStreamAndGltf) {
  MESHWAVE_REQUIRE_DATA();
  Result<Animation> input = ReadAnimation(test::DataPath("gltf/CesiumMan.gltf"));
  ASSERT_TRUE(input.ok()) << input.status().ToString();
  ASSERT_EQ(input->attributes.size(), 1u);
  EXPECT_EQ(input->attributes[0].name, "TEXCOORD_0");
  ASSERT_EQ(input->texture.mime_type, "image/jpeg");
  input->positions.resize(size_t(input->vertex_count) * 3 * 8);
  EncoderSettings s = Settings(EncodeMode::kVertexHierarchy, 16);
  s.vertex_base_vertices = 300;
  s.gop = 8;
  s.rate_bpvf = 16;  // 8 frames: the unweld table and the UVs alone take about 9 bpvf
  s.texture = true;
  EncodeReport rep;
  Result<std::vector<uint8_t>> bytes = Encoder(s).Encode(*input, &rep);
  ASSERT_TRUE(bytes.ok()) << bytes.status().ToString();
  EXPECT_EQ(rep.bytes_texture, input->texture.bytes.size());
  // --rate is the geometry's: the texture comes on top.
  EXPECT_LE(double(bytes->size() - rep.bytes_texture) * 8 / (double(input->vertex_count) * 8), 16.0);
  Result<Animation> out = Decoder(Original()).Decode(*bytes);
  ASSERT_TRUE(out.ok()) << out.status().ToString();
  ASSERT_EQ(out->vertex_count, input->vertex_count);
  EXPECT_TRUE(SameTriangleSet(out->triangles, input->triangles));  // BASE's order (the unweld table by corners)
  EXPECT_LE(MaxError(out->attributes, input->attributes), 1e-4);
  EXPECT_EQ(out->texture.bytes, input->texture.bytes);
  EXPECT_EQ(out->texture.mime_type, "image/jpeg");
  // Without --texture only the UVs travel.
  s.texture = false;
  Result<std::vector<uint8_t>> plain = Encoder(s).Encode(*input);
  ASSERT_TRUE(plain.ok());
  Result<Animation> plain_out = Decoder(Original()).Decode(*plain);
  ASSERT_TRUE(plain_out.ok());
  EXPECT_TRUE(plain_out->texture.empty());
  EXPECT_EQ(plain_out->attributes.size(), 1u);

  test::TempDir dir;
  for (const char* name : {"out.glb", "out.gltf"}) {
    ASSERT_TRUE(WriteAnimation(*out, dir.path(name)).ok());
    Result<Animation> back = ReadAnimation(dir.path(name));
    ASSERT_TRUE(back.ok()) << back.status().ToString();
    EXPECT_EQ(back->vertex_count, out->vertex_count);
    EXPECT_EQ(back->triangles, out->triangles);
    EXPECT_EQ(back->attributes, out->attributes) << name;  // float32 written as is
    EXPECT_EQ(back->texture.bytes, out->texture.bytes) << name;
  }
}

// Fox: unindexed (every corner its own vertex), so welding merges most of them.
TEST(Attributes, UnindexedGltfKeepsEveryCornersUv) {
  MESHWAVE_REQUIRE_DATA();
  Result<Animation> input = ReadAnimation(test::DataPath("gltf/Fox.glb"));
  ASSERT_TRUE(input.ok()) << input.status().ToString();
  ASSERT_FALSE(input->attributes.empty());
  input->positions.resize(size_t(input->vertex_count) * 3 * 8);
  EncoderSettings s = Settings(EncodeMode::kVertexHierarchy, 0);
  s.vertex_base_vertices = 64;
  s.gop = 8;
  s.rate_bpvf = 12;
  Result<std::vector<uint8_t>> bytes = Encoder(s).Encode(*input);
  ASSERT_TRUE(bytes.ok()) << bytes.status().ToString();
  Result<Animation> out = Decoder(Original()).Decode(*bytes);
  ASSERT_TRUE(out.ok()) << out.status().ToString();
  ASSERT_EQ(out->vertex_count, input->vertex_count);
  EXPECT_EQ(out->attributes, input->attributes);
}

// Every prefix, and flips inside ATTR behind a repaired CRC: an error or a
// decode whose attributes fit its vertices, never a crash.
TEST(Attributes, HostileAttrBytes) {
  const Animation input = Torus();
  Result<std::vector<uint8_t>> full = Encoder(Settings(EncodeMode::kVertexHierarchy, 12)).Encode(input);
  ASSERT_TRUE(full.ok());
  size_t attr_offset = 0;
  uint32_t attr_length = 0;
  ASSERT_TRUE(test::FindChunk(*full, "ATTR", &attr_offset, &attr_length));
  ASSERT_GT(attr_length, 0u);
  DecodeOptions o = Original();
  o.limits.max_memory_bytes = 64 << 20;
  auto check = [&](const std::vector<uint8_t>& b) {
    Result<Animation> a = Decoder(o).Decode(b);
    if (!a.ok()) {
      EXPECT_FALSE(a.status().message().empty());
      return;
    }
    for (const VertexAttribute& x : a->attributes) EXPECT_EQ(x.values.size(), size_t(a->vertex_count) * x.components);
  };
  for (size_t n = 0; n <= attr_offset + 12 + attr_length + 8; ++n) check(std::vector<uint8_t>(full->begin(), full->begin() + ptrdiff_t(n)));
  std::mt19937 rng(41);
  for (int i = 0; i < 400; ++i) {
    std::vector<uint8_t> b = *full;
    for (int k = 0, flips = 1 + int(rng() % 3); k < flips; ++k)
      b[attr_offset + 8 + rng() % attr_length] ^= uint8_t(1u << (rng() % 8));
    RepairChunkCrcs(&b);
    check(b);
  }
}

}  // namespace
}  // namespace meshwave
