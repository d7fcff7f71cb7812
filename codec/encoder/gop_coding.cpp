// GOP coding: transform, zerotree blocks, hulls and layers (gop_coding.h).
#include "gop_coding.h"

#include <algorithm>
#include <cmath>

#include "../common/byte_io.h"
#include "forward_transform.h"

namespace meshwave {
namespace {

BlockHull MakeHull(const std::vector<uint32_t>& sizes, const CodedBlock& b) {
  BlockHull h;
  std::vector<double> rate{0}, drop{0};
  for (size_t i = 0; i < sizes.size(); ++i) {
    rate.push_back(rate.back() + double(sizes[i]) + kPassTableBytes);
    drop.push_back(drop.back() + b.distortion_drop[i]);
  }
  h.passes.push_back(0);
  h.slopes.push_back(INFINITY);
  for (uint32_t i = 1; i < rate.size(); ++i) {
    if (drop[i] <= drop[h.passes.back()]) continue;
    for (;;) {
      const uint32_t last = h.passes.back();
      const double s = (drop[i] - drop[last]) / std::max(rate[i] - rate[last], 1e-9);
      if (h.passes.size() > 1 && s >= h.slopes.back()) {
        h.passes.pop_back();
        h.slopes.pop_back();
        continue;
      }
      h.passes.push_back(i);
      h.slopes.push_back(s);
      break;
    }
  }
  return h;
}

// Layers: 8 per halving of the slope below the GOP's steepest. Passes of one
// hull segment share its slope; passes past the last hull point (they remove
// no distortion) go last.
constexpr double kLayersPerOctave = 8;

// Also records the blocks' top planes.
void ComputeLayers(GopCode* g) {
  double steepest = 0;
  for (const BlockHull& h : g->hulls)
    for (size_t k = 1; k < h.slopes.size(); ++k)
      if (std::isfinite(h.slopes[k])) steepest = std::max(steepest, h.slopes[k]);
  auto layer_of = [&](double slope) {
    if (!(slope > 0)) return kMaxLayer;
    if (!std::isfinite(slope) || slope >= steepest) return 0u;
    return uint32_t(std::min<double>(kMaxLayer, std::floor(kLayersPerOctave * std::log2(steepest / slope))));
  };
  g->top_planes.clear();
  for (const CodedBlock& b : g->blocks) g->top_planes.push_back(int8_t(b.top_plane));
  g->layers.resize(g->blocks.size());
  for (size_t b = 0; b < g->blocks.size(); ++b) {
    const BlockHull& h = g->hulls[b];
    std::vector<uint32_t>& layers = g->layers[b];
    layers.assign(g->sizes[b].size(), kMaxLayer);
    for (size_t k = 1; k < h.passes.size(); ++k)
      for (uint32_t p = h.passes[k - 1]; p < h.passes[k]; ++p) layers[p] = layer_of(h.slopes[k]);
    for (size_t p = 1; p < layers.size(); ++p) layers[p] = std::max(layers[p], layers[p - 1]);
  }
}

std::vector<std::vector<GopPassEntry>> KeptPasses(const GopCode& g, const std::vector<uint32_t>& keep) {
  std::vector<std::vector<GopPassEntry>> out(g.blocks.size());
  for (size_t b = 0; b < g.blocks.size(); ++b)
    for (uint32_t p = 0; p < keep[b]; ++p) out[b].push_back({g.layers[b][p], g.sizes[b][p]});
  return out;
}

GopHeader MakeHeader(const GopCode& g, const std::vector<uint32_t>& keep) {
  GopHeader header;
  header.first_frame = g.first_frame;
  header.frame_count = g.frame_count;
  header.top_plane = g.top_planes;
  header.block_passes = KeptPasses(g, keep);
  return header;
}

}  // namespace

size_t GopCode::byte_count() const {
  size_t n = 0;
  for (const CodedBlock& b : blocks)
    for (const auto& p : b.passes) n += p.size();
  return n;
}

void GopCode::DropBytes() {
  for (CodedBlock& b : blocks) std::vector<std::vector<uint8_t>>().swap(b.passes);
  has_bytes = false;
}

void GopCode::KeepOnly(const std::vector<uint32_t>& keep) {
  for (size_t b = 0; b < blocks.size(); ++b) {
    if (blocks[b].passes.size() > keep[b]) blocks[b].passes.resize(keep[b]);
    blocks[b].passes.shrink_to_fit();
  }
}

GopCode GopCoder::Code(uint32_t first_frame, uint32_t frame_count, std::vector<float> rows) const {
  GopCode g;
  g.first_frame = first_frame;
  g.frame_count = frame_count;
  const uint32_t nv = h->vertex_count();
  const size_t width = size_t(nv) * 3;
  for (uint32_t r = 0; spatial_first && r < frame_count; ++r) ForwardSpatial(*low_transform, rows.data() + size_t(r) * width);
  ForwardGopTemporal(rows.data(), frame_count, width, head->temporal_filter, head->temporal_levels, head->period);
  const TemporalBands bands = MakeGopBands(frame_count, head->temporal_levels, head->period);
  std::vector<float> block(nv);
  for (uint32_t r = 0; r < frame_count; ++r) {
    const uint32_t band = bands.band_of_row[r];
    const bool high = band > 0;
    float* row = rows.data() + size_t(r) * width;
    if (spatial_low && !high) ForwardSpatial(*low_transform, row);
    if (high && high_transform) ForwardSpatial(*high_transform, row);
    for (int c = 0; c < 3; ++c) {
      for (uint32_t v = 0; v < nv; ++v)
        block[v] = row[size_t(v) * 3 + size_t(c)] * head->weights[head->WeightIndex(high, bands.depth[band], vertex_levels[v])] /
                   head->step;
      for (uint32_t lg = 0; lg < head->level_groups(); ++lg) {
        g.blocks.push_back(EncodeZerotreeBlock(*h, vertex_levels, head->GroupBand(lg), block.data(), head->reconstruction_offset));
        std::vector<uint32_t> sizes;
        for (const auto& p : g.blocks.back().passes) sizes.push_back(uint32_t(p.size()));
        g.hulls.push_back(MakeHull(sizes, g.blocks.back()));
        g.sizes.push_back(std::move(sizes));
      }
    }
  }
  ComputeLayers(&g);
  return g;
}

std::vector<uint32_t> KeepAt(const GopCode& g, double lambda) {
  std::vector<uint32_t> keep(g.blocks.size(), 0);
  for (size_t b = 0; b < g.blocks.size(); ++b) {
    const BlockHull& h = g.hulls[b];
    for (size_t k = 1; k < h.passes.size() && h.slopes[k] >= lambda; ++k) keep[b] = h.passes[k];
  }
  return keep;
}

std::vector<uint8_t> AssembleGop(const GopCode& g, const std::vector<uint32_t>& keep) {
  const GopHeader header = MakeHeader(g, keep);
  ByteWriter w;
  WriteGopHeader(header, &w);
  std::vector<uint32_t> next(g.blocks.size(), 0);
  for (const GopPass& p : GopStreamOrder(header.block_passes)) w.Bytes(g.blocks[p.block].passes[next[p.block]++]);
  return std::move(w.bytes());
}

uint64_t GopChunkBytes(const GopCode& g, const std::vector<uint32_t>& keep) {
  ByteWriter w;
  WriteGopHeader(MakeHeader(g, keep), &w);
  uint64_t n = 12 + w.size();
  for (size_t b = 0; b < g.blocks.size(); ++b)
    for (uint32_t p = 0; p < keep[b]; ++p) n += g.sizes[b][p];
  return n;
}

uint64_t GopBytesAt(const GopCode& g, const std::vector<uint32_t>& keep, double table_scale) {
  uint64_t n = 12;
  for (size_t b = 0; b < g.blocks.size(); ++b)
    for (uint32_t p = 0; p < keep[b]; ++p) n += g.sizes[b][p];
  const uint64_t table = GopHeaderBound(g.first_frame, g.frame_count, g.top_planes, KeptPasses(g, keep));
  return n + uint64_t(std::ceil(double(table) * table_scale));
}

double RemainingDistortion(const GopCode& g, const std::vector<uint32_t>& keep) {
  double d = 0;
  for (size_t b = 0; b < g.blocks.size(); ++b) {
    d += g.blocks[b].initial_distortion;
    for (uint32_t p = 0; p < keep[b]; ++p) d -= g.blocks[b].distortion_drop[p];
  }
  return std::max(d, 0.0);
}

}  // namespace meshwave
