// Encoding at scale: frames read on demand, preparation in passes, bounded
// memory with the same bytes, --quality, segments joined by concat, refusals.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "meshwave/decoder.h"
#include "meshwave/encoder.h"
#include "meshwave/frame_source.h"
#include "meshwave/io.h"
#include "meshwave/metrics.h"
#include "meshwave/prepare.h"
#include "meshwave/procedural.h"
#include "test_support.h"

namespace meshwave {
namespace {

using test::CliRun;
using test::ReadBytes;
CliRun Meshwave(const std::string& args, const test::TempDir& dir) { return test::RunMeshwave(args, dir); }

TEST(FrameSource, PointCachesReadByRangeMatchTheWholeRead) {
  test::TempDir dir;
  const Animation a = MakeWavingTorus(16, 8, 21);
  for (const char* name : {"t.pc2", "t.mdd"}) {
    const std::string path = dir.path(name);
    ASSERT_TRUE(WriteAnimation(a, path).ok());
    Result<Animation> whole = ReadAnimation(path);
    ASSERT_TRUE(whole.ok()) << whole.status().ToString();
    Result<std::unique_ptr<FrameSource>> src = OpenFrameSource(path);
    ASSERT_TRUE(src.ok()) << src.status().ToString();
    EXPECT_EQ((*src)->frame_count(), 21u);
    EXPECT_EQ((*src)->shape().triangles, whole->triangles);
    EXPECT_TRUE((*src)->shape().positions.empty());
    EXPECT_EQ((*src)->resident_bytes(), 0u);  // nothing held: frames are read by seeking
    EXPECT_DOUBLE_EQ((*src)->shape().frame_rate, whole->frame_rate);
    for (size_t first : {0, 5, 20}) {
      const size_t count = std::min<size_t>(7, 21 - first);
      Result<Animation> part = ReadSourceFrames(**src, first, count);
      ASSERT_TRUE(part.ok());
      EXPECT_TRUE(test::SameAnimation(*part, ExtractFrames(*whole, first, count)));
    }
    std::vector<float> buf(size_t(a.vertex_count) * 3 * 2);
    Status past = (*src)->Read(20, 2, buf.data());
    EXPECT_FALSE(past.ok());
    EXPECT_NE(past.message().find("past"), std::string::npos) << past.message();
  }
}

TEST(FrameSource, MeshSequencesAreCheckedFrameByFrame) {
  test::TempDir dir;
  Animation a = MakeWavingTorus(8, 6, 4);
  std::filesystem::create_directories(dir.path("seq"));
  for (size_t f = 0; f < 4; ++f) ASSERT_TRUE(WriteMeshFrame(a, f, dir.path("seq/frame_" + std::to_string(f) + ".obj")).ok());
  Result<std::unique_ptr<FrameSource>> src = OpenFrameSource(dir.path("seq"));
  ASSERT_TRUE(src.ok()) << src.status().ToString();
  Result<Animation> all = ReadSourceFrames(**src, 0, 4);
  ASSERT_TRUE(all.ok());
  Result<Animation> whole = ReadAnimation(dir.path("seq"));
  ASSERT_TRUE(whole.ok());
  EXPECT_TRUE(test::SameAnimation(*all, *whole));
  // A frame whose connectivity differs fails when it is read, naming the file and frame.
  Animation other = a;
  std::swap(other.triangles[3][0], other.triangles[3][1]);
  ASSERT_TRUE(WriteMeshFrame(other, 2, dir.path("seq/frame_2.obj")).ok());
  Result<std::unique_ptr<FrameSource>> again = OpenFrameSource(dir.path("seq"));
  ASSERT_TRUE(again.ok());
  std::vector<float> buf(size_t(a.vertex_count) * 3);
  EXPECT_TRUE((*again)->Read(1, 1, buf.data()).ok());
  Status bad = (*again)->Read(2, 1, buf.data());
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("frame_2.obj (frame 2)"), std::string::npos) << bad.message();
}

TEST(FrameSource, GltfFramesBakedOnReadMatchTheWholeBake) {
  MESHWAVE_REQUIRE_DATA();
  for (const char* name : {"gltf/CesiumMan.gltf", "gltf/Fox.glb", "gltf/RobotExpressive.glb"}) {
    SCOPED_TRACE(name);
    ReadOptions o;
    o.gltf_clip = "all";
    Result<Animation> whole = ReadAnimation(test::DataPath(name), o);
    ASSERT_TRUE(whole.ok()) << whole.status().ToString();
    Result<std::unique_ptr<FrameSource>> src = OpenFrameSource(test::DataPath(name), o);
    ASSERT_TRUE(src.ok()) << src.status().ToString();
    EXPECT_EQ((*src)->resident_bytes(), 0u);
    EXPECT_EQ((*src)->shape().parts.size(), whole->parts.size());
    Result<Animation> all = ReadSourceFrames(**src, 0, (*src)->frame_count());
    ASSERT_TRUE(all.ok());
    EXPECT_TRUE(test::SameAnimation(*all, *whole));
    // Out of order, one frame at a time.
    const size_t last = (*src)->frame_count() - 1;
    Result<Animation> one = ReadSourceFrames(**src, last, 1);
    ASSERT_TRUE(one.ok());
    EXPECT_TRUE(test::SameAnimation(*one, ExtractFrames(*whole, last, 1)));
  }
}

TEST(GltfOutput, ReadsBackAsTheSameAnimation) {
  // Decoded frames written as glTF morph targets read back (meshwave's own
  // glTF baker, tinygltf) as the same frames and triangles.
  test::TempDir dir;
  const Animation a = MakeWavingTorus(16, 8, 12);
  EncoderSettings s;
  s.mode = EncodeMode::kVertexHierarchy;
  s.auto_mode = false;
  s.rate_bpvf = 6;
  s.gop = 4;
  Result<std::vector<uint8_t>> bytes = Encoder(s).Encode(a);
  ASSERT_TRUE(bytes.ok());
  DecodeOptions o;
  o.original_connectivity = true;
  Result<Animation> dec = Decoder(o).Decode(*bytes);
  ASSERT_TRUE(dec.ok());
  for (const char* name : {"t.glb", "t.gltf"}) {
    SCOPED_TRACE(name);
    ASSERT_TRUE(WriteAnimation(*dec, dir.path(name)).ok());
    ReadOptions ro;  // the rate the file records
    Result<Animation> back = ReadAnimation(dir.path(name), ro);
    ASSERT_TRUE(back.ok()) << back.status().ToString();
    EXPECT_EQ(back->triangles, dec->triangles);
    ASSERT_EQ(back->frame_count(), dec->frame_count());
    ASSERT_EQ(back->vertex_count, dec->vertex_count);
    double worst = 0;
    for (size_t i = 0; i < dec->positions.size(); ++i) worst = std::max(worst, double(std::fabs(back->positions[i] - dec->positions[i])));
    EXPECT_LT(worst, 1e-5);
  }
  // Every frame count and rate comes back whole: the last key time is a
  // float32 that may fall an ulp short of the grid (59 frames at 30 fps end at
  // 1.93333328 s), and a rate other than the default 30 is the file's own.
  for (const double rate : {30.0, 24.0, 60.0})
    for (const uint32_t frames : {2u, 59u, 100u, 203u}) {
      SCOPED_TRACE(std::to_string(frames) + " frames at " + std::to_string(rate) + " fps");
      Animation t = MakeWavingTorus(6, 3, frames);
      t.frame_rate = rate;
      ASSERT_TRUE(WriteAnimation(t, dir.path("n.glb")).ok());
      Result<Animation> back = ReadAnimation(dir.path("n.glb"));
      ASSERT_TRUE(back.ok()) << back.status().ToString();
      EXPECT_EQ(back->frame_count(), frames);
      EXPECT_EQ(back->frame_rate, rate);
      if (back->frame_count() == frames) {
        EXPECT_LT(std::fabs(back->frame(frames - 1)[0] - t.frame(frames - 1)[0]), 1e-5);
      }
      // A rate the caller asks for still resamples the clip.
      ReadOptions twice;
      twice.gltf_fps = 2 * rate;
      back = ReadAnimation(dir.path("n.glb"), twice);
      ASSERT_TRUE(back.ok()) << back.status().ToString();
      EXPECT_EQ(back->frame_count(), 2 * frames - 1);
    }
  Animation many = MakeWavingTorus(4, 3, 3000);
  Status refused = WriteAnimation(many, dir.path("long.glb"));
  EXPECT_EQ(refused.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(refused.message().find("--frames"), std::string::npos) << refused.message();
}

TEST(PrepareSource, WeldsOnlyWhatCoincidesInEveryFrame) {
  // Vertex 4 duplicates vertex 0 in every frame; vertex 5 duplicates vertex 1
  // in frame 0 only (the second pass over the frames must keep it apart).
  Animation a = MakeGrid(3, 3, 1, 1, 0, 40);
  const uint32_t n = a.vertex_count;
  Animation b = a;
  b.vertex_count = n + 2;
  b.positions.clear();
  for (size_t f = 0; f < 40; ++f) {
    const float* p = a.frame(f);
    b.positions.insert(b.positions.end(), p, p + size_t(n) * 3);
    b.positions.insert(b.positions.end(), p, p + 3);
    b.positions.insert(b.positions.end(), p + 3, p + 6);
    if (f == 33) b.positions.back() += 1e-3f;
  }
  b.triangles.push_back({n, 1, 3});      // uses the copy of vertex 0
  b.triangles.push_back({n + 1, 2, 4});  // uses the near copy of vertex 1
  PrepareReport rep;
  Result<Animation> p = PrepareAnimation(b, {}, &rep);
  ASSERT_TRUE(p.ok()) << p.status().ToString();
  EXPECT_EQ(rep.welded_vertices, 1u);
  EXPECT_EQ(p->input_to_vertex[n], p->input_to_vertex[0]);
  EXPECT_NE(p->input_to_vertex[n + 1], p->input_to_vertex[1]);
  // A non-finite value in a late frame names the frame and vertex.
  b.positions[(37 * size_t(b.vertex_count) + 2) * 3 + 1] = NAN;
  Result<Animation> bad = PrepareAnimation(b);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("frame 37 vertex 2: coordinate y is NaN"), std::string::npos) << bad.status().message();
}

class ScaleEncode : public ::testing::Test {
 protected:
  static Animation Torus() { return MakeWavingTorus(24, 12, 40); }
  static EncoderSettings Settings(EncodeMode mode) {
    EncoderSettings s;
    s.auto_mode = false;
    s.mode = mode;
    s.gop = 8;
    s.remesh.levels = 1;
    return s;
  }
};

TEST_F(ScaleEncode, AFileSourceGivesTheBytesOfTheAnimationInMemory) {
  test::TempDir dir;
  ASSERT_TRUE(WriteAnimation(Torus(), dir.path("t.pc2")).ok());
  Result<Animation> a = ReadAnimation(dir.path("t.pc2"));  // what the file holds (a PC2 has no known frame rate)
  ASSERT_TRUE(a.ok());
  Result<std::unique_ptr<FrameSource>> src = OpenFrameSource(dir.path("t.pc2"));
  ASSERT_TRUE(src.ok());
  for (EncodeMode mode : {EncodeMode::kTemporal, EncodeMode::kVertexHierarchy, EncodeMode::kSpatioTemporal}) {
    EncoderSettings s = Settings(mode);
    s.rate_bpvf = 3;
    Result<std::vector<uint8_t>> from_memory = Encoder(s).Encode(*a);
    Result<std::vector<uint8_t>> from_file = Encoder(s).Encode(**src);
    ASSERT_TRUE(from_memory.ok() && from_file.ok()) << from_memory.status().ToString() << from_file.status().ToString();
    EXPECT_EQ(*from_memory, *from_file) << "mode " << int(mode);
  }
}

TEST_F(ScaleEncode, ATightBudgetSpillsOrCodesGopsAgainWithTheSameBytes) {
  const Animation a = Torus();
  // No target: every plane is kept, so no slope floor prunes the pass bytes.
  EncoderSettings s = Settings(EncodeMode::kVertexHierarchy);
  EncodeReport free_rep;
  Result<std::vector<uint8_t>> free_bytes = Encoder(s).Encode(a, &free_rep);
  ASSERT_TRUE(free_bytes.ok());
  EXPECT_EQ(free_rep.gops_coded_twice + free_rep.gops_spilled, 0u);
  // The smallest budget (in 5 % steps) that the encoder accepts leaves no room
  // for the pass bytes: they go to the spill file, or without one the GOPs are
  // coded again when written.
  for (bool spill : {true, false}) {
    SCOPED_TRACE(spill ? "spill" : "code again");
    s.spill = spill;
    bool moved = false;
    for (double budget = 16 << 10; budget < 512.0 * (1 << 20) && !moved; budget *= 1.05) {
      s.max_memory = uint64_t(budget);
      EncodeReport rep;
      Result<std::vector<uint8_t>> bytes = Encoder(s).Encode(a, &rep);
      if (!bytes.ok()) {
        EXPECT_EQ(bytes.status().code(), StatusCode::kLimitExceeded) << bytes.status().ToString();
        EXPECT_NE(bytes.status().message().find("--max-memory"), std::string::npos);
        continue;
      }
      EXPECT_EQ(*bytes, *free_bytes) << "budget " << budget;
      moved = (spill ? rep.gops_spilled : rep.gops_coded_twice) > 0;
      EXPECT_EQ(spill ? rep.gops_coded_twice : rep.gops_spilled, 0u);
      if (spill && moved) {
        EXPECT_GT(rep.bytes_spilled, 0u);
      }
    }
    EXPECT_TRUE(moved);
  }
}

TEST_F(ScaleEncode, ThreadCountDoesNotChangeTheBytes) {
  const Animation a = Torus();
  for (double rate : {0.0, 3.0}) {
    EncoderSettings s = Settings(EncodeMode::kVertexHierarchy);
    s.rate_bpvf = rate;
    s.threads = 1;
    Result<std::vector<uint8_t>> one = Encoder(s).Encode(a);
    s.threads = 2;
    Result<std::vector<uint8_t>> two = Encoder(s).Encode(a);
    s.threads = 5;
    Result<std::vector<uint8_t>> five = Encoder(s).Encode(a);
    ASSERT_TRUE(one.ok() && two.ok() && five.ok());
    EXPECT_EQ(*one, *two);
    EXPECT_EQ(*one, *five);
  }
}

TEST_F(ScaleEncode, QualityIsOneSlopeInEveryGop) {
  const Animation a = Torus();
  double last_bytes = 0, last_kg = INFINITY;
  for (double q : {40.0, 60.0, 80.0, 95.0}) {
    EncoderSettings s = Settings(EncodeMode::kVertexHierarchy);
    s.quality = q;
    Result<std::vector<uint8_t>> bytes = Encoder(s).Encode(a);
    ASSERT_TRUE(bytes.ok()) << bytes.status().ToString();
    DecodeOptions o;
    o.original_connectivity = true;
    Result<Animation> dec = Decoder(o).Decode(*bytes);
    ASSERT_TRUE(dec.ok());
    Result<double> kg = KarniGotsmanError(a, *dec);
    ASSERT_TRUE(kg.ok());
    EXPECT_GT(double(bytes->size()), last_bytes) << "quality " << q;
    EXPECT_LT(*kg, last_kg) << "quality " << q;
    last_bytes = double(bytes->size());
    last_kg = *kg;
  }
  EncoderSettings both = Settings(EncodeMode::kVertexHierarchy);
  both.quality = 50;
  both.rate_bpvf = 2;
  EXPECT_EQ(Encoder(both).Encode(a).status().code(), StatusCode::kInvalidArgument);
}

TEST_F(ScaleEncode, MaxErrorIsMetOnTheDecodedStream) {
  const Animation a = Torus();
  EncoderSettings s;  // defaults: auto mode
  s.gop = 8;
  s.max_error = 0.05;
  EncodeReport rep;
  Result<std::vector<uint8_t>> bytes = Encoder(s).Encode(a, &rep);
  ASSERT_TRUE(bytes.ok()) << bytes.status().ToString();
  EXPECT_EQ(rep.mode, int(EncodeMode::kVertexHierarchy));
  EXPECT_GT(rep.measured_rms, 0.0);
  EXPECT_LE(rep.measured_rms, 0.05);
  Result<Animation> dec = Decoder().Decode(*bytes);
  ASSERT_TRUE(dec.ok());
  Result<Animation> prepared = PrepareAnimation(a);
  ASSERT_TRUE(prepared.ok());
  AnimationErrorOptions eo;
  eo.frame_step = std::max<size_t>(1, a.frame_count() / 24);
  Result<AnimationError> err = CompareAnimations(*prepared, *dec, eo);
  ASSERT_TRUE(err.ok());
  EXPECT_LE(*err->rms_percent_diag, 0.05);
  // A looser target gives a smaller stream.
  s.max_error = 0.2;
  Result<std::vector<uint8_t>> loose = Encoder(s).Encode(a);
  ASSERT_TRUE(loose.ok());
  EXPECT_LT(loose->size(), bytes->size());
}

class Segments : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(WriteAnimation(MakeWavingTorus(24, 12, 44), dir_.path("t.pc2")).ok());
  }
  std::string Encode(const std::string& out, const std::string& extra) {
    CliRun r = Meshwave("encode " + dir_.path("t.pc2") + " -o " + dir_.path(out) + " --gop 8 --levels 1 --json " + extra, dir_);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return dir_.path(out);
  }
  test::TempDir dir_;
};

