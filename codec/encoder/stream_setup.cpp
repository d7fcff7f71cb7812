// Encoder setup steps (stream_setup.h).
#include "stream_setup.h"

#include <algorithm>
#include <cmath>
#include <thread>
#include <unordered_map>

#include "../common/byte_io.h"
#include "../common/edge_map.h"
#include "../common/wavelet.h"
#include "forward_transform.h"
#include "memory_budget.h"
#include "period_detect.h"
#include "meshwave/decoder.h"
#include "meshwave/metrics.h"

namespace meshwave {

Status CheckSettings(const EncoderSettings& s, const std::vector<double>& targets) {
  for (double t : targets)
    if (t < 0 || !std::isfinite(t)) return Status(StatusCode::kInvalidArgument, "encode: the target must be positive");
  const int given = (s.rate_bpvf > 0) + (s.max_error > 0) + (s.quality >= 0);
  if (given > 1) return Status(StatusCode::kInvalidArgument, "encode: give one of --rate, --quality and --max-error");
  bool rated = false;
  for (double t : targets) rated = rated || t > 0;
  if (rated && s.quality >= 0) return Status(StatusCode::kInvalidArgument, "encode: give --rate or --quality, not both");
  if (s.rate_bpvf < 0 || s.max_error < 0 || !std::isfinite(s.rate_bpvf) || !std::isfinite(s.max_error))
    return Status(StatusCode::kInvalidArgument, "encode: the target must be positive");
  if (s.quality > 100 || !std::isfinite(s.quality) || (s.quality < 0 && s.quality != -1))
    return Status(StatusCode::kInvalidArgument, "encode: --quality must be 0..100");
  if (s.gop < 1 || s.gop > 1024) return Status(StatusCode::kInvalidArgument, "encode: GOP size must be 1..1024");
  if (s.threads < 0)
    return Status(StatusCode::kInvalidArgument,
                  "encode: threads must be 0 (every core) or a number of threads, is " + std::to_string(s.threads));
  if (s.period < -1 || (s.period > 0 && uint32_t(s.period) >= s.gop))
    return Status(StatusCode::kInvalidArgument, "encode: --period must be auto, 0 or 1 .. GOP size - 1 (" +
                                                    std::to_string(s.gop - 1) + "), is " + std::to_string(s.period));
  if (s.precision_bits < 4 || s.precision_bits > 24) return Status(StatusCode::kInvalidArgument, "encode: precision must be 4..24 bits");
  if (s.location_bits > 16) return Status(StatusCode::kInvalidArgument, "encode: location bits must be at most 16");
  if ((s.segment_first || s.segment_end) && s.max_error > 0)
    return Status(StatusCode::kInvalidArgument, "encode: --max-error measures the decoded stream, which a segment (--frames) is not; "
                                                "use --quality or --rate");
  return Status::Ok();
}

SequenceHeader MakeSequenceHeader(const EncoderSettings& s, FrameSource& source, uint32_t input_vertices, uint32_t levels,
                                  int level_split, double diagonal, const std::array<float, 3>& center) {
  const Animation& shape = source.shape();
  const size_t frames = source.frame_count();
  const bool vertex_mode = s.mode == EncodeMode::kVertexHierarchy;
  SequenceHeader head;
  head.mode = s.mode;
  head.temporal_filter = TemporalFilter(s.temporal_filter);
  // The semiregular modes' filter; mode 4 predicts over its own hierarchy, and its HEAD holds 0.
  head.spatial_filter = vertex_mode ? SpatialWavelet::kLinear : SpatialFilter(s.spatial_filter);
  head.spatial_high_bands = (s.mode == EncodeMode::kSpatioTemporal && s.spatial_high_bands) || vertex_mode;
  head.frame_rate_known = shape.frame_rate_known;
  head.global_frame_low_band = vertex_mode ? !s.vertex_local_frames : s.mode == EncodeMode::kSpatioTemporal && !s.local_frames;
  uint32_t tl = s.temporal_levels;
  if (tl == 0)
    while ((2u << tl) <= s.gop) ++tl;
  head.temporal_levels = uint8_t(std::min<uint32_t>(tl, 10));
  head.spatial_levels = uint8_t(levels);
  head.level_split = uint8_t(level_split >= 0 ? uint32_t(level_split)
                             : s.level_split < 0 ? levels
                                                 : std::min<uint32_t>(uint32_t(s.level_split), levels));
  head.gop_size = uint16_t(s.gop);
  head.frame_count = uint32_t(frames);
  head.input_vertex_count = input_vertices;
  head.frame_rate = shape.frame_rate;
  head.start_time = shape.start_time;
  head.step = float(diagonal * std::ldexp(1.0, -int(s.precision_bits)));
  head.center = center;
  head.reconstruction_offset = s.reconstruction_offset;
  head.period = uint16_t(ChoosePeriod(s, source));
  return head;
}

void SetWeights(const EncoderSettings& s, size_t frames, const std::vector<double>& sgain, bool spatial, SequenceHeader* head) {
  head->weights.assign(head->weight_count(), 1.f);
  std::vector<uint32_t> lengths{std::min<uint32_t>(s.gop, uint32_t(frames))};
  if (frames % s.gop && frames > s.gop) lengths.push_back(uint32_t(frames % s.gop));
  std::vector<uint8_t> set(head->weight_count(), 0);
  for (uint32_t n : lengths) {
    const TemporalBands bands = MakeGopBands(n, head->temporal_levels, head->period);
    const std::vector<double> tgain = TemporalBandGains(n, head->temporal_filter, head->temporal_levels, head->period);
    for (size_t b = 0; b < tgain.size(); ++b) {
      const bool high = b > 0;
      const bool sp = spatial && (!high || head->spatial_high_bands);
      for (uint32_t j = 0; j <= head->spatial_levels; ++j) {
        const size_t i = head->WeightIndex(high, bands.depth[b], j);
        if (set[i]) continue;
        set[i] = 1;
        head->weights[i] = float(std::sqrt(tgain[b] * (sp ? sgain[j] : 1.0)));
      }
    }
  }
}

Status CanonicalOrder(const Hierarchy& old_h, const Hierarchy& h, const std::vector<uint32_t>& base_input_vertex,
                      std::vector<uint32_t>* old_of_new) {
  const uint32_t base_count = h.base_count();
  old_of_new->assign(h.vertex_count(), 0);
  std::unordered_map<uint64_t, uint32_t> old_mid;
  for (uint32_t v = base_count; v < old_h.vertex_count(); ++v) {
    const auto e = old_h.parent_edge[v - base_count];
    old_mid[EdgeKey(e[0], e[1])] = v;
  }
  for (uint32_t v = 0; v < base_count; ++v) (*old_of_new)[v] = base_input_vertex[v];
  for (uint32_t v = base_count; v < h.vertex_count(); ++v) {
    const auto e = h.parent_edge[v - base_count];
    auto it = old_mid.find(EdgeKey((*old_of_new)[e[0]], (*old_of_new)[e[1]]));
    if (it == old_mid.end()) return Status(StatusCode::kInvalidData, "encode: reordered hierarchy has an unknown edge");
    (*old_of_new)[v] = it->second;
  }
  return Status::Ok();
}

MemoryPlan PlanMemory(const EncoderSettings& s, const Animation& shape, size_t frames, uint64_t source_bytes,
                      size_t remesh_frames, uint64_t budget) {
  MemoryPlan plan;
  const uint64_t v_in = shape.vertex_count;
  // The coded signal: the input's vertices, or about 4^levels times the remesh's base.
  const bool remeshed = remesh_frames > 0;
  const uint64_t base = s.remesh.base_vertices ? s.remesh.base_vertices : std::max<uint64_t>(v_in / 8, std::min<uint64_t>(v_in, 128));
  const uint64_t nv = remeshed ? base * (uint64_t(1) << (2 * s.remesh.levels)) : v_in;
  const uint64_t g = std::min<uint64_t>(s.gop, frames);
  // Fixed: the source's own frames, the mesh and hierarchy, the remesh sample
  // (its frames, the affine motion at 12 doubles per vertex and frame, MAPS).
  const uint64_t mesh = uint64_t(shape.triangles.size()) * 48 + v_in * 64 + nv * 160;
  const uint64_t remesh = remeshed ? uint64_t(remesh_frames) * v_in * (12 + 96 + 12) + uint64_t(remesh_frames) * nv * 12 + v_in * 2048
                                   : 0;
  const uint64_t fixed = source_bytes + mesh + remesh;
  // Per GOP in flight: the signal and the pass bytes of every plane before
  // they are pruned (measured on 100k vertices at 128 frames: 21 bytes per
  // vertex and frame in all).
  const uint64_t per_gop = g * nv * 24;
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  uint32_t want = uint32_t(s.threads > 0 ? unsigned(s.threads) : hw);
  want = uint32_t(std::min<uint64_t>(want, (frames + s.gop - 1) / s.gop));
  want = std::max<uint32_t>(want, 1);
  plan.gops_in_flight = want;
  while (plan.gops_in_flight > 1 && fixed + plan.gops_in_flight * per_gop > budget) --plan.gops_in_flight;
  plan.estimate = fixed + plan.gops_in_flight * per_gop;
  if (plan.estimate > budget) {
    std::string parts = "one GOP of " + std::to_string(g) + " frames " + FormatBytes(per_gop);
    if (source_bytes) parts = "the input's frames held in memory " + FormatBytes(source_bytes) + ", " + parts;
    if (remesh) parts += ", the remesh from " + std::to_string(remesh_frames) + " frames " + FormatBytes(remesh);
    plan.status = Status(StatusCode::kLimitExceeded,
                         "encode: needs about " + FormatBytes(plan.estimate) + " (" + parts + ", the mesh " + FormatBytes(mesh) +
                             "), more than --max-memory " + FormatBytes(budget) + ": raise --max-memory, lower --gop" +
                             (remeshed ? ", use --mode i or iv (no remesh)" : "") +
                             (source_bytes ? ", or give the frames as a point cache (.pc2/.mdd), which is read a GOP at a time" : ""));
    return plan;
  }
  // Pass bytes kept in memory between coding and writing (with --rate, about
  // 1.5 times the output): at most 1/32 of one GOP's working set, so that
  // memory does not grow with the frames; the rest waits in a temporary file.
  plan.pass_byte_allowance = std::min<uint64_t>(budget - plan.estimate, std::max<uint64_t>(per_gop / 32, 16u << 20));
  return plan;
}

double QualitySlope(double quality, uint32_t precision_bits) {
  // A uniform quantizer of step D has RMS error D / sqrt(12) and, at high rate,
  // dD/dR = 2 ln 2 D per bit: 16 ln 2 e^2 per byte for RMS error e.
  const double e = std::exp2(double(precision_bits) - quality / 8.0);  // in finest steps
  return 16.0 * std::log(2.0) * e * e;
}

void WriteSegmentChunk(uint32_t first_gop, uint32_t gop_count, uint32_t total_gops, ByteWriter* out) {
  ByteWriter w;
  w.Varint(first_gop);
  w.Varint(gop_count);
  w.Varint(total_gops);
  WriteChunk(kChunkSegment, w.bytes(), out);
}

std::vector<uint8_t> AssembleStream(const std::vector<uint8_t>& prefix, const std::vector<std::vector<uint8_t>>& chunks) {
  std::vector<uint64_t> sizes;
  for (const auto& c : chunks) sizes.push_back(c.size());
  ByteWriter toc;
  WriteToc(sizes, &toc);
  ByteWriter file;
  file.Bytes(prefix);
  WriteChunk(kChunkToc, toc.bytes(), &file);
  for (const auto& c : chunks) file.Bytes(c);
  WriteChunk(kChunkEnd, {}, &file);
  return std::move(file.bytes());
}

Result<std::vector<uint8_t>> FitMaxError(const EncoderSettings& s, FrameSource& prepared_source, size_t frames,
                                         const std::function<Selection(double)>& select_at,
                                         const std::function<Result<std::vector<uint8_t>>(const Selection&)>& assemble,
                                         const std::function<double(const Selection&)>& estimated_rms, Selection* chosen,
                                         EncodeReport* rep) {
  Result<Animation> prepared = ReadSourceFrames(prepared_source, 0, frames);
  if (!prepared.ok()) return prepared.status();
  AnimationErrorOptions eo;
  eo.frame_step = std::max<size_t>(1, frames / 24);
  eo.threads = s.threads;
  DecodeOptions dopt;
  dopt.threads = s.threads;
  dopt.huge_pages = false;  // reuse the memory the encoder freed (DecodeOptions::huge_pages)
  const Decoder decoder(dopt);
  auto measure = [&](const Selection& sel, std::vector<uint8_t>* bytes) -> Result<double> {
    Result<std::vector<uint8_t>> b = assemble(sel);
    if (!b.ok()) return b.status();
    *bytes = std::move(*b);
    Result<Animation> dec = decoder.Decode(*bytes);
    if (!dec.ok()) return dec.status();
    Result<AnimationError> err = CompareAnimations(*prepared, *dec, eo);
    if (!err.ok()) return err.status();
    return *err->rms_percent_diag;
  };
  std::vector<uint8_t> best;
  Result<double> e0 = measure(*chosen, &best);
  if (!e0.ok()) return e0.status();
  rep->measured_rms = *e0;
  if (*e0 > s.max_error)
    return Status(StatusCode::kInvalidArgument,
                  "encode: --max-error " + std::to_string(s.max_error) + " is below what mode " +
                      ModeName(s.mode) +
                      " reaches (" + std::to_string(*e0) + " % with every plane kept)" +
                      (s.mode == EncodeMode::kTemporal || s.mode == EncodeMode::kVertexHierarchy
                           ? "; raise --precision"
                           : "; try more levels, or mode i or iv"));
  // The measured error is close to a constant multiple of the coefficient-domain
  // estimate: each step scales the estimate by the ratio measured at the last
  // point and solves on it, keeping the smallest stream within the target.
  // On samba at 0.02, 0.05 and 0.1 %: 19, 11.5 and 12.6 s in mode iv (a
  // bisection of 9 decodes: 27 s and 0.726 bpvf at 0.05 %, against 0.740 here;
  // in mode iii it took 105 s).
  const double target = s.max_error;
  auto solve = [&](double ratio, double lo, double hi) {  // largest log2 lambda with ratio * estimate <= target
    for (int it = 0; it < 50; ++it) {
      const double mid = (lo + hi) / 2;
      if (ratio * estimated_rms(select_at(std::exp2(mid))) > target) hi = mid; else lo = mid;
    }
    return lo;
  };
  double feasible = -40, infeasible = 40, ratio = 1;
  double l = solve(ratio, feasible, infeasible);
  for (int it = 0; it < 6; ++it) {
    std::vector<uint8_t> bytes;
    const Selection sel = select_at(std::exp2(l));
    Result<double> e = measure(sel, &bytes);
    if (!e.ok()) return e.status();
    if (*e <= target) {
      if (l > feasible) {
        feasible = l;
        best = std::move(bytes);
        rep->measured_rms = *e;
        *chosen = sel;
      }
      // Within 3 % below the target: the measurement itself moves by about 5 %
      // between neighbouring slopes (sampled surface distance).
      if (*e >= 0.97 * target) break;
    } else {
      infeasible = std::min(infeasible, l);
    }
    const double est = estimated_rms(sel);
    if (est > 0 && *e > 0) ratio = *e / est;
    double next = solve(ratio * 1.005, feasible, infeasible);
    if (next <= feasible + 1e-3 || next >= infeasible - 1e-3) next = (feasible + infeasible) / 2;
    if (std::fabs(next - l) < 1e-3 || infeasible - feasible < 1e-3) break;
    l = next;
  }
  return best;
}

}  // namespace meshwave
