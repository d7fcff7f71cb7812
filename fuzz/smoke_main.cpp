// A libFuzzer-free driver for the harnesses, for the CI smoke: replays the
// seeds, then random mutations of them (bit flips, byte changes, cuts,
// duplicated slices), a fixed number of times with a fixed seed.
//   smoke ITERATIONS SEED_FILE...
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <random>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s ITERATIONS SEED_FILE...\n", argv[0]);
    return 2;
  }
  const long iterations = std::atol(argv[1]);
  std::vector<std::vector<uint8_t>> seeds;
  for (int i = 2; i < argc; ++i) {
    std::ifstream in(argv[i], std::ios::binary);
    seeds.emplace_back((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    LLVMFuzzerTestOneInput(seeds.back().data(), seeds.back().size());
  }
  std::mt19937 rng(20261214);
  for (long it = 0; it < iterations; ++it) {
    std::vector<uint8_t> b = seeds[rng() % seeds.size()];
    const int edits = 1 + int(rng() % 4);
    for (int e = 0; e < edits && !b.empty(); ++e) {
      const size_t at = rng() % b.size();
      switch (rng() % 5) {
        case 0: b[at] ^= uint8_t(1u << (rng() % 8)); break;
        case 1: b[at] = uint8_t(rng()); break;
        case 2: b.resize(at); break;
        case 3: {
          const size_t n = std::min<size_t>(b.size() - at, 1 + rng() % 64);
          b.insert(b.begin() + ptrdiff_t(rng() % b.size()), b.begin() + ptrdiff_t(at), b.begin() + ptrdiff_t(at + n));
          break;
        }
        default: b[at] = uint8_t(b[at] + 1 - 2 * int(rng() % 2)); break;
      }
    }
    LLVMFuzzerTestOneInput(b.data(), b.size());
  }
  std::printf("%ld inputs, no crash\n", iterations + long(seeds.size()));
  return 0;
}
