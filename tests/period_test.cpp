// HEAD.period: the repeat band's transform, the encoder's detection, and
// streams of looped animations through every decoder path (format-spec 6).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "../codec/common/gop_temporal.h"
#include "../codec/encoder/forward_transform.h"
#include "../codec/encoder/period_detect.h"
#include "../fuzz/repair_crc.h"
#include "test_support.h"
#include "meshwave/decoder.h"
#include "meshwave/encoder.h"
#include "meshwave/metrics.h"
#include "meshwave/procedural.h"

namespace meshwave {
namespace {

// The torus's first `cycle` frames, repeated to `frames` frames.
Animation Looped(uint32_t cycle, uint32_t frames) {
  Animation a = MakeWavingTorus(16, 8, cycle);
  const size_t per = size_t(a.vertex_count) * 3;
  std::vector<float> p(per * frames);
  for (uint32_t t = 0; t < frames; ++t)
    std::copy_n(a.positions.begin() + ptrdiff_t((t % cycle) * per), per, p.begin() + ptrdiff_t(t * per));
  a.positions = std::move(p);
  return a;
}

TEST(GopTemporal, RepeatBandLayout) {
  const TemporalBands b = MakeGopBands(20, 3, 6);
  ASSERT_EQ(b.band_of_row.size(), 20u);
  EXPECT_EQ(b.first.back(), 6u);
  EXPECT_EQ(b.count.back(), 14u);
  EXPECT_EQ(b.depth.back(), 0u);
  for (uint32_t r = 6; r < 20; ++r) EXPECT_EQ(b.band_of_row[r], b.first.size() - 1);
  // The key cycle's bands are those of 6 frames.
  const TemporalBands k = MakeTemporalBands(6, 3);
  for (uint32_t r = 0; r < 6; ++r) EXPECT_EQ(b.band_of_row[r], k.band_of_row[r]);
  // No repeat band when the GOP is not longer than the period.
  EXPECT_EQ(MakeGopBands(6, 3, 6).first.size(), MakeTemporalBands(6, 3).first.size());
  EXPECT_EQ(GopStopLevel(b, 20, 6, 2), 0u);
  EXPECT_TRUE(GopBandNeeded(b, uint32_t(b.first.size() - 1), 0));
}

TEST(GopTemporal, ForwardThenInverseIsTheIdentity) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  for (TemporalFilter f : {TemporalFilter::kHaar, TemporalFilter::kLeGall53, TemporalFilter::kCdf97})
    for (auto [n, p] : std::vector<std::pair<uint32_t, uint32_t>>{{12, 6}, {10, 3}, {5, 4}, {8, 8}, {9, 1}, {7, 0}}) {
      const size_t width = 5;
      std::vector<float> x(size_t(n) * width);
      for (float& v : x) v = u(rng);
      std::vector<float> y = x;
      ForwardGopTemporal(y.data(), n, width, f, 4, p);
      InverseGopTemporal(y.data(), n, width, f, 4, p, 0);
      for (size_t i = 0; i < x.size(); ++i) ASSERT_NEAR(y[i], x[i], 1e-5) << "n " << n << " P " << p << " at " << i;
    }
}

TEST(GopTemporal, ExactRepeatsLeaveAZeroRepeatBand) {
  const Animation a = Looped(5, 17);
  std::vector<float> rows = a.positions;
  const size_t width = size_t(a.vertex_count) * 3;
  ForwardGopTemporal(rows.data(), 17, width, TemporalFilter::kCdf97, 3, 5);
  for (size_t i = 5 * width; i < rows.size(); ++i) ASSERT_EQ(rows[i], 0.f);
}

TEST(GopTemporal, KeyBandGainsCountTheRepeats) {
  // A GOP of 3 cycles of 4 frames with Haar: each key coefficient comes back
  // three times; the repeat band's gain is 1.
  const std::vector<double> g = TemporalBandGains(12, TemporalFilter::kHaar, 2, 4);
  const std::vector<double> plain = TemporalBandGains(4, TemporalFilter::kHaar, 2);
  ASSERT_EQ(g.size(), plain.size() + 1);
  for (size_t b = 0; b < plain.size(); ++b) EXPECT_NEAR(g[b], 3 * plain[b], 1e-9);
  EXPECT_NEAR(g.back(), 1.0, 1e-9);
}

TEST(PeriodDetect, FindsTheCycleAndNothingElse) {
  const Animation looped = Looped(5, 17);
  EXPECT_EQ(DetectPeriod(looped.positions.data(), 17, looped.vertex_count), 5u);
  // A twice-repeated cycle with noise far below its motion is still found.
  Animation noisy = Looped(6, 12);
  std::mt19937 rng(3);
  std::normal_distribution<float> e(0.f, 1e-5f);
  for (float& v : noisy.positions) v += e(rng);
  EXPECT_EQ(DetectPeriod(noisy.positions.data(), 12, noisy.vertex_count), 6u);
  const Animation wave = MakeWavingTorus(16, 8, 17);  // no repeat
  EXPECT_EQ(DetectPeriod(wave.positions.data(), 17, wave.vertex_count), 0u);
  const Animation still = Looped(1, 8);  // a static mesh repeats its first frame
  EXPECT_EQ(DetectPeriod(still.positions.data(), 8, still.vertex_count), 1u);
  // Fewer than two cycles: no period.
  const Animation short_loop = Looped(7, 12);
  EXPECT_EQ(DetectPeriod(short_loop.positions.data(), 12, short_loop.vertex_count), 0u);
}

struct Coded {
  std::vector<uint8_t> bytes;
  EncodeReport report;
};
Coded Encode(const Animation& a, EncodeMode mode, int period, double rate, uint32_t gop) {
  EncoderSettings s;
  s.mode = mode;
  s.auto_mode = false;
  s.gop = gop;
  s.rate_bpvf = rate;
  s.period = period;
  s.vertex_base_vertices = 24;
  Coded c;
  Result<std::vector<uint8_t>> b = Encoder(s).Encode(a, &c.report);
  EXPECT_TRUE(b.ok()) << b.status().ToString();
  if (b.ok()) c.bytes = std::move(*b);
  return c;
}

double Kg(const Animation& ref, const std::vector<uint8_t>& bytes) {
  DecodeOptions o;
  o.original_connectivity = true;
  Result<Animation> d = Decoder(o).Decode(bytes);
  EXPECT_TRUE(d.ok()) << d.status().ToString();
  if (!d.ok()) return NAN;
  Result<double> kg = KarniGotsmanError(ref, *d);
  EXPECT_TRUE(kg.ok());
  return kg.ok() ? *kg : NAN;
}

TEST(PeriodStream, FoundAndCheaperInEveryMode) {
  const Animation a = Looped(8, 32);
  for (EncodeMode mode : {EncodeMode::kTemporal, EncodeMode::kVertexHierarchy}) {
    const Coded with = Encode(a, mode, -1, 4, 32), without = Encode(a, mode, 0, 4, 32);
    EXPECT_EQ(with.report.period, 8u);
    EXPECT_EQ(without.report.period, 0u);
    const double kg_with = Kg(a, with.bytes), kg_without = Kg(a, without.bytes);
    // Same size (the rate target), a clearly lower error.
    EXPECT_NEAR(double(with.bytes.size()), double(without.bytes.size()), 0.03 * double(without.bytes.size()));
    EXPECT_LT(kg_with, 0.7 * kg_without) << "mode " << int(mode);
  }
}

TEST(PeriodStream, AutoModeFindsItOnceForEveryCandidate) {
  const Animation a = Looped(8, 32);
  EncoderSettings s;  // --mode auto: modes iv and i, the lower KG kept
  s.gop = 32;
  s.rate_bpvf = 4;
  s.vertex_base_vertices = 24;
  EncodeReport rep;
  Result<std::vector<uint8_t>> b = Encoder(s).Encode(a, &rep);
  ASSERT_TRUE(b.ok()) << b.status().ToString();
  EXPECT_EQ(rep.period, 8u);
  EXPECT_TRUE(rep.mode == 1 || rep.mode == 4);
  EXPECT_NEAR(Kg(a, *b), rep.kg_percent, 1e-9);
}

TEST(PeriodStream, EveryGopMustRepeat) {
  // GOPs of 16: a 4-frame loop throughout, then a loop followed by motion that never repeats.
  const Animation looped = Looped(4, 32);
  EXPECT_EQ(Encode(looped, EncodeMode::kTemporal, -1, 8, 16).report.period, 4u);
  Animation mixed = Looped(4, 16);
  const Animation wave = MakeWavingTorus(16, 8, 16);
  mixed.positions.insert(mixed.positions.end(), wave.positions.begin(), wave.positions.end());
  ASSERT_EQ(mixed.frame_count(), 32u);
  EXPECT_EQ(Encode(mixed, EncodeMode::kTemporal, -1, 8, 16).report.period, 0u);
  // A last GOP no longer than the period has no repeat band and does not count.
  Animation tail = Looped(4, 16);
  tail.positions.insert(tail.positions.end(), wave.positions.begin(), wave.positions.begin() + ptrdiff_t(3 * 3 * tail.vertex_count));
  ASSERT_EQ(tail.frame_count(), 19u);
  EXPECT_EQ(Encode(tail, EncodeMode::kTemporal, -1, 8, 16).report.period, 4u);
}

TEST(PeriodStream, EveryDecoderPathAgrees) {
  // Two GOPs: one of 20 frames (key cycle of 6 and a repeat band), one of 10.
  const Animation a = Looped(6, 30);
  const Coded c = Encode(a, EncodeMode::kVertexHierarchy, 6, 8, 20);
  DecodeOptions o;
  o.original_connectivity = true;
  Result<Animation> full = Decoder(o).Decode(c.bytes);
  ASSERT_TRUE(full.ok()) << full.status().ToString();
  ASSERT_EQ(full->frame_count(), 30u);
  const size_t per = size_t(full->vertex_count) * 3;
  // Every 2nd frame: frames 0, 2, ... of the full decode, exactly.
  DecodeOptions half = o;
  half.temporal_level = 1;
  Result<Animation> h = Decoder(half).Decode(c.bytes);
  ASSERT_TRUE(h.ok()) << h.status().ToString();
  ASSERT_EQ(h->frame_count(), 15u);
  for (size_t k = 0; k < 15; ++k)
    for (size_t i = 0; i < per; ++i) ASSERT_EQ(h->positions[k * per + i], full->positions[2 * k * per + i]) << k;
  // A frame range inside the repeats.
  DecodeOptions range = o;
  range.first_frame = 13;
  range.frame_count = 9;
  Result<Animation> r = Decoder(range).Decode(c.bytes);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->frame_count(), 9u);
  for (size_t i = 0; i < 9 * per; ++i) ASSERT_EQ(r->positions[i], full->positions[13 * per + i]);
  // The streaming decoder, bytes in pieces of 97.
  StreamDecoder sd(o);
  std::vector<float> streamed;
  for (size_t at = 0; at < c.bytes.size(); at += 97)
    ASSERT_TRUE(sd.Push(c.bytes.data() + at, std::min<size_t>(97, c.bytes.size() - at),
                        [&](uint32_t, const float* p) {
                          streamed.insert(streamed.end(), p, p + per);
                          return true;
                        })
                    .ok());
  ASSERT_TRUE(sd.Finish().ok());
  EXPECT_EQ(streamed, full->positions);
}

