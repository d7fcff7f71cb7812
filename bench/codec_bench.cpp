// Microbenchmarks for the decoder's hot kernels: range decoding, zerotree
// decoding, inverse temporal and spatial lifting, mode iv's vertex hierarchy
// and fan-frame synthesis, and a full GOP decode.
// Run: build/bench/meshwave_codec_bench
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstring>
#include <random>
#include <string>

#include "../codec/common/batch_synthesis.h"
#include "../codec/common/hierarchy.h"
#include "../codec/common/range_coder.h"
#include "../codec/common/vertex_hierarchy.h"
#include "../codec/common/wavelet.h"
#include "../codec/common/zerotree.h"
#include "../codec/decoder/draco_connectivity.h"
#include "../codec/encoder/draco_connectivity_encoder.h"
#include "../codec/encoder/forward_transform.h"
#include "../codec/encoder/zerotree_encoder.h"
#include "meshwave/decoder.h"
#include "meshwave/encoder.h"
#include "meshwave/io.h"
#include "meshwave/procedural.h"
#include "../tests/octasphere.h"

namespace meshwave {
namespace {

// The unit octasphere with noise of 1e-3, as the lifting benchmarks' signal.
test::SphereHierarchy MakeOctasphere(uint32_t levels) { return test::Octasphere(levels, 1e-3f); }

// 1 M random bits, a 1 with probability percent / 100.
std::vector<int> RandomBits(int64_t percent) {
  std::mt19937 rng(1);
  std::bernoulli_distribution bit(double(percent) / 100);
  std::vector<int> bits(1 << 20);
  for (int& b : bits) b = bit(rng);
  return bits;
}

// Decodes 1 M adaptive bits with Decode, or with DecodeFlat (no branch on the bit).
void RangeDecodeBits(benchmark::State& state, bool flat) {
  const std::vector<int> bits = RandomBits(state.range(0));  // arg: probability of a 1, in %
  RangeEncoder enc;
  BitModel m;
  for (int b : bits) enc.Encode(m, b);
  const std::vector<uint8_t> bytes = enc.Finish();
  for (auto _ : state) {
    RangeDecoder dec(bytes.data(), bytes.size());
    BitModel dm;
    int sum = 0;
    if (flat)
      for (size_t i = 0; i < bits.size(); ++i) sum += dec.DecodeFlat(dm);
    else
      for (size_t i = 0; i < bits.size(); ++i) sum += dec.Decode(dm);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(bits.size()));
  state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(bytes.size()));
}
void BM_RangeDecode(benchmark::State& state) { RangeDecodeBits(state, false); }
void BM_RangeDecodeFlat(benchmark::State& state) { RangeDecodeBits(state, true); }
// 10 %: mostly predictable decisions; 30 and 50 %: what refinement and sign bits look like.
BENCHMARK(BM_RangeDecode)->Arg(10)->Arg(30)->Arg(50)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RangeDecodeFlat)->Arg(10)->Arg(30)->Arg(50)->Unit(benchmark::kMillisecond);

// The estimate behind an interleaved coder (not in the format): the same 1 M
// bits alternated over two range-coder streams, decoded in turn, so that the
// two streams' chains of dependent steps can overlap. Arg 1: the probability
// of a 1 in %; arg 2: 1 if both streams update one shared model (as a
// zerotree's contexts would be shared), 0 if each has its own; arg 3: 1 for
// DecodeFlat.
void BM_RangeDecodeTwoStreams(benchmark::State& state) {
  const std::vector<int> bits = RandomBits(state.range(0));
  const bool shared = state.range(1) != 0, flat = state.range(2) != 0;
  RangeEncoder enc[2];
  BitModel m[2];
  for (size_t i = 0; i < bits.size(); ++i) enc[i & 1].Encode(m[shared ? 0 : i & 1], bits[i]);
  const std::vector<uint8_t> bytes[2] = {enc[0].Finish(), enc[1].Finish()};
  for (auto _ : state) {
    RangeDecoder a(bytes[0].data(), bytes[0].size()), b(bytes[1].data(), bytes[1].size());
    BitModel ma, mb;
    BitModel& mb_used = shared ? ma : mb;
    int sum = 0;
    if (flat)
      for (size_t i = 0; i < bits.size(); i += 2) sum += a.DecodeFlat(ma) + b.DecodeFlat(mb_used);
    else
      for (size_t i = 0; i < bits.size(); i += 2) sum += a.Decode(ma) + b.Decode(mb_used);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(bits.size()));
}
BENCHMARK(BM_RangeDecodeTwoStreams)
    ->ArgsProduct({{10, 30, 50}, {0, 1}, {0, 1}})
    ->Unit(benchmark::kMillisecond);

