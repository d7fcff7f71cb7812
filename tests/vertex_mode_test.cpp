// Mode (iv): the vertex hierarchy over the input mesh, its lifting transform,
// and the codec on it (DESIGN.md 1b).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <set>

#include "../codec/common/batch_synthesis.h"
#include "../codec/common/vertex_hierarchy.h"
#include "../codec/common/wavelet.h"
#include "../codec/encoder/forward_transform.h"
#include "meshwave/decoder.h"
#include "meshwave/encoder.h"
#include "meshwave/io.h"
#include "meshwave/metrics.h"
#include "meshwave/prepare.h"
#include "meshwave/procedural.h"
#include "meshwave/topology.h"
#include "test_support.h"

namespace meshwave {
namespace {

Animation HorseOrTorus() {
  if (test::HaveData()) {
    Result<Animation> a = ReadAnimation(test::DataPath("horse-gallop.pc2"));
    if (a.ok()) return std::move(*a);
  }
  return MakeWavingTorus(48, 24, 12);
}

// Every level: triangles over that level's vertices only, manifold, with the
// input's Euler characteristic, boundary loops and components; every stencil
// and tree parent on a coarser level.
void ExpectValidHierarchy(const VertexHierarchy& vh, const std::vector<Triangle>& input, uint32_t n) {
  const Hierarchy& h = vh.h;
  ASSERT_EQ(h.vertex_count(), n);
  ASSERT_EQ(vh.vertex_of.size(), n);
  EXPECT_EQ(std::set<uint32_t>(vh.vertex_of.begin(), vh.vertex_of.end()).size(), n) << "not a permutation";
  const TopologyStats in = ComputeTopology(n, input);
  for (uint32_t j = 0; j <= h.levels; ++j) {
    for (const Triangle& t : h.level_triangles[j])
      for (uint32_t x : t) ASSERT_LT(x, h.level_vertices[j]) << "level " << j;
    const TopologyStats s = ComputeTopology(h.level_vertices[j], h.level_triangles[j]);
    EXPECT_EQ(s.non_manifold_edges, 0u) << "level " << j;
    EXPECT_EQ(s.euler_characteristic, in.euler_characteristic) << "level " << j;
    EXPECT_EQ(s.boundary_loops, in.boundary_loops) << "level " << j;
    EXPECT_EQ(s.components, in.components) << "level " << j;
  }
  // The finest level is the input, renumbered.
  std::vector<Triangle> finest = h.level_triangles[h.levels];
  for (Triangle& t : finest)
    for (uint32_t& x : t) x = vh.vertex_of[x];
  EXPECT_TRUE(SameTriangleSet(finest, input));
  const uint32_t base = h.base_count();
  for (uint32_t j = 1; j <= h.levels; ++j)
    for (uint32_t v = h.level_vertices[j - 1]; v < h.level_vertices[j]; ++v) {
      const uint32_t i = v - base;
      ASSERT_GT(vh.stencils.begin[i + 1], vh.stencils.begin[i]);
      float sum = 0;
      for (uint32_t k = vh.stencils.begin[i]; k < vh.stencils.begin[i + 1]; ++k) {
        ASSERT_LT(vh.stencils.index[k], h.level_vertices[j - 1]);
        sum += vh.stencils.weight[k];
      }
      EXPECT_NEAR(sum, 1.f, 1e-5f);
      if (h.tree_parent[v] != UINT32_MAX) {
        EXPECT_LT(h.tree_parent[v], h.level_vertices[j - 1]);
      }
    }
}

TEST(VertexHierarchy, EveryLevelIsAValidMeshOfInputVertices) {
  const Animation a = HorseOrTorus();
  VertexHierarchy vh;
  ASSERT_TRUE(BuildVertexHierarchy(a.vertex_count, a.triangles, kChooseVertexLevels, 64, &vh).ok());
  EXPECT_GE(vh.h.levels, 5u);
  EXPECT_LT(vh.h.base_count(), a.vertex_count / 20);
  ExpectValidHierarchy(vh, a.triangles, a.vertex_count);
}

TEST(VertexHierarchy, TheDecoderRebuildsTheSameHierarchyFromTheLevelCount) {
  const Animation a = HorseOrTorus();
  VertexHierarchy enc, dec;
  ASSERT_TRUE(BuildVertexHierarchy(a.vertex_count, a.triangles, kChooseVertexLevels, 64, &enc).ok());
  ASSERT_TRUE(BuildVertexHierarchy(a.vertex_count, a.triangles, enc.h.levels, 0, &dec).ok());
  EXPECT_EQ(enc.vertex_of, dec.vertex_of);
  EXPECT_EQ(enc.h.level_vertices, dec.h.level_vertices);
  EXPECT_EQ(enc.h.level_triangles, dec.h.level_triangles);
  EXPECT_EQ(enc.stencils.index, dec.stencils.index);
  EXPECT_EQ(enc.stencils.update, dec.stencils.update);
}

TEST(VertexHierarchy, MultipleComponentsBoundariesAndDegenerateInputStayValid) {
  if (!test::HaveData()) GTEST_SKIP() << "shared data absent";
  Result<Animation> chicken = ReadAnimation(test::DataPath("chickenCrossing.pc2"));
  ASSERT_TRUE(chicken.ok());
  VertexHierarchy vh;
  ASSERT_TRUE(BuildVertexHierarchy(chicken->vertex_count, chicken->triangles, kChooseVertexLevels, 64, &vh).ok());
  ExpectValidHierarchy(vh, chicken->triangles, chicken->vertex_count);
  // A tetrahedron cannot be simplified; repeated and out-of-range corners do not crash.
  const std::vector<Triangle> tet = {{0, 1, 2}, {0, 2, 3}, {0, 3, 1}, {1, 3, 2}};
  VertexHierarchy t;
  EXPECT_TRUE(BuildVertexHierarchy(4, tet, kChooseVertexLevels, 1, &t).ok());
  EXPECT_EQ(t.h.levels, 0u);
  // More levels than the connectivity allows is an error that names the field.
  const Status too_deep = BuildVertexHierarchy(4, tet, 1, 0, &t);
  EXPECT_FALSE(too_deep.ok());
  EXPECT_NE(too_deep.ToString().find("HEAD.spatial_levels"), std::string::npos) << too_deep.ToString();
  const std::vector<Triangle> junk = {{0, 0, 1}, {1, 2, 9}, {2, 3, 4}, {2, 4, 5}, {2, 5, 3}, {2, 3, 4}};
  EXPECT_TRUE(BuildVertexHierarchy(6, junk, kChooseVertexLevels, 1, &t).ok());
}

// The hierarchy is part of the format (format-spec 3.2): the decoder must
// derive, from any triangle list, exactly what the encoder derived. A hash of
// everything it derives on 3000 damaged grids (holes, duplicate, flipped,
// stray, degenerate and out-of-range faces, some lists shuffled) pins that
// down, so that a faster derivation that changes one choice on odd input is
// caught here rather than as streams that decode wrong. A change to the hash
// is a change to the format.
TEST(VertexHierarchy, DamagedGridsDeriveThePinnedHierarchies) {
  auto mix = [](uint64_t h, uint64_t x) { return (h ^ x) * 0x100000001b3ull; };
  uint64_t all = 0xcbf29ce484222325ull;
  size_t built = 0, levels = 0;
  for (uint32_t seed = 0; seed < 3000; ++seed) {
    std::mt19937 rng(seed);  // its outputs are fixed by the standard; nothing else random is used
    const uint32_t w = 3 + uint32_t(rng() % 28), h = 3 + uint32_t(rng() % 28), n = w * h;
    std::vector<Triangle> t;
    for (uint32_t y = 0; y + 1 < h; ++y)
      for (uint32_t x = 0; x + 1 < w; ++x) {
        const uint32_t a = y * w + x, b = a + 1, c = a + w, d = c + 1;
        if (rng() % 2)
          t.push_back({a, b, d}), t.push_back({a, d, c});
        else
          t.push_back({a, b, c}), t.push_back({b, d, c});
      }
    const size_t damage = seed % 8 == 0 ? 0 : 1 + rng() % 12;
    for (size_t k = 0; k < damage && !t.empty(); ++k) {
      const uint32_t kind = uint32_t(rng() % 6);
      const size_t f = rng() % t.size();
      if (kind == 0) t.erase(t.begin() + std::ptrdiff_t(f));
      if (kind == 1) t.push_back(t[f]);
      if (kind == 2) std::swap(t[f][0], t[f][1]);
      if (kind == 3) t.push_back({uint32_t(rng() % n), uint32_t(rng() % n), uint32_t(rng() % n)});
      if (kind == 4) t.push_back({t[f][0], t[f][0], t[f][1]});
      if (kind == 5) t.push_back({t[f][0], t[f][1], n + uint32_t(rng() % 3)});
    }
    if (seed % 3 == 0)
      for (size_t i = t.size(); i > 1; --i) std::swap(t[i - 1], t[rng() % i]);  // Fisher-Yates
    VertexHierarchy vh;
    const Status st = BuildVertexHierarchy(n, t, kChooseVertexLevels, 1 + uint32_t(rng() % 40), &vh);
    uint64_t one = mix(0xcbf29ce484222325ull, st.ok());
    if (st.ok()) {
      ++built, levels += vh.h.levels;
      for (uint32_t x : vh.h.level_vertices) one = mix(one, x);
      for (uint32_t x : vh.vertex_of) one = mix(one, x);
      for (uint32_t x : vh.h.tree_parent) one = mix(one, x);
      for (const std::vector<Triangle>& level : vh.h.level_triangles)
        for (const Triangle& tr : level)
          for (uint32_t c : tr) one = mix(one, c);
      for (uint32_t x : vh.stencils.index) one = mix(one, x);
      for (uint32_t x : vh.stencils.fan) one = mix(one, x);
      for (float x : vh.stencils.update) {
        uint32_t bits;
        std::memcpy(&bits, &x, 4);
        one = mix(one, bits);
      }
    }
    all = mix(all, one);
  }
  EXPECT_EQ(built, 3000u);
  EXPECT_GT(levels, 3000u);  // the grids do get simplified
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016llx", static_cast<unsigned long long>(all));
  EXPECT_STREQ(hex, "f088ef6ade4b01ff");  // the same from the hierarchy code of commit 71dbdb1 on
}

// Zero levels is zero rounds, not "choose": the decoder must not build levels
// the encoder did not code (a mesh with fewer vertices than the base size).
TEST(VertexHierarchy, ZeroLevelsMeansNoRound) {
  const Animation torus = MakeWavingTorus(24, 8, 4);
  VertexHierarchy vh;
  ASSERT_TRUE(BuildVertexHierarchy(torus.vertex_count, torus.triangles, 0, 0, &vh).ok());
  EXPECT_EQ(vh.h.levels, 0u);
  EXPECT_EQ(vh.h.base_count(), torus.vertex_count);
}

TEST(VertexMode, MeshSmallerThanTheBaseRoundTrips) {
  const Animation torus = MakeWavingTorus(24, 8, 12);  // 192 vertices, below the default base of 300
  for (uint32_t base : {300u, 32u}) {
    EncoderSettings s;
    s.mode = EncodeMode::kVertexHierarchy;
    s.auto_mode = false;
    s.gop = 4;
    s.vertex_base_vertices = base;
    Result<std::vector<uint8_t>> bytes = Encoder(s).Encode(torus);  // every plane kept
    ASSERT_TRUE(bytes.ok()) << bytes.status().ToString();
    DecodeOptions o;
    o.original_connectivity = true;
    Result<Animation> dec = Decoder(o).Decode(*bytes);
    ASSERT_TRUE(dec.ok()) << dec.status().ToString();
    EXPECT_LT(*KarniGotsmanError(torus, *dec), 0.05) << "base " << base;
  }
}

// A glTF split at its UV seams comes back with the input's own vertex list
// and triangles (the ORIG unweld table), at the finest level: in the input's
// order with keep_triangle_order, else the same oriented triangles in the order
// of the mesh the decoder holds (BASE's; the map's in mode iii) from a table
// that codes only each seam corner's copy (much smaller).
TEST(VertexMode, SeamSplitGltfComesBackWithItsOwnVertices) {
  MESHWAVE_REQUIRE_DATA();
  Result<Animation> input = ReadAnimation(test::DataPath("gltf/CesiumMan.gltf"));
  ASSERT_TRUE(input.ok()) << input.status().ToString();
  for (EncodeMode mode : {EncodeMode::kVertexHierarchy, EncodeMode::kTemporal, EncodeMode::kSpatioTemporal}) {
    uint64_t ordered_bytes = 0;
    for (bool keep_order : {true, false}) {
      EncoderSettings s;
      s.mode = mode;
      s.auto_mode = false;
      s.rate_bpvf = 4;
      s.keep_triangle_order = keep_order;
      EncodeReport rep;
      Result<std::vector<uint8_t>> bytes = Encoder(s).Encode(*input, &rep);
      ASSERT_TRUE(bytes.ok()) << bytes.status().ToString();
      EXPECT_GT(rep.bytes_original, 0u);  // the unweld table
      if (keep_order) ordered_bytes = rep.bytes_original;
      else if (mode == EncodeMode::kSpatioTemporal)  // ORIG also holds the map: measured 13470 against 22468
        EXPECT_LT(double(rep.bytes_original), 0.7 * double(ordered_bytes)) << "the table by corners";
      else EXPECT_LT(rep.bytes_original * 3, ordered_bytes) << "the table by corners";  // measured 2288 against 11286
      DecodeOptions o;
      o.original_connectivity = true;
      Result<Animation> dec = Decoder(o).Decode(*bytes);
      ASSERT_TRUE(dec.ok()) << dec.status().ToString();
      ASSERT_EQ(dec->vertex_count, input->vertex_count);
      if (keep_order) EXPECT_EQ(dec->triangles, input->triangles);  // the input's own list, in its order
      else EXPECT_TRUE(SameTriangleSet(dec->triangles, input->triangles));
      // Measured 0.017 % (mode iv), 0.165 % (mode i) and 0.20 % (mode iii) when this test was written.
      EXPECT_LT(*KarniGotsmanError(*input, *dec), mode == EncodeMode::kVertexHierarchy ? 0.05 : 0.4) << int(mode);
    }
  }
}

// An input without seams (nothing welded) keeps its triangle order too when
// asked: ORIG then holds a table of the order alone (measured 20,827 bytes on
// horse-gallop, 9.9 bits a triangle); by default it has no ORIG and the
// triangles come in BASE's order.
TEST(VertexMode, AnInputWithoutSeamsKeepsItsTriangleOrderWhenAsked) {
  MESHWAVE_REQUIRE_DATA();
  Result<Animation> input = ReadAnimation(test::DataPath("horse-gallop.pc2"));
  ASSERT_TRUE(input.ok()) << input.status().ToString();
  for (EncodeMode mode : {EncodeMode::kVertexHierarchy, EncodeMode::kTemporal}) {
    for (bool keep_order : {false, true}) {
      EncoderSettings s;
      s.mode = mode;
      s.auto_mode = false;
      s.rate_bpvf = 4;
      s.keep_triangle_order = keep_order;
      EncodeReport rep;
      Result<std::vector<uint8_t>> bytes = Encoder(s).Encode(*input, &rep);
      ASSERT_TRUE(bytes.ok()) << bytes.status().ToString();
      if (keep_order) {
        EXPECT_GT(rep.bytes_original, 0u);
        EXPECT_LT(rep.bytes_original * 8, input->triangles.size() * 12) << "about 10 bits a triangle";
      } else {
        EXPECT_EQ(rep.bytes_original, 0u);
      }
      DecodeOptions o;
      o.original_connectivity = true;
      Result<Animation> dec = Decoder(o).Decode(*bytes);
      ASSERT_TRUE(dec.ok()) << dec.status().ToString();
      ASSERT_EQ(dec->vertex_count, input->vertex_count);
      if (keep_order) EXPECT_EQ(dec->triangles, input->triangles);
      else EXPECT_NE(dec->triangles, input->triangles);  // Draco's order: what the option is for
      EXPECT_TRUE(SameTriangleSet(dec->triangles, input->triangles));
      EXPECT_LT(*KarniGotsmanError(*input, *dec), mode == EncodeMode::kVertexHierarchy ? 0.1 : 0.5) << int(mode);
    }
  }
}

class VertexLifting : public ::testing::TestWithParam<bool> {};

TEST_P(VertexLifting, PerfectReconstruction) {
  const Animation a = HorseOrTorus();
  VertexHierarchy vh;
  ASSERT_TRUE(BuildVertexHierarchy(a.vertex_count, a.triangles, kChooseVertexLevels, 64, &vh).ok());
  const SpatialTransform t{&vh.h, vh.stencils, GetParam()};
  std::vector<float> p(size_t(a.vertex_count) * 3);
  for (uint32_t k = 0; k < a.vertex_count; ++k)
    for (int d = 0; d < 3; ++d) p[size_t(k) * 3 + d] = a.positions[size_t(vh.vertex_of[k]) * 3 + d];
  std::vector<float> x = p;
  ForwardSpatial(t, x.data());
  // Details are far smaller than positions: the prediction works.
  double detail = 0, position = 0;
  for (uint32_t v = vh.h.base_count(); v < a.vertex_count; ++v)
    for (int d = 0; d < 3; ++d) detail += double(x[size_t(v) * 3 + d]) * x[size_t(v) * 3 + d], position += double(p[size_t(v) * 3 + d]) * p[size_t(v) * 3 + d];
  EXPECT_LT(detail, 0.01 * position);
  InverseSpatial(t, x.data(), vh.h.levels);
  for (size_t i = 0; i < x.size(); ++i) ASSERT_NEAR(x[i], p[i], 1e-4f) << i;
}

INSTANTIATE_TEST_SUITE_P(Frames, VertexLifting, ::testing::Bool(),
                         [](const auto& param_info) { return param_info.param ? "LocalFrames" : "GlobalFrame"; });

// Format-spec 6 defines a fan's turns as the binary64 cos and sin of 2 pi k / n
// rounded to binary32. None of those values, for fans of up to 1024 vertices,
// lies within two binary64 ulps of a binary32 rounding boundary, so a C library
// whose cos and sin are off by up to two ulps gives the same turns, and decoders
// built on other libms get the same bits; the table and the direct computation
// past it are those values.
TEST(VertexLifting, FanTurnsDoNotDependOnTheLastBitsOfLibm) {
  for (uint32_t n = 1; n <= 1024; ++n)
    for (uint32_t k = 0; k < n; ++k) {
      const double a = 6.283185307179586 * double(k) / double(n);
      float turn[2];
      wavelet_detail::FanTurn(k, n, &turn[0], &turn[1]);
      const double exact[2] = {std::cos(a), std::sin(a)};
      for (int i = 0; i < 2; ++i) {
        ASSERT_EQ(turn[i], float(exact[i])) << "n " << n << " k " << k;
        double lo = exact[i], hi = exact[i];
        for (int ulp = 0; ulp < 2; ++ulp) lo = std::nextafter(lo, -2.0), hi = std::nextafter(hi, 2.0);
        ASSERT_EQ(float(lo), turn[i]) << "n " << n << " k " << k << (i ? " sin" : " cos");
        ASSERT_EQ(float(hi), turn[i]) << "n " << n << " k " << k << (i ? " sin" : " cos");
      }
    }
}

// The decoder synthesizes several rows at once (SIMD lanes); every row must
// get the bits the one-row synthesis gives it, including the lanes whose fan
// frames take a special case (a collapsed fan, a fan along its own normal).
// The fan frame's tangent, P(C) - n x S (format-spec 6), is the sum of the
// fan's in-plane offsets turned back by their places: the same direction as
// that sum taken the long way, in binary64, in the plane of the frame towards
// r_0; where the normal vanishes, the frame towards r_0 (the identity here).
// Fan frames do not depend on the units: a fan scaled by 2^k (exact in
// binary32) has the very same frame, from edges of 2^-40 to 2^60 (the normal's
// squared length, which grows with the fourth power of the edges, under- or
// overflows binary32 beyond about 2^+-30; format-spec 6, "normalized"), and
// so does mode iii's frame of an edge.
TEST(VertexLifting, FramesDoNotDependOnTheUnits) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  for (uint32_t k = 3; k <= 12; ++k) {
    Stencils s;
    s.fan_begin = {0, k};
    std::vector<float> p(size_t(k) * 3);
    for (uint32_t i = 0; i < k; ++i) {
      s.fan.push_back(i);
      const double a = 6.283185307179586 * i / k;
      p[i * 3] = float(std::cos(a)) + 0.3f * u(rng), p[i * 3 + 1] = float(std::sin(a)) + 0.3f * u(rng);
      p[i * 3 + 2] = 0.3f * u(rng);
    }
    float unit[9];
    wavelet_detail::FanFrame(s, 0, p.data(), unit);
    float normal[3], edge[3] = {p[0], p[1], p[2]}, unit_edge[9];
    std::copy_n(p.data() + 3, 3, normal);
    wavelet_detail::OrthonormalFrame(normal, edge, unit_edge);
    for (int e = -40; e <= 60; e += 5) {
      std::vector<float> q(p);
      for (float& x : q) x = std::ldexp(x, e);
      float f[9], g[9], n2[3], e2[3];
      wavelet_detail::FanFrame(s, 0, q.data(), f);
      for (int d = 0; d < 3; ++d) n2[d] = std::ldexp(normal[d], 2 * e), e2[d] = std::ldexp(edge[d], e);  // a normal scales twice
      wavelet_detail::OrthonormalFrame(n2, e2, g);
      for (int j = 0; j < 9; ++j) {
        ASSERT_EQ(f[j], unit[j]) << "fan of " << k << " at 2^" << e << ", entry " << j;
        ASSERT_EQ(g[j], unit_edge[j]) << "edge frame at 2^" << e << ", entry " << j;
      }
    }
  }
  float zero[3] = {0, 0, 0}, edge[3] = {1, 0, 0}, f[9], unit[3];
  EXPECT_FALSE(wavelet_detail::UnitNormal(zero, unit));
  wavelet_detail::OrthonormalFrame(zero, edge, f);
  for (int j = 0; j < 9; ++j) EXPECT_EQ(f[j], j % 4 == 0 ? 1.f : 0.f);  // no direction: the identity
  const float inf[3] = {INFINITY, 0, 0};
  EXPECT_FALSE(wavelet_detail::UnitNormal(inf, unit));
}

// The codec does not depend on the units: the torus scaled by 2^40 or 2^-40
// (where fan normals' squared lengths over- and underflow binary32) decodes
// to exactly 2^40 or 2^-40 times the unscaled decode. Before the scaled
// normal (format-spec 6), the decode at 2^40, scaled back, was up to 0.068
// units from the unscaled one (`meshwave generate`'s torus, this encode).
TEST(VertexMode, ScaledInputsDecodeToTheScaledDecode) {
  const Animation torus = MakeWavingTorus(24, 8, 12);
  EncoderSettings s;
  s.mode = EncodeMode::kVertexHierarchy;
  s.auto_mode = false;
  s.rate_bpvf = 6;
  s.gop = 4;
  s.vertex_base_vertices = 24;
  DecodeOptions o;
  o.original_connectivity = true;
  Result<std::vector<uint8_t>> plain = Encoder(s).Encode(torus);
  ASSERT_TRUE(plain.ok()) << plain.status().ToString();
  Result<Animation> want = Decoder(o).Decode(*plain);
  ASSERT_TRUE(want.ok());
  for (int e : {40, -40, 20}) {
    Animation scaled = torus;
    for (float& x : scaled.positions) x = std::ldexp(x, e);
    Result<std::vector<uint8_t>> bytes = Encoder(s).Encode(scaled);
    ASSERT_TRUE(bytes.ok()) << bytes.status().ToString();
    Result<Animation> got = Decoder(o).Decode(*bytes);
    ASSERT_TRUE(got.ok()) << got.status().ToString();
    ASSERT_EQ(got->positions.size(), want->positions.size());
    size_t differ = 0;
    for (size_t i = 0; i < got->positions.size(); ++i) differ += got->positions[i] != std::ldexp(want->positions[i], e);
    EXPECT_EQ(differ, 0u) << "2^" << e;
  }
}

TEST(VertexLifting, FanTangentIsTheTurnedSumOfTheInPlaneOffsets) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  for (uint32_t k = 3; k <= 70; ++k) {  // past FanTurns' table too
    for (int trial = 0; trial < 20; ++trial) {
      Stencils s;
      s.fan_begin = {0, k};
      std::vector<float> p(size_t(k) * 3);
      const float noise = trial < 10 ? 0.2f : 1.f;  // near-regular fans, then wild ones
      for (uint32_t i = 0; i < k; ++i) {
        s.fan.push_back(i);
        const double a = 6.283185307179586 * i / k;
        p[i * 3] = float(std::cos(a)) + noise * u(rng), p[i * 3 + 1] = float(std::sin(a)) + noise * u(rng);
        p[i * 3 + 2] = noise * u(rng);
      }
      float f[9];
      wavelet_detail::FanFrame(s, 0, p.data(), f);
      double c[3] = {0, 0, 0}, n[3] = {0, 0, 0};
      for (uint32_t i = 0; i < k; ++i)
        for (int d = 0; d < 3; ++d) c[d] += p[i * 3 + d] / double(k);
      auto off = [&](uint32_t i, int d) { return double(p[(i % k) * 3 + d]) - c[d]; };
      for (uint32_t i = 0; i < k; ++i) {
        n[0] += off(i, 1) * off(i + 1, 2) - off(i, 2) * off(i + 1, 1);
        n[1] += off(i, 2) * off(i + 1, 0) - off(i, 0) * off(i + 1, 2);
        n[2] += off(i, 0) * off(i + 1, 1) - off(i, 1) * off(i + 1, 0);
      }
      const double nl = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      for (double& x : n) x /= nl;
      // (t0, u0): the frame towards r_0.
      double t0[3], e_n = 0;
      for (int d = 0; d < 3; ++d) e_n += off(0, d) * n[d];
      for (int d = 0; d < 3; ++d) t0[d] = off(0, d) - e_n * n[d];
      const double tl0 = std::sqrt(t0[0] * t0[0] + t0[1] * t0[1] + t0[2] * t0[2]);
      for (double& x : t0) x /= tl0;
      const double u0[3] = {n[1] * t0[2] - n[2] * t0[1], n[2] * t0[0] - n[0] * t0[2], n[0] * t0[1] - n[1] * t0[0]};
      double zx = 0, zy = 0;
      for (uint32_t i = 0; i < k; ++i) {
        const double x = off(i, 0) * t0[0] + off(i, 1) * t0[1] + off(i, 2) * t0[2];
        const double y = off(i, 0) * u0[0] + off(i, 1) * u0[1] + off(i, 2) * u0[2];
        const double a = 6.283185307179586 * i / k;
        zx += x * std::cos(a) + y * std::sin(a), zy += y * std::cos(a) - x * std::sin(a);
      }
      const double zl = std::hypot(zx, zy);
      ASSERT_GT(zl, 1e-3) << k << " " << trial;
      for (int d = 0; d < 3; ++d) {
        EXPECT_NEAR(f[d], n[d], 1e-4) << "normal, fan of " << k << ", trial " << trial;
        EXPECT_NEAR(f[3 + d], (zx * t0[d] + zy * u0[d]) / zl, 1e-4) << "tangent, fan of " << k << ", trial " << trial;
        EXPECT_NEAR(f[6 + d], n[(d + 1) % 3] * f[3 + (d + 2) % 3] - n[(d + 2) % 3] * f[3 + (d + 1) % 3], 1e-4);
      }
    }
  }
  // A fan on a line has no normal: the frame towards r_0 (OrthonormalFrame), the identity.
  Stencils s;
  s.fan_begin = {0, 4};
  s.fan = {0, 1, 2, 3};
  const std::vector<float> line = {0, 0, 0, 1, 0, 0, 2, 0, 0, 3, 0, 0};
  float f[9];
  wavelet_detail::FanFrame(s, 0, line.data(), f);
  for (int i = 0; i < 9; ++i) EXPECT_EQ(f[i], i % 4 == 0 ? 1.f : 0.f) << i;
}

