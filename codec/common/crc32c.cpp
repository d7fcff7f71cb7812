#include "byte_io.h"

#include <array>
#include <cstring>

namespace meshwave {
namespace {

std::array<uint32_t, 256> MakeTable() {
  std::array<uint32_t, 256> table{};
  for (uint32_t i = 0; i < 256; ++i) {
    uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? (c >> 1) ^ 0x82F63B78u : c >> 1;
    table[i] = c;
  }
  return table;
}

#if defined(__x86_64__) && defined(__GNUC__)
#define MESHWAVE_CRC32C_HARDWARE 1
// SSE4.2's crc32 instruction computes this very CRC, 8 bytes per instruction
// (a decode checks every chunk: horse-gallop's 101 kB took 0.22 ms a byte at a
// time, 1.3 % of its decode).
__attribute__((target("sse4.2"))) uint32_t Crc32cSse42(const uint8_t* data, size_t n, uint32_t crc) {
  uint64_t c = ~crc;
  for (; n >= 8; data += 8, n -= 8) {
    uint64_t word;
    std::memcpy(&word, data, 8);
    c = __builtin_ia32_crc32di(c, word);
  }
  uint32_t c32 = uint32_t(c);
  for (; n > 0; ++data, --n) c32 = __builtin_ia32_crc32qi(c32, *data);
  return ~c32;
}
#endif

}  // namespace

uint32_t Crc32cPortable(const uint8_t* data, size_t n, uint32_t crc) {
  static const std::array<uint32_t, 256> table = MakeTable();
  crc = ~crc;
  for (size_t i = 0; i < n; ++i) crc = table[(crc ^ data[i]) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

uint32_t Crc32c(const uint8_t* data, size_t n, uint32_t crc) {
#ifdef MESHWAVE_CRC32C_HARDWARE
  static const bool sse42 = __builtin_cpu_supports("sse4.2");
  if (sse42) return Crc32cSse42(data, n, crc);
#endif
  return Crc32cPortable(data, n, crc);
}

}  // namespace meshwave
