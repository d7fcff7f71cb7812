// Recomputes the CRC-32C of every complete chunk of a .mwv stream, so that
// corrupted payloads get past the CRC to the parsers (fuzzing, hostile tests).
#pragma once

#include <cstdint>
#include <cstring>
#include <vector>

#include "../codec/common/byte_io.h"

namespace meshwave {

inline void RepairChunkCrcs(std::vector<uint8_t>* b) {
  for (size_t pos = 12; pos + 12 <= b->size();) {
    uint32_t length;
    std::memcpy(&length, b->data() + pos + 4, 4);
    if (length > b->size() - pos - 12) break;
    const uint32_t crc = Crc32c(b->data() + pos + 8, length, Crc32c(b->data() + pos, 4));
    std::memcpy(b->data() + pos + 8 + length, &crc, 4);
    pos += 12 + size_t(length);
  }
}

}  // namespace meshwave
