// The push-style streaming decoder against the one-shot decoder.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <new>
#include <random>
#include <thread>

#include "../codec/common/huge_pages.h"
#include "meshwave/decoder.h"
#include "meshwave/encoder.h"
#include "meshwave/meshwave_c.h"
#include "meshwave/procedural.h"

namespace meshwave {
namespace {

std::vector<uint8_t> Stream(bool original) {
  EncoderSettings s;
  s.auto_mode = false;
  s.remesh.levels = 2;
  s.gop = 8;
  s.rate_bpvf = 8;
  s.original_connectivity = original;
  Result<std::vector<uint8_t>> b = Encoder(s).Encode(MakeWavingTorus(32, 12, 30));
  EXPECT_TRUE(b.ok()) << b.status().ToString();
  return b.ok() ? *b : std::vector<uint8_t>();
}

// Mode (iv) on the input's own mesh, GOPs of `gop` frames.
std::vector<uint8_t> ModeFourStream(const Animation& a, uint32_t gop = 8) {
  EncoderSettings s;
  s.mode = EncodeMode::kVertexHierarchy;
  s.auto_mode = false;
  s.gop = gop;
  s.rate_bpvf = 8;
  s.vertex_base_vertices = 64;
  Result<std::vector<uint8_t>> b = Encoder(s).Encode(a);
  EXPECT_TRUE(b.ok()) << b.status().ToString();
  return b.ok() ? *b : std::vector<uint8_t>();
}

TEST(StreamDecoder, AnyChunkingGivesTheOneShotFrames) {
  for (bool original : {false, true}) {
    const std::vector<uint8_t> bytes = Stream(original);
    DecodeOptions o;
    o.original_connectivity = original;
    Result<Animation> whole = Decoder(o).Decode(bytes);
    ASSERT_TRUE(whole.ok());
    for (size_t max_piece : {size_t(1), size_t(7), size_t(500), bytes.size()}) {
      StreamDecoder dec(o);
      size_t max_buffered = 0;
      // The first frames arrive before the shape is known to the test: collect sizes afterwards.
      std::vector<std::vector<float>> frames;
      std::mt19937 rng{uint32_t(max_piece)};
      size_t pos = 0;
      uint32_t expected = 0;
      while (pos < bytes.size()) {
        const size_t n = std::min(bytes.size() - pos, 1 + size_t(rng() % max_piece));
        const Status s = dec.Push(bytes.data() + pos, n, [&](uint32_t f, const float* p) {
          EXPECT_EQ(f, expected++);
          frames.emplace_back(p, p + size_t(whole->vertex_count) * 3);
          return true;
        });
        ASSERT_TRUE(s.ok()) << s.ToString();
        max_buffered = std::max(max_buffered, dec.buffered_bytes());
        pos += n;
      }
      ASSERT_TRUE(dec.Finish().ok());
      ASSERT_EQ(frames.size(), whole->frame_count()) << "piece " << max_piece;
      for (size_t f = 0; f < frames.size(); ++f)
        for (size_t i = 0; i < frames[f].size(); ++i) ASSERT_EQ(frames[f][i], whole->frame(f)[i]) << "frame " << f;
      ASSERT_NE(dec.shape(), nullptr);
      EXPECT_EQ(dec.shape()->triangles, whole->triangles);
      EXPECT_LT(max_buffered, bytes.size());  // never the whole file (4 GOPs)
    }
  }
}

// Mode (iv): the streaming decoder rebuilds the vertex hierarchy from BASE and
// gives the one-shot frames, on the input mesh and at a coarser level.
TEST(StreamDecoder, ModeFourGivesTheOneShotFrames) {
  const std::vector<uint8_t> bytes = ModeFourStream(MakeWavingTorus(32, 12, 30));
  ASSERT_FALSE(bytes.empty());
  for (int lod : {-1, 1}) {
    DecodeOptions o;
    o.original_connectivity = true;
    o.lod = lod;
    Result<Animation> whole = Decoder(o).Decode(bytes);
    ASSERT_TRUE(whole.ok()) << whole.status().ToString();
    StreamDecoder dec(o);
    std::vector<float> got;
    for (size_t pos = 0; pos < bytes.size(); pos += 97) {
      const Status st = dec.Push(bytes.data() + pos, std::min<size_t>(97, bytes.size() - pos), [&](uint32_t, const float* p) {
        got.insert(got.end(), p, p + size_t(whole->vertex_count) * 3);
        return true;
      });
      ASSERT_TRUE(st.ok()) << st.ToString();
    }
    ASSERT_TRUE(dec.Finish().ok());
    EXPECT_EQ(got, whole->positions) << "lod " << lod;
    ASSERT_NE(dec.shape(), nullptr);
    EXPECT_EQ(dec.shape()->triangles, whole->triangles);
  }
}

TEST(StreamDecoder, FramesArriveBeforeTheEnd) {
  const std::vector<uint8_t> bytes = Stream(false);
  StreamDecoder dec;
  uint32_t frames = 0;
  const size_t half = bytes.size() / 2;
  ASSERT_TRUE(dec.Push(bytes.data(), half, [&](uint32_t, const float*) { return ++frames, true; }).ok());
  EXPECT_GT(frames, 0u);
  EXPECT_LT(frames, 30u);
  EXPECT_FALSE(dec.ended());
  const Status unfinished = dec.Finish();
  EXPECT_FALSE(unfinished.ok());
  EXPECT_NE(unfinished.message().find("needs more data"), std::string::npos);
  ASSERT_TRUE(dec.Push(bytes.data() + half, bytes.size() - half, [&](uint32_t, const float*) { return ++frames, true; }).ok());
  EXPECT_EQ(frames, 30u);
  EXPECT_TRUE(dec.Finish().ok());
}

TEST(StreamDecoder, CorruptionIsAStickyError) {
  std::vector<uint8_t> bytes = Stream(false);
  bytes[bytes.size() * 2 / 3] ^= 0x01;
  StreamDecoder dec;
  const Status s = dec.Push(bytes.data(), bytes.size(), [](uint32_t, const float*) { return true; });
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("CRC"), std::string::npos) << s.ToString();
  const uint8_t more = 0;
  EXPECT_EQ(dec.Push(&more, 1, [](uint32_t, const float*) { return true; }).message(), s.message());
  EXPECT_FALSE(dec.Finish().ok());
}

// Where the last GOP_ chunk of a stream starts (its type), walking the chunk headers.
size_t LastGopChunk(const std::vector<uint8_t>& bytes) {
  size_t at = 12, last = 0;
  while (at + 8 <= bytes.size()) {
    uint32_t length;
    std::memcpy(&length, bytes.data() + at + 4, 4);
    if (std::memcmp(bytes.data() + at, "GOP_", 4) == 0) last = at;
    at += size_t(length) + 12;
  }
  return last;
}

// A stream with a TOC_ says how long every GOP_ chunk is: a GOP_ whose length
// field was hit so that it runs past the end is corrupt, not cut, for the
// one-shot and the streaming decoder alike; the same bytes cut inside that GOP
// without the damage are a prefix.
TEST(StreamDecoder, AGopLengthThatDisagreesWithTheTocIsCorruptNotCut) {
  const std::vector<uint8_t> good = Stream(false);
  ASSERT_NE(std::search(good.begin(), good.end(), std::begin("TOC_"), std::begin("TOC_") + 4), good.end());
  const size_t gop = LastGopChunk(good);
  ASSERT_GT(gop, 0u);
  std::vector<uint8_t> bad = good;
  bad[gop + 6] ^= 0x10;  // the length's third byte: 1 MiB longer than the stream
  const auto keep = [](uint32_t, const float*) { return true; };

  const Result<Animation> one_shot = Decoder().Decode(bad);
  ASSERT_FALSE(one_shot.ok());
  EXPECT_NE(one_shot.status().message().find("TOC_"), std::string::npos) << one_shot.status().ToString();
  EXPECT_NE(one_shot.status().message().find("corrupt"), std::string::npos) << one_shot.status().ToString();
  StreamDecoder dec;
  const Status s = dec.Push(bad.data(), bad.size(), keep);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("GOP_.length at byte " + std::to_string(gop)), std::string::npos) << s.ToString();
  EXPECT_NE(s.message().find("corrupt"), std::string::npos) << s.ToString();

