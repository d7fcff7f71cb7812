// Rate allocation over the truncation points of every block of every GOP:
// one slope threshold, then single passes by falling slope while they fit.
// Works on pass sizes and distortion drops alone (no pass bytes).
#pragma once

#include <cstdint>
#include <vector>

#include "gop_coding.h"

namespace meshwave {

using Selection = std::vector<std::vector<uint32_t>>;  // passes kept, per GOP and block

// Pass bytes of the GOPs seen so far by hull slope, in 1/16-octave buckets.
// floor(): a slope below which no pass is kept for a stream of `target` bytes,
// since the passes above it already hold that many. More GOPs only raise it,
// so an encoder may drop the bytes below it as soon as a GOP is coded.
// The floor counts kFloorMargin times the target, so the allocation's last
// single passes (by falling slope, where they fit) still have room. With 1.5,
// horse-gallop at 4 bpvf (modes i, iv) and a 100k-vertex, 250-frame animation
// at 2 bpvf (mode iv) gave the bytes of the unpruned allocation; on the four
// shared sequences at 0.5-16 bpvf in mode (iv), 1.1 changed 6 of the 24
// streams of 1.5 (by at most 0.13 % of their bytes).
class SlopeFloor {
 public:
  static constexpr double kFloorMargin = 1.5;
  explicit SlopeFloor(uint64_t target_bytes) : target_(uint64_t(double(target_bytes) * kFloorMargin)), bytes_(kBuckets, 0) {}
  void Add(const GopCode& g);
  double floor() const;  // 0 while the GOPs hold fewer than target bytes

 private:
  static constexpr int kPerOctave = 16, kOctaves = 64, kBuckets = 2 * kPerOctave * kOctaves + 1;
  uint64_t target_;
  std::vector<uint64_t> bytes_;
};

class RateAllocator {
 public:
  // prefix_bytes: the stream before TOC_ (magic, HEAD, BASE, ORIG).
  RateAllocator(const std::vector<GopCode>& gops, uint64_t prefix_bytes);
  Selection SelectAt(double lambda) const;
  // The stream's exact size for a selection (TOC_, GOP_ and END_ chunks included).
  uint64_t ExactBytes(const Selection& sel) const;
  double Distortion(const Selection& sel) const;
  // The selection of at most `target` bytes, pass tables measured. It keeps
  // no pass below SlopeFloor(target) over every GOP.
  Selection Allocate(uint64_t target);

 private:
  uint64_t Estimate(const Selection& sel) const;
  Selection AllocateEstimated(uint64_t target, const Selection& cap) const;
  void Trim(Selection* sel, double excess) const;
  double PassSlope(size_t gop, size_t block, uint32_t pass) const;
  double PassCost(size_t gop, size_t block, uint32_t pass) const;

  const std::vector<GopCode>& gops_;
  uint64_t prefix_bytes_;
  uint64_t fixed_;  // prefix + END_ + TOC_ (estimated)
  // Pass tables are estimated from their bound times table_scale_, which is
  // then measured on the exact sizes.
  double table_scale_ = 1.0;
};

}  // namespace meshwave
