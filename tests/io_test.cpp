#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

#include "../codec/io/file_bytes.h"
#include "meshwave/io.h"
#include "meshwave/procedural.h"
#include "test_support.h"

namespace meshwave {
namespace {

using test::SameAnimation;
using test::TempDir;
using test::WriteText;

// A torus with awkward float values mixed in: -0, a denormal, large and tiny magnitudes.
Animation AwkwardAnimation() {
  Animation a = MakeWavingTorus(12, 6, 5);
  a.positions[0] = -0.0f;
  a.positions[1] = std::numeric_limits<float>::denorm_min();
  a.positions[2] = 3.4e38f;
  a.positions[3] = 1.17549435e-38f;
  a.positions[4] = 0.1f;
  a.positions[5] = -123456.789f;
  return a;
}

TEST(RoundTrip, EveryWriterAndReaderIsExact) {
  TempDir dir;
  const Animation a = AwkwardAnimation();
  struct Case {
    std::string out;
    SequenceFormat format;
  } cases[] = {{"obj/", SequenceFormat::kObj}, {"ply/", SequenceFormat::kPly}, {"off/", SequenceFormat::kOff},
               {"anim.pc2", SequenceFormat::kObj}, {"anim2.mdd", SequenceFormat::kObj}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.out);
    WriteOptions w;
    w.sequence_format = c.format;
    ASSERT_TRUE(WriteAnimation(a, dir.path(c.out), w).ok());
    Result<Animation> back = ReadAnimation(dir.path(c.out));
    ASSERT_TRUE(back.ok()) << back.status().ToString();
    EXPECT_TRUE(SameAnimation(a, *back));
  }
}

TEST(RoundTrip, FrameRateSurvivesMdd) {
  TempDir dir;
  Animation a = MakeWavingTorus(8, 4, 3);
  a.frame_rate = 24.0;
  ASSERT_TRUE(WriteAnimation(a, dir.path("a.mdd")).ok());
  Result<Animation> back = ReadAnimation(dir.path("a.mdd"));
  ASSERT_TRUE(back.ok());
  EXPECT_TRUE(back->frame_rate_known);
  EXPECT_NEAR(back->frame_rate, 24.0, 1e-3);
}

TEST(RoundTrip, ReadsGlobInNaturalOrder) {
  TempDir dir;
  Animation a = MakeWavingTorus(8, 4, 12);
  for (size_t f = 0; f < a.frame_count(); ++f)
    ASSERT_TRUE(WriteMeshFrame(a, f, dir.path("pose" + std::to_string(f) + ".obj")).ok());  // pose10 sorts after pose9
  Result<Animation> back = ReadAnimation(dir.path("pose*.obj"));
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_TRUE(SameAnimation(a, *back));
}

TEST(NaturalOrder, ComparesDigitRunsByValue) {
  EXPECT_TRUE(io::NaturalLess("f2.obj", "f10.obj"));
  EXPECT_FALSE(io::NaturalLess("f10.obj", "f2.obj"));
  EXPECT_TRUE(io::NaturalLess("a_9", "b_1"));
  EXPECT_TRUE(io::NaturalLess("frame_0009", "frame_0010"));
}

TEST(ObjReader, ParsesNegativeIndicesSlashesAndPolygons) {
  ReadLimits limits;
  Result<io::MeshFile> m = io::ParseObj(
      "# comment\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/1 4/1\nf -4 -2 -1\n", "q.obj", limits);
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  ASSERT_EQ(m->triangles.size(), 3u);
  EXPECT_EQ(m->triangles[0], (Triangle{0, 1, 2}));
  EXPECT_EQ(m->triangles[1], (Triangle{0, 2, 3}));
  EXPECT_EQ(m->triangles[2], (Triangle{0, 2, 3}));
  EXPECT_EQ(m->polygons_triangulated, 1u);
}

TEST(ObjReader, NamesFileAndLineOfBadIndex) {
  Result<io::MeshFile> m = io::ParseObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n", "bad.obj", ReadLimits{});
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.status().code(), StatusCode::kInvalidData);
  EXPECT_NE(m.status().message().find("bad.obj line 4"), std::string::npos) << m.status().message();
  EXPECT_NE(m.status().message().find("index 7"), std::string::npos) << m.status().message();
}

TEST(ObjReader, RejectsGarbageCoordinate) {
  Result<io::MeshFile> m = io::ParseObj("v 0 0 0\nv 1 zero 0\n", "g.obj", ReadLimits{});
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.status().message().find("line 2"), std::string::npos);
}

