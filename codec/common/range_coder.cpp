#include "range_coder.h"

namespace meshwave {

void RangeEncoder::ShiftLow() {
  if (uint32_t(low_) < 0xFF000000u || (low_ >> 32) != 0) {
    const uint8_t carry = uint8_t(low_ >> 32);
    uint8_t byte = cache_;
    do {
      if (first_)
        first_ = false;
      else
        out_.push_back(uint8_t(byte + carry));
      byte = 0xFF;
    } while (--cache_size_ != 0);
    cache_ = uint8_t(low_ >> 24);
  }
  ++cache_size_;
  low_ = (low_ & 0x00FFFFFFu) << 8;
}

std::vector<uint8_t> RangeEncoder::Finish() {
  // Any value in [low, low + range) decodes the same symbols. Pick the one with
  // the most low zero bits: a multiple of 2^32 when the interval holds one,
  // else of 2^24 (range >= 2^24 always holds one).
  const uint64_t up32 = (low_ + 0xFFFFFFFFull) & ~0xFFFFFFFFull;
  if (up32 < low_ + range_) {
    low_ = up32;
    ShiftLow();  // emits the pending bytes with the carry
  } else {
    low_ = (low_ + 0xFFFFFFull) & ~0xFFFFFFull;
    ShiftLow();
    ShiftLow();
  }
  // Flush the pending byte run (cache and 0xFF run) through one more shift of a zero low.
  low_ = 0;
  ShiftLow();
  while (!out_.empty() && out_.back() == 0) out_.pop_back();
  std::vector<uint8_t> result;
  result.swap(out_);
  low_ = 0;
  range_ = 0xFFFFFFFFu;
  cache_ = 0;
  cache_size_ = 1;
  first_ = true;
  return result;
}

}  // namespace meshwave