void BM_ZerotreeDecode(benchmark::State& state) {
  const test::SphereHierarchy s = MakeOctasphere(6);
  const std::vector<uint8_t> levels = VertexLevels(s.h);
  std::vector<float> x = s.p;
  ForwardSpatial(MakeSpatialTransform(s.h, SpatialFilter::kLinear, true), x.data());
  std::vector<float> c(s.h.vertex_count());
  for (uint32_t v = 0; v < c.size(); ++v) c[v] = x[size_t(v) * 3] / 1e-5f;  // normal component, step 1e-5
  const CodedBlock block = EncodeZerotreeBlock(s.h, levels, LevelBand{}, c.data(), 0.5f);
  const size_t keep = size_t(state.range(0));
  std::vector<PassSpan> spans;
  size_t bytes = 0;
  for (size_t i = 0; i < std::min(keep, block.passes.size()); ++i) {
    spans.push_back({block.passes[i].data(), block.passes[i].size()});
    bytes += block.passes[i].size();
  }
  ZerotreeWorkspace ws;
  std::vector<uint32_t> vertices;
  std::vector<float> values;
  for (auto _ : state) {
    (void)DecodeZerotreeBlock(s.h, levels, LevelBand{}, block.top_plane, spans, 0.5f, &ws, &vertices, &values);
    benchmark::DoNotOptimize(values.data());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(c.size()));
  state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(bytes));
  state.counters["significant"] = double(vertices.size());
}
BENCHMARK(BM_ZerotreeDecode)->Arg(4)->Arg(8)->Arg(12)->Unit(benchmark::kMillisecond);

void BM_InverseTemporal(benchmark::State& state) {
  const uint32_t frames = 64;
  const size_t width = 80000 * 3;
  std::vector<float> rows(frames * width, 0.25f);
  for (auto _ : state) {
    InverseTemporal(rows.data(), frames, width, TemporalFilter(state.range(0)), 6);
    benchmark::DoNotOptimize(rows.data());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(frames) * int64_t(width / 3));
  state.SetLabel(state.range(0) == 0 ? "haar" : state.range(0) == 1 ? "5/3" : "9/7");
}
BENCHMARK(BM_InverseTemporal)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

void BM_InverseSpatial(benchmark::State& state) {
  const test::SphereHierarchy s = MakeOctasphere(6);
  const SpatialTransform t = MakeSpatialTransform(s.h, SpatialFilter(state.range(0)), state.range(1) != 0);
  std::vector<float> x = s.p;
  ForwardSpatial(t, x.data());
  std::vector<float> y;
  for (auto _ : state) {
    y = x;
    InverseSpatial(t, y.data(), s.h.levels);
    benchmark::DoNotOptimize(y.data());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(s.h.vertex_count()));
  state.SetLabel(std::string(state.range(0) == 0 ? "linear" : state.range(0) == 1 ? "butterfly" : "loop") +
                 (state.range(1) ? ", local frames" : ", x y z"));
}
BENCHMARK(BM_InverseSpatial)->Args({0, 1})->Args({0, 0})->Args({1, 1})->Args({2, 1})->Unit(benchmark::kMillisecond);

