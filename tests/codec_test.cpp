// Codec: range coder, lifting transforms, zerotree coder, container, and the
// encoder/decoder round trip on procedural and real animations.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <set>

#include "../codec/common/format.h"
#include "../codec/common/hierarchy.h"
#include "../codec/common/range_coder.h"
#include "../codec/common/wavelet.h"
#include "../codec/common/zerotree.h"
#include "../codec/encoder/forward_transform.h"
#include "../codec/encoder/header_check.h"
#include "../codec/encoder/zerotree_encoder.h"
#include "meshwave/decoder.h"
#include "meshwave/encoder.h"
#include "meshwave/io.h"
#include "meshwave/metrics.h"
#include "meshwave/prepare.h"
#include "meshwave/procedural.h"
#include "meshwave/remesh.h"
#include "meshwave/topology.h"
#include "octasphere.h"
#include "test_support.h"

namespace meshwave {
namespace {

TEST(RangeCoder, RoundTripsSegmentsWithSharedModels) {
  std::mt19937 rng(7);
  for (double p1 : {0.5, 0.1, 0.01, 0.9, 0.999}) {
    std::bernoulli_distribution bit(p1);
    std::vector<std::vector<int>> segments(5);
    BitModel enc_models[4];
    RangeEncoder enc;
    std::vector<std::vector<uint8_t>> bytes;
    for (size_t s = 0; s < segments.size(); ++s) {
      const size_t n = s * 997 + 1;
      for (size_t i = 0; i < n; ++i) segments[s].push_back(bit(rng));
      for (size_t i = 0; i < n; ++i) {
        if (i % 7 == 3)
          enc.EncodeDirect(segments[s][i]);
        else
          enc.Encode(enc_models[i % 4], segments[s][i]);
      }
      bytes.push_back(enc.Finish());
    }
    BitModel dec_models[4];
    for (size_t s = 0; s < segments.size(); ++s) {
      RangeDecoder dec(bytes[s].data(), bytes[s].size());
      for (size_t i = 0; i < segments[s].size(); ++i) {
        const int b = i % 7 == 3 ? dec.DecodeDirect() : dec.Decode(dec_models[i % 4]);
        ASSERT_EQ(b, segments[s][i]) << "p1 " << p1 << " segment " << s << " bit " << i;
      }
    }
    // Skewed bits compress: far fewer bytes than bits / 8.
    if (p1 == 0.01) {
      size_t total = 0, nbits = 0;
      for (size_t s = 0; s < segments.size(); ++s) total += bytes[s].size(), nbits += segments[s].size();
      EXPECT_LT(total * 8, nbits / 3);
    }
  }
}

TEST(RangeCoder, EmptySegmentIsEmpty) {
  RangeEncoder enc;
  EXPECT_TRUE(enc.Finish().empty());
}

// DecodeFlat (no branch on the bit) is Decode with other instructions: the
// same bits and the same model updates, decision after decision, on any bytes:
// coded streams, runs that drive a model to its bounds, random bytes and
// streams cut short (read as if followed by zeros).
TEST(RangeCoder, FlatDecodeGivesTheBitsAndModelsOfDecode) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 60; ++trial) {
    std::vector<uint8_t> bytes;
    const size_t bits = 1 + rng() % 4000;
    if (trial % 3 == 2) {
      bytes.resize(rng() % 600);
      for (uint8_t& b : bytes) b = uint8_t(rng());
    } else {
      const double p1 = trial % 3 == 0 ? 0.5 : (trial % 2 ? 0.002 : 0.998);
      std::bernoulli_distribution bit(p1);
      RangeEncoder enc;
      BitModel models[3];
      for (size_t i = 0; i < bits; ++i) enc.Encode(models[i % 3], bit(rng));
      bytes = enc.Finish();
      bytes.resize(bytes.size() - bytes.size() * size_t(trial % 4) / 8);  // some cut short
    }
    RangeDecoder a(bytes.data(), bytes.size()), b(bytes.data(), bytes.size());
    BitModel ma[3], mb[3];
    for (size_t i = 0; i < bits; ++i) {
      if (i % 17 == 16) {
        ASSERT_EQ(a.DecodeDirect(), b.DecodeDirect());
        continue;
      }
      const int x = a.Decode(ma[i % 3]), y = b.DecodeFlat(mb[i % 3]);
      ASSERT_EQ(x, y) << "trial " << trial << " bit " << i;
      ASSERT_EQ(ma[i % 3].p, mb[i % 3].p) << "trial " << trial << " bit " << i;
    }
  }
}

class TemporalLifting : public ::testing::TestWithParam<std::tuple<TemporalFilter, uint32_t>> {};

TEST_P(TemporalLifting, PerfectReconstruction) {
  const auto [filter, levels] = GetParam();
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1, 1);
  for (uint32_t n : {1u, 2u, 3u, 5u, 8u, 16u, 17u, 31u, 32u, 64u, 70u}) {
    const size_t width = 7;
    std::vector<float> x(n * width), y;
    for (float& v : x) v = u(rng);
    y = x;
    ForwardTemporal(y.data(), n, width, filter, levels);
    InverseTemporal(y.data(), n, width, filter, levels);
    float err = 0;
    for (size_t i = 0; i < x.size(); ++i) err = std::max(err, std::fabs(x[i] - y[i]));
    EXPECT_LT(err, 2e-5f) << "n " << n;
  }
}

