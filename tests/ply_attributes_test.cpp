// Per-vertex texture coordinates and colours of PLY inputs (s/t, u/v, ...;
// red/green/blue/alpha) read as TEXCOORD_0 and COLOR_0, carried by the codec
// like a glTF input's, and written back by the PLY writer.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "../codec/io/file_bytes.h"
#include "meshwave/decoder.h"
#include "meshwave/encoder.h"
#include "meshwave/io.h"
#include "meshwave/procedural.h"
#include "test_support.h"

namespace meshwave {
namespace {

using test::TempDir;
using test::WriteText;


double SrgbToLinear(double x) { return x <= 0.04045 ? x / 12.92 : std::pow((x + 0.055) / 1.055, 2.4); }

TEST(PlyAttributes, TexcoordsAndColoursAreRead) {
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "property float texture_u\nproperty float texture_v\nproperty uchar red\nproperty uchar green\n"
      "property uchar blue\nproperty uchar alpha\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0 0 0 255 0 0 255\n1 0 0 1 0.25 0 128 0 128\n0 1 0 0.5 1 0 0 10 0\n3 0 1 2\n";
  Result<io::MeshFile> m = io::ParsePly(ply, "c.ply", ReadLimits{});
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  const VertexAttribute* uv = test::FindAttribute(m->attributes, "TEXCOORD_0");
  ASSERT_NE(uv, nullptr);
  EXPECT_EQ(uv->values, (std::vector<float>{0, 1, 1, 0.75f, 0.5f, 0}));  // v turned to 1 - v
  const VertexAttribute* color = test::FindAttribute(m->attributes, "COLOR_0");
  ASSERT_NE(color, nullptr);
  ASSERT_EQ(color->components, 4u);
  EXPECT_EQ(color->values[0], 1.f);
  EXPECT_EQ(color->values[3], 1.f);  // alpha stays linear: 255 -> 1
  EXPECT_FLOAT_EQ(color->values[5], float(SrgbToLinear(128 / 255.0)));
  EXPECT_FLOAT_EQ(color->values[7], float(128 / 255.0));
  EXPECT_FLOAT_EQ(color->values[10], float(SrgbToLinear(10 / 255.0)));
  // Float colours as they are; a file without colours or texture coordinates has none.
  Result<io::MeshFile> f = io::ParsePly(
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "property float red\nproperty float green\nproperty float blue\nelement face 1\nproperty list uchar int vertex_indices\n"
      "end_header\n0 0 0 0.5 2 -1\n1 0 0 0 0 0\n0 1 0 0 0 0\n3 0 1 2\n",
      "f.ply", ReadLimits{});
  ASSERT_TRUE(f.ok()) << f.status().ToString();
  ASSERT_NE(test::FindAttribute(f->attributes, "COLOR_0"), nullptr);
  EXPECT_EQ(test::FindAttribute(f->attributes, "COLOR_0")->values[0], 0.5f);
  EXPECT_EQ(test::FindAttribute(f->attributes, "COLOR_0")->values[1], 1.f);  // clamped
  EXPECT_EQ(test::FindAttribute(f->attributes, "COLOR_0")->values[2], 0.f);
  EXPECT_EQ(test::FindAttribute(f->attributes, "TEXCOORD_0"), nullptr);
}

TEST(PlyAttributes, ASecondVertexElementIsRefused) {
  // Its attributes would not match the vertices (found by fuzz_ply).
  Result<io::MeshFile> m = io::ParsePly(
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nproperty float s\n"
      "property float t\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
      "0 0 0 0 0\n1 1 1\n2 2 2\n",
      "two.ply", ReadLimits{});
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.status().message().find("two.ply: a second vertex element"), std::string::npos) << m.status().message();
}

TEST(PlyAttributes, EverySrgbByteComesBackFromLinear) {
  for (int b = 0; b < 256; ++b) {
    const float linear = float(SrgbToLinear(b / 255.0));
    EXPECT_EQ(io::LinearToSrgbByte(linear), float(b)) << b;
  }
}

TEST(PlyAttributes, WrittenAndReadBack) {
  const Animation input = MakeTexturedTorus(16, 8, 3);  // TEXCOORD_0 and an RGB COLOR_0
  TempDir dir;
  WriteOptions w;
  w.sequence_format = SequenceFormat::kPly;
  ASSERT_TRUE(WriteAnimation(input, dir.path("out/"), w).ok());
  Result<Animation> back = ReadAnimation(dir.path("out"));
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->positions, input.positions);
  EXPECT_EQ(back->triangles, input.triangles);
  const VertexAttribute *uv = test::FindAttribute(back->attributes, "TEXCOORD_0"), *uv_in = test::FindAttribute(input.attributes, "TEXCOORD_0");
  const VertexAttribute *color = test::FindAttribute(back->attributes, "COLOR_0"), *color_in = test::FindAttribute(input.attributes, "COLOR_0");
  ASSERT_TRUE(uv && uv_in && color && color_in);
  for (size_t i = 0; i < uv->values.size(); ++i) EXPECT_NEAR(uv->values[i], uv_in->values[i], std::ldexp(1.0, -24)) << i;
  // Colours as sRGB bytes: each comes back as the byte it was written as.
  for (size_t i = 0; i < color->values.size(); ++i)
    EXPECT_EQ(io::LinearToSrgbByte(color->values[i]), io::LinearToSrgbByte(color_in->values[i])) << i;
  // A second trip changes nothing.
  ASSERT_TRUE(WriteAnimation(*back, dir.path("again/"), w).ok());
  Result<Animation> again = ReadAnimation(dir.path("again"));
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(test::FindAttribute(again->attributes, "COLOR_0")->values, color->values);
  EXPECT_EQ(again->positions, back->positions);

