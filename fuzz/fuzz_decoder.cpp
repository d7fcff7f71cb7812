// libFuzzer harness for the one-shot decoder. The first byte picks decode
// options; the rest is the stream, whose chunk CRCs are recomputed (when
// MESHWAVE_FUZZ_REPAIR_CRC is set) so that mutations reach the parsers
// behind the CRC.
#include <cstdint>
#include <cstring>
#include <vector>

#include "repair_crc.h"
#include "meshwave/decoder.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const uint8_t selector = data[0];
  std::vector<uint8_t> b(data + 1, data + size);
#ifdef MESHWAVE_FUZZ_REPAIR_CRC
  meshwave::RepairChunkCrcs(&b);
#endif
  meshwave::DecodeOptions o;
  o.original_connectivity = selector & 1;
  o.lod = (selector >> 1) & 1 ? int((selector >> 2) & 3) : -1;
  o.temporal_level = (selector >> 4) & 3;
  o.max_bytes = (selector & 0x40) ? b.size() / 2 : 0;
  o.threads = 1;
  o.limits.max_vertices = 1 << 18;
  o.limits.max_frames = 1 << 12;
  o.limits.max_memory_bytes = 512 << 20;
  (void)meshwave::Decoder(o).Decode(b);
  return 0;
}