// Mode iv: the vertex hierarchy the decoder derives from the connectivity of
// a torus of 96 x 96 vertices (samba has 9971).
Animation Torus9k(uint32_t frames) { return MakeWavingTorus(96, 96, frames); }

void BM_VertexHierarchy(benchmark::State& state) {
  const Animation a = Torus9k(1);
  for (auto _ : state) {
    VertexHierarchy vh;
    benchmark::DoNotOptimize(BuildVertexHierarchy(a.vertex_count, a.triangles, kChooseVertexLevels, 300, &vh).ok());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(a.vertex_count));
}
BENCHMARK(BM_VertexHierarchy)->Unit(benchmark::kMillisecond);

// The same on the four sequences' own connectivity (MESHWAVE_DATA_DIR), with
// the decoder's arguments. The label carries an FNV-1a hash of everything the
// hierarchy holds, so that two builds can be checked to derive the same one.
const char* const kSequences[] = {"horse-gallop", "samba", "pcow", "chickenCrossing"};

uint64_t HierarchyHash(const VertexHierarchy& vh) {
  uint64_t hash = 1469598103934665603ull;
  auto add = [&](uint32_t x) { hash = (hash ^ x) * 1099511628211ull; };
  for (uint32_t x : vh.vertex_of) add(x);
  for (uint32_t x : vh.h.level_vertices) add(x);
  for (const std::vector<Triangle>& level : vh.h.level_triangles)
    for (const Triangle& t : level)
      for (uint32_t c : t) add(c);
  for (uint32_t x : vh.h.tree_parent) add(x);
  for (uint32_t x : vh.stencils.begin) add(x);
  for (uint32_t x : vh.stencils.index) add(x);
  for (uint32_t x : vh.stencils.fan) add(x);
  for (float w : vh.stencils.update) {
    uint32_t bits;
    std::memcpy(&bits, &w, 4);
    add(bits);
  }
  return hash;
}

// Sequence `name`'s mesh from MESHWAVE_DATA_DIR; the benchmark is skipped without it.
Result<Animation> SequenceMesh(benchmark::State& state, const std::string& name) {
  Result<Animation> mesh = ReadMesh(std::string(MESHWAVE_DATA_DIR) + "/" + name + ".obj");
  if (!mesh.ok()) state.SkipWithError(("no " + name + ".obj in MESHWAVE_DATA_DIR").c_str());
  return mesh;
}

void BM_VertexHierarchyOf(benchmark::State& state) {
  const std::string name = kSequences[state.range(0)];
  const Result<Animation> mesh = SequenceMesh(state, name);
  if (!mesh.ok()) return;
  const Animation& a = mesh.value();
  VertexHierarchy first;  // the encoder's choice of levels, then the decoder's call with that count
  if (!BuildVertexHierarchy(a.vertex_count, a.triangles, kChooseVertexLevels, EncoderSettings().vertex_base_vertices, &first).ok()) {
    state.SkipWithError("the hierarchy failed");
    return;
  }
  for (auto _ : state) {
    VertexHierarchy vh;
    benchmark::DoNotOptimize(BuildVertexHierarchy(a.vertex_count, a.triangles, first.h.levels, 0, &vh).ok());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(a.vertex_count));
  char label[96];
  std::snprintf(label, sizeof label, "%s, %u levels, hash %016llx", name.c_str(), first.h.levels,
                static_cast<unsigned long long>(HierarchyHash(first)));
  state.SetLabel(label);
}
BENCHMARK(BM_VertexHierarchyOf)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