// The inverse runs the interleave and every lifting step in one sweep down the
// rows; the bits must be those of the definition, one pass per step
// (wavelet_detail::LiftRows), which is what the encoder and the format assume.
TEST(TemporalLifting, TheInverseSweepGivesTheBitsOfOnePassPerStep) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-100.f, 100.f);
  for (TemporalFilter filter : {TemporalFilter::kHaar, TemporalFilter::kLeGall53, TemporalFilter::kCdf97})
    for (uint32_t n = 1; n <= 40; ++n)
      for (uint32_t levels = 0; levels <= 6; ++levels)
        for (uint32_t stop = 0; stop <= levels; ++stop) {
          const size_t width = 1 + rng() % 1300;
          std::vector<float> x(n * width);
          for (float& v : x) v = u(rng);
          std::vector<float> ref = x;
          InverseTemporal(x.data(), n, width, filter, levels, stop);
          const TemporalBands bands = MakeTemporalBands(n, levels);
          const LiftingScheme& s = TemporalScheme(filter);
          std::vector<uint32_t> lengths{n};
          for (uint32_t k = 0; k < bands.levels; ++k) lengths.push_back((lengths.back() + 1) / 2);
          for (uint32_t k = bands.levels; k-- > stop;) {
            const uint32_t len = lengths[k], lows = lengths[k + 1];
            const std::vector<float> band(ref.begin(), ref.begin() + std::ptrdiff_t(len * width));
            for (uint32_t i = 0; i < len; ++i) {
              const float scale = 1.f / ((i % 2 == 0) ? s.even_scale : s.odd_scale);
              const float* from = band.data() + size_t((i % 2 == 0) ? i / 2 : lows + i / 2) * width;
              for (size_t c = 0; c < width; ++c) ref[i * width + c] = scale != 1.f ? from[c] * scale : from[c];
            }
            for (size_t st = s.steps.size(); st-- > 0;) wavelet_detail::LiftRows(ref.data(), len, width, width, s.steps[st], -1.f);
          }
          ASSERT_EQ(std::memcmp(x.data(), ref.data(), x.size() * sizeof(float)), 0)
              << "filter " << int(filter) << " frames " << n << " levels " << levels << " stop " << stop;
        }
}

TEST_P(TemporalLifting, ConstantSignalHasNoHighBand) {
  const auto [filter, levels] = GetParam();
  const uint32_t n = 32;
  std::vector<float> x(n, 2.5f);
  ForwardTemporal(x.data(), n, 1, filter, levels);
  const TemporalBands bands = MakeTemporalBands(n, levels);
  for (uint32_t r = bands.count[0]; r < n; ++r) EXPECT_NEAR(x[r], 0.f, 1e-5f) << "row " << r;
  // Stopping the inverse at level k gives the low band of level k: the constant again (DC gain 1).
  for (uint32_t k = 1; k <= bands.levels; ++k) {
    std::vector<float> y(n, 2.5f);
    ForwardTemporal(y.data(), n, 1, filter, levels);
    InverseTemporal(y.data(), n, 1, filter, levels, k);
    for (uint32_t r = 0; r < (n >> k); ++r) EXPECT_NEAR(y[r], 2.5f, 1e-4f) << "level " << k << " row " << r;
  }
}

INSTANTIATE_TEST_SUITE_P(AllFilters, TemporalLifting,
                         ::testing::Combine(::testing::Values(TemporalFilter::kHaar, TemporalFilter::kLeGall53, TemporalFilter::kCdf97),
                                            ::testing::Values(1u, 2u, 3u, 4u, 6u)));

using test::Octasphere;
using test::SphereHierarchy;

TEST(Hierarchy, CountsParentsAndZerotree) {
  const SphereHierarchy s = Octasphere(3);
  const Hierarchy& h = s.h;
  // V_{j+1} = V_j + E_j, F_{j+1} = 4 F_j; closed genus 0: E = 3F/2.
  for (uint32_t j = 0; j < h.levels; ++j) {
    EXPECT_EQ(h.level_vertices[j + 1], h.level_vertices[j] + h.level_triangles[j].size() * 3 / 2);
    EXPECT_EQ(h.level_triangles[j + 1].size(), 4 * h.level_triangles[j].size());
  }
  // Level >= 2 vertices have a parent of the previous level; on a closed mesh
  // every vertex of levels 1 .. L-1 has 4 children.
  for (uint32_t v = 0; v < h.vertex_count(); ++v) {
    const uint8_t level = h.LevelOf(v);
    if (level >= 2) {
      ASSERT_NE(h.tree_parent[v], UINT32_MAX);
      EXPECT_EQ(h.LevelOf(h.tree_parent[v]), level - 1);
    } else {
      EXPECT_EQ(h.tree_parent[v], UINT32_MAX);
    }
    if (level >= 1 && level < h.levels) {
      EXPECT_EQ(h.child_begin[v + 1] - h.child_begin[v], 4u) << v;
    }
  }
}

