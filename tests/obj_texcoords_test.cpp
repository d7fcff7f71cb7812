// Texture coordinates of OBJ inputs (vt): each (position, vt) pair a vertex,
// as glTF splits them, so the codec carries them as TEXCOORD_0 like a glTF
// input's; OBJ sequences, point caches beside an OBJ, and the OBJ writer.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <set>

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


// A unit square of 4 positions cut along its diagonal into two UV islands:
// positions 1 and 3 (one-based) are on the cut and get two texture coordinates each.
constexpr const char* kSeamSquare =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
    "vt 0 0\nvt 0.5 0\nvt 0.5 0.5\nvt 0.5 0.5 0\nvt 1 1\nvt 0.25\n"
    "f 1/1/1 2/2/1 3/3/1\nf 1/4 3/5 4/6\n";

TEST(ObjTexcoords, EachPositionAndTexcoordPairIsAVertex) {
  Result<io::MeshFile> m = io::ParseObj(kSeamSquare, "square.obj", ReadLimits{});
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  // Positions 1 and 3 have two vt each: 6 vertices, by position then vt index.
  ASSERT_EQ(m->vertex_count(), 6u);
  EXPECT_EQ(m->file_positions, 4u);
  EXPECT_EQ(m->position_of, (std::vector<uint32_t>{0, 0, 1, 2, 2, 3}));
  ASSERT_EQ(m->triangles.size(), 2u);
  EXPECT_EQ(m->triangles[0], (Triangle{0, 2, 3}));
  EXPECT_EQ(m->triangles[1], (Triangle{1, 4, 5}));
  // u and 1 - v (glTF's top-left origin); a vt without v has v = 0.
  EXPECT_EQ(m->uv, (std::vector<float>{0, 1, 0.5f, 0.5f, 0.5f, 1, 0.5f, 0.5f, 1, 0, 0.25f, 1}));
  // Each vertex at its position's coordinates.
  const float file[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  for (uint32_t v = 0; v < 6; ++v)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(m->positions[3 * v + k], file[m->position_of[v]][k]) << v;
}

TEST(ObjTexcoords, VertexColoursWhenEveryVLineHasOne) {
  // sRGB floats after x y z, made linear; the split copies share their position's.
  Result<io::MeshFile> m = io::ParseObj(std::string("v 0 0 0 1 0.5 0\nv 1 0 0 0 0 0\nv 1 1 0 0.2 0.2 0.2\nv 0 1 0 1 1 1\n") +
                                            "vt 0 0\nvt 1 1\nf 1/1 2/1 3/1\nf 1/2 3/2 4/2\n",
                                        "c.obj", ReadLimits{});
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  ASSERT_EQ(m->attributes.size(), 1u);
  const VertexAttribute& c = m->attributes[0];
  EXPECT_EQ(c.name, "COLOR_0");
  ASSERT_EQ(c.values.size(), size_t(m->vertex_count()) * 3);
  ASSERT_EQ(m->vertex_count(), 6u);  // positions 1 and 3 split by vt
  EXPECT_EQ(c.values[0], 1.f);
  EXPECT_FLOAT_EQ(c.values[1], io::SrgbToLinear(0.5f));
  EXPECT_EQ(std::vector<float>(c.values.begin(), c.values.begin() + 3), std::vector<float>(c.values.begin() + 3, c.values.begin() + 6));
  EXPECT_NEAR(io::LinearToSrgb(io::SrgbToLinear(0.2f)), 0.2f, 1e-7);
  // One v line without a colour, or "v x y z w": no colours.
  Result<io::MeshFile> some = io::ParseObj("v 0 0 0 1 0 0\nv 1 0 0\nv 0 1 0 0 0 1\nf 1 2 3\n", "s.obj", ReadLimits{});
  ASSERT_TRUE(some.ok());
  EXPECT_TRUE(some->attributes.empty());
  Result<io::MeshFile> w = io::ParseObj("v 0 0 0 1\nv 1 0 0 1\nv 0 1 0 1\nf 1 2 3\n", "w.obj", ReadLimits{});
  ASSERT_TRUE(w.ok());
  EXPECT_TRUE(w->attributes.empty());
}

TEST(ObjTexcoords, OnlyWhenEveryCornerNamesOne) {
  // The second face has no vt: the file's texture coordinates are not read.
  Result<io::MeshFile> m = io::ParseObj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/1\nf 1 3 4\n", "m.obj", ReadLimits{});
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  EXPECT_EQ(m->vertex_count(), 4u);
  EXPECT_TRUE(m->uv.empty());
  EXPECT_TRUE(m->position_of.empty());
  // A position no face uses keeps one vertex, at u = v = 0.
  Result<io::MeshFile> spare = io::ParseObj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 5 5 5\nvt 0 0\nvt 1 0\nf 1/1 2/2 3/2\n", "s.obj", ReadLimits{});
  ASSERT_TRUE(spare.ok()) << spare.status().ToString();
  EXPECT_EQ(spare->vertex_count(), 4u);
  EXPECT_EQ(spare->uv, (std::vector<float>{0, 1, 1, 1, 1, 1, 0, 1}));
}

TEST(ObjTexcoords, BadTexcoordsNameTheFileAndLine) {
  Result<io::MeshFile> range = io::ParseObj("v 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nf 1/1 2/1 3/4\n", "r.obj", ReadLimits{});
  ASSERT_FALSE(range.ok());
  EXPECT_EQ(range.status().code(), StatusCode::kInvalidData);
  EXPECT_NE(range.status().message().find("r.obj line 5"), std::string::npos) << range.status().message();
  EXPECT_NE(range.status().message().find("texture coordinate index 4"), std::string::npos) << range.status().message();
  Result<io::MeshFile> text = io::ParseObj("v 0 0 0\nvt 0 zero\n", "t.obj", ReadLimits{});
  ASSERT_FALSE(text.ok());
  EXPECT_NE(text.status().message().find("t.obj line 2"), std::string::npos) << text.status().message();
  Result<io::MeshFile> index = io::ParseObj("v 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nf 1/x 2/1 3/1\n", "i.obj", ReadLimits{});
  ASSERT_FALSE(index.ok());
  EXPECT_NE(index.status().message().find("i.obj line 5"), std::string::npos) << index.status().message();
  // Negative vt indices count from the end, as positions do.
  Result<io::MeshFile> negative = io::ParseObj("v 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nvt 1 1\nf 1/-2 2/-1 3/-1\n", "n.obj", ReadLimits{});
  ASSERT_TRUE(negative.ok()) << negative.status().ToString();
  EXPECT_EQ(negative->uv, (std::vector<float>{0, 1, 1, 0, 1, 0}));
  // The split counts against the vertex limit.
  ReadLimits limits;
  limits.max_vertices = 5;
  Result<io::MeshFile> big = io::ParseObj(kSeamSquare, "b.obj", limits);
  ASSERT_FALSE(big.ok());
  EXPECT_EQ(big.status().code(), StatusCode::kLimitExceeded);
}

// The sequence's frames: the square moving, the same texture coordinates.
void WriteSquareSequence(const TempDir& dir, int frames, bool change_last) {
  std::filesystem::create_directories(dir.path("seq"));
  for (int f = 0; f < frames; ++f) {
    std::string text = "v 0 0 " + std::to_string(f) + "\nv 1 0 0\nv 1 1 0\nv 0 1 " + std::to_string(f) + "\n";
    text += change_last && f == frames - 1 ? "vt 0 0.125\n" : "vt 0 0\n";
    text += "vt 0.5 0\nvt 0.5 0.5\nvt 0.5 0.5\nvt 1 1\nvt 0.25 0\nf 1/1 2/2 3/3\nf 1/4 3/5 4/6\n";
    WriteText(dir.path("seq/f" + std::to_string(f) + ".obj"), text);
  }
}

TEST(ObjTexcoords, ASequenceCarriesOneSetForEveryFrame) {
  TempDir dir;
  WriteSquareSequence(dir, 3, false);
  Result<Animation> a = ReadAnimation(dir.path("seq"));
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  ASSERT_EQ(a->vertex_count, 6u);
  ASSERT_EQ(a->frame_count(), 3u);
  ASSERT_EQ(a->attributes.size(), 1u);
  EXPECT_EQ(a->attributes[0].name, "TEXCOORD_0");
  EXPECT_EQ(a->attributes[0].values.size(), 12u);
  EXPECT_EQ(a->vertex(2, 1)[2], 2.f);  // vertex 1 is position 1 at z = frame
  // The streaming frame source gives the same shape and frames.
  Result<std::unique_ptr<FrameSource>> src = OpenFrameSource(dir.path("seq"));
  ASSERT_TRUE(src.ok()) << src.status().ToString();
  EXPECT_EQ((*src)->shape().attributes, a->attributes);
  Result<Animation> streamed = ReadSourceFrames(**src, 0, 3);
  ASSERT_TRUE(streamed.ok());
  EXPECT_EQ(streamed->positions, a->positions);

  TempDir other;
  WriteSquareSequence(other, 3, true);
  Result<Animation> bad = ReadAnimation(other.path("seq"));
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), StatusCode::kInvalidData);
  EXPECT_NE(bad.status().message().find("f2.obj (frame 2): vertex 0 (position 1)"), std::string::npos) << bad.status().message();
  EXPECT_NE(bad.status().message().find("has another TEXCOORD_0 than in frame 0"), std::string::npos) << bad.status().message();
}