TEST_F(Segments, ConcatGivesTheBytesOfOneEncodeWithQuality) {
  for (const char* mode : {"iv", "iii", "auto"}) {
    SCOPED_TRACE(mode);
    const std::string opts = std::string("--quality 70 --mode ") + mode;
    const std::string whole = Encode("whole.mwv", opts);
    const std::string a = Encode("a.mwv", opts + " --frames 0:16"), b = Encode("b.mwv", opts + " --frames 16:40"),
                      c = Encode("c.mwv", opts + " --frames 40:");
    CliRun j = Meshwave("concat " + c + " " + a + " " + b + " -o " + dir_.path("joined.mwv"), dir_);
    ASSERT_EQ(j.exit_code, 0) << j.err;
    EXPECT_EQ(ReadBytes(dir_.path("joined.mwv")), ReadBytes(whole));
    // A segment alone is refused by the decoder, which says what to do.
    CliRun d = Meshwave("decode " + b, dir_);
    EXPECT_EQ(d.exit_code, 1);
    EXPECT_NE(d.err.find("meshwave concat"), std::string::npos) << d.err;
    EXPECT_NE(d.err.find("GOPs 2..4 of 6"), std::string::npos) << d.err;
    // The streaming decoder refuses it too, at the SEGM chunk, before any frame.
    const std::vector<uint8_t> seg = ReadBytes(b);
    StreamDecoder stream;
    uint32_t frames = 0;
    Status st = stream.Push(seg.data(), seg.size(), [&](uint32_t, const float*) { return ++frames > 0; });
    EXPECT_FALSE(st.ok());
    EXPECT_NE(st.message().find("meshwave concat"), std::string::npos) << st.message();
    EXPECT_EQ(frames, 0u);
  }
}