TEST(Hierarchy, BoundaryEdgesHaveThreeChildren) {
  const Animation grid = MakeGrid(2, 2, 1, 1, 0);
  const Hierarchy h = BuildHierarchy(grid.vertex_count, grid.triangles, 2);
  size_t three = 0, four = 0;
  for (uint32_t v = h.level_vertices[0]; v < h.level_vertices[1]; ++v) {
    const uint32_t n = h.child_begin[v + 1] - h.child_begin[v];
    EXPECT_TRUE(n == 3 || n == 4);
    (n == 3 ? three : four)++;
  }
  EXPECT_EQ(three, 8u);  // the boundary edges of a 2 x 2 grid
  EXPECT_EQ(four, 8u);
}

class SpatialLifting : public ::testing::TestWithParam<std::tuple<SpatialFilter, bool>> {};

TEST_P(SpatialLifting, PerfectReconstruction) {
  const auto [filter, local] = GetParam();
  const SphereHierarchy s = Octasphere(4);
  const SpatialTransform t = MakeSpatialTransform(s.h, filter, local);
  std::vector<float> x = s.p;
  ForwardSpatial(t, x.data());
  InverseSpatial(t, x.data(), s.h.levels);
  for (size_t i = 0; i < x.size(); ++i) ASSERT_NEAR(x[i], s.p[i], 1e-5f) << i;
}

TEST_P(SpatialLifting, DetailsShrinkWithLevel) {
  const auto [filter, local] = GetParam();
  const SphereHierarchy s = Octasphere(4);
  const SpatialTransform t = MakeSpatialTransform(s.h, filter, local);
  std::vector<float> x = s.p;
  ForwardSpatial(t, x.data());
  double previous = INFINITY;
  for (uint32_t j = 1; j <= s.h.levels; ++j) {
    double e = 0;
    for (uint32_t v = s.h.level_vertices[j - 1]; v < s.h.level_vertices[j]; ++v)
      for (int d = 0; d < 3; ++d) e = std::max(e, double(std::fabs(x[size_t(v) * 3 + d])));
    EXPECT_LT(e, previous) << "level " << j;
    previous = e;
  }
}

TEST(SpatialLifting, LinearDetailsOfTheSphereAreNormal) {
  // Midpoints pushed radially: the linear detail is along the normal only.
  const SphereHierarchy s = Octasphere(3);
  const SpatialTransform t = MakeSpatialTransform(s.h, SpatialFilter::kLinear, true);
  std::vector<float> x = s.p;
  ForwardSpatial(t, x.data());
  // The frame's normal averages the parents' vertex normals, so it is close
  // to (not exactly) radial.
  double normal = 0, tangential = 0;
  for (uint32_t v = s.h.base_count(); v < s.h.vertex_count(); ++v) {
    EXPECT_GT(x[size_t(v) * 3], 0.f) << v;  // outward
    normal += double(x[size_t(v) * 3]) * x[size_t(v) * 3];
    tangential += double(x[size_t(v) * 3 + 1]) * x[size_t(v) * 3 + 1] + double(x[size_t(v) * 3 + 2]) * x[size_t(v) * 3 + 2];
  }
  EXPECT_GT(normal, 50 * tangential);
}

INSTANTIATE_TEST_SUITE_P(AllFilters, SpatialLifting,
                         ::testing::Combine(::testing::Values(SpatialFilter::kLinear, SpatialFilter::kButterfly, SpatialFilter::kLoop),
                                            ::testing::Bool()));

// Every band a stream can use: all levels, each level alone, and a split.
class ZerotreeBands : public ::testing::TestWithParam<std::pair<uint32_t, uint32_t>> {};

TEST_P(ZerotreeBands, EveryPrefixOfPassesDecodesToTheTruncatedValues) {
  const LevelBand band{GetParam().first, GetParam().second};
  const SphereHierarchy s = Octasphere(3);
  const std::vector<uint8_t> levels = VertexLevels(s.h);
  std::mt19937 rng(11);
  std::exponential_distribution<float> mag(1.0f);
  std::vector<float> c(s.h.vertex_count());
  for (uint32_t v = 0; v < c.size(); ++v)
    c[v] = (rng() & 1 ? 1.f : -1.f) * mag(rng) * 3000.f / float(1 << (2 * levels[v])) * ((rng() % 4) ? 1.f : 0.f);
  const CodedBlock block = EncodeZerotreeBlock(s.h, levels, band, c.data(), 0.5f);
  ASSERT_GE(block.top_plane, 4);
  ASSERT_EQ(block.passes.size(), size_t(block.top_plane) + 1);
  double distortion = block.initial_distortion;
  std::vector<float> out(c.size());
  for (size_t k = 0; k <= block.passes.size(); ++k) {
    std::vector<PassSpan> spans;
    for (size_t i = 0; i < k; ++i) spans.push_back({block.passes[i].data(), block.passes[i].size()});
    ASSERT_TRUE(DecodeZerotreeBlock(s.h, levels, band, block.top_plane, spans, 0.5f, out.data()).ok());
    const int low = block.top_plane - int(k) + 1;  // lowest decoded plane
    double d = 0;
    for (uint32_t v = 0; v < c.size(); ++v) {
      if (!band.Contains(levels[v])) {  // not this block's: left at 0, not counted
        ASSERT_EQ(out[v], 0.f) << "vertex " << v << " outside the band";
        continue;
      }
      const uint32_t m = uint32_t(std::fabs(c[v]));
      float expect = 0;
      if (k > 0 && (m >> low) != 0) expect = float((m >> low) << low) + 0.5f * float(1u << low);
      if (c[v] < 0) expect = -expect;
      ASSERT_EQ(out[v], expect) << "passes " << k << " vertex " << v;
      d += (double(c[v]) - out[v]) * (double(c[v]) - out[v]);
    }
    // The encoder's distortion bookkeeping matches the decoder's output.
    if (k > 0) distortion -= block.distortion_drop[k - 1];
    EXPECT_NEAR(d, distortion, 1e-6 * block.initial_distortion + 1e-3) << "passes " << k;
  }
}