TEST(ObjTexcoords, APointCacheHoldsTheFilesPositions) {
  TempDir dir;
  WriteText(dir.path("sq.obj"), kSeamSquare);
  // Two frames of the 4 positions; the second moves position 3 (one-based) up by 1.
  Animation cache;
  cache.vertex_count = 4;
  cache.positions = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 1, 1, 1, 0, 1, 0};
  ASSERT_TRUE(WritePointCache2(cache, dir.path("sq.pc2")).ok());
  Result<Animation> a = ReadAnimation(dir.path("sq.pc2"));
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  ASSERT_EQ(a->vertex_count, 6u);
  ASSERT_EQ(a->frame_count(), 2u);
  ASSERT_EQ(a->attributes.size(), 1u);
  // Vertices 3 and 4 are position 3: both moved in frame 1.
  EXPECT_EQ(a->vertex(1, 3)[2], 1.f);
  EXPECT_EQ(a->vertex(1, 4)[2], 1.f);
  EXPECT_EQ(a->vertex(1, 2)[2], 0.f);
  Result<std::unique_ptr<FrameSource>> src = OpenFrameSource(dir.path("sq.pc2"));
  ASSERT_TRUE(src.ok()) << src.status().ToString();
  Result<Animation> streamed = ReadSourceFrames(**src, 1, 1);
  ASSERT_TRUE(streamed.ok()) << streamed.status().ToString();
  EXPECT_EQ(std::vector<float>(a->frame(1), a->frame(1) + 18), streamed->positions);
  // A cache of as many points as the split vertices does not fit the file's positions.
  Animation wrong;
  wrong.vertex_count = 6;
  wrong.positions.assign(18, 0.f);
  ASSERT_TRUE(WritePointCache2(wrong, dir.path("w.pc2")).ok());
  ReadOptions o;
  o.mesh_path = dir.path("sq.obj");
  Result<Animation> bad = ReadAnimation(dir.path("w.pc2"), o);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("has 4 vertices"), std::string::npos) << bad.status().message();
}

