// libFuzzer harness for the container's header parsers: HEAD, GOP_ and TOC_
// payloads on arbitrary bytes (the first byte picks which).
#include <cstdint>

#include "../codec/common/format.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  meshwave::ByteReader r(data + 1, size - 1);
  switch (data[0] % 3) {
    case 0: {
      meshwave::SequenceHeader h;
      if (meshwave::ReadSequenceHeader(&r, &h).ok() && h.weights.size() != h.weight_count()) __builtin_trap();
      break;
    }
    case 1: {
      meshwave::GopHeader g;
      if (meshwave::ReadGopHeader(&r, 64, 2, &g).ok() && g.top_plane.size() != size_t(g.frame_count) * 6) __builtin_trap();
      break;
    }
    default: {
      std::vector<uint64_t> sizes;
      (void)meshwave::ReadToc(&r, data[0], &sizes);
      break;
    }
  }
  return 0;
}
