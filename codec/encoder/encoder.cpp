// Encoder: prepare, remesh (modes ii, iii), put the hierarchy in Draco's base
// order, transform every GOP, code every block on all its planes, then choose
// each block's truncation point for the target (rate or error) and write the
// container.
#include "meshwave/encoder.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <unordered_map>

#include "../common/byte_io.h"
#include "../common/edge_map.h"
#include "../common/format.h"
#include "../common/hierarchy.h"
#include "../common/parallel.h"
#include "../common/wavelet.h"
#include "draco_connectivity_encoder.h"
#include "forward_transform.h"
#include "location_coder.h"
#include "orig_chunk.h"
#include "vertex_mode.h"
#include "../common/location_model.h"
#include "meshwave/decoder.h"
#include "meshwave/metrics.h"
#include "meshwave/prepare.h"
#include "zerotree_encoder.h"

namespace meshwave {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// What a pass adds to its GOP's pass table, on average (measured: about 1.5 bytes).
constexpr double kPassTableBytes = 1.5;

// Truncation points of a block on the upper convex hull of its (rate, distortion drop) curve.
struct BlockHull {
  std::vector<uint32_t> passes;  // cumulative pass count at each hull point (first is 0)
  std::vector<double> slopes;    // slope of the segment ending at each hull point (index >= 1)
};

BlockHull MakeHull(const CodedBlock& b) {
  BlockHull h;
  std::vector<double> rate{0}, drop{0};
  for (size_t i = 0; i < b.passes.size(); ++i) {
    rate.push_back(rate.back() + double(b.passes[i].size()) + kPassTableBytes);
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

struct GopCode {
  uint32_t first_frame = 0, frame_count = 0;
  std::vector<CodedBlock> blocks;  // per row, component and level group
  std::vector<BlockHull> hulls;
  std::vector<std::vector<uint32_t>> layers;  // per block and pass: quantized slope (0 = steepest)
  std::vector<int8_t> top_planes;             // per block, as the GOP header stores them
};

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
    layers.assign(g->blocks[b].passes.size(), kMaxLayer);
    for (size_t k = 1; k < h.passes.size(); ++k)
      for (uint32_t p = h.passes[k - 1]; p < h.passes[k]; ++p) layers[p] = layer_of(h.slopes[k]);
    for (size_t p = 1; p < layers.size(); ++p) layers[p] = std::max(layers[p], layers[p - 1]);
  }
}

std::vector<std::vector<GopPassEntry>> KeptPasses(const GopCode& g, const std::vector<uint32_t>& keep) {
  std::vector<std::vector<GopPassEntry>> out(g.blocks.size());
  for (size_t b = 0; b < g.blocks.size(); ++b)
    for (uint32_t p = 0; p < keep[b]; ++p) out[b].push_back({g.layers[b][p], uint32_t(g.blocks[b].passes[p].size())});
  return out;
}


// The GOP chunk's payload for a given number of passes per block.
std::vector<uint8_t> AssembleGop(const GopCode& g, const std::vector<uint32_t>& keep) {
  GopHeader header;
  header.first_frame = g.first_frame;
  header.frame_count = g.frame_count;
  header.top_plane = g.top_planes;
  header.block_passes = KeptPasses(g, keep);
  ByteWriter w;
  WriteGopHeader(header, &w);
  std::vector<uint32_t> next(g.blocks.size(), 0);
  for (const GopPass& p : GopStreamOrder(header.block_passes)) w.Bytes(g.blocks[p.block].passes[next[p.block]++]);
  return std::move(w.bytes());
}

// Passes kept per block at slope threshold lambda.
std::vector<uint32_t> KeepAt(const GopCode& g, double lambda) {
  std::vector<uint32_t> keep(g.blocks.size(), 0);
  for (size_t b = 0; b < g.blocks.size(); ++b) {
    const BlockHull& h = g.hulls[b];
    for (size_t k = 1; k < h.passes.size() && h.slopes[k] >= lambda; ++k) keep[b] = h.passes[k];
  }
  return keep;
}

// Chunk bytes (framing included), with the pass table estimated as
// table_scale times its bound.
uint64_t GopBytesAt(const GopCode& g, const std::vector<uint32_t>& keep, double table_scale) {
  uint64_t n = 12;
  for (size_t b = 0; b < g.blocks.size(); ++b)
    for (uint32_t p = 0; p < keep[b]; ++p) n += g.blocks[b].passes[p].size();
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

}  // namespace

Result<std::vector<std::vector<uint8_t>>> Encoder::EncodeImpl(const Animation& input, const std::vector<double>& targets,
                                                              std::vector<EncodeReport>* reports) const {
  const auto start = std::chrono::steady_clock::now();
  EncodeReport rep;
  std::vector<std::vector<uint8_t>> outs;
  if (reports) reports->clear();
  const EncoderSettings& s = settings_;
  for (double t : targets)
    if (t < 0 || !std::isfinite(t)) return Status(StatusCode::kInvalidArgument, "encode: the target must be positive");
  if (s.rate_bpvf > 0 && s.max_error > 0) return Status(StatusCode::kInvalidArgument, "encode: give --rate or --max-error, not both");
  if (s.rate_bpvf < 0 || s.max_error < 0 || !std::isfinite(s.rate_bpvf) || !std::isfinite(s.max_error))
    return Status(StatusCode::kInvalidArgument, "encode: the target must be positive");
  if (s.gop < 1 || s.gop > 1024) return Status(StatusCode::kInvalidArgument, "encode: GOP size must be 1..1024");
  if (s.precision_bits < 4 || s.precision_bits > 24) return Status(StatusCode::kInvalidArgument, "encode: precision must be 4..24 bits");
  if (s.location_bits > 16) return Status(StatusCode::kInvalidArgument, "encode: location bits must be at most 16");
  PrepareOptions prepare_options;
  prepare_options.validate.min_frames = 1;
  Result<Animation> prepared_or = PrepareAnimation(input, prepare_options);
  if (!prepared_or.ok()) return prepared_or.status();
  const Animation& prepared = *prepared_or;
  const size_t frames = prepared.frame_count();
  if (frames > UINT32_MAX || prepared.vertex_count == 0) return Status(StatusCode::kInvalidArgument, "encode: empty animation");

  const BoundingBox box = FrameBoundingBox(prepared, 0);
  const double diagonal = box.diagonal() > 0 ? box.diagonal() : 1.0;
  const std::array<float, 3> center = {float((box.min[0] + box.max[0]) / 2), float((box.min[1] + box.max[1]) / 2),
                                       float((box.min[2] + box.max[2]) / 2)};

  // The signal to code and its hierarchy, in the encoder's order.
  SemiregularMesh old_mesh;
  std::vector<float> old_positions;
  uint32_t levels = 0;
  const bool vertex_mode = s.mode == EncodeMode::kVertexHierarchy;
  const bool remeshed = s.mode != EncodeMode::kTemporal && !vertex_mode;
  auto t0 = std::chrono::steady_clock::now();
  if (remeshed) {
    RemeshOptions ro = s.remesh;
    ro.threads = s.threads;
    Result<Remeshed> r = RemeshAnimation(prepared, ro, &rep.remesh);
    if (!r.ok()) return r.status();
    old_mesh = std::move(r->mesh);
    old_positions = std::move(r->animation.positions);
    levels = old_mesh.levels;
  } else {
    old_mesh.levels = 0;
    old_mesh.level_vertices = {prepared.vertex_count};
    old_mesh.level_triangles = {prepared.triangles};
    old_positions = prepared.positions;
  }
  rep.seconds_remesh = SecondsSince(t0);
  const uint32_t base_count = old_mesh.level_vertices[0];
  const Hierarchy old_h = BuildHierarchy(base_count, old_mesh.level_triangles[0], levels);
  if (old_h.level_vertices != old_mesh.level_vertices)
    return Status(StatusCode::kInvalidData, "encode: the remesher's hierarchy differs from the canonical subdivision");

  // Base connectivity through Draco; its decoded order is canonical. In mode
  // (i) with the original connectivity, the base stream carries the input's indices.
  // Mode (iv) always carries them: its hierarchy is built on Draco's order.
  const bool base_with_index = !remeshed && (s.original_connectivity || vertex_mode);
  Result<EncodedConnectivity> base = EncodeConnectivity(base_count, old_mesh.level_triangles[0], base_with_index);
  if (!base.ok()) return base.status();
  VertexModeSetup vm;
  if (vertex_mode) MESHWAVE_RETURN_IF_ERROR(BuildVertexMode(*base, s.vertex_base_vertices, s.vertex_level_blocks, &vm));
  const Hierarchy h = vertex_mode ? std::move(vm.vh.h) : BuildHierarchy(base_count, base->decoded.triangles, levels);
  if (!vertex_mode && h.level_vertices != old_h.level_vertices)
    return Status(StatusCode::kInvalidData, "encode: reordered hierarchy differs");
  levels = h.levels;
  // Canonical vertex -> encoder vertex, through parent edges.
  std::vector<uint32_t> old_of_new(h.vertex_count()), new_of_old(h.vertex_count());
  if (vertex_mode) {
    old_of_new = std::move(vm.old_of_new);
  } else {
    std::unordered_map<uint64_t, uint32_t> old_mid;
    for (uint32_t v = base_count; v < old_h.vertex_count(); ++v) {
      const auto e = old_h.parent_edge[v - base_count];
      old_mid[EdgeKey(e[0], e[1])] = v;
    }
    for (uint32_t v = 0; v < base_count; ++v) old_of_new[v] = base->input_vertex[v];
    for (uint32_t v = base_count; v < h.vertex_count(); ++v) {
      const auto e = h.parent_edge[v - base_count];
      auto it = old_mid.find(EdgeKey(old_of_new[e[0]], old_of_new[e[1]]));
      if (it == old_mid.end()) return Status(StatusCode::kInvalidData, "encode: reordered hierarchy has an unknown edge");
      old_of_new[v] = it->second;
    }
    for (uint32_t v = 0; v < h.vertex_count(); ++v) new_of_old[old_of_new[v]] = v;
  }
  const uint32_t nv = h.vertex_count();
  std::vector<float> positions(frames * nv * 3);
  for (size_t f = 0; f < frames; ++f)
    for (uint32_t v = 0; v < nv; ++v)
      for (int c = 0; c < 3; ++c)
        positions[(f * nv + v) * 3 + size_t(c)] = old_positions[(f * nv + old_of_new[v]) * 3 + size_t(c)] - center[size_t(c)];
  old_positions.clear();
  old_positions.shrink_to_fit();

  SequenceHeader head;
  head.mode = s.mode;
  head.temporal_filter = TemporalFilter(s.temporal_filter);
  head.spatial_filter = SpatialFilter(s.spatial_filter);
  head.spatial_high_bands = (s.mode == EncodeMode::kSpatioTemporal && s.spatial_high_bands) || vertex_mode;
  head.frame_rate_known = prepared.frame_rate_known;
  head.global_frame_low_band = vertex_mode ? !s.vertex_local_frames : s.mode == EncodeMode::kSpatioTemporal && !s.local_frames;
  uint32_t tl = s.temporal_levels;
  if (tl == 0)
    while ((2u << tl) <= s.gop) ++tl;
  head.temporal_levels = uint8_t(std::min<uint32_t>(tl, 10));
  head.spatial_levels = uint8_t(levels);
  head.level_split = uint8_t(vertex_mode ? vm.level_split
                                         : s.level_split < 0 ? levels : std::min<uint32_t>(uint32_t(s.level_split), levels));
  head.gop_size = uint16_t(s.gop);
  head.frame_count = uint32_t(frames);
  head.input_vertex_count = input.vertex_count;
  head.frame_rate = prepared.frame_rate;
  head.start_time = prepared.start_time;
  head.step = float(diagonal * std::ldexp(1.0, -int(s.precision_bits)));
  head.center = center;
  head.reconstruction_offset = s.reconstruction_offset;

  // Weights: square roots of the synthesis gains, so that equal steps in every
  // block mean equal output error.
  const bool spatial = s.mode == EncodeMode::kSpatioTemporal || vertex_mode;
  const SpatialTransform low_transform = vertex_mode ? SpatialTransform{&h, vm.vh.stencils, !head.global_frame_low_band}
                                                     : MakeSpatialTransform(h, head.spatial_filter, !head.global_frame_low_band);
  const std::vector<double> sgain = vertex_mode ? SpatialLevelGains(low_transform)
                                    : spatial   ? SpatialLevelGains(h, head.spatial_filter)
                                                : std::vector<double>(levels + 1, 1.0);
  head.weights.assign(head.weight_count(), 1.f);
  {
    std::vector<uint32_t> lengths{std::min<uint32_t>(s.gop, uint32_t(frames))};
    if (frames % s.gop && frames > s.gop) lengths.push_back(uint32_t(frames % s.gop));
    std::vector<uint8_t> set(head.weight_count(), 0);
    for (uint32_t n : lengths) {
      const TemporalBands bands = MakeTemporalBands(n, head.temporal_levels);
      const std::vector<double> tgain = TemporalBandGains(n, head.temporal_filter, head.temporal_levels);
      for (size_t b = 0; b < tgain.size(); ++b) {
        const bool high = b > 0;
        const bool sp = spatial && (!high || head.spatial_high_bands);
        for (uint32_t j = 0; j <= levels; ++j) {
          const size_t i = head.WeightIndex(high, bands.depth[b], j);
          if (set[i]) continue;
          set[i] = 1;
          head.weights[i] = float(std::sqrt(tgain[b] * (sp ? sgain[j] : 1.0)));
        }
      }
    }
  }

  // Chunks before the GOPs.
  ByteWriter base_payload;
  base_payload.U32(base_count);
  base_payload.U32(uint32_t(old_mesh.level_triangles[0].size()));
  base_payload.U8(base_with_index ? 1 : 0);
  base_payload.Bytes(base->bytes);
  // ORIG: the map onto the surface (modes 2, 3) and the input's own vertex
  // list when preparation welded or split vertices.
  std::vector<uint8_t> orig_payload;
  const bool orig_map = remeshed && s.original_connectivity;
  // Preparation keeps a provenance map even when it changed nothing.
  bool changed = prepared.has_provenance_map() && (prepared.input_to_vertex.size() != prepared.vertex_count ||
                                                   prepared.input_triangles != prepared.triangles);
  for (size_t v = 0; v < prepared.input_to_vertex.size() && !changed; ++v) changed = prepared.input_to_vertex[v] != v;
  const bool orig_unweld = s.original_connectivity && changed;
  if (orig_map || orig_unweld) {
    ByteWriter w;
    w.U8(uint8_t((orig_map ? 1 : 0) | (orig_unweld ? 2 : 0)));
    if (orig_map) {
      std::vector<float> centred(prepared.positions);
      for (size_t i = 0; i < centred.size(); ++i) centred[i] -= center[i % 3];
      MESHWAVE_RETURN_IF_ERROR(BuildOrigChunk(prepared, old_mesh, old_h, new_of_old, h, s.location_bits, centred, positions,
                                              s.map_corrections ? float(head.step * 4) : 0.f, &w));
    }
    if (orig_unweld) {
      const std::vector<uint8_t> table =
          EncodeUnweld(prepared.input_to_vertex, prepared.input_triangles, prepared.vertex_count, prepared.triangles);
      w.U32(uint32_t(prepared.input_to_vertex.size()));
      w.U32(uint32_t(prepared.input_triangles.size()));
      w.U32(uint32_t(table.size()));
      w.Bytes(table);
    }
    orig_payload = std::move(w.bytes());
  }
  ByteWriter head_payload;
  WriteSequenceHeader(head, &head_payload);
  ByteWriter prefix;
  prefix.Bytes(kMagic.data(), kMagic.size());
  prefix.U16(kFormatVersion);
  prefix.U16(0);
  WriteChunk(kChunkHead, head_payload.bytes(), &prefix);
  rep.bytes_header = prefix.size();
  WriteChunk(kChunkBase, base_payload.bytes(), &prefix);
  rep.bytes_base = prefix.size() - rep.bytes_header;
  if (!orig_payload.empty()) WriteChunk(kChunkOrig, orig_payload, &prefix);
  rep.bytes_original = prefix.size() - rep.bytes_header - rep.bytes_base;

  // Transform and code every GOP (in parallel).
  t0 = std::chrono::steady_clock::now();
  const uint32_t gop_count = uint32_t((frames + s.gop - 1) / s.gop);
  std::vector<GopCode> gops(gop_count);
  const std::vector<uint8_t> vertex_levels = VertexLevels(h);
  // Mode (iii)'s high bands only (mode iv's hierarchy has no parent edges to build stencils from).
  const bool high_spatial = s.mode == EncodeMode::kSpatioTemporal && head.spatial_high_bands;
  const SpatialTransform high_transform = high_spatial ? MakeSpatialTransform(h, head.spatial_filter, false) : SpatialTransform{};
  const size_t width = size_t(nv) * 3;
  std::atomic<size_t> done{0};
  std::atomic<bool> cancelled{false};
  ParallelFor(gop_count, s.threads, [&](size_t gi) {
    if (cancelled) return;
    GopCode& g = gops[gi];
    g.first_frame = uint32_t(gi * s.gop);
    g.frame_count = uint32_t(std::min<size_t>(s.gop, frames - g.first_frame));
    std::vector<float> rows(positions.begin() + ptrdiff_t(size_t(g.first_frame) * width),
                            positions.begin() + ptrdiff_t(size_t(g.first_frame + g.frame_count) * width));
    // Mode (iv): spatial first, in each frame's local frames, then temporal.
    for (uint32_t r = 0; vertex_mode && r < g.frame_count; ++r) ForwardSpatial(low_transform, rows.data() + size_t(r) * width);
    ForwardTemporal(rows.data(), g.frame_count, width, head.temporal_filter, head.temporal_levels);
    const TemporalBands bands = MakeTemporalBands(g.frame_count, head.temporal_levels);
    std::vector<float> block(nv);
    for (uint32_t r = 0; r < g.frame_count; ++r) {
      const uint32_t band = bands.band_of_row[r];
      const bool high = band > 0;
      float* row = rows.data() + size_t(r) * width;
      if (spatial && !vertex_mode && !high) ForwardSpatial(low_transform, row);
      if (high && high_spatial) ForwardSpatial(high_transform, row);
      for (int c = 0; c < 3; ++c) {
        for (uint32_t v = 0; v < nv; ++v)
          block[v] = row[size_t(v) * 3 + size_t(c)] * head.weights[head.WeightIndex(high, bands.depth[band], vertex_levels[v])] / head.step;
        for (uint32_t lg = 0; lg < head.level_groups(); ++lg) {
          g.blocks.push_back(EncodeZerotreeBlock(h, vertex_levels, head.GroupBand(lg), block.data(), head.reconstruction_offset));
          g.hulls.push_back(MakeHull(g.blocks.back()));
        }
      }
    }
    ComputeLayers(&g);
    const size_t d = ++done;
    if (s.progress && !s.progress(double(d) / gop_count)) cancelled = true;
  });
  if (cancelled) return Status(StatusCode::kCancelled, "encode: cancelled");
  rep.seconds_transform_coding = SecondsSince(t0);

  // Rate allocation: one slope threshold for every block of every GOP.
  t0 = std::chrono::steady_clock::now();
  const uint64_t fixed = prefix.size() + 12 + 12 + 2 + uint64_t(gop_count) * 4;  // + END_, TOC_ (sizes below 2^28)
  using Selection = std::vector<std::vector<uint32_t>>;  // passes kept, per GOP and block
  auto select_at = [&](double lambda) {
    Selection sel;
    for (const GopCode& g : gops) sel.push_back(KeepAt(g, lambda));
    return sel;
  };
  // Pass tables are estimated from their bound times table_scale, which is
  // then measured on an assembled stream; the final stream is checked.
  double table_scale = 1.0;
  auto bytes_of = [&](const Selection& sel) {
    uint64_t n = fixed;
    for (size_t i = 0; i < gops.size(); ++i) n += GopBytesAt(gops[i], sel[i], table_scale);
    return n;
  };
  auto distortion_of = [&](const Selection& sel) {
    double d = 0;
    for (size_t i = 0; i < gops.size(); ++i) d += RemainingDistortion(gops[i], sel[i]);
    return d;
  };
  const double vertex_frames = double(input.vertex_count) * double(frames);
  const double step2 = double(head.step) * head.step;
  auto coding_rms = [&](double distortion) {
    return 100.0 * std::sqrt(distortion * step2 / (double(nv) * double(frames))) / diagonal;
  };
  auto assemble = [&](const Selection& sel) {
    std::vector<ByteWriter> chunks(gops.size());
    std::vector<uint64_t> sizes;
    for (size_t i = 0; i < gops.size(); ++i) {
      WriteChunk(kChunkGop, AssembleGop(gops[i], sel[i]), &chunks[i]);
      sizes.push_back(chunks[i].size());
    }
    ByteWriter toc;
    WriteToc(sizes, &toc);
    ByteWriter file;
    file.Bytes(prefix.bytes());
    WriteChunk(kChunkToc, toc.bytes(), &file);
    for (ByteWriter& c : chunks) file.Bytes(c.bytes());
    WriteChunk(kChunkEnd, {}, &file);
    return std::move(file.bytes());
  };
  // Passes by falling slope, each with what it would add to the stream.
  struct Candidate {
    double slope;
    size_t gop, block;
  };
  auto pass_slope = [&](size_t gi, size_t b, uint32_t p) {
    const CodedBlock& block = gops[gi].blocks[b];
    return block.distortion_drop[p] / (double(block.passes[p].size()) + kPassTableBytes);
  };
  auto next_passes = [&](const Selection& sel) {
    std::vector<Candidate> next;
    for (size_t gi = 0; gi < gops.size(); ++gi)
      for (size_t b = 0; b < gops[gi].blocks.size(); ++b) {
        const uint32_t p = sel[gi][b];
        if (p >= gops[gi].blocks[b].passes.size()) continue;
        next.push_back({pass_slope(gi, b, p), gi, b});
      }
    std::sort(next.begin(), next.end(), [](const Candidate& x, const Candidate& y) {
      if (x.slope != y.slope) return x.slope > y.slope;
      return x.gop != y.gop ? x.gop < y.gop : x.block < y.block;
    });
    return next;
  };
  auto pass_cost = [&](size_t gi, size_t b, uint32_t p) {
    const uint64_t size = gops[gi].blocks[b].passes[p].size();
    return double(size) + table_scale * double(ExpGolombBits(size) + 4) / 8.0;
  };
  // Drops the last kept pass of the lowest-slope blocks until `excess` bytes are saved.
  auto trim = [&](Selection* sel, double excess) {
    std::vector<Candidate> last;
    for (size_t gi = 0; gi < gops.size(); ++gi)
      for (size_t b = 0; b < gops[gi].blocks.size(); ++b) {
        const uint32_t p = (*sel)[gi][b];
        if (p == 0) continue;
        last.push_back({pass_slope(gi, b, p - 1), gi, b});
      }
    std::sort(last.begin(), last.end(), [](const Candidate& x, const Candidate& y) {
      if (x.slope != y.slope) return x.slope < y.slope;
      return x.gop != y.gop ? x.gop < y.gop : x.block < y.block;
    });
    double saved = 0;
    for (const Candidate& c : last) {
      if (saved >= excess) break;
      saved += pass_cost(c.gop, c.block, --(*sel)[c.gop][c.block]);
    }
  };
  // The selection of at most `target` bytes (estimated): slope bisection, then
  // single passes by falling slope while they fit.
  auto allocate = [&](uint64_t target) {
    Selection sel = select_at(0);
    if (bytes_of(sel) <= target) return sel;
    double lo = -40, hi = 40;  // log2 lambda: bytes fall as lambda grows
    for (int it = 0; it < 60; ++it) {
      const double mid = (lo + hi) / 2;
      if (bytes_of(select_at(std::exp2(mid))) > target) lo = mid; else hi = mid;
    }
    sel = select_at(std::exp2(hi));
    for (int round = 0; round < 4; ++round) {
      double total = double(bytes_of(sel));
      bool added = false;
      for (const Candidate& c : next_passes(sel)) {
        const double cost = pass_cost(c.gop, c.block, sel[c.gop][c.block]);
        if (total + cost > double(target)) continue;
        total += cost;
        ++sel[c.gop][c.block];
        added = true;
      }
      const uint64_t exact = bytes_of(sel);
      if (exact > target) trim(&sel, double(exact - target));
      if (!added) break;
    }
    for (int guard = 0; guard < 16; ++guard) {
      const uint64_t exact = bytes_of(sel);
      if (exact <= target) break;
      trim(&sel, double(exact - target));
    }
    return sel;
  };
  for (const double rate_target : targets) {
  t0 = std::chrono::steady_clock::now();
  EncodeReport rep_t = rep;
  Selection chosen = select_at(0);  // everything
  std::vector<uint8_t> assembled;
  if (rate_target > 0) {
    const uint64_t target = uint64_t(rate_target * vertex_frames / 8.0);
    table_scale = 1.0;
    const uint64_t minimum = assemble(select_at(INFINITY)).size();  // exact: the tables are coded
    if (minimum > target && targets.size() > 1) {
      rep_t.below_minimum = true;
      chosen = select_at(INFINITY);
    } else if (minimum > target) {
      return Status(StatusCode::kInvalidArgument,
                    "encode: --rate " + std::to_string(rate_target) + " is below what the headers, base mesh and map need (" +
                        std::to_string(double(minimum) * 8 / vertex_frames) + " bpvf)");
    }
    if (!rep_t.below_minimum) {
      chosen = allocate(target);
      // Measure the tables' real size against their bound, allocate again.
      assembled = assemble(chosen);
      const double bound = double(bytes_of(chosen));
      uint64_t segments = fixed;
      for (size_t i = 0; i < gops.size(); ++i) segments += GopBytesAt(gops[i], chosen[i], 0.0);
      if (bound > double(segments) && double(assembled.size()) > double(segments))
        table_scale = std::min(1.0, (double(assembled.size()) - double(segments)) / (bound - double(segments)) * 1.02);
      chosen = allocate(target);
      assembled = assemble(chosen);
      for (int guard = 0; guard < 16 && assembled.size() > target; ++guard) {
        trim(&chosen, double(assembled.size() - target));
        assembled = assemble(chosen);
      }
    }
  }
  std::vector<uint8_t> out;
  if (s.max_error > 0) {
    // Bisection on the measured RMS surface distance (about 24 sampled frames).
    AnimationErrorOptions eo;
    eo.frame_step = std::max<size_t>(1, frames / 24);
    eo.threads = s.threads;
    DecodeOptions dopt;
    dopt.threads = s.threads;
    const Decoder decoder(dopt);
    auto measure = [&](const Selection& sel, std::vector<uint8_t>* bytes) -> Result<double> {
      *bytes = assemble(sel);
      Result<Animation> dec = decoder.Decode(*bytes);
      if (!dec.ok()) return dec.status();
      Result<AnimationError> err = CompareAnimations(prepared, *dec, eo);
      if (!err.ok()) return err.status();
      return *err->rms_percent_diag;
    };
    std::vector<uint8_t> best;
    Result<double> e0 = measure(chosen, &best);
    if (!e0.ok()) return e0.status();
    rep_t.measured_rms = *e0;
    if (*e0 > s.max_error)
      return Status(StatusCode::kInvalidArgument,
                    "encode: --max-error " + std::to_string(s.max_error) + " is below what this remeshing reaches (" +
                        std::to_string(*e0) + " % with every plane kept); try more levels or mode 1");
    double lo = -40, hi = 40;
    // Bracket from the coefficient-domain estimate, then bisect on the measurement.
    for (int it = 0; it < 60; ++it) {
      const double mid = (lo + hi) / 2;
      if (coding_rms(distortion_of(select_at(std::exp2(mid)))) > s.max_error) hi = mid; else lo = mid;
    }
    lo = std::max(-40.0, lo - 4);
    hi = std::min(40.0, hi + 2);
    for (int it = 0; it < 8; ++it) {
      const double mid = (lo + hi) / 2;
      std::vector<uint8_t> bytes;
      const Selection sel = select_at(std::exp2(mid));
      Result<double> e = measure(sel, &bytes);
      if (!e.ok()) return e.status();
      if (*e <= s.max_error) {
        lo = mid;
        best = std::move(bytes);
        rep_t.measured_rms = *e;
        chosen = sel;
      } else {
        hi = mid;
      }
    }
    out = std::move(best);
  } else {
    out = assembled.empty() ? assemble(chosen) : std::move(assembled);
  }
  rep_t.seconds_allocation = SecondsSince(t0);
  rep_t.estimated_coding_rms = coding_rms(distortion_of(chosen));
  rep_t.bytes = out.size();
  rep_t.bytes_gops = out.size() - prefix.size() - 12;
  rep_t.bpvf = double(out.size()) * 8.0 / vertex_frames;
  rep_t.mode = int(s.mode);
  rep_t.input_vertices = input.vertex_count;
  rep_t.frames = uint32_t(frames);
  rep_t.semiregular_vertices = nv;
  rep_t.base_vertices = vertex_mode ? h.base_count() : base_count;  // mode (iv): the hierarchy's base
  rep_t.seconds = SecondsSince(start);
  outs.push_back(std::move(out));
  if (reports) reports->push_back(rep_t);
  }
  return outs;
}

Result<std::vector<uint8_t>> Encoder::Encode(const Animation& input, EncodeReport* report) const {
  std::vector<EncodeReport> reports;
  Result<std::vector<std::vector<uint8_t>>> r = settings_.auto_mode ? EncodeAuto(input, {settings_.rate_bpvf}, &reports)
                                                                     : EncodeImpl(input, {settings_.rate_bpvf}, &reports);
  if (!r.ok()) return r.status();
  if (report) *report = reports[0];
  return std::move(r->front());
}

Result<std::vector<std::vector<uint8_t>>> Encoder::EncodeRates(const Animation& input, const std::vector<double>& rates,
                                                               std::vector<EncodeReport>* reports) const {
  if (settings_.max_error > 0) return Status(StatusCode::kInvalidArgument, "encode: EncodeRates takes rates, not --max-error");
  for (double r : rates)
    if (!(r > 0)) return Status(StatusCode::kInvalidArgument, "encode: every rate must be positive");
  return settings_.auto_mode ? EncodeAuto(input, rates, reports) : EncodeImpl(input, rates, reports);
}

Status Encoder::Encode(const Animation& input, std::ostream& out, EncodeReport* report) const {
  Result<std::vector<uint8_t>> bytes = Encode(input, report);
  if (!bytes.ok()) return bytes.status();
  out.write(reinterpret_cast<const char*>(bytes->data()), std::streamsize(bytes->size()));
  if (!out) return Status(StatusCode::kIoError, "encode: could not write the stream");
  return Status::Ok();
}

}  // namespace meshwave
