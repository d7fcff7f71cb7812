// Faces of more than 3 corners: kept by the mesh writers, and given back by a
// decode on the input's connectivity through the POLY chunk (spec 4.9).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <map>
#include <random>

#include "../codec/common/format.h"
#include "../codec/common/polygons.h"
#include "meshwave/decoder.h"
#include "meshwave/encoder.h"
#include "meshwave/io.h"
#include "meshwave/meshwave_c.h"
#include "meshwave/metrics.h"
#include "meshwave/procedural.h"
#include "test_support.h"

namespace meshwave {
namespace {

// Each face's corners, in order (flattened faces split by their counts); a
// triangle's from its least corner (a decoder keeps a triangle's orientation,
// not its first corner; a polygon's first corner it keeps).
std::vector<std::vector<uint32_t>> FaceCorners(const Animation& a) {
  std::vector<uint32_t> flat;
  std::vector<std::vector<uint32_t>> faces;
  std::vector<uint32_t> counts = a.polygon_corners;
  if (counts.empty()) {
    for (const Triangle& t : a.triangles) flat.insert(flat.end(), t.begin(), t.end());
    counts.assign(a.triangles.size(), 3);
  } else {
    EXPECT_TRUE(FacesFromFans(a.triangles, a.polygon_corners, &flat));
  }
  size_t at = 0;
  for (uint32_t c : counts) {
    faces.emplace_back(flat.begin() + ptrdiff_t(at), flat.begin() + ptrdiff_t(at + c)), at += c;
    if (c == 3) std::rotate(faces.back().begin(), std::min_element(faces.back().begin(), faces.back().end()), faces.back().end());
  }
  return faces;
}

// The animation's triangles paired into quads where two share an edge (in
// order, greedily), each quad (a, b, c, d) from (a, b, c) and (a, c, d); a
// pentagon is made of every 50th quad and a third triangle where one fits.
Animation WithPolygons(const Animation& in) {
  std::map<std::pair<uint32_t, uint32_t>, uint32_t> edge;  // directed edge -> triangle
  for (uint32_t t = 0; t < in.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) edge[{in.triangles[t][size_t(k)], in.triangles[t][size_t(k + 1) % 3]}] = t;
  std::vector<uint8_t> used(in.triangles.size(), 0);
  std::vector<std::vector<uint32_t>> faces;
  for (uint32_t t = 0; t < in.triangles.size(); ++t) {
    if (used[t]) continue;
    used[t] = 1;
    std::vector<uint32_t> f(in.triangles[t].begin(), in.triangles[t].end());
    // Grow the fan from f[0]: a triangle across (f[0], last corner) adds a corner.
    const size_t want = faces.size() % 50 == 0 ? 5 : 4;
    while (f.size() < want) {
      auto it = edge.find({f[0], f.back()});
      if (it == edge.end() || used[it->second]) break;
      const Triangle& u = in.triangles[it->second];
      const int k = u[0] == f[0] ? 0 : u[1] == f[0] ? 1 : 2;
      const uint32_t d = u[size_t(k + 2) % 3];
      if (std::count(f.begin(), f.end(), d)) break;
      used[it->second] = 1;
      f.push_back(d);
    }
    faces.push_back(f);
  }
  Animation out = in;
  out.triangles.clear();
  out.polygon_corners.clear();
  for (const std::vector<uint32_t>& f : faces) {
    for (size_t j = 1; j + 1 < f.size(); ++j) out.triangles.push_back({f[0], f[j], f[j + 1]});
    out.polygon_corners.push_back(uint32_t(f.size()));
  }
  return out;
}

TEST(Polygons, TheSegmentRoundTripsAndHostileBytesAreRefusedOrConsistent) {
  const Animation torus = WithPolygons(MakeWavingTorus(16, 8, 2));
  ASSERT_GT(torus.polygon_count(), 50u);
  // The encoder's view: the faces over the triangles in a shuffled order.
  std::vector<uint32_t> order(torus.triangles.size());
  for (uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  std::mt19937 rng(7);
  std::shuffle(order.begin(), order.end(), rng);
  std::vector<uint32_t> position(order.size());
  std::vector<Triangle> shuffled(order.size());
  for (uint32_t i = 0; i < order.size(); ++i) {
    position[order[i]] = i;
    const Triangle& t = torus.triangles[order[i]];
    shuffled[i] = i % 3 == 0 ? t : Triangle{t[1], t[2], t[0]};  // rotated, as a decoder's may be
  }
  std::vector<PolygonFan> fans;
  size_t t = 0;
  for (uint32_t c : torus.polygon_corners) {
    PolygonFan f;
    for (uint32_t j = 0; j + 2 < c; ++j) f.triangles.push_back(position[t + j]);  // in fan order
    f.apex = torus.triangles[t][0];
    t += c - 2;
    if (c > 3) fans.push_back(f);
  }
  uint32_t kept = 0, left_out = 0;
  const std::vector<uint8_t> payload = EncodePolygons(shuffled, fans, &kept, &left_out);
  EXPECT_EQ(kept, fans.size());  // a manifold mesh: every fan found across its edges
  EXPECT_EQ(left_out, 0u);
  std::vector<Triangle> tri = shuffled;
  std::vector<uint32_t> corners;
  ASSERT_TRUE(DecodePolygons(payload.data(), payload.size(), 0, &tri, &corners).ok());
  Animation back;
  back.triangles = tri;
  back.polygon_corners = corners;
  std::vector<std::vector<uint32_t>> want = FaceCorners(torus), got = FaceCorners(back);
  std::sort(want.begin(), want.end());
  std::sort(got.begin(), got.end());
  EXPECT_EQ(got, want);  // every face with its own first corner
  // A wrong polygon count, and random bytes: an error, or faces that cover the triangles.
  tri = shuffled;
  std::vector<uint8_t> miscounted = payload;
  miscounted[0] = uint8_t(miscounted[0] + 1);  // polygon_count (u32, little-endian) + 1
  EXPECT_FALSE(DecodePolygons(miscounted.data(), miscounted.size(), 0, &tri, &corners).ok());
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<uint8_t> junk(5 + rng() % 64);
    for (uint8_t& b : junk) b = uint8_t(rng());
    junk[0] = uint8_t(1 + rng() % 40), junk[1] = junk[2] = junk[3] = 0;  // polygon_count 1 .. 40
    tri = shuffled;
    const Status st = DecodePolygons(junk.data(), junk.size(), 0, &tri, &corners);
    if (!st.ok()) {
      EXPECT_NE(st.message().find("POLY.faces"), std::string::npos) << st.message();
      continue;
    }
    size_t sum = 0;
    for (uint32_t c : corners) sum += c - 2;
    EXPECT_EQ(sum, shuffled.size());
    EXPECT_EQ(tri.size(), shuffled.size());
  }
}

TEST(Polygons, ClosedAndBrokenFansAreNoPolygon) {
  // Around vertex 0: a closed fan of 4 triangles, then a fan whose rim forks.
  const std::vector<Triangle> t = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 1}, {0, 5, 6}, {0, 5, 7}};
  std::vector<uint32_t> c;
  EXPECT_FALSE(PolygonCorners(t, {0, 1, 2, 3}, 0, &c));
  EXPECT_TRUE(PolygonCorners(t, {0, 1, 2}, 0, &c));
  EXPECT_EQ(c, (std::vector<uint32_t>{0, 1, 2, 3, 4}));
  EXPECT_FALSE(PolygonCorners(t, {4, 5}, 0, &c));  // two edges from 5
  EXPECT_FALSE(PolygonCorners(t, {0, 4}, 0, &c));  // not one chain
  EXPECT_FALSE(PolygonCorners(t, {0, 1}, 1, &c));  // vertex 1 is not in triangle 1
}