INSTANTIATE_TEST_SUITE_P(Bands, ZerotreeBands,
                         ::testing::Values(std::make_pair(0u, UINT32_MAX), std::make_pair(0u, 0u), std::make_pair(1u, 1u),
                                           std::make_pair(2u, 2u), std::make_pair(3u, 3u), std::make_pair(0u, 1u),
                                           std::make_pair(2u, 3u)),
                         [](const auto& param_info) {
                           return "Levels" + std::to_string(param_info.param.first) + "to" +
                                  (param_info.param.second == UINT32_MAX ? std::string("All") : std::to_string(param_info.param.second));
                         });

TEST(Zerotree, AllZeroBlockHasNoPasses) {
  const SphereHierarchy s = Octasphere(2);
  std::vector<float> c(s.h.vertex_count(), 0.4f);
  const CodedBlock block = EncodeZerotreeBlock(s.h, VertexLevels(s.h), LevelBand{}, c.data(), 0.5f);
  EXPECT_EQ(block.top_plane, -1);
  EXPECT_TRUE(block.passes.empty());
}

// The decoder keeps its lists in arrays of n entries, which a tree (each vertex
// under one parent) cannot outgrow. Under a malformed tree, in which every root
// lists every finer vertex as its child, the lists would: the block is refused,
// nothing is written past them.
TEST(Zerotree, ATreeThatListsAChildTwiceIsRefused) {
  const SphereHierarchy s = Octasphere(3);
  const Hierarchy& h = s.h;
  std::mt19937 rng(5);
  std::normal_distribution<float> g(0.f, 40.f);
  std::vector<float> c(h.vertex_count());
  for (float& x : c) x = g(rng);
  const std::vector<uint8_t> levels = VertexLevels(h);
  const CodedBlock block = EncodeZerotreeBlock(h, levels, LevelBand{}, c.data(), 0.5f);
  ASSERT_GE(block.top_plane, 0);
  std::vector<PassSpan> spans;
  for (const auto& pass : block.passes) spans.push_back({pass.data(), pass.size()});
  ZerotreeWorkspace ws;
  std::vector<uint32_t> vertices;
  std::vector<float> values;
  ASSERT_TRUE(DecodeZerotreeBlock(h, levels, LevelBand{}, block.top_plane, spans, 0.5f, &ws, &vertices, &values).ok());
  ASSERT_FALSE(vertices.empty());
  const std::vector<uint32_t> good_vertices = vertices;
  const std::vector<float> good_values = values;
  Hierarchy bad = h;
  const uint32_t roots = ZerotreeRoots(h), n = h.vertex_count();
  bad.child_list.clear();
  for (uint32_t v = 0; v < n; ++v) {
    bad.child_begin[v] = uint32_t(bad.child_list.size());
    if (v < roots)
      for (uint32_t child = roots; child < n; ++child) bad.child_list.push_back(child);
  }
  bad.child_begin[n] = uint32_t(bad.child_list.size());
  const Status st = DecodeZerotreeBlock(bad, levels, LevelBand{}, block.top_plane, spans, 0.5f, &ws, &vertices, &values);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("outgrew"), std::string::npos) << st.message();
  EXPECT_TRUE(vertices.empty());
  // The workspace is clean again: the good tree decodes as before.
  ASSERT_TRUE(DecodeZerotreeBlock(h, levels, LevelBand{}, block.top_plane, spans, 0.5f, &ws, &vertices, &values).ok());
  EXPECT_EQ(vertices, good_vertices);
  EXPECT_EQ(values, good_values);
}

// ---- Encoder and decoder ----

EncoderSettings FastSettings(EncodeMode mode) {
  EncoderSettings s;
  s.mode = mode;
  s.auto_mode = false;
  s.remesh.levels = 2;
  s.gop = 8;
  return s;
}

double MaxDifference(const Animation& a, const Animation& b) {
  double m = 0;
  for (size_t i = 0; i < a.positions.size(); ++i) m = std::max(m, double(std::fabs(a.positions[i] - b.positions[i])));
  return m;
}