TEST(VertexLifting, RowsAtOnceGiveTheOneRowBits) {
  const Animation a = HorseOrTorus();
  VertexHierarchy vh;
  ASSERT_TRUE(BuildVertexHierarchy(a.vertex_count, a.triangles, kChooseVertexLevels, 64, &vh).ok());
  const SpatialTransform t{&vh.h, vh.stencils, true};
  const size_t width = size_t(a.vertex_count) * 3;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> detail(-0.01f, 0.01f);
  const uint32_t frames = uint32_t(std::min<size_t>(a.frame_count(), 13));
  std::vector<float> rows(width * frames);
  for (uint32_t r = 0; r < frames; ++r) {
    std::vector<float> p(width);
    for (uint32_t k = 0; k < a.vertex_count; ++k)
      for (int d = 0; d < 3; ++d) p[size_t(k) * 3 + d] = a.positions[(size_t(r) * a.vertex_count + vh.vertex_of[k]) * 3 + d];
    ForwardSpatial(t, p.data());
    for (size_t i = 0; i < width; ++i) p[i] += detail(rng);  // a decoder's values are not the encoder's
    if (r == 3) std::fill(p.begin(), p.end(), 0.f);            // every fan collapsed
    if (r == 5)                                                 // the base on a line: its fans have no normal
      for (uint32_t k = 0; k < vh.h.base_count(); ++k) p[size_t(k) * 3 + 2] = 0.f, p[size_t(k) * 3] = 0.f;
    std::copy(p.begin(), p.end(), rows.begin() + std::ptrdiff_t(r * width));
  }
  for (uint32_t max_level : {vh.h.levels, vh.h.levels > 1 ? vh.h.levels - 1 : 1u}) {
    std::vector<float> one = rows;
    for (uint32_t r = 0; r < frames; ++r) InverseSpatial(t, one.data() + r * width, max_level);
    for (uint32_t count = 1; count <= frames; count += 5) {
      std::vector<uint32_t> ids;
      for (uint32_t r = 0; r < count; ++r) ids.push_back((r * 7) % frames);  // a spread-out subset
      std::sort(ids.begin(), ids.end());
      ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
      for (int threads : {1, 3}) {  // batches on several workers too
        std::vector<float> many = rows;
        InverseSpatialRows(t, many.data(), width, ids.data(), ids.size(), max_level, threads);
        for (uint32_t r = 0; r < frames; ++r) {
          const bool done = std::binary_search(ids.begin(), ids.end(), r);
          const float* want = (done ? one.data() : rows.data()) + r * width;
          ASSERT_EQ(std::memcmp(want, many.data() + r * width, width * sizeof(float)), 0)
              << "row " << r << " of " << ids.size() << ", max_level " << max_level << ", " << threads << " threads";
        }
      }
    }
  }
}