TEST(Polygons, TheMeshWritersKeepThem) {
  const Animation torus = WithPolygons(MakeWavingTorus(16, 8, 1));
  test::TempDir dir;
  for (const char* ext : {".obj", ".ply", ".off"}) {
    const std::string path = dir.path(std::string("torus") + ext);
    ASSERT_TRUE(WriteAnimation(torus, path).ok()) << ext;
    Result<Animation> back = ReadAnimation(path);
    ASSERT_TRUE(back.ok()) << back.status().ToString();
    EXPECT_EQ(back->polygon_corners, torus.polygon_corners) << ext;
    EXPECT_EQ(back->triangles, torus.triangles) << ext;
  }
}

// horse-gallop's triangles paired into quads (and some pentagons): every mode
// gives the faces back on the input's connectivity, one-shot and streamed.
TEST(Polygons, EveryModeGivesTheFacesBackOnRealData) {
  MESHWAVE_REQUIRE_DATA();
  Result<Animation> horse = ReadAnimation(test::DataPath("horse-gallop.pc2"));
  ASSERT_TRUE(horse.ok()) << horse.status().ToString();
  const Animation input = WithPolygons(*horse);
  ASSERT_GT(input.polygon_count(), 7000u);
  std::vector<std::vector<uint32_t>> want = FaceCorners(input);
  std::sort(want.begin(), want.end());
  const Animation torus = WithPolygons(MakeWavingTorus(32, 24, 12));
  std::vector<std::vector<uint32_t>> torus_want = FaceCorners(torus);
  std::sort(torus_want.begin(), torus_want.end());
  for (EncodeMode mode : {EncodeMode::kVertexHierarchy, EncodeMode::kTemporal, EncodeMode::kSpatioTemporal}) {
    const bool remesh = mode == EncodeMode::kSpatioTemporal;  // the torus: a remesh of the horse is slow for the suite
    const Animation& in = remesh ? torus : input;
    EncoderSettings s;
    s.mode = mode;
    s.auto_mode = false;
    s.rate_bpvf = remesh ? 16 : 4;
    EncodeReport rep;
    Result<std::vector<uint8_t>> bytes = Encoder(s).Encode(in, &rep);
    ASSERT_TRUE(bytes.ok()) << bytes.status().ToString();
    EXPECT_TRUE(rep.warnings.empty()) << rep.warnings[0];
    uint32_t poly_bytes = 0;
    ASSERT_TRUE(test::FindChunk(*bytes, "POLY", nullptr, &poly_bytes));
    // Measured 1.99 bits a polygon on horse-gallop (2,017 bytes with the chunk
    // header for 8,104) when this test was written; 3.3 with each further
    // triangle's index gap instead of the edge it lies across.
    if (!remesh) EXPECT_LT(poly_bytes * 8, in.polygon_count() * 5 / 2) << "bits per polygon";
    std::printf("mode %d: POLY %u bytes with its header for %u polygons, %.2f bits a polygon\n", int(mode), poly_bytes + 12,
                in.polygon_count(), double(poly_bytes + 12) * 8 / in.polygon_count());
    DecodeOptions o;
    o.original_connectivity = true;
    Result<Animation> dec = Decoder(o).Decode(*bytes);
    ASSERT_TRUE(dec.ok()) << dec.status().ToString();
    EXPECT_EQ(dec->polygon_count(), in.polygon_count());
    std::vector<std::vector<uint32_t>> got = FaceCorners(*dec);
    std::sort(got.begin(), got.end());
    EXPECT_EQ(got, remesh ? torus_want : want) << int(mode);
    EXPECT_LT(*KarniGotsmanError(in, *dec), remesh ? 0.4 : 0.3);
    // The streaming decoder gives the same faces.
    StreamDecoder sd(o);
    ASSERT_TRUE(sd.Push(bytes->data(), bytes->size(), [](uint32_t, const float*) { return true; }).ok());
    ASSERT_NE(sd.shape(), nullptr);
    EXPECT_EQ(sd.shape()->polygon_corners, dec->polygon_corners);
    EXPECT_EQ(sd.shape()->triangles, dec->triangles);
    // The C API gives the same faces.
    if (mode == EncodeMode::kTemporal) {
      mw_decoder_options options;
      mw_decoder_options_init(&options);
      options.original_connectivity = 1;
      mw_decoder* d = mw_decoder_create(&options);
      ASSERT_NE(d, nullptr);
      EXPECT_EQ(mw_decoder_face_count(d), 0u);  // before the first GOP
      ASSERT_EQ(mw_decoder_push(d, bytes->data(), bytes->size(), [](void*, uint32_t, const float*, uint32_t) { return 1; },
                                nullptr),
                MW_OK);
      std::vector<uint32_t> counts(mw_decoder_face_count(d));
      ASSERT_EQ(mw_decoder_face_corners(d, counts.data()), MW_OK);
      EXPECT_EQ(counts, dec->polygon_corners);
      std::vector<uint32_t> tri(size_t(mw_decoder_triangle_count(d)) * 3);
      ASSERT_EQ(mw_decoder_triangles(d, tri.data()), MW_OK);
      EXPECT_EQ(std::memcmp(tri.data(), dec->triangles.data(), tri.size() * 4), 0);
      mw_decoder_destroy(d);
    }
    // A coarser level of mode iv has other triangles: no polygons there.
    if (mode == EncodeMode::kVertexHierarchy) {
      o.lod = 2;
      Result<Animation> coarse = Decoder(o).Decode(*bytes);
      ASSERT_TRUE(coarse.ok()) << coarse.status().ToString();
      EXPECT_TRUE(coarse->polygon_corners.empty());
    }
  }
}

}  // namespace
}  // namespace meshwave