TEST(Codec, ModeOneAtFullPrecisionIsNearLossless) {
  const Animation torus = MakeWavingTorus(24, 12, 20);
  EncoderSettings s = FastSettings(EncodeMode::kTemporal);
  s.precision_bits = 18;
  EncodeReport rep;
  Result<std::vector<uint8_t>> bytes = Encoder(s).Encode(torus, &rep);
  ASSERT_TRUE(bytes.ok()) << bytes.status().ToString();
  EXPECT_EQ(rep.bytes, bytes->size());
  DecodeOptions o;
  o.original_connectivity = true;
  Result<Animation> dec = Decoder(o).Decode(*bytes);
  ASSERT_TRUE(dec.ok()) << dec.status().ToString();
  ASSERT_EQ(dec->vertex_count, torus.vertex_count);
  ASSERT_EQ(dec->frame_count(), torus.frame_count());
  EXPECT_TRUE(SameTriangleSet(dec->triangles, torus.triangles));
  const double diag = FrameBoundingBox(torus, 0).diagonal();
  EXPECT_LT(MaxDifference(torus, *dec), diag * 2e-5);
  EXPECT_DOUBLE_EQ(dec->frame_rate, torus.frame_rate);
}

class CodecModes : public ::testing::TestWithParam<EncodeMode> {};

// KG error at 6 bpvf of each mode on the torus.
double ModeError(EncodeMode mode) {
  const Animation torus = MakeWavingTorus(32, 12, 20);
  EncoderSettings s = FastSettings(mode);
  s.rate_bpvf = 6;
  Result<std::vector<uint8_t>> a = Encoder(s).Encode(torus);
  if (!a.ok()) return INFINITY;
  DecodeOptions o;
  o.original_connectivity = true;
  Result<Animation> dec = Decoder(o).Decode(*a);
  if (!dec.ok()) return INFINITY;
  Result<double> kg = KarniGotsmanError(torus, *dec);
  return kg.ok() ? *kg : INFINITY;
}

TEST(Codec, SpatioTemporalBeatsTemporalAfterRemeshing) {
  const double ii = ModeError(EncodeMode::kRemeshedTemporal), iii = ModeError(EncodeMode::kSpatioTemporal);
  EXPECT_LT(iii, ii);
  EXPECT_LT(ii, 40.0);
}

TEST_P(CodecModes, RoundTripAndDeterminism) {
  const Animation torus = MakeWavingTorus(32, 12, 20);
  EncoderSettings s = FastSettings(GetParam());
  s.rate_bpvf = 6;
  Result<std::vector<uint8_t>> a = Encoder(s).Encode(torus);
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  Result<std::vector<uint8_t>> b = Encoder(s).Encode(torus);
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(*a, *b) << "two encodes differ";
  const double bpvf = double(a->size()) * 8 / (double(torus.vertex_count) * double(torus.frame_count()));
  EXPECT_LE(bpvf, 6.0);
  EXPECT_GT(bpvf, 6.0 * 0.97);
  DecodeOptions o;
  o.original_connectivity = true;
  Result<Animation> dec = Decoder(o).Decode(*a);
  ASSERT_TRUE(dec.ok()) << dec.status().ToString();
  ASSERT_EQ(dec->vertex_count, torus.vertex_count);
  Result<double> kg = KarniGotsmanError(torus, *dec);
  ASSERT_TRUE(kg.ok());
  // Mode (ii) codes positions of a mesh with 5 times the input's vertices: far coarser at this rate.
  EXPECT_LT(*kg, GetParam() == EncodeMode::kRemeshedTemporal ? 40.0 : 3.0);
}

// The smallest meshes: a lone triangle (whose vertex order is all predicted,
// so BASE's vertex-order stream is empty), two triangles sharing an edge, a
// tetrahedron, in every mode and auto.
TEST_P(CodecModes, TinyMeshesRoundTrip) {
  const std::vector<std::vector<Triangle>> meshes = {{{0, 1, 2}}, {{0, 1, 2}, {0, 2, 3}}, {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}}};
  for (const std::vector<Triangle>& tris : meshes) {
    Animation a;
    a.vertex_count = tris.size() == 1 ? 3 : 4;
    a.triangles = tris;
    const float corners[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {tris.size() == 2 ? 1.f : 0.f, tris.size() == 2 ? 1.f : 0.f, tris.size() == 2 ? 0.f : 1.f}};
    for (int f = 0; f < 12; ++f)
      for (uint32_t v = 0; v < a.vertex_count; ++v)
        for (int k = 0; k < 3; ++k) a.positions.push_back(corners[v][k] + 0.05f * float(std::sin(0.4 * f + v + k)));
    for (bool automatic : {false, true}) {
      EncoderSettings s = FastSettings(GetParam());
      s.auto_mode = automatic;
      Result<std::vector<uint8_t>> bytes = Encoder(s).Encode(a);
      ASSERT_TRUE(bytes.ok()) << tris.size() << " triangles: " << bytes.status().ToString();
      DecodeOptions o;
      o.original_connectivity = true;
      Result<Animation> dec = Decoder(o).Decode(*bytes);
      ASSERT_TRUE(dec.ok()) << tris.size() << " triangles, auto " << automatic << ": " << dec.status().ToString();
      ASSERT_EQ(dec->vertex_count, a.vertex_count);
      ASSERT_EQ(dec->frame_count(), a.frame_count());
      EXPECT_TRUE(SameTriangleSet(dec->triangles, a.triangles));
      EXPECT_LT(*KarniGotsmanError(a, *dec), 0.1) << tris.size() << " triangles, auto " << automatic;
    }
  }
}

