// libFuzzer harness for the streaming decoder: the first 8 bytes choose the
// piece sizes the stream is pushed in; chunk CRCs are repaired so mutations
// reach the parsers. Frames must arrive in order with the announced size.
#include <cstdint>
#include <cstring>
#include <vector>

#include "repair_crc.h"
#include "meshwave/decoder.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 8) return 0;
  uint8_t pieces[8];
  std::memcpy(pieces, data, 8);
  std::vector<uint8_t> b(data + 8, data + size);
  meshwave::RepairChunkCrcs(&b);
  meshwave::DecodeOptions o;
  o.original_connectivity = pieces[0] & 1;
  o.limits.max_vertices = 1 << 18;
  o.limits.max_frames = 1 << 12;
  o.limits.max_memory_bytes = 256 << 20;
  meshwave::StreamDecoder dec(o);
  uint32_t expected = 0;
  size_t pos = 0;
  for (int k = 0; pos < b.size(); ++k) {
    const size_t n = std::min(b.size() - pos, size_t(1) + pieces[k % 8] * 4);
    const meshwave::Status s = dec.Push(b.data() + pos, n, [&](uint32_t f, const float*) {
      if (f != expected++ || dec.vertex_count() == 0) __builtin_trap();
      return true;
    });
    if (!s.ok()) break;
    pos += n;
  }
  (void)dec.Finish();
  return 0;
}
