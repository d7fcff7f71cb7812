// RateAllocator (allocation.h).
#include "allocation.h"

#include <algorithm>
#include <cmath>

#include "../common/byte_io.h"
#include "../common/location_model.h"

namespace meshwave {
namespace {

struct Candidate {
  double slope;
  size_t gop, block;
};

}  // namespace

void SlopeFloor::Add(const GopCode& g) {
  for (size_t b = 0; b < g.hulls.size(); ++b) {
    const BlockHull& h = g.hulls[b];
    for (size_t k = 1; k < h.passes.size(); ++k) {
      uint64_t n = 0;
      for (uint32_t p = h.passes[k - 1]; p < h.passes[k]; ++p) n += g.sizes[b][p];
      const double s = h.slopes[k];
      int i = kBuckets - 1;
      if (std::isfinite(s)) i = std::clamp(int(std::floor(kPerOctave * std::log2(std::max(s, 1e-300)))) + kPerOctave * kOctaves, 0, kBuckets - 1);
      bytes_[size_t(i)] += n;
    }
  }
}

double SlopeFloor::floor() const {
  uint64_t sum = 0;
  for (int i = kBuckets; i-- > 0;) {
    sum += bytes_[size_t(i)];
    if (sum >= target_) return i == 0 ? 0.0 : std::exp2(double(i - kPerOctave * kOctaves) / kPerOctave);
  }
  return 0.0;
}

RateAllocator::RateAllocator(const std::vector<GopCode>& gops, uint64_t prefix_bytes)
    : gops_(gops), prefix_bytes_(prefix_bytes), fixed_(prefix_bytes + 12 + 12 + 2 + uint64_t(gops.size()) * 4) {}

Selection RateAllocator::SelectAt(double lambda) const {
  Selection sel;
  for (const GopCode& g : gops_) sel.push_back(KeepAt(g, lambda));
  return sel;
}

uint64_t RateAllocator::ExactBytes(const Selection& sel) const {
  std::vector<uint64_t> sizes;
  uint64_t n = prefix_bytes_ + 12;  // END_
  for (size_t i = 0; i < gops_.size(); ++i) {
    sizes.push_back(GopChunkBytes(gops_[i], sel[i]));
    n += sizes.back();
  }
  ByteWriter toc;
  WriteToc(sizes, &toc);
  return n + 12 + toc.size();
}

double RateAllocator::Distortion(const Selection& sel) const {
  double d = 0;
  for (size_t i = 0; i < gops_.size(); ++i) d += RemainingDistortion(gops_[i], sel[i]);
  return d;
}

uint64_t RateAllocator::Estimate(const Selection& sel) const {
  uint64_t n = fixed_;
  for (size_t i = 0; i < gops_.size(); ++i) n += GopBytesAt(gops_[i], sel[i], table_scale_);
  return n;
}

double RateAllocator::PassSlope(size_t gi, size_t b, uint32_t p) const {
  return gops_[gi].blocks[b].distortion_drop[p] / (double(gops_[gi].sizes[b][p]) + kPassTableBytes);
}

double RateAllocator::PassCost(size_t gi, size_t b, uint32_t p) const {
  const uint64_t size = gops_[gi].sizes[b][p];
  return double(size) + table_scale_ * double(ExpGolombBits(size) + 4) / 8.0;
}

// Drops the last kept pass of the lowest-slope blocks until `excess` bytes are saved.
void RateAllocator::Trim(Selection* sel, double excess) const {
  std::vector<Candidate> last;
  for (size_t gi = 0; gi < gops_.size(); ++gi)
    for (size_t b = 0; b < gops_[gi].blocks.size(); ++b) {
      const uint32_t p = (*sel)[gi][b];
      if (p == 0) continue;
      last.push_back({PassSlope(gi, b, p - 1), gi, b});
    }
  std::sort(last.begin(), last.end(), [](const Candidate& x, const Candidate& y) {
    if (x.slope != y.slope) return x.slope < y.slope;
    return x.gop != y.gop ? x.gop < y.gop : x.block < y.block;
  });
  double saved = 0;
  for (const Candidate& c : last) {
    if (saved >= excess) break;
    saved += PassCost(c.gop, c.block, --(*sel)[c.gop][c.block]);
  }
}

// Slope bisection, then single passes by falling slope while they fit.
Selection RateAllocator::AllocateEstimated(uint64_t target, const Selection& cap) const {
  Selection sel = cap;
  if (Estimate(sel) <= target) return sel;
  double lo = -40, hi = 40;  // log2 lambda: bytes fall as lambda grows
  for (int it = 0; it < 60; ++it) {
    const double mid = (lo + hi) / 2;
    if (Estimate(SelectAt(std::exp2(mid))) > target) lo = mid; else hi = mid;
  }
  sel = SelectAt(std::exp2(hi));
  for (size_t gi = 0; gi < sel.size(); ++gi)
    for (size_t b = 0; b < sel[gi].size(); ++b) sel[gi][b] = std::min(sel[gi][b], cap[gi][b]);
  for (int round = 0; round < 4; ++round) {
    double total = double(Estimate(sel));
    bool added = false;
    std::vector<Candidate> next;
    for (size_t gi = 0; gi < gops_.size(); ++gi)
      for (size_t b = 0; b < gops_[gi].blocks.size(); ++b) {
        const uint32_t p = sel[gi][b];
        if (p >= cap[gi][b]) continue;
        next.push_back({PassSlope(gi, b, p), gi, b});
      }
    std::sort(next.begin(), next.end(), [](const Candidate& x, const Candidate& y) {
      if (x.slope != y.slope) return x.slope > y.slope;
      return x.gop != y.gop ? x.gop < y.gop : x.block < y.block;
    });
    for (const Candidate& c : next) {
      const double cost = PassCost(c.gop, c.block, sel[c.gop][c.block]);
      if (total + cost > double(target)) continue;
      total += cost;
      ++sel[c.gop][c.block];
      added = true;
    }
    const uint64_t exact = Estimate(sel);
    if (exact > target) Trim(&sel, double(exact - target));
    if (!added) break;
  }
  for (int guard = 0; guard < 16; ++guard) {
    const uint64_t exact = Estimate(sel);
    if (exact <= target) break;
    Trim(&sel, double(exact - target));
  }
  return sel;
}

Selection RateAllocator::Allocate(uint64_t target) {
  SlopeFloor floor(target);
  for (const GopCode& g : gops_) floor.Add(g);
  const Selection cap = SelectAt(floor.floor());
  table_scale_ = 1.0;
  Selection chosen = AllocateEstimated(target, cap);
  // Measure the tables' real size against their bound, allocate again.
  const double exact = double(ExactBytes(chosen));
  const double bound = double(Estimate(chosen));
  uint64_t segments = fixed_;
  for (size_t i = 0; i < gops_.size(); ++i) segments += GopBytesAt(gops_[i], chosen[i], 0.0);
  if (bound > double(segments) && exact > double(segments))
    table_scale_ = std::min(1.0, (exact - double(segments)) / (bound - double(segments)) * 1.02);
  chosen = AllocateEstimated(target, cap);
  for (int guard = 0; guard < 16; ++guard) {
    const uint64_t size = ExactBytes(chosen);
    if (size <= target) break;
    Trim(&chosen, double(size - target));
  }
  return chosen;
}

}  // namespace meshwave