TEST(ObjReader, EnforcesVertexLimit) {
  ReadLimits limits;
  limits.max_vertices = 2;
  Result<io::MeshFile> m = io::ParseObj("v 0 0 0\nv 1 0 0\nv 0 1 0\n", "l.obj", limits);
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.status().code(), StatusCode::kLimitExceeded);
}

TEST(OffReader, ParsesAndRejectsImpossibleCounts) {
  Result<io::MeshFile> m = io::ParseOff("OFF\n# c\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n3 0 2 3\n", "a.off", ReadLimits{});
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  EXPECT_EQ(m->vertex_count(), 4u);
  EXPECT_EQ(m->triangles.size(), 3u);
  Result<io::MeshFile> huge = io::ParseOff("OFF\n4000000000 1 0\n0 0 0\n", "h.off", ReadLimits{});
  ASSERT_FALSE(huge.ok());
  Result<io::MeshFile> bad = io::ParseOff("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "b.off", ReadLimits{});
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("b.off line 6"), std::string::npos) << bad.status().message();
}

// Geomview's variants, as MeshLab and others write them: COFF (colours, 0-255
// or 0-1, as sRGB), NOFF (normals, skipped), STOFF (texture coordinates) and
// their combinations; 4OFF and nOFF (other than 3 coordinates) are refused.
TEST(OffReader, ReadsColoursNormalsAndTextureCoordinates) {
  Result<io::MeshFile> c = io::ParseOff("COFF\n3 1 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 128\n0 1 0 0 0 255 0\n3 0 1 2\n",
                                        "c.off", ReadLimits{});
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  ASSERT_EQ(c->attributes.size(), 1u);
  const VertexAttribute& color = c->attributes[0];
  EXPECT_EQ(color.name, "COLOR_0");
  ASSERT_EQ(color.components, 4u);
  EXPECT_FLOAT_EQ(color.values[0], 1.f);                       // 255: full red
  EXPECT_FLOAT_EQ(color.values[4 + 3], 128.f / 255.f);         // alpha stays linear
  EXPECT_FLOAT_EQ(color.values[8 + 2], 1.f);
  EXPECT_FLOAT_EQ(color.values[4 + 0], 0.f);
  Result<io::MeshFile> all = io::ParseOff(
      "STCNOFF\n3 1 0\n0 0 0 0 0 1 1 0 0 0.25 0.5\n1 0 0 0 0 1 0 1 0 1 0\n0 1 0 0 0 1 0 0 0.5 0 1\n3 0 1 2\n", "s.off",
      ReadLimits{});
  ASSERT_TRUE(all.ok()) << all.status().ToString();
  ASSERT_EQ(all->attributes.size(), 2u);
  EXPECT_EQ(all->attributes[0].components, 3u);  // r g b, floats
  EXPECT_FLOAT_EQ(all->attributes[0].values[6 + 2], io::SrgbToLinear(0.5f));  // vertex 2, blue
  EXPECT_EQ(all->attributes[1].name, "TEXCOORD_0");
  EXPECT_EQ(all->attributes[1].values, (std::vector<float>{0.25f, 0.5f, 1.f, 1.f, 0.f, 0.f}));  // t turned to 1 - t
  Result<io::MeshFile> n =
      io::ParseOff("NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n", "n.off", ReadLimits{});
  ASSERT_TRUE(n.ok()) << n.status().ToString();
  EXPECT_TRUE(n->attributes.empty());
  Result<io::MeshFile> short_color =
      io::ParseOff("COFF\n3 1 0\n0 0 0 1 0\n1 0 0 0 1 0\n0 1 0 0 0 1\n3 0 1 2\n", "b.off", ReadLimits{});
  ASSERT_FALSE(short_color.ok());
  EXPECT_NE(short_color.status().message().find("b.off line 3: vertex 0 has 2 values after x y z; COFF wants r g b"),
            std::string::npos)
      << short_color.status().message();
  Result<io::MeshFile> four = io::ParseOff("4OFF\n3 1 0\n0 0 0 1\n1 0 0 1\n0 1 0 1\n3 0 1 2\n", "f.off", ReadLimits{});
  EXPECT_EQ(four.status().code(), StatusCode::kUnsupported);
  // The writer writes them back: STCOFF, the same values once read again.
  Animation a;
  a.vertex_count = 3;
  a.triangles = {{0, 1, 2}};
  a.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  a.attributes = all->attributes;
  const test::TempDir dir;
  ASSERT_TRUE(WriteAnimation(a, dir.path("w.off")).ok());
  Result<Animation> back = ReadAnimation(dir.path("w.off"));
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  ASSERT_EQ(back->attributes.size(), 2u);
  for (size_t k = 0; k < 2; ++k)
    for (size_t i = 0; i < a.attributes[k].values.size(); ++i)
      EXPECT_NEAR(back->attributes[k].values[i], a.attributes[k].values[i], 1e-6) << k << " " << i;
}