// The encoder's check of its header chunks accepts what it wrote and refuses
// headers that would decode to another mesh than the input.
TEST_P(CodecModes, HeaderCheckTellsTheInputsMeshFromAnother) {
  const Animation torus = MakeWavingTorus(32, 12, 20);
  EncoderSettings s = FastSettings(GetParam());
  s.rate_bpvf = 6;
  Result<std::vector<uint8_t>> bytes = Encoder(s).Encode(torus);
  ASSERT_TRUE(bytes.ok()) << bytes.status().ToString();
  size_t toc = 0;
  ASSERT_TRUE(test::FindChunk(*bytes, "TOC_", &toc));
  const std::vector<uint8_t> prefix(bytes->begin(), bytes->begin() + ptrdiff_t(toc));
  std::vector<Triangle> out;
  ASSERT_TRUE(CheckHeaderChunks(prefix, torus, true, 0, &out).ok());
  EXPECT_TRUE(SameTriangleSet(out, torus.triangles));
  Animation other = torus;
  std::swap(other.triangles[5][1], other.triangles[5][2]);  // one triangle flipped
  const Status flipped = CheckHeaderChunks(prefix, other, true, 0, &out);
  EXPECT_FALSE(flipped.ok());
  EXPECT_NE(flipped.message().find("other triangles than the input's"), std::string::npos) << flipped.ToString();
  other = torus;
  other.vertex_count += 1;
  EXPECT_FALSE(CheckHeaderChunks(prefix, other, true, 0, &out).ok());
  // Cut inside BASE: the decoder's own error, named.
  const std::vector<uint8_t> cut(prefix.begin(), prefix.begin() + ptrdiff_t(prefix.size() - 20));
  const Status truncated = CheckHeaderChunks(cut, torus, true, 0, &out);
  EXPECT_FALSE(truncated.ok());
  EXPECT_NE(truncated.message().find("internal error"), std::string::npos) << truncated.ToString();
}

INSTANTIATE_TEST_SUITE_P(Modes, CodecModes,
                         ::testing::Values(EncodeMode::kTemporal, EncodeMode::kRemeshedTemporal, EncodeMode::kSpatioTemporal,
                                           EncodeMode::kVertexHierarchy),
                         [](const auto& param_info) { return "Mode" + std::to_string(int(param_info.param)); });

TEST(Codec, ScalableDecodes) {
  const Animation torus = MakeWavingTorus(32, 12, 21);
  EncoderSettings s = FastSettings(EncodeMode::kSpatioTemporal);
  s.rate_bpvf = 40;  // every band keeps passes
  Result<std::vector<uint8_t>> bytes = Encoder(s).Encode(torus);
  ASSERT_TRUE(bytes.ok()) << bytes.status().ToString();
  DecodeInfo full_info;
  Result<Animation> full = Decoder().Decode(*bytes, &full_info);
  ASSERT_TRUE(full.ok());
  ASSERT_EQ(full_info.levels, 2u);
  EXPECT_EQ(full->frame_count(), 21u);
  EXPECT_EQ(full->vertex_count, full_info.level_vertices.back());
  // A frame range decodes to the same frames as the full decode.
  DecodeOptions range;
  range.first_frame = 9;
  range.frame_count = 9;
  DecodeInfo range_info;
  Result<Animation> part = Decoder(range).Decode(*bytes, &range_info);
  ASSERT_TRUE(part.ok());
  ASSERT_EQ(part->frame_count(), 9u);
  EXPECT_EQ(range_info.gops_decoded, 2u);  // GOPs of 8: frames 8-15 and 16-20
  EXPECT_LT(range_info.bytes_read, full_info.bytes_read);
  for (size_t f = 0; f < 9; ++f)
    for (size_t i = 0; i < size_t(part->vertex_count) * 3; ++i)
      ASSERT_EQ(part->frame(f)[i], full->frame(9 + f)[i]) << "frame " << f;
  // Each LOD has its level's vertices and triangles, reads fewer bytes than
  // the next (every level has blocks of its own), and its vertices are where
  // the full decode puts them: the spatial transform has no update step.
  uint64_t previous_bytes = 0;
  for (int lod = 0; lod <= 2; ++lod) {
    DecodeOptions o;
    o.lod = lod;
    DecodeInfo info;
    Result<Animation> a = Decoder(o).Decode(*bytes, &info);
    ASSERT_TRUE(a.ok());
    EXPECT_EQ(a->vertex_count, full_info.level_vertices[size_t(lod)]);
    EXPECT_EQ(a->frame_count(), 21u);
    EXPECT_GT(info.bytes_read, previous_bytes) << "lod " << lod;
    previous_bytes = info.bytes_read;
    for (size_t f = 0; f < 21; f += 5)
      for (size_t i = 0; i < size_t(a->vertex_count) * 3; ++i)
        ASSERT_FLOAT_EQ(a->frame(f)[i], full->frame(f)[i]) << "lod " << lod << " frame " << f;
  }
  EXPECT_EQ(previous_bytes, full_info.bytes_read);
  // Temporal level k: every 2^k-th frame of each GOP, fewer bytes read.
  DecodeOptions half;
  half.temporal_level = 1;
  DecodeInfo half_info;
  Result<Animation> h = Decoder(half).Decode(*bytes, &half_info);
  ASSERT_TRUE(h.ok());
  EXPECT_EQ(h->frame_count(), 4u + 4u + 3u);
  EXPECT_LT(half_info.bytes_read, full_info.bytes_read);
  EXPECT_DOUBLE_EQ(h->frame_rate, torus.frame_rate / 2);
}