TEST_F(Segments, ConcatRefusesGapsOverlapsAndMixedInputs) {
  const std::string a = Encode("a.mwv", "--quality 70 --mode iv --frames 0:16");
  const std::string b = Encode("b.mwv", "--quality 70 --mode iv --frames 16:40");
  const std::string b2 = Encode("b2.mwv", "--quality 70 --mode iv --frames 8:40");
  const std::string other = Encode("o.mwv", "--quality 70 --mode i --frames 40:");
  const std::string out = dir_.path("joined.mwv");
  CliRun gap = Meshwave("concat " + a + " " + b + " -o " + out, dir_);
  EXPECT_EQ(gap.exit_code, 1);
  EXPECT_NE(gap.err.find("GOPs 5..5 are in no segment"), std::string::npos) << gap.err;
  CliRun overlap = Meshwave("concat " + a + " " + b2 + " -o " + out, dir_);
  EXPECT_EQ(overlap.exit_code, 1);
  EXPECT_NE(overlap.err.find("overlap"), std::string::npos) << overlap.err;
  CliRun mixed = Meshwave("concat " + a + " " + b + " " + other + " -o " + out, dir_);
  EXPECT_EQ(mixed.exit_code, 1);
  EXPECT_NE(mixed.err.find("differ"), std::string::npos) << mixed.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  // Off a GOP boundary.
  CliRun off = Meshwave("encode " + dir_.path("t.pc2") + " -o " + out + " --gop 8 --frames 4:16", dir_);
  EXPECT_EQ(off.exit_code, 2);
  EXPECT_NE(off.err.find("GOP boundaries"), std::string::npos) << off.err;
}

