// Input vertices in no triangle (a loose point of a vertex cache, a locator
// baked with the mesh). Draco keeps only the points that triangles use, so the
// container's other vertices come after Draco's (format-spec 3): every mode
// carries them, and the decoder gives back the input's vertex list whole.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "meshwave/decoder.h"
#include "meshwave/encoder.h"
#include "meshwave/io.h"
#include "meshwave/metrics.h"
#include "meshwave/procedural.h"
#include "meshwave/topology.h"
#include "test_support.h"

namespace meshwave {
namespace {

// `a` with loose vertices inserted before input vertices `at` (ascending, the
// vertex count itself for the end): each one follows the vertex it displaces,
// a tenth of the frame-0 diagonal away, so that it moves like the mesh.
Animation WithIsolatedVertices(const Animation& a, const std::vector<uint32_t>& at, std::vector<uint32_t>* isolated) {
  const uint32_t n = a.vertex_count, m = n + uint32_t(at.size());
  const double offset = 0.1 * FrameBoundingBox(a, 0).diagonal();
  std::vector<uint32_t> new_of_old(n);
  isolated->clear();
  for (uint32_t v = 0, k = 0; v <= n; ++v) {
    while (k < at.size() && at[k] == v) isolated->push_back(v + k), ++k;
    if (v < n) new_of_old[v] = v + k;
  }
  Animation out;
  out.vertex_count = m;
  out.frame_rate = a.frame_rate;
  out.triangles = a.triangles;
  for (Triangle& t : out.triangles)
    for (uint32_t& x : t) x = new_of_old[x];
  out.positions.assign(a.frame_count() * size_t(m) * 3, 0.f);
  for (size_t f = 0; f < a.frame_count(); ++f) {
    for (uint32_t v = 0; v < n; ++v) std::copy_n(a.vertex(f, v), 3, out.frame(f) + size_t(new_of_old[v]) * 3);
    for (size_t k = 0; k < at.size(); ++k) {
      const float* follow = a.vertex(f, std::min(at[k], n - 1));
      float* p = out.frame(f) + size_t((*isolated)[k]) * 3;
      p[0] = float(follow[0] + offset), p[1] = follow[1], p[2] = float(follow[2] - offset);
    }
  }
  return out;
}

// Largest distance of a decoded isolated vertex from its input position, in % of the diagonal.
double IsolatedError(const Animation& in, const Animation& dec, const std::vector<uint32_t>& isolated) {
  const double diagonal = FrameBoundingBox(in, 0).diagonal();
  double worst = 0;
  for (size_t f = 0; f < in.frame_count(); ++f)
    for (uint32_t v : isolated) {
      const float *p = in.vertex(f, v), *q = dec.vertex(f, v);
      worst = std::max(worst, std::hypot(double(p[0]) - q[0], double(p[1]) - q[1], double(p[2]) - q[2]));
    }
  return 100 * worst / diagonal;
}

void ExpectRoundTrip(const Animation& input, const std::vector<uint32_t>& isolated, EncodeMode mode, double rate,
                     double max_kg, double max_isolated) {
  ASSERT_EQ(ComputeTopology(input.vertex_count, input.triangles).isolated_vertices, isolated.size());
  EncoderSettings s;
  s.mode = mode;
  s.auto_mode = false;
  s.rate_bpvf = rate;
  s.gop = 16;
  Result<std::vector<uint8_t>> bytes = Encoder(s).Encode(input);
  ASSERT_TRUE(bytes.ok()) << bytes.status().ToString();
  DecodeOptions o;
  o.original_connectivity = true;
  Result<Animation> dec = Decoder(o).Decode(*bytes);
  ASSERT_TRUE(dec.ok()) << dec.status().ToString();
  ASSERT_EQ(dec->vertex_count, input.vertex_count);
  ASSERT_EQ(dec->frame_count(), input.frame_count());
  EXPECT_TRUE(SameTriangleSet(dec->triangles, input.triangles));
  EXPECT_LT(*KarniGotsmanError(input, *dec), max_kg);
  EXPECT_LT(IsolatedError(input, *dec, isolated), max_isolated);
  // A streamed decode gives the same frames.
  StreamDecoder sd(o);
  std::vector<float> streamed;
  const Status pushed = sd.Push(bytes->data(), bytes->size(), [&](uint32_t, const float* p) {
    streamed.insert(streamed.end(), p, p + size_t(input.vertex_count) * 3);
    return true;
  });
  ASSERT_TRUE(pushed.ok()) << pushed.ToString();
  ASSERT_TRUE(sd.Finish().ok());
  EXPECT_EQ(sd.vertex_count(), input.vertex_count);
  EXPECT_EQ(streamed, dec->positions);
}

// horse-gallop with loose vertices first, inside the index range and last, in
// the modes on the input mesh (iv, i); mode iii's map carries them as
// unlocated vertices with their own trajectories (the torus: a remesh of the
// horse is slow for the suite).
TEST(IsolatedVertices, EveryModeKeepsThemOnRealData) {
  MESHWAVE_REQUIRE_DATA();
  Result<Animation> horse = ReadAnimation(test::DataPath("horse-gallop.pc2"));
  ASSERT_TRUE(horse.ok()) << horse.status().ToString();
  std::vector<uint32_t> isolated;
  // The two before vertex 4000 coincide in every frame: preparation welds
  // them, and ORIG's unweld table gives both back.
  const Animation input = WithIsolatedVertices(*horse, {0, 4000, 4000, horse->vertex_count}, &isolated);
  // Measured when this test was written: KG 0.135 % and the loose vertices
  // within 0.045 % of the diagonal (mode iv, 4 bpvf); 0.201 % and 0.114 %
  // (mode i, 8 bpvf); the torus in mode iii 0.267 % and 3e-6 %.
  ExpectRoundTrip(input, isolated, EncodeMode::kVertexHierarchy, 4, 0.2, 0.2);
  ExpectRoundTrip(input, isolated, EncodeMode::kTemporal, 8, 0.3, 0.3);
  const Animation torus = MakeWavingTorus(32, 24, 12);
  std::vector<uint32_t> torus_isolated;
  const Animation loose_torus = WithIsolatedVertices(torus, {7, torus.vertex_count}, &torus_isolated);
  ExpectRoundTrip(loose_torus, torus_isolated, EncodeMode::kSpatioTemporal, 16, 0.4, 1e-3);
}

}  // namespace
}  // namespace meshwave