TEST(Codec, LongerPrefixesDecodeCloser) {
  // One GOP, so that every prefix cuts inside it.
  const Animation torus = MakeWavingTorus(32, 12, 16);
  EncoderSettings s = FastSettings(EncodeMode::kSpatioTemporal);
  s.gop = 16;
  s.rate_bpvf = 10;
  Result<std::vector<uint8_t>> bytes = Encoder(s).Encode(torus);
  ASSERT_TRUE(bytes.ok());
  double previous = INFINITY;
  for (double share : {0.5, 0.7, 1.0}) {
    DecodeOptions o;
    o.original_connectivity = true;
    o.max_bytes = uint64_t(share * double(bytes->size()));
    Result<Animation> a = Decoder(o).Decode(*bytes);
    ASSERT_TRUE(a.ok()) << share << ": " << a.status().ToString();
    ASSERT_EQ(a->frame_count(), 16u);
    const Result<double> kg = KarniGotsmanError(torus, *a);
    ASSERT_TRUE(kg.ok());
    EXPECT_LT(*kg, previous) << "prefix " << share;
    previous = *kg;
  }
}

TEST(Codec, RejectsBadSettings) {
  const Animation torus = MakeWavingTorus(16, 8, 4);
  EncoderSettings s;
  s.rate_bpvf = 2;
  s.max_error = 0.1;
  EXPECT_EQ(Encoder(s).Encode(torus).status().code(), StatusCode::kInvalidArgument);
  s = EncoderSettings();
  s.rate_bpvf = 0.01;  // below the headers
  s.remesh.levels = 1;
  const Result<std::vector<uint8_t>> r = Encoder(s).Encode(torus);
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(r.status().message().find("below"), std::string::npos);
  // A negative thread count is refused by both sides, not taken as "every core".
  s = EncoderSettings();
  s.threads = -2;
  const Result<std::vector<uint8_t>> neg = Encoder(s).Encode(torus);
  EXPECT_EQ(neg.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(neg.status().message().find("threads must be 0"), std::string::npos) << neg.status().ToString();
  Result<std::vector<uint8_t>> fine = Encoder(EncoderSettings{}).Encode(torus);
  ASSERT_TRUE(fine.ok());
  DecodeOptions o;
  o.threads = -1;
  EXPECT_EQ(Decoder(o).Decode(*fine).status().code(), StatusCode::kInvalidArgument);
  StreamDecoder streamed(o);
  EXPECT_EQ(streamed.Push(fine->data(), fine->size(), nullptr).code(), StatusCode::kInvalidArgument);
}

TEST(Codec, CorruptionIsDetected) {
  const Animation torus = MakeWavingTorus(16, 8, 8);
  EncoderSettings s = FastSettings(EncodeMode::kSpatioTemporal);
  s.rate_bpvf = 30;
  Result<std::vector<uint8_t>> bytes = Encoder(s).Encode(torus);
  ASSERT_TRUE(bytes.ok()) << bytes.status().ToString();
  std::vector<uint8_t> bad = *bytes;
  bad[bad.size() / 2] ^= 0x10;
  Result<Animation> a = Decoder().Decode(bad);
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.status().message().find("CRC"), std::string::npos) << a.status().ToString();
  bad = *bytes;
  bad[1] = 'X';
  EXPECT_NE(Decoder().Decode(bad).status().message().find("magic"), std::string::npos);
  bad = *bytes;
  bad[8] = 9;
  EXPECT_NE(Decoder().Decode(bad).status().message().find("version"), std::string::npos);
}

// ---- Real sequences ----