TEST_F(Segments, WithRateEachSegmentMeetsTheRate) {
  const std::string a = Encode("a.mwv", "--rate 4 --mode iv --frames 0:24");
  const std::string b = Encode("b.mwv", "--rate 4 --mode iv --frames 24:");
  for (const auto& [path, frames] : {std::pair{a, 24}, std::pair{b, 20}})
    EXPECT_LE(double(ReadBytes(path).size()) * 8, 4.0 * 24 * 12 * frames) << path;
  CliRun j = Meshwave("concat " + a + " " + b + " -o " + dir_.path("joined.mwv"), dir_);
  ASSERT_EQ(j.exit_code, 0) << j.err;
  CliRun d = Meshwave("decode " + dir_.path("joined.mwv") + " --json", dir_);
  ASSERT_EQ(d.exit_code, 0) << d.err;
  EXPECT_EQ(nlohmann::json::parse(d.out)["frames"], 44);
}

// A .pc2 output is always written a frame at a time (--frame-by-frame or
// not): the files are byte for byte what the library's whole decode writes.
TEST_F(Segments, FrameByFrameDecodeWritesTheSameFiles) {
  const std::string mwv = Encode("t.mwv", "--rate 3 --mode iv");
  const std::vector<uint8_t> bytes = ReadBytes(mwv);
  for (const char* extra : {"", " --original-connectivity", " --lod 1 --temporal-level 1"}) {
    SCOPED_TRACE(extra);
    DecodeOptions o;
    o.original_connectivity = std::string(extra).find("original") != std::string::npos;
    if (std::string(extra).find("--lod") != std::string::npos) o.lod = 1, o.temporal_level = 1;
    Result<Animation> whole = Decoder(o).Decode(bytes);
    ASSERT_TRUE(whole.ok()) << whole.status().ToString();
    ASSERT_TRUE(WriteAnimation(*whole, dir_.path("whole.pc2")).ok());
    for (const char* flag : {"", " --frame-by-frame"}) {
      SCOPED_TRACE(flag);
      CliRun streamed = Meshwave("decode " + mwv + " -o " + dir_.path("streamed.pc2") + flag + " --json" + extra, dir_);
      ASSERT_EQ(streamed.exit_code, 0) << streamed.err;
      const nlohmann::json f = nlohmann::json::parse(streamed.out);
      EXPECT_TRUE(f["written_frame_by_frame"].get<bool>());
      EXPECT_EQ(f["frames"], whole->frame_count());
      EXPECT_EQ(ReadBytes(dir_.path("whole.pc2")), ReadBytes(dir_.path("streamed.pc2")));
      EXPECT_EQ(ReadBytes(dir_.path("whole.obj")), ReadBytes(dir_.path("streamed.obj")));
      EXPECT_FALSE(std::filesystem::exists(dir_.path("streamed.pc2.partial")));
    }
  }
  EXPECT_EQ(Meshwave("decode " + mwv + " -o " + dir_.path("x.mdd") + " --frame-by-frame", dir_).exit_code, 2);
}