  const std::vector<uint8_t> cut(good.begin(), good.begin() + ptrdiff_t(gop + 40));
  EXPECT_TRUE(Decoder().Decode(cut).ok());
  StreamDecoder prefix;
  EXPECT_TRUE(prefix.Push(cut.data(), cut.size(), keep).ok());
  EXPECT_NE(prefix.Finish().message().find("needs more data"), std::string::npos);
}

TEST(StreamDecoder, ForgedChunkLengthHitsTheMemoryLimit) {
  std::vector<uint8_t> bytes = Stream(false);
  const uint32_t huge = 0xFFFFFFF0u;
  std::memcpy(bytes.data() + 12 + 4, &huge, 4);  // HEAD's length
  DecodeOptions o;
  o.limits.max_memory_bytes = 64 << 20;
  StreamDecoder dec(o);
  const Status s = dec.Push(bytes.data(), bytes.size(), [](uint32_t, const float*) { return true; });
  EXPECT_EQ(s.code(), StatusCode::kLimitExceeded) << s.ToString();
}

// A GOP decodes on several workers (its rows' blocks, the temporal lifting's
// columns, mode 4's batches of rows, the output frames), or GOPs side by side:
// any thread count gives the frames of one thread, one-shot, frame by frame
// and streamed. The torus rows hold 1152 floats, two column blocks of the
// temporal lifting; the looped one has a repeat band.
TEST(StreamDecoder, EveryThreadCountGivesTheFramesOfOne) {
  Animation looped = MakeWavingTorus(32, 12, 5);
  const size_t per = size_t(looped.vertex_count) * 3;
  std::vector<float> p(per * 30);
  for (size_t t = 0; t < 30; ++t) std::copy_n(looped.positions.begin() + ptrdiff_t((t % 5) * per), per, p.begin() + ptrdiff_t(t * per));
  looped.positions = std::move(p);
  const std::vector<uint8_t> mode4 = ModeFourStream(MakeWavingTorus(32, 12, 30), 16);
  const std::vector<uint8_t> mode4_looped = ModeFourStream(looped, 16);
  ASSERT_FALSE(mode4.empty() || mode4_looped.empty());
  struct Case {
    std::vector<uint8_t> bytes;
    bool original;
    int lod;
    uint32_t temporal_level;
  };
  const std::vector<Case> cases = {{Stream(false), false, -1, 0}, {Stream(true), true, -1, 0}, {mode4, true, -1, 0},
                                   {mode4, true, 1, 1},           {mode4_looped, true, -1, 0}};
  for (size_t ci = 0; ci < cases.size(); ++ci) {
    const Case& c = cases[ci];
    DecodeOptions o;
    o.original_connectivity = c.original;
    o.lod = c.lod;
    o.temporal_level = c.temporal_level;
    o.threads = 1;
    Result<Animation> one = Decoder(o).Decode(c.bytes);
    ASSERT_TRUE(one.ok()) << one.status().ToString();
    ASSERT_GT(one->frame_count(), 1u);
    for (int threads : {2, 3, 5}) {
      o.threads = threads;
      Result<Animation> many = Decoder(o).Decode(c.bytes);
      ASSERT_TRUE(many.ok()) << many.status().ToString();
      EXPECT_EQ(many->positions, one->positions) << "case " << ci << ", " << threads << " threads";
      std::vector<float> by_frame, streamed;
      uint32_t expected = 0;
      ASSERT_TRUE(Decoder(o)
                      .DecodeFrames(c.bytes.data(), c.bytes.size(),
                                    [&](uint32_t f, const float* q) {
                                      EXPECT_EQ(f, expected++);
                                      by_frame.insert(by_frame.end(), q, q + size_t(one->vertex_count) * 3);
                                      return true;
                                    })
                      .ok());
      EXPECT_EQ(by_frame, one->positions) << "case " << ci << ", " << threads << " threads, frame by frame";
      StreamDecoder dec(o);
      ASSERT_TRUE(dec.Push(c.bytes.data(), c.bytes.size(), [&](uint32_t, const float* q) {
                       streamed.insert(streamed.end(), q, q + size_t(one->vertex_count) * 3);
                       return true;
                     }).ok());
      ASSERT_TRUE(dec.Finish().ok());
      EXPECT_EQ(streamed, one->positions) << "case " << ci << ", " << threads << " threads, streamed";
    }
  }
}