TEST(PlyReader, ReadsAsciiWithExtraProperties) {
  const std::string ply =
      "ply\nformat ascii 1.0\ncomment x\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "property uchar red\nelement face 1\nproperty list uchar int vertex_indices\nproperty int flags\n"
      "element extra 1\nproperty list uchar float values\nend_header\n0 0 0 255\n1 0 0 0\n0 2.5 0 7\n3 0 1 2 9\n2 1.5 2.5\n";
  Result<io::MeshFile> m = io::ParsePly(ply, "a.ply", ReadLimits{});
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  EXPECT_EQ(m->vertex_count(), 3u);
  EXPECT_FLOAT_EQ(m->positions[7], 2.5f);
  ASSERT_EQ(m->triangles.size(), 1u);
}

TEST(PlyReader, ReadsBigEndianDoubles) {
  std::string ply =
      "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
      "element face 1\nproperty list uchar ushort vertex_indices\nend_header\n";
  auto put_be = [&ply](const void* p, size_t n) {
    const unsigned char* b = static_cast<const unsigned char*>(p);
    for (size_t i = n; i-- > 0;) ply += char(b[i]);
  };
  const double coords[9] = {0, 0, 0, 1, 0, 0, 0, -3.25, 0};
  for (double c : coords) put_be(&c, 8);
  ply += char(3);
  for (uint16_t i : {uint16_t(2), uint16_t(1), uint16_t(0)}) put_be(&i, 2);
  Result<io::MeshFile> m = io::ParsePly(ply, "be.ply", ReadLimits{});
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  EXPECT_FLOAT_EQ(m->positions[7], -3.25f);
  EXPECT_EQ(m->triangles[0], (Triangle{2, 1, 0}));
}

TEST(PlyReader, RejectsTruncatedBodyAndForgedCounts) {
  std::string head = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                     "property float z\nend_header\n";
  Result<io::MeshFile> truncated = io::ParsePly(head + std::string(20, '\0'), "t.ply", ReadLimits{});
  ASSERT_FALSE(truncated.ok());
  EXPECT_NE(truncated.status().message().find("end of data"), std::string::npos);
  std::string forged = "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
                       "property float y\nproperty float z\nend_header\n";
  EXPECT_FALSE(io::ParsePly(forged + "abc", "f.ply", ReadLimits{}).ok());
}

// Found by fuzz_ply: an index or list length beyond uint32 (or NaN) was cast
// before it was range-checked (undefined behaviour).
TEST(PlyReader, RejectsIndicesAndCountsOutOfRange) {
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                           "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                           "0 0 0\n1 0 0\n0 1 0\n";
  for (const char* face : {"3 0 1 1e22\n", "3 0 1 -1e22\n", "3 0 1 nan\n", "3 0 1 4294967296\n"}) {
    Result<io::MeshFile> m = io::ParsePly(head + face, "r.ply", ReadLimits{});
    ASSERT_FALSE(m.ok()) << face;
    EXPECT_NE(m.status().message().find("face 0"), std::string::npos) << m.status().ToString();
  }
  const std::string list_head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                "property float z\nelement face 1\nproperty list float int vertex_indices\nend_header\n"
                                "0 0 0\n1 0 0\n0 1 0\n";
  for (const char* face : {"nan 0 1 2\n", "1e30 0 1 2\n", "2.5 0 1 2\n"})
    EXPECT_FALSE(io::ParsePly(list_head + face, "r.ply", ReadLimits{}).ok()) << face;
}

class PointCacheTest : public ::testing::Test {
 protected:
  void SetUp() override {
    Animation a = MakeWavingTorus(8, 4, 3);
    ASSERT_TRUE(WriteAnimation(a, dir_.path("c.pc2")).ok());
    bytes_ = *io::ReadFileBytes(dir_.path("c.pc2"));
  }
  Status ReadModified(const std::string& bytes) {
    WriteText(dir_.path("c.pc2"), bytes);
    return ReadAnimation(dir_.path("c.pc2")).status();
  }
  TempDir dir_;
  std::string bytes_;
};

