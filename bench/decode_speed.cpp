// Native decode speed as a player sees it: frames handed to a callback that
// keeps nothing (no whole-sequence buffer), one thread unless --threads says
// otherwise (0: all cores), best of N runs; the same measure as bench/rd.cpp's.
// Prints one JSON object.
// --stream: through StreamDecoder, the whole file pushed at once (GOP by GOP
// inside), as a player fed by the network decodes.
// Usage: meshwave_decode_speed IN.mwv [--original-connectivity] [--stream] [--repeat N] [--threads N]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "meshwave/decoder.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s IN.mwv [--original-connectivity] [--stream] [--repeat N] [--threads N]\n", argv[0]);
    return 2;
  }
  meshwave::DecodeOptions o;
  o.threads = 1;
  int repeat = 3;
  bool stream = false;
  for (int i = 2; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--original-connectivity")) o.original_connectivity = true;
    else if (!std::strcmp(argv[i], "--stream")) stream = true;
    else if (!std::strcmp(argv[i], "--repeat") && i + 1 < argc) repeat = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--threads") && i + 1 < argc) o.threads = std::max(0, std::atoi(argv[++i]));
  }
  std::ifstream in(argv[1], std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "%s: cannot open\n", argv[1]);
    return 2;
  }
  const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  double best = 1e30;
  meshwave::DecodeStages stages;
  uint64_t frames = 0, vertices = 0;
  for (int r = 0; r < repeat; ++r) {
    frames = 0;
    meshwave::DecodeInfo info;
    const meshwave::FrameCallback count = [&](uint32_t, const float*) {
      ++frames;
      return true;
    };
    const auto t = std::chrono::steady_clock::now();
    meshwave::Status st;
    if (stream) {
      meshwave::StreamDecoder d(o);
      st = d.Push(bytes.data(), bytes.size(), count);
      if (st.ok()) st = d.Finish();
      vertices = d.vertex_count();
    } else {
      auto a = meshwave::Decoder(o).DecodeFrames(bytes.data(), bytes.size(), count, &info);
      st = a.status();
      vertices = info.output_vertices;
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
    if (!st.ok()) {
      std::fprintf(stderr, "%s: %s\n", argv[1], st.ToString().c_str());
      return 1;
    }
    if (s < best) best = s, stages = info.stages;
  }
  std::printf("{\"frames\": %llu, \"vertices\": %llu, \"seconds\": %.6f, \"vertex_frames_per_second\": %.1f",
              static_cast<unsigned long long>(frames), static_cast<unsigned long long>(vertices), best,
              double(frames) * double(vertices) / best);
  if (!stream)  // the stages of the fastest run (DecodeStages)
    std::printf(", \"stages\": {\"headers\": %.6f, \"coefficients\": %.6f, \"temporal\": %.6f, \"spatial\": %.6f, \"output\": %.6f}",
                stages.headers, stages.coefficients, stages.temporal, stages.spatial, stages.output);
  std::printf("}\n");
  return 0;
}