TEST(AutoMode, WithoutATargetWeighsSizeAgainstError) {
  // With no target every plane is kept, so the candidates differ in size:
  // horse-gallop's mode (i) stream is 1.55x mode (iv)'s for 3 % less KG error
  // (measured when this test was written). Auto keeps mode (iv), whose error
  // stays within the finest step's; with a rate target it keeps the lower KG.
  MESHWAVE_REQUIRE_DATA();
  Result<Animation> input = ReadAnimation(test::DataPath("horse-gallop.pc2"));
  ASSERT_TRUE(input.ok());
  auto encode = [&](bool auto_mode, EncodeMode mode, double rate, EncodeReport* rep) {
    EncoderSettings s;
    s.auto_mode = auto_mode;
    s.mode = mode;
    s.rate_bpvf = rate;
    Result<std::vector<uint8_t>> b = Encoder(s).Encode(*input, rep);
    EXPECT_TRUE(b.ok()) << b.status().ToString();
    return b.ok() ? *b : std::vector<uint8_t>();
  };
  EncodeReport auto_rep, iv_rep, i_rep;
  const std::vector<uint8_t> chosen = encode(true, EncodeMode::kSpatioTemporal, 0, &auto_rep);
  const std::vector<uint8_t> iv = encode(false, EncodeMode::kVertexHierarchy, 0, &iv_rep);
  const std::vector<uint8_t> i = encode(false, EncodeMode::kTemporal, 0, &i_rep);
  EXPECT_GT(double(i.size()), 1.3 * double(iv.size()));
  EXPECT_EQ(auto_rep.mode, 4);
  EXPECT_TRUE(chosen == iv) << chosen.size() << " bytes kept, mode (iv) " << iv.size();
  // At a rate both reach, the streams have the same size and the lower error wins.
  EncodeReport rated;
  encode(true, EncodeMode::kSpatioTemporal, 16, &rated);
  DecodeOptions o;
  o.original_connectivity = true;
  double kg[2];
  for (int k = 0; k < 2; ++k) {
    EncodeReport r;
    Result<Animation> dec = Decoder(o).Decode(encode(false, k ? EncodeMode::kTemporal : EncodeMode::kVertexHierarchy, 16, &r));
    ASSERT_TRUE(dec.ok());
    kg[k] = *KarniGotsmanError(*input, *dec);
  }
  EXPECT_EQ(rated.mode, kg[1] < kg[0] ? 1 : 4) << kg[0] << " " << kg[1];
}