// A failed decode to .pc2 leaves an existing output as it was and no .partial
// file: a corrupt stream (caught before any frame), and a .partial path that
// cannot be written (here a directory, which is left alone).
TEST_F(Segments, AFailedPc2DecodeKeepsTheExistingOutput) {
  const std::string mwv = Encode("t.mwv", "--rate 3 --mode iv");
  std::vector<uint8_t> bad = ReadBytes(mwv);
  bad[bad.size() / 2] ^= 0x5A;
  {
    std::ofstream out(dir_.path("bad.mwv"), std::ios::binary);
    out.write(reinterpret_cast<const char*>(bad.data()), std::streamsize(bad.size()));
  }
  ASSERT_EQ(Meshwave("decode " + mwv + " -o " + dir_.path("out.pc2"), dir_).exit_code, 0);
  const std::vector<uint8_t> before = ReadBytes(dir_.path("out.pc2"));
  ASSERT_FALSE(before.empty());
  CliRun corrupt = Meshwave("decode " + dir_.path("bad.mwv") + " -o " + dir_.path("out.pc2"), dir_);
  EXPECT_EQ(corrupt.exit_code, 1) << corrupt.err;
  EXPECT_NE(corrupt.err.find("bad.mwv"), std::string::npos) << corrupt.err;
  EXPECT_EQ(ReadBytes(dir_.path("out.pc2")), before);
  EXPECT_FALSE(std::filesystem::exists(dir_.path("out.pc2.partial")));
  std::filesystem::create_directory(dir_.path("out.pc2.partial"));
  CliRun unwritable = Meshwave("decode " + mwv + " -o " + dir_.path("out.pc2") + " --lod 0", dir_);
  EXPECT_EQ(unwritable.exit_code, 1) << unwritable.err;
  EXPECT_NE(unwritable.err.find("out.pc2.partial"), std::string::npos) << unwritable.err;
  EXPECT_EQ(ReadBytes(dir_.path("out.pc2")), before);
  EXPECT_TRUE(std::filesystem::is_directory(dir_.path("out.pc2.partial")));
}

TEST_F(Segments, ARefusedEncodeLeavesNoFile) {
  const std::string out = dir_.path("refused.mwv");
  CliRun r = Meshwave("encode " + dir_.path("t.pc2") + " -o " + out + " --mode iv --max-memory 64k", dir_);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("more than --max-memory"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("raise --max-memory"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  for (const auto& e : std::filesystem::directory_iterator(dir_.path())) EXPECT_EQ(e.path().string().find("partial"), std::string::npos);
  EXPECT_EQ(Meshwave("encode " + dir_.path("t.pc2") + " -o " + out + " --max-memory lots", dir_).exit_code, 2);
}

}  // namespace
}  // namespace meshwave
