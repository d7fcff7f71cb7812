// Hostile input to the decoder: every prefix, bit flips with and without a
// repaired CRC, trailing bytes, forged counts, version and magic changes.
// Each must give an error or a valid (partial) decode, never a crash or hang.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "../codec/common/byte_io.h"
#include "../codec/common/format.h"
#include "../fuzz/repair_crc.h"
#include "test_support.h"
#include "meshwave/decoder.h"
#include "meshwave/encoder.h"
#include "meshwave/io.h"
#include "meshwave/procedural.h"

namespace meshwave {
namespace {

std::vector<uint8_t> SmallStream(EncodeMode mode, uint32_t frames = 9) {  // GOPs of 4 frames
  EncoderSettings s;
  s.mode = mode;
  s.auto_mode = false;
  s.remesh.levels = 1;
  s.gop = 4;
  s.rate_bpvf = 24;
  Result<std::vector<uint8_t>> bytes = Encoder(s).Encode(MakeWavingTorus(16, 8, frames));
  EXPECT_TRUE(bytes.ok()) << bytes.status().ToString();
  return bytes.ok() ? *bytes : std::vector<uint8_t>();
}

struct ChunkAt {
  size_t offset, length;  // of the chunk header, and its payload length
};
std::vector<ChunkAt> Chunks(const std::vector<uint8_t>& b) {
  std::vector<ChunkAt> out;
  size_t pos = 12;
  while (pos + 8 <= b.size()) {
    uint32_t length;
    std::memcpy(&length, b.data() + pos + 4, 4);
    if (pos + 12 + size_t(length) > b.size()) break;
    out.push_back({pos, length});
    pos += 12 + length;
  }
  return out;
}

DecodeOptions Tight(bool original) {
  DecodeOptions o;
  o.original_connectivity = original;
  o.limits.max_vertices = 1 << 16;
  o.limits.max_frames = 1 << 10;
  o.limits.max_memory_bytes = 256 << 20;
  o.threads = 1;
  return o;
}

// Decodes and checks the invariants of any successful result.
void DecodeAnything(const std::vector<uint8_t>& bytes, bool original) {
  Result<Animation> a = Decoder(Tight(original)).Decode(bytes);
  if (!a.ok()) {
    EXPECT_FALSE(a.status().message().empty());
    return;
  }
  EXPECT_EQ(a->positions.size(), a->frame_count() * size_t(a->vertex_count) * 3);
  for (const Triangle& t : a->triangles)
    for (uint32_t v : t) ASSERT_LT(v, a->vertex_count);
}

class Hostile : public ::testing::TestWithParam<EncodeMode> {};

TEST_P(Hostile, EveryPrefix) {
  const std::vector<uint8_t> full = SmallStream(GetParam());
  ASSERT_FALSE(full.empty());
  const size_t full_frames = Decoder(Tight(false)).Decode(full)->frame_count();
  for (size_t n = 0; n < full.size(); ++n) {
    const std::vector<uint8_t> prefix(full.begin(), full.begin() + ptrdiff_t(n));
    Result<Animation> a = Decoder(Tight(true)).Decode(prefix);
    if (a.ok()) {
      EXPECT_LE(a->frame_count(), full_frames);
    }
    DecodeAnything(prefix, false);
  }
}

TEST_P(Hostile, BitFlipsAreCaughtByTheCrc) {
  const std::vector<uint8_t> full = SmallStream(GetParam());
  std::mt19937 rng(17);
  for (size_t i = 0; i < 2 * full.size(); ++i) {  // every byte, twice on average
    std::vector<uint8_t> b = full;
    const size_t at = 12 + rng() % (b.size() - 12);
    b[at] ^= uint8_t(1u << (rng() % 8));
    // An error, or (a flipped chunk length reaching past the end) a prefix reported as incomplete.
    DecodeInfo info;
    const bool ok = Decoder(Tight(true)).Decode(b, &info).ok();
    EXPECT_TRUE(!ok || !info.complete) << "flip at " << at;
  }
}

TEST_P(Hostile, BitFlipsBehindARepairedCrc) {
  const std::vector<uint8_t> full = SmallStream(GetParam());
  std::mt19937 rng(23);
  for (int i = 0; i < 1500; ++i) {
    std::vector<uint8_t> b = full;
    const int flips = 1 + int(rng() % 3);
    for (int k = 0; k < flips; ++k) b[12 + rng() % (b.size() - 12)] ^= uint8_t(1u << (rng() % 8));
    RepairChunkCrcs(&b);
    DecodeAnything(b, true);
    DecodeAnything(b, false);
  }
}

// Hostile bytes on several threads: the result of one thread, error message
// included, whether the GOPs are decoded side by side (2 threads, 5 GOPs) or
// one at a time on every worker (3 threads), one-shot or frame by frame.
TEST_P(Hostile, ThreadsGiveTheResultOfOne) {
  const std::vector<uint8_t> full = SmallStream(GetParam(), 17);
  ASSERT_FALSE(full.empty());
  auto decode = [](const std::vector<uint8_t>& b, int threads, bool by_frame) {
    DecodeOptions o = Tight(true);
    o.threads = threads;
    std::vector<float> frames;
    Result<Animation> a = by_frame ? Decoder(o).DecodeFrames(b.data(), b.size(), [&](uint32_t, const float* p) {
      frames.insert(frames.end(), p, p + 16 * 8 * 3);
      return true;
    })
                                   : Decoder(o).Decode(b);
    if (!a.ok()) return std::make_pair(false, a.status().ToString());
    return std::make_pair(true, std::string(reinterpret_cast<const char*>(by_frame ? frames.data() : a->positions.data()),
                                            (by_frame ? frames.size() : a->positions.size()) * sizeof(float)));
  };
  std::mt19937 rng(31);
  int errors = 0;
  for (int i = 0; i < 300; ++i) {
    std::vector<uint8_t> b = full;
    b[12 + rng() % (b.size() - 12)] ^= uint8_t(1u << (rng() % 8));
    RepairChunkCrcs(&b);
    for (bool by_frame : {false, true}) {
      const auto one = decode(b, 1, by_frame);
      errors += !one.first;
      EXPECT_EQ(decode(b, 2, by_frame), one) << "flip " << i << ", 2 threads";
      EXPECT_EQ(decode(b, 3, by_frame), one) << "flip " << i << ", 3 threads";
    }
  }
  EXPECT_GT(errors, 0);  // some flips are errors, so their messages were compared too
}

INSTANTIATE_TEST_SUITE_P(Modes, Hostile, ::testing::Values(EncodeMode::kTemporal, EncodeMode::kSpatioTemporal, EncodeMode::kVertexHierarchy),
                         [](const auto& param_info) { return "Mode" + std::to_string(int(param_info.param)); });

// The unweld table (a seam-split glTF): flips inside ORIG, behind a repaired
// CRC, give an error or some animation, never a crash.
// The container's CRC-32C: the standard check value, and the hardware path
// (where the CPU has one) against the byte-at-a-time one at every length and
// alignment up to 64 bytes, and continued over a split.
TEST(Crc32c, CheckValueAndEveryPathAgree) {
  const char* check = "123456789";
  EXPECT_EQ(Crc32c(reinterpret_cast<const uint8_t*>(check), 9), 0xE3069283u);
  EXPECT_EQ(Crc32cPortable(reinterpret_cast<const uint8_t*>(check), 9), 0xE3069283u);
  std::mt19937 rng(11);
  std::vector<uint8_t> bytes(200);
  for (uint8_t& b : bytes) b = uint8_t(rng());
  for (size_t offset = 0; offset < 8; ++offset)
    for (size_t n = 0; n <= 64; ++n) {
      const uint32_t want = Crc32cPortable(bytes.data() + offset, n);
      ASSERT_EQ(Crc32c(bytes.data() + offset, n), want) << offset << " " << n;
      for (size_t cut : {size_t(0), n / 3, n})
        ASSERT_EQ(Crc32c(bytes.data() + offset + cut, n - cut, Crc32c(bytes.data() + offset, cut)), want) << cut;
    }
}

TEST(HostileStream, BitFlipsInTheUnweldTable) {
  if (!test::HaveData()) GTEST_SKIP() << "shared data absent";
  Result<Animation> input = ReadAnimation(test::DataPath("gltf/CesiumMan.gltf"));
  ASSERT_TRUE(input.ok());
  input->positions.resize(size_t(input->vertex_count) * 3 * 8);  // 8 frames are enough
  EncoderSettings s;
  s.mode = EncodeMode::kVertexHierarchy;
  s.auto_mode = false;
  s.gop = 8;
  s.rate_bpvf = 12;  // 8 frames: the unweld table and the UVs (ATTR) alone take about 9 bpvf
  Result<std::vector<uint8_t>> full = Encoder(s).Encode(*input);
  ASSERT_TRUE(full.ok()) << full.status().ToString();
  const std::vector<ChunkAt> chunks = Chunks(*full);
  ASSERT_GE(chunks.size(), 3u);
  const ChunkAt orig = chunks[2];
  ASSERT_EQ(std::memcmp(full->data() + orig.offset, "ORIG", 4), 0);
  std::mt19937 rng(29);
  for (int i = 0; i < 600; ++i) {
    std::vector<uint8_t> b = *full;
    for (int k = 0, flips = 1 + int(rng() % 3); k < flips; ++k)
      b[orig.offset + 8 + rng() % orig.length] ^= uint8_t(1u << (rng() % 8));
    RepairChunkCrcs(&b);
    DecodeAnything(b, true);
  }
}

// A prefix that ends inside ORIG says the stream was cut, not that it was
// encoded without the original connectivity.
TEST(HostileStream, PrefixInsideOrigNeedsMoreData) {
  const std::vector<uint8_t> bytes = SmallStream(EncodeMode::kSpatioTemporal);
  const std::vector<ChunkAt> chunks = Chunks(bytes);
  ASSERT_GE(chunks.size(), 3u);
  const ChunkAt orig = chunks[2];
  ASSERT_EQ(std::memcmp(bytes.data() + orig.offset, "ORIG", 4), 0);
  const std::vector<uint8_t> cut(bytes.begin(), bytes.begin() + ptrdiff_t(orig.offset + 12 + orig.length / 2));
  Result<Animation> a = Decoder(Tight(true)).Decode(cut);
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.status().code(), StatusCode::kParseError);
  EXPECT_NE(a.status().message().find("needs more data"), std::string::npos) << a.status().ToString();
  EXPECT_EQ(a.status().message().find("encoded without"), std::string::npos) << a.status().ToString();
}

TEST(HostileStream, TrailingBytesAfterTheEndAreRejected) {
  std::vector<uint8_t> b = SmallStream(EncodeMode::kSpatioTemporal);
  b.push_back(0x42);
  Result<Animation> a = Decoder().Decode(b);
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.status().message().find("after END_"), std::string::npos) << a.status().ToString();
}