TEST(ObjTexcoords, TheWriterSharesSeamPositionsAndReadsBack) {
  // A glTF-like torus: its seam vertices are copies of one position with other UVs.
  const Animation input = MakeTexturedTorus(16, 8, 3);
  const VertexAttribute* uv = nullptr;
  for (const VertexAttribute& at : input.attributes)
    if (at.name == "TEXCOORD_0") uv = &at;
  ASSERT_NE(uv, nullptr);
  TempDir dir;
  WriteOptions w;
  w.sequence_format = SequenceFormat::kObj;
  ASSERT_TRUE(WriteAnimation(input, dir.path("out/"), w).ok());
  // One `v` per (position, colour) of the input (a `v` line holds one colour:
  // the 16 x 8 grid's positions, and one seam whose two sides differ in colour), a vt per vertex.
  std::set<std::vector<float>> distinct;
  const VertexAttribute* input_color = test::FindAttribute(input.attributes, "COLOR_0");
  ASSERT_NE(input_color, nullptr);
  for (uint32_t v = 0; v < input.vertex_count; ++v)
    distinct.insert({input.vertex(0, v)[0], input.vertex(0, v)[1], input.vertex(0, v)[2], input_color->values[3 * v],
                     input_color->values[3 * v + 1], input_color->values[3 * v + 2]});
  EXPECT_GT(distinct.size(), 16u * 8u);
  std::ifstream in(dir.path("out/frame_00000.obj"));
  size_t v_lines = 0, vt_lines = 0;
  for (std::string line; std::getline(in, line);) v_lines += line.rfind("v ", 0) == 0, vt_lines += line.rfind("vt ", 0) == 0;
  EXPECT_EQ(v_lines, distinct.size());
  EXPECT_LT(v_lines, size_t(input.vertex_count));
  EXPECT_EQ(vt_lines, size_t(input.vertex_count));
  Result<Animation> back = ReadAnimation(dir.path("out"));
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  ASSERT_EQ(back->vertex_count, input.vertex_count);
  ASSERT_EQ(back->frame_count(), input.frame_count());
  ASSERT_EQ(back->attributes.size(), 2u);  // TEXCOORD_0 and, from `v x y z r g b`, COLOR_0
  // The same vertices, renumbered by (position, vt): each read-back vertex is
  // an input vertex with its positions in every frame bit for bit and its UV
  // (v goes through 1 - v twice: exact from 0.5 up, within 2^-24 below).
  std::vector<uint32_t> input_of(back->vertex_count, UINT32_MAX);
  ASSERT_NE(test::FindAttribute(back->attributes, "TEXCOORD_0"), nullptr);
  const std::vector<float>& buv = test::FindAttribute(back->attributes, "TEXCOORD_0")->values;
  for (uint32_t b = 0; b < back->vertex_count; ++b)
    for (uint32_t i = 0; i < input.vertex_count && input_of[b] == UINT32_MAX; ++i) {
      bool same = std::fabs(buv[2 * b] - uv->values[2 * i]) <= std::ldexp(1.0, -24) &&
                  std::fabs(buv[2 * b + 1] - uv->values[2 * i + 1]) <= std::ldexp(1.0, -24);
      for (size_t f = 0; f < input.frame_count() && same; ++f)
        same = std::memcmp(back->vertex(f, b), input.vertex(f, i), 12) == 0;
      if (same) input_of[b] = i;
    }
  std::vector<uint32_t> sorted = input_of;
  std::sort(sorted.begin(), sorted.end());
  for (uint32_t i = 0; i < input.vertex_count; ++i) ASSERT_EQ(sorted[i], i) << "an input vertex is missing";
  ASSERT_EQ(back->triangles.size(), input.triangles.size());
  for (size_t t = 0; t < input.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(input_of[back->triangles[t][k]], input.triangles[t][k]) << t;
  // Colours through sRGB text and back: within 1e-6.
  const VertexAttribute *color = test::FindAttribute(back->attributes, "COLOR_0"), *color_in = test::FindAttribute(input.attributes, "COLOR_0");
  ASSERT_TRUE(color && color_in);
  for (uint32_t b = 0; b < back->vertex_count; ++b)
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(color->values[3 * b + k], color_in->values[3 * input_of[b] + k], 1e-6) << b;
  // A point cache holds a point per vertex, so its OBJ keeps a `v` per vertex:
  // it reads back in the input's own order.
  ASSERT_TRUE(WriteAnimation(input, dir.path("t.pc2"), w).ok());
  Result<Animation> cache = ReadAnimation(dir.path("t.pc2"));
  ASSERT_TRUE(cache.ok()) << cache.status().ToString();
  EXPECT_EQ(cache->triangles, input.triangles);
  EXPECT_EQ(cache->positions, input.positions);
  ASSERT_NE(test::FindAttribute(cache->attributes, "TEXCOORD_0"), nullptr);
  for (size_t i = 0; i < uv->values.size(); ++i)
    EXPECT_NEAR(test::FindAttribute(cache->attributes, "TEXCOORD_0")->values[i], uv->values[i], std::ldexp(1.0, -24)) << i;
}

TEST(ObjTexcoords, AnObjWithSeamsComesBackAsWritten) {
  // Read, written, read again: the same vertices in the same order (each
  // position's copies are adjacent, as the reader numbers them).
  TempDir dir;
  WriteSquareSequence(dir, 3, false);
  Result<Animation> a = ReadAnimation(dir.path("seq"));
  ASSERT_TRUE(a.ok());
  ASSERT_TRUE(WriteAnimation(*a, dir.path("out/")).ok());
  std::ifstream in(dir.path("out/frame_00002.obj"));
  size_t v_lines = 0;
  for (std::string line; std::getline(in, line);) v_lines += line.rfind("v ", 0) == 0;
  EXPECT_EQ(v_lines, 4u);
  Result<Animation> b = ReadAnimation(dir.path("out"));
  ASSERT_TRUE(b.ok()) << b.status().ToString();
  EXPECT_EQ(b->triangles, a->triangles);
  EXPECT_EQ(b->positions, a->positions);
  EXPECT_EQ(b->attributes, a->attributes);  // 0, 0.5, 1, 0.25 and their 1 - v are exact
}

TEST(ObjTexcoords, TheCodecCarriesThemLikeAGltfInputs) {
  // The square sequence, welded for coding (positions 1 and 3 each one vertex)
  // and given back on the input's six vertices with their texture coordinates.
  TempDir dir;
  WriteSquareSequence(dir, 8, false);
  Result<Animation> input = ReadAnimation(dir.path("seq"));
  ASSERT_TRUE(input.ok());
  EncoderSettings s;
  s.mode = EncodeMode::kVertexHierarchy;
  s.auto_mode = false;
  s.rate_bpvf = 400;  // six vertices: the headers dominate
  s.vertex_base_vertices = 4;
  s.attribute_bits = 0;
  Result<std::vector<uint8_t>> bytes = Encoder(s).Encode(*input);
  ASSERT_TRUE(bytes.ok()) << bytes.status().ToString();
  EXPECT_TRUE(test::FindChunk(*bytes, "ATTR"));
  DecodeOptions o;
  o.original_connectivity = true;
  Result<Animation> out = Decoder(o).Decode(*bytes);
  ASSERT_TRUE(out.ok()) << out.status().ToString();
  ASSERT_EQ(out->vertex_count, 6u);
  // The same triangles (in BASE's order and rotation, format-spec 4).
  auto canonical = [](std::vector<Triangle> t) {
    for (Triangle& x : t) std::rotate(x.begin(), std::min_element(x.begin(), x.end()), x.end());
    std::sort(t.begin(), t.end());
    return t;
  };
  EXPECT_EQ(canonical(out->triangles), canonical(input->triangles));
  EXPECT_EQ(out->attributes, input->attributes);
  // The two copies of a seam position decode to one point.
  for (size_t f = 0; f < out->frame_count(); ++f)
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(out->vertex(f, 0)[k], out->vertex(f, 1)[k]);
      EXPECT_EQ(out->vertex(f, 3)[k], out->vertex(f, 4)[k]);
    }
}

}  // namespace
}  // namespace meshwave