TEST_F(PointCacheTest, RejectsTruncatedAndTrailingBytes) {
  Status s = ReadModified(bytes_.substr(0, bytes_.size() - 5));
  EXPECT_EQ(s.code(), StatusCode::kParseError);
  EXPECT_NE(s.message().find("bytes"), std::string::npos) << s.message();
  EXPECT_EQ(ReadModified(bytes_ + "x").code(), StatusCode::kParseError);
  EXPECT_EQ(ReadModified(bytes_.substr(0, 10)).code(), StatusCode::kParseError);
}

TEST_F(PointCacheTest, RejectsForgedCountsWithoutAllocating) {
  std::string forged = bytes_;
  const int32_t huge = 0x7fffffff;
  std::memcpy(&forged[28], &huge, 4);  // frames
  Status s = ReadModified(forged);
  EXPECT_EQ(s.code(), StatusCode::kLimitExceeded) << s.ToString();
  const int32_t negative = -5;
  std::memcpy(&forged[28], &negative, 4);
  EXPECT_EQ(ReadModified(forged).code(), StatusCode::kParseError);
}

// Found by fuzz_pc2: a cache with no frames reached memcpy with null pointers.
TEST_F(PointCacheTest, ZeroFramesIsAnErrorNotUndefinedBehaviour) {
  std::string b = bytes_.substr(0, 32);
  const int32_t zero = 0;
  std::memcpy(&b[28], &zero, 4);  // samples
  EXPECT_FALSE(ReadModified(b).ok());
}

TEST_F(PointCacheTest, RejectsPointCountThatDiffersFromMesh) {
  std::string forged = bytes_;
  const int32_t points = 31, frames = 3;  // 31 * 3 * 12 bytes: pad so the size matches
  std::memcpy(&forged[16], &points, 4);
  std::memcpy(&forged[28], &frames, 4);
  forged.resize(32 + 31 * 3 * 12);
  Status s = ReadModified(forged);
  EXPECT_EQ(s.code(), StatusCode::kInvalidData);
  EXPECT_NE(s.message().find("31 points"), std::string::npos) << s.message();
}

TEST_F(PointCacheTest, ExplainsMissingMesh) {
  std::filesystem::remove(dir_.path("c.obj"));
  Status s = ReadAnimation(dir_.path("c.pc2")).status();
  EXPECT_EQ(s.code(), StatusCode::kIoError);
  EXPECT_NE(s.message().find("--mesh"), std::string::npos) << s.message();
}

TEST(SequenceReader, NamesTheFrameWhoseConnectivityDiffers) {
  TempDir dir;
  Animation a = MakeWavingTorus(8, 4, 3);
  ASSERT_TRUE(WriteAnimation(a, dir.path("seq/")).ok());
  Animation changed = a;
  std::swap(changed.triangles[5][0], changed.triangles[5][1]);
  ASSERT_TRUE(WriteMeshFrame(changed, 2, dir.path("seq/frame_00002.obj")).ok());
  Status s = ReadAnimation(dir.path("seq")).status();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("frame_00002.obj (frame 2)"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("triangle 5"), std::string::npos) << s.message();
}

TEST(SequenceReader, NamesTheFrameWithWrongVertexCount) {
  TempDir dir;
  Animation a = MakeWavingTorus(8, 4, 2);
  ASSERT_TRUE(WriteAnimation(a, dir.path("seq/")).ok());
  WriteText(dir.path("seq/frame_00001.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  Status s = ReadAnimation(dir.path("seq")).status();
  EXPECT_EQ(s.code(), StatusCode::kInvalidData);
  EXPECT_NE(s.message().find("frame 1"), std::string::npos) << s.message();
}

TEST(ReadAnimation, ExplainsUnknownInputs) {
  TempDir dir;
  WriteText(dir.path("x.abc"), "hello");
  EXPECT_EQ(ReadAnimation(dir.path("x.abc")).status().code(), StatusCode::kUnsupported);
  EXPECT_EQ(ReadAnimation(dir.path("missing.pc2")).status().code(), StatusCode::kIoError);
  std::filesystem::create_directories(dir.path("empty"));
  EXPECT_EQ(ReadAnimation(dir.path("empty")).status().code(), StatusCode::kInvalidData);
}

}  // namespace
}  // namespace meshwave
