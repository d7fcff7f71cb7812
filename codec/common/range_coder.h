// Adaptive binary arithmetic coding: a range coder over 12-bit probabilities
// (the construction of LZMA's coder), with two changes for an embedded stream
// of many short segments: the always-zero first byte is not written, and a
// segment ends with as few bytes as identify a value in the final interval,
// its trailing zero bytes dropped (the decoder reads zeros past the end).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace meshwave {

constexpr int kProbBits = 12;
constexpr uint32_t kProbOne = 1u << kProbBits;

// Probability that the next bit is 0, adapted after every coded bit.
struct BitModel {
  uint16_t p = kProbOne / 2;
  void Update(int bit, int shift) {
    if (bit)
      p = uint16_t(p - (p >> shift));
    else
      p = uint16_t(p + ((kProbOne - p) >> shift));
  }
};

constexpr int kAdaptShift = 4;

class RangeEncoder {
 public:
  void Encode(BitModel& m, int bit) {
    const uint32_t bound = (range_ >> kProbBits) * m.p;
    if (!bit) {
      range_ = bound;
    } else {
      low_ += bound;
      range_ -= bound;
    }
    m.Update(bit, kAdaptShift);
    while (range_ < (1u << 24)) {
      range_ <<= 8;
      ShiftLow();
    }
  }
  // A bit with probability 1/2, no model.
  void EncodeDirect(int bit) {
    range_ >>= 1;
    if (bit) low_ += range_;
    while (range_ < (1u << 24)) {
      range_ <<= 8;
      ShiftLow();
    }
  }
  // Ends the segment and returns its bytes; the encoder is ready for a new one.
  std::vector<uint8_t> Finish();

 private:
  void ShiftLow();
  uint64_t low_ = 0;
  uint32_t range_ = 0xFFFFFFFFu;
  uint8_t cache_ = 0;
  uint64_t cache_size_ = 1;
  bool first_ = true;  // the first byte out is always 0 and is not written
  std::vector<uint8_t> out_;
};

class RangeDecoder {
 public:
  RangeDecoder(const uint8_t* data, size_t size) : data_(data), size_(size) {
    for (int i = 0; i < 4; ++i) code_ = (code_ << 8) | Next();
  }
  int Decode(BitModel& m) {
    const uint32_t bound = (range_ >> kProbBits) * m.p;
    int bit;
    if (code_ < bound) {
      range_ = bound;
      bit = 0;
    } else {
      code_ -= bound;
      range_ -= bound;
      bit = 1;
    }
    m.Update(bit, kAdaptShift);
    Normalize();
    return bit;
  }
  // Decode's bits and model updates without a branch on the bit, for decisions
  // near 1/2 (signs, refinement) whose branches the CPU cannot predict: 3.4
  // against 5.4 ns a bit at p = 1/2, but 3.4 against 2.2 at p = 0.1, where the
  // branch is mostly right (`meshwave_codec_bench --benchmark_filter=RangeDecode`).
  int DecodeFlat(BitModel& m) {
    const uint32_t bound = (range_ >> kProbBits) * m.p;
    const uint32_t bit = code_ >= bound;
    const uint32_t mask = 0u - bit;
    code_ -= bound & mask;
    range_ = bound + ((range_ - bound - bound) & mask);
    const uint32_t p = m.p;
    const uint32_t p0 = p + ((kProbOne - p) >> kAdaptShift), p1 = p - (p >> kAdaptShift);
    m.p = uint16_t((p1 & mask) | (p0 & ~mask));
    Normalize();
    return int(bit);
  }
  int DecodeDirect() {
    range_ >>= 1;
    int bit = 0;
    if (code_ >= range_) {
      code_ -= range_;
      bit = 1;
    }
    Normalize();
    return bit;
  }
 private:
  void Normalize() {
    while (range_ < (1u << 24)) {
      range_ <<= 8;
      code_ = (code_ << 8) | Next();
    }
  }
  uint32_t Next() {
    const uint32_t b = pos_ < size_ ? data_[pos_] : 0;
    ++pos_;
    return b;
  }
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
  uint32_t code_ = 0;
  uint32_t range_ = 0xFFFFFFFFu;
};

}  // namespace meshwave