TEST(CodecData, SpatioTemporalTransformsReconstructRealSequences) {
  MESHWAVE_REQUIRE_DATA();
  Result<Animation> input = ReadAnimation(test::DataPath("horse-gallop.pc2"));
  ASSERT_TRUE(input.ok());
  Result<Animation> prepared = PrepareAnimation(*input);
  ASSERT_TRUE(prepared.ok());
  RemeshOptions ro;
  ro.levels = 3;
  Result<Remeshed> r = RemeshAnimation(*prepared, ro);
  ASSERT_TRUE(r.ok());
  const Hierarchy h = BuildHierarchy(r->mesh.level_vertices[0], r->mesh.level_triangles[0], 3);
  // The remesher's hierarchy is the canonical subdivision.
  ASSERT_EQ(h.level_vertices, r->mesh.level_vertices);
  for (uint32_t j = 0; j <= 3; ++j) ASSERT_EQ(h.level_triangles[j], r->mesh.level_triangles[j]) << "level " << j;
  ASSERT_EQ(h.parent_edge, r->mesh.parent_edge);
  const size_t width = size_t(h.vertex_count()) * 3;
  const double diag = FrameBoundingBox(*prepared, 0).diagonal();
  for (SpatialFilter sf : {SpatialFilter::kLinear, SpatialFilter::kButterfly, SpatialFilter::kLoop}) {
    // As the codec: local frames in the temporal low band, x, y, z in the high bands.
    const SpatialTransform low = MakeSpatialTransform(h, sf, true), high = MakeSpatialTransform(h, sf, false);
    for (TemporalFilter tf : {TemporalFilter::kHaar, TemporalFilter::kLeGall53, TemporalFilter::kCdf97})
      for (uint32_t gop : {16u, 32u, 48u}) {
        std::vector<float> rows(r->animation.positions.begin(), r->animation.positions.begin() + ptrdiff_t(gop * width));
        ForwardTemporal(rows.data(), gop, width, tf, 5);
        const uint32_t lows = MakeTemporalBands(gop, 5).count[0];
        for (uint32_t row = 0; row < gop; ++row) ForwardSpatial(row < lows ? low : high, rows.data() + row * width);
        for (uint32_t row = 0; row < gop; ++row) InverseSpatial(row < lows ? low : high, rows.data() + row * width, 3);
        InverseTemporal(rows.data(), gop, width, tf, 5);
        double err = 0;
        for (size_t i = 0; i < rows.size(); ++i) err = std::max(err, double(std::fabs(rows[i] - r->animation.positions[i])));
        EXPECT_LT(err, 1e-5 * diag) << "spatial " << int(sf) << " temporal " << int(tf) << " gop " << gop;
      }
  }
}

struct RateCase {
  const char* file;
  double bpvf;
};

class CodecRate : public ::testing::TestWithParam<RateCase> {};

TEST_P(CodecRate, HitsTheRateAndDecodesOntoTheInput) {
  MESHWAVE_REQUIRE_DATA();
  Result<Animation> input = ReadAnimation(test::DataPath(GetParam().file));
  ASSERT_TRUE(input.ok());
  EncoderSettings s;
  s.rate_bpvf = GetParam().bpvf;
  EncodeReport rep;
  Result<std::vector<uint8_t>> bytes = Encoder(s).Encode(*input, &rep);
  ASSERT_TRUE(bytes.ok()) << bytes.status().ToString();
  const double bpvf = double(bytes->size()) * 8 / (double(input->vertex_count) * double(input->frame_count()));
  EXPECT_LE(bpvf, s.rate_bpvf);
  EXPECT_GE(bpvf, 0.97 * s.rate_bpvf);
  DecodeOptions o;
  o.original_connectivity = true;
  Result<Animation> dec = Decoder(o).Decode(*bytes);
  ASSERT_TRUE(dec.ok()) << dec.status().ToString();
  ASSERT_EQ(dec->vertex_count, input->vertex_count);
  ASSERT_EQ(dec->frame_count(), input->frame_count());
  EXPECT_TRUE(SameTriangleSet(dec->triangles, input->triangles));
  const double kg = *KarniGotsmanError(*input, *dec);
  // Bounds with margin above the values measured when this test was written.
  EXPECT_LT(kg, 0.45) << GetParam().file;
  // The default (auto) mode measured the stream it kept.
  EXPECT_TRUE(rep.mode == 1 || rep.mode == 3 || rep.mode == 4);
  EXPECT_NEAR(rep.kg_percent, kg, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Sequences, CodecRate,
                         ::testing::Values(RateCase{"horse-gallop.pc2", 4}, RateCase{"samba.pc2", 2}),
                         [](const auto& param_info) { return test::ParamName(param_info.param.file); });

}  // namespace
}  // namespace meshwave

namespace meshwave {
namespace {

// One analysis for several rates gives, at each rate, the stream a single
// encode at that rate gives.
TEST(Codec, EncodeRatesMatchesSingleEncodes) {
  const Animation torus = MakeWavingTorus(32, 12, 20);
  EncoderSettings s = FastSettings(EncodeMode::kSpatioTemporal);
  const std::vector<double> rates = {3, 6, 12};
  Result<std::vector<std::vector<uint8_t>>> many = Encoder(s).EncodeRates(torus, rates);
  ASSERT_TRUE(many.ok()) << many.status().ToString();
  ASSERT_EQ(many->size(), rates.size());
  for (size_t i = 0; i < rates.size(); ++i) {
    s.rate_bpvf = rates[i];
    Result<std::vector<uint8_t>> one = Encoder(s).Encode(torus);
    ASSERT_TRUE(one.ok());
    EXPECT_TRUE(*one == (*many)[i]) << "rate " << rates[i] << ": " << one->size() << " vs " << (*many)[i].size() << " bytes";
  }
}

}  // namespace
}  // namespace meshwave