TEST(PeriodStream, HostileBytes) {
  const Animation a = Looped(4, 12);
  const Coded c = Encode(a, EncodeMode::kVertexHierarchy, -1, 16, 12);
  ASSERT_EQ(c.report.period, 4u);
  DecodeOptions o;
  o.original_connectivity = true;
  o.limits.max_memory_bytes = 256 << 20;
  o.threads = 1;
  auto anything = [&](const std::vector<uint8_t>& b) {
    Result<Animation> d = Decoder(o).Decode(b);
    if (!d.ok()) {
      EXPECT_FALSE(d.status().message().empty());
      return;
    }
    EXPECT_EQ(d->positions.size(), d->frame_count() * size_t(d->vertex_count) * 3);
  };
  for (size_t n = 0; n < c.bytes.size(); ++n) anything(std::vector<uint8_t>(c.bytes.begin(), c.bytes.begin() + ptrdiff_t(n)));
  std::mt19937 rng(29);
  for (int i = 0; i < 600; ++i) {
    std::vector<uint8_t> b = c.bytes;
    b[12 + rng() % (b.size() - 12)] ^= uint8_t(1u << (rng() % 8));
    RepairChunkCrcs(&b);
    anything(b);
  }
}

TEST(PeriodStream, SettingsAreChecked) {
  EncoderSettings s;
  s.gop = 8;
  s.period = 8;
  Result<std::vector<uint8_t>> b = Encoder(s).Encode(Looped(4, 8));
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.status().message().find("--period"), std::string::npos) << b.status().message();
}

}  // namespace
}  // namespace meshwave