// The C API's decoder on three workers: the frames of the one-thread decode,
// handed out on the pushing thread; threads are set before the first push only.
TEST(StreamDecoder, CApiThreadsGiveTheSameFrames) {
  const std::vector<uint8_t> bytes = Stream(true);
  DecodeOptions o;
  o.original_connectivity = true;
  o.threads = 1;
  Result<Animation> one = Decoder(o).Decode(bytes);
  ASSERT_TRUE(one.ok());
  mw_decoder_options co;
  mw_decoder_options_init(&co);
  co.original_connectivity = 1;
  mw_decoder* d = mw_decoder_create(&co);
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(mw_decoder_set_threads(d, -1), MW_ERROR_INVALID_ARGUMENT);
  ASSERT_EQ(mw_decoder_set_threads(d, 3), MW_OK);
  struct Seen {
    std::vector<float> positions;
    std::thread::id thread;
    bool same_thread = true;
  } seen{{}, std::this_thread::get_id()};
  for (size_t at = 0; at < bytes.size(); at += 501) {
    ASSERT_EQ(mw_decoder_push(d, bytes.data() + at, std::min<size_t>(501, bytes.size() - at),
                              [](void* u, uint32_t, const float* p, uint32_t n) {
                                Seen* s = static_cast<Seen*>(u);
                                s->same_thread &= std::this_thread::get_id() == s->thread;
                                s->positions.insert(s->positions.end(), p, p + size_t(n) * 3);
                                return 1;
                              },
                              &seen),
              MW_OK)
        << mw_decoder_error_message(d);
  }
  EXPECT_EQ(mw_decoder_finish(d), MW_OK);
  EXPECT_EQ(mw_decoder_set_threads(d, 1), MW_ERROR_INVALID_ARGUMENT);
  EXPECT_TRUE(seen.same_thread);
  EXPECT_EQ(seen.positions, one->positions);
  mw_decoder_destroy(d);
}