  // Frames that change their colours are refused, naming the vertex.
  Animation changed = *back;
  for (VertexAttribute& a : changed.attributes)
    if (a.name == "COLOR_0") a.values[3 * 5] = 0.f, a.values[3 * 5 + 1] = 0.f;
  changed.positions.resize(size_t(changed.vertex_count) * 3);  // one frame
  ASSERT_TRUE(WriteAnimation(changed, dir.path("one/"), w).ok());
  std::filesystem::copy_file(dir.path("one/frame_00000.ply"), dir.path("out/frame_00002.ply"),
                             std::filesystem::copy_options::overwrite_existing);
  Result<Animation> bad = ReadAnimation(dir.path("out"));
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("frame_00002.ply (frame 2): vertex 5 has another COLOR_0"), std::string::npos)
      << bad.status().message();
}

TEST(PlyAttributes, TheCodecCarriesThem) {
  TempDir dir;
  WriteOptions w;
  w.sequence_format = SequenceFormat::kPly;
  ASSERT_TRUE(WriteAnimation(MakeTexturedTorus(16, 8, 6), dir.path("seq/"), w).ok());
  Result<Animation> input = ReadAnimation(dir.path("seq"));
  ASSERT_TRUE(input.ok());
  EncoderSettings s;
  s.mode = EncodeMode::kVertexHierarchy;
  s.auto_mode = false;
  s.rate_bpvf = 96;  // float32 attributes on 153 vertices over 6 frames
  s.vertex_base_vertices = 24;
  s.attribute_bits = 0;
  Result<std::vector<uint8_t>> bytes = Encoder(s).Encode(*input);
  ASSERT_TRUE(bytes.ok()) << bytes.status().ToString();
  DecodeOptions o;
  o.original_connectivity = true;
  Result<Animation> out = Decoder(o).Decode(*bytes);
  ASSERT_TRUE(out.ok()) << out.status().ToString();
  EXPECT_EQ(out->attributes, input->attributes);  // float32: exact
}

}  // namespace
}  // namespace meshwave
