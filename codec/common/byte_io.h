// Little-endian byte writer and a bounds-checked reader for the .mwv container.
// The reader never reads past its end: every read reports failure instead, and
// the caller turns it into a Status naming the syntax element and byte offset.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "meshwave/status.h"

namespace meshwave {

class ByteWriter {
 public:
  void U8(uint8_t v) { bytes_.push_back(v); }
  void U16(uint16_t v) { Raw(&v, 2); }
  void U32(uint32_t v) { Raw(&v, 4); }
  void F32(float v) { Raw(&v, 4); }
  void F64(double v) { Raw(&v, 8); }
  // Unsigned LEB128.
  void Varint(uint64_t v) {
    while (v >= 0x80) {
      bytes_.push_back(uint8_t(v | 0x80));
      v >>= 7;
    }
    bytes_.push_back(uint8_t(v));
  }
  void Bytes(const uint8_t* data, size_t n) { bytes_.insert(bytes_.end(), data, data + n); }
  void Bytes(const std::vector<uint8_t>& b) { bytes_.insert(bytes_.end(), b.begin(), b.end()); }
  std::vector<uint8_t>& bytes() { return bytes_; }
  size_t size() const { return bytes_.size(); }

 private:
  void Raw(const void* p, size_t n) {  // the codec only builds on little-endian hosts
    const uint8_t* b = static_cast<const uint8_t*>(p);
    bytes_.insert(bytes_.end(), b, b + n);
  }
  std::vector<uint8_t> bytes_;
};

class ByteReader {
 public:
  // `base_offset` is the position of data[0] in the file, for messages.
  ByteReader(const uint8_t* data, size_t size, size_t base_offset = 0)
      : data_(data), size_(size), base_(base_offset) {}

  size_t offset() const { return base_ + pos_; }  // absolute
  size_t position() const { return pos_; }
  size_t remaining() const { return size_ - pos_; }
  const uint8_t* cursor() const { return data_ + pos_; }

  bool U8(uint8_t* v) { return Raw(v, 1); }
  bool U16(uint16_t* v) { return Raw(v, 2); }
  bool U32(uint32_t* v) { return Raw(v, 4); }
  bool F32(float* v) { return Raw(v, 4); }
  bool F64(double* v) { return Raw(v, 8); }
  bool Varint(uint64_t* v) {
    uint64_t out = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      uint8_t b;
      if (!U8(&b)) return false;
      if (shift == 63 && b > 1) return false;  // does not fit 64 bits
      out |= uint64_t(b & 0x7F) << shift;
      if (!(b & 0x80)) {
        *v = out;
        return true;
      }
    }
    return false;
  }
  bool Skip(size_t n) {
    if (n > remaining()) return false;
    pos_ += n;
    return true;
  }

  // "parse error: <what> at byte <offset>: <why>"
  Status Error(const std::string& element, const std::string& why) const {
    return Status(StatusCode::kParseError, element + " at byte " + std::to_string(offset()) + ": " + why);
  }

 private:
  bool Raw(void* v, size_t n) {
    if (n > remaining()) return false;
    std::memcpy(v, data_ + pos_, n);
    pos_ += n;
    return true;
  }
  const uint8_t* data_;
  size_t size_;
  size_t base_;
  size_t pos_ = 0;
};

// CRC-32C (Castagnoli, reflected polynomial 0x82F63B78), as used by iSCSI and ext4:
// with SSE4.2's instruction where the CPU has it, else a byte at a time.
// `crc` continues an earlier call's result over the bytes that follow.
uint32_t Crc32c(const uint8_t* data, size_t n, uint32_t crc = 0);
// The same, a byte at a time on any CPU (the tests hold the two together).
uint32_t Crc32cPortable(const uint8_t* data, size_t n, uint32_t crc = 0);

}  // namespace meshwave