TEST(VertexMode, RoundTripRateAndLevelsOfDetailOnTheInputMesh) {
  MESHWAVE_REQUIRE_DATA();
  Result<Animation> input = ReadAnimation(test::DataPath("horse-gallop.pc2"));
  ASSERT_TRUE(input.ok());
  EncoderSettings s;
  s.mode = EncodeMode::kVertexHierarchy;
  s.auto_mode = false;
  s.rate_bpvf = 4;
  EncodeReport rep;
  Result<std::vector<uint8_t>> bytes = Encoder(s).Encode(*input, &rep);
  ASSERT_TRUE(bytes.ok()) << bytes.status().ToString();
  EXPECT_EQ(rep.mode, 4);
  EXPECT_EQ(rep.bytes_original, 0u);  // no map: the hierarchy is the input mesh
  const double bpvf = double(bytes->size()) * 8 / (double(input->vertex_count) * double(input->frame_count()));
  EXPECT_LE(bpvf, 4.0);
  EXPECT_GE(bpvf, 0.97 * 4.0);
  DecodeOptions o;
  o.original_connectivity = true;
  DecodeInfo info;
  Result<Animation> dec = Decoder(o).Decode(*bytes, &info);
  ASSERT_TRUE(dec.ok()) << dec.status().ToString();
  ASSERT_EQ(dec->vertex_count, input->vertex_count);
  EXPECT_TRUE(SameTriangleSet(dec->triangles, input->triangles));
  // Measured 0.163 % when this test was written.
  EXPECT_LT(*KarniGotsmanError(*input, *dec), 0.2);
  // Each coarser level: that level's vertices (input positions, in input
  // order) and a valid mesh with the input's topology.
  ASSERT_GE(info.levels, 3u);
  for (int lod : {int(info.levels) - 1, int(info.levels) - 3, 0}) {
    o.lod = lod;
    DecodeInfo li;
    Result<Animation> coarse = Decoder(o).Decode(*bytes, &li);
    ASSERT_TRUE(coarse.ok()) << coarse.status().ToString();
    ASSERT_EQ(coarse->vertex_count, info.level_vertices[size_t(lod)]);
    EXPECT_EQ(ComputeTopology(coarse->vertex_count, coarse->triangles).non_manifold_edges, 0u);
    EXPECT_EQ(ComputeTopology(coarse->vertex_count, coarse->triangles).euler_characteristic,
              ComputeTopology(input->vertex_count, input->triangles).euler_characteristic);
    // Every output vertex is an input vertex, near its input position.
    const BoundingBox box = FrameBoundingBox(*input, 0);
    double worst = 0;
    for (uint32_t v = 0; v < coarse->vertex_count; ++v) {
      double best = INFINITY;
      const float* c = coarse->positions.data() + size_t(v) * 3;
      for (uint32_t k = 0; k < input->vertex_count; ++k) {
        const float* q = input->positions.data() + size_t(k) * 3;
        best = std::min(best, double(std::hypot(c[0] - q[0], c[1] - q[1], c[2] - q[2])));
      }
      worst = std::max(worst, best);
    }
    // The update step smooths coarse levels: the base (about 50 vertices) sits
    // further from the input's vertices than a level near the finest.
    EXPECT_LT(worst, (lod == 0 ? 0.1 : 0.02) * box.diagonal()) << "lod " << lod;
  }
}

}  // namespace
}  // namespace meshwave