TEST(HostileStream, ForgedCountsAreRejected) {
  const std::vector<uint8_t> full = SmallStream(EncodeMode::kSpatioTemporal);
  const std::vector<ChunkAt> chunks = Chunks(full);
  ASSERT_GE(chunks.size(), 4u);
  auto forge = [&](size_t chunk, size_t field_offset, uint32_t value) {
    std::vector<uint8_t> b = full;
    std::memcpy(b.data() + chunks[chunk].offset + 8 + field_offset, &value, 4);
    RepairChunkCrcs(&b);
    return Decoder(Tight(true)).Decode(b);
  };
  // HEAD.frame_count (offset 8), BASE.vertex_count (0) and triangle_count (4).
  Result<Animation> a = forge(0, 8, 1u << 30);
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.status().code(), StatusCode::kLimitExceeded) << a.status().ToString();
  a = forge(1, 0, 0xFFFFFFF0u);
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.status().message().find("BASE.vertex_count"), std::string::npos) << a.status().ToString();
  a = forge(1, 4, 0x7FFFFFFFu);
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.status().message().find("BASE.triangle_count"), std::string::npos) << a.status().ToString();
  // A chunk length pointing past the end is a cut stream, not a crash.
  std::vector<uint8_t> b = full;
  const uint32_t huge = 0xFFFFFFF0u;
  std::memcpy(b.data() + chunks[3].offset + 4, &huge, 4);
  DecodeAnything(b, true);
}

}  // namespace
}  // namespace meshwave