// The decoder's first step in mode iv: Draco's decode of the connectivity
// (constant positions, as BASE holds it beside a vertex-order stream), of a
// sequence's mesh encoded at Draco speed 0 or 3. The label gives its bytes.
void BM_DracoConnectivity(benchmark::State& state) {
  const std::string name = kSequences[state.range(0)];
  const Result<Animation> mesh = SequenceMesh(state, name);
  if (!mesh.ok()) return;
  const Animation& a = mesh.value();
  const Result<std::vector<uint8_t>> bytes = EncodeDraco(a.vertex_count, a.triangles, false, int(state.range(1)));
  if (!bytes.ok()) {
    state.SkipWithError("Draco failed");
    return;
  }
  const uint32_t faces = uint32_t(a.triangles.size());
  for (auto _ : state)
    benchmark::DoNotOptimize(DecodeConnectivity(bytes->data(), bytes->size(), a.vertex_count, faces, false, "bench").ok());
  state.SetLabel(name + ", speed " + std::to_string(state.range(1)) + ", " + std::to_string(bytes->size()) + " bytes");
}
BENCHMARK(BM_DracoConnectivity)->ArgsProduct({{0, 1, 2, 3}, {0, 3}})->Unit(benchmark::kMillisecond);

// Mode iv's spatial synthesis (fan frames) of 32 frames: one row at a time
// (0) or as SIMD lanes (1). Items: vertex-frames.
void BM_VertexSynthesis(benchmark::State& state) {
  const uint32_t frames = 32;
  const Animation a = Torus9k(frames);
  VertexHierarchy vh;
  if (!BuildVertexHierarchy(a.vertex_count, a.triangles, kChooseVertexLevels, 300, &vh).ok()) {
    state.SkipWithError("hierarchy");
    return;
  }
  const SpatialTransform t{&vh.h, vh.stencils, true};
  const size_t width = size_t(a.vertex_count) * 3;
  std::vector<float> rows(width * frames);
  for (uint32_t r = 0; r < frames; ++r) {
    float* row = rows.data() + r * width;
    for (uint32_t k = 0; k < a.vertex_count; ++k)
      for (int d = 0; d < 3; ++d) row[size_t(k) * 3 + d] = a.positions[(size_t(r) * a.vertex_count + vh.vertex_of[k]) * 3 + d];
    ForwardSpatial(t, row);
  }
  std::vector<uint32_t> ids(frames);
  for (uint32_t r = 0; r < frames; ++r) ids[r] = r;
  std::vector<float> y;
  for (auto _ : state) {
    y = rows;
    if (state.range(0))
      InverseSpatialRows(t, y.data(), width, ids.data(), ids.size(), vh.h.levels);
    else
      for (uint32_t r = 0; r < frames; ++r) InverseSpatial(t, y.data() + r * width, vh.h.levels);
    benchmark::DoNotOptimize(y.data());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(a.vertex_count) * frames);
  state.SetLabel(state.range(0) ? "rows as lanes" : "one row at a time");
}
BENCHMARK(BM_VertexSynthesis)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// A whole stream of one 32-frame GOP of a remeshed torus at 4 bpvf, decoded
// through the frame callback on one thread (items: output vertex-frames).
void BM_GopDecode(benchmark::State& state) {
  const Animation torus = MakeWavingTorus(96, 32, 32);
  EncoderSettings s;
  s.auto_mode = false;
  s.gop = 32;
  s.rate_bpvf = 4;
  s.original_connectivity = state.range(0) != 0;
  Result<std::vector<uint8_t>> bytes = Encoder(s).Encode(torus);
  if (!bytes.ok()) {
    state.SkipWithError(bytes.status().ToString().c_str());
    return;
  }
  DecodeOptions o;
  o.threads = 1;
  o.original_connectivity = state.range(0) != 0;
  uint64_t vertex_frames = 0;
  for (auto _ : state) {
    Result<Animation> shape = Decoder(o).DecodeFrames(bytes->data(), bytes->size(), [](uint32_t, const float*) { return true; });
    vertex_frames += uint64_t(shape->vertex_count) * 32;
  }
  state.SetItemsProcessed(int64_t(vertex_frames));
  state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(bytes->size()));
  state.SetLabel(state.range(0) ? "original connectivity" : "finest semiregular level");
}
BENCHMARK(BM_GopDecode)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace meshwave

BENCHMARK_MAIN();