// Decoder::Inspect reads the header chunks alone: what a decode with the same
// options reports before its first frame, without a GOP, and the same errors.
TEST(StreamDecoder, InspectGivesTheDecodesInfoWithoutAGop) {
  const std::vector<uint8_t> mode4 = ModeFourStream(MakeWavingTorus(32, 12, 30));
  ASSERT_FALSE(mode4.empty());
  const std::vector<std::pair<std::vector<uint8_t>, bool>> cases = {{mode4, true}, {Stream(true), true}, {Stream(false), false}};
  for (const auto& [bytes, original] : cases) {
    for (int lod : {-1, 1}) {
      DecodeOptions o;
      o.original_connectivity = original;
      o.lod = lod;
      DecodeInfo decoded, inspected;
      ASSERT_TRUE(Decoder(o).Decode(bytes, &decoded).ok());
      ASSERT_TRUE(Decoder(o).Inspect(bytes.data(), bytes.size(), &inspected).ok());
      EXPECT_EQ(inspected.mode, decoded.mode);
      EXPECT_EQ(inspected.frames_in_stream, decoded.frames_in_stream);
      EXPECT_GT(inspected.frame_rate, 0.0);
      EXPECT_EQ(inspected.frame_rate, decoded.frame_rate);
      EXPECT_EQ(inspected.input_vertex_count, decoded.input_vertex_count);
      EXPECT_EQ(inspected.levels, decoded.levels);
      EXPECT_EQ(inspected.level_vertices, decoded.level_vertices);
      EXPECT_EQ(inspected.output_vertices, decoded.output_vertices);
      EXPECT_EQ(inspected.has_original_connectivity, decoded.has_original_connectivity);
      EXPECT_EQ(inspected.gops_decoded, 0u);
      EXPECT_TRUE(inspected.complete);
    }
  }
  // The header chunks of a cut stream are enough; a stream cut inside them is an error.
  DecodeOptions o;
  o.original_connectivity = true;
  DecodeInfo info;
  const size_t cut = mode4.size() * 3 / 4;
  EXPECT_TRUE(Decoder(o).Inspect(mode4.data(), cut, &info).ok());
  EXPECT_FALSE(info.complete);
  EXPECT_FALSE(Decoder(o).Inspect(mode4.data(), 40, &info).ok());
}

// DecodeInfo::stages: every stage of a mode 4 decode took time, and on one
// thread they are disjoint parts of the decode's time. (How much of it they
// cover depends on the machine's load, so it is not asserted.)
TEST(StreamDecoder, DecodeInfoSaysWhereTheTimeWent) {
  const std::vector<uint8_t> bytes = ModeFourStream(MakeWavingTorus(32, 12, 30));
  ASSERT_FALSE(bytes.empty());
  DecodeOptions o;
  o.original_connectivity = true;
  o.threads = 1;
  DecodeInfo info;
  ASSERT_TRUE(Decoder(o).Decode(bytes, &info).ok());
  const DecodeStages& t = info.stages;
  for (double stage : {t.headers, t.coefficients, t.temporal, t.spatial, t.output}) EXPECT_GT(stage, 0.0);
  const double sum = t.headers + t.coefficients + t.temporal + t.spatial + t.output;
  EXPECT_LE(sum, info.seconds);
}

// The GOP buffer's allocator: 2 MiB-aligned when that large (so that the
// huge-page hint covers all of it), every float kept, impossible sizes refused.
TEST(HugePages, LargeBuffersAreAlignedAndKeepTheirValues) {
  const size_t count = (size_t(5) << 20) / sizeof(float) + 7;
  HugeFloatBuffer big = AllocateHugeFloats(count);
  ASSERT_NE(big.get(), nullptr);
  EXPECT_EQ(reinterpret_cast<uintptr_t>(big.get()) % (size_t(2) << 20), 0u);
  for (size_t i = 0; i < count; ++i) big[i] = float(i % 4093);
  size_t wrong = 0;
  for (size_t i = 0; i < count; ++i) wrong += big[i] != float(i % 4093);
  EXPECT_EQ(wrong, 0u);
  HugeFloatBuffer small = AllocateHugeFloats(3);
  ASSERT_NE(small.get(), nullptr);
  small[2] = 1.5f;
  EXPECT_EQ(small[2], 1.5f);
  EXPECT_THROW(AllocateHugeFloats(SIZE_MAX / 2), std::bad_alloc);
  std::vector<float> v(1000, 2.f);
  AdviseHugePages(v.data(), v.size() * sizeof(float));  // less than a huge page: nothing to advise, nothing changed
  EXPECT_EQ(std::count(v.begin(), v.end(), 2.f), 1000);
}

// DecodeOptions::huge_pages on and off give the same frames. Each decode runs
// in a thread of its own, so that each allocates its GOP rows afresh (the
// buffer is kept per thread); 12288 vertices x 16 frames make the rows and the
// frames 2.4 MB, past a huge page, so the mapping is taken when asked for.
TEST(HugePages, DecodesGiveTheSameFramesWithAndWithout) {
  const std::vector<uint8_t> bytes = ModeFourStream(MakeWavingTorus(128, 96, 16), 16);
  ASSERT_FALSE(bytes.empty());
  auto decode = [&](bool huge, std::vector<float>* positions) {
    Status st;
    std::thread worker([&] {
      DecodeOptions o;
      o.original_connectivity = true;
      o.threads = 1;
      o.huge_pages = huge;
      Result<Animation> r = Decoder(o).Decode(bytes);
      if (!r.ok()) st = r.status();
      else *positions = r->positions;
    });
    worker.join();
    return st;
  };
  std::vector<float> with, without;
  ASSERT_TRUE(decode(true, &with).ok());
  ASSERT_TRUE(decode(false, &without).ok());
  ASSERT_EQ(with.size(), size_t(12288) * 3 * 16);
  EXPECT_TRUE(with == without);
}

}  // namespace
}  // namespace meshwave
