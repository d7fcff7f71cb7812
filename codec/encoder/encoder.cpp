// Encoder: prepare, remesh (modes ii, iii), put the hierarchy in Draco's base
// order, then read, transform and code the GOPs a few at a time (every block
// on all its planes), choose each block's truncation point for the target
// (rate, quality or error) and write the container.
#include "meshwave/encoder.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <memory>
#include <mutex>

#include "../common/byte_io.h"
#include "../common/edge_map.h"
#include "../common/format.h"
#include "../common/hierarchy.h"
#include "../common/parallel.h"
#include "../common/wavelet.h"
#include "allocation.h"
#include "attribute_chunk.h"
#include "draco_connectivity_encoder.h"
#include "forward_transform.h"
#include "location_coder.h"
#include "part_chunk.h"
#include "header_check.h"
#include "polygon_chunk.h"
#include "unweld_corners.h"
#include "gop_coding.h"
#include "gop_signal.h"
#include "memory_budget.h"
#include "orig_chunk.h"
#include "spill_file.h"
#include "stream_setup.h"
#include "vertex_mode.h"
#include "meshwave/frame_source.h"
#include "meshwave/prepare.h"

namespace meshwave {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// A rate for messages: "8", "95.99" (std::to_string gives "8.000000").
std::string RateText(double bpvf) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.4g", bpvf);
  return text;
}

}  // namespace

Result<std::vector<std::vector<uint8_t>>> Encoder::EncodeImpl(FrameSource& input, const std::vector<double>& targets,
                                                              std::vector<EncodeReport>* reports, std::ostream* sink) const {
  const auto start = std::chrono::steady_clock::now();
  EncodeReport rep;
  std::vector<std::vector<uint8_t>> outs;
  if (reports) reports->clear();
  const EncoderSettings& s = settings_;
  MESHWAVE_RETURN_IF_ERROR(CheckSettings(s, targets));
  PrepareOptions prepare_options;
  prepare_options.validate.min_frames = 1;
  PrepareReport prepare_report;
  Result<std::unique_ptr<FrameSource>> prepared_or = PrepareSource(input, prepare_options, &prepare_report);
  if (!prepared_or.ok()) return prepared_or.status();
  rep.warnings = prepare_report.validation.warnings;
  FrameSource& prepared = **prepared_or;
  const Animation& shape = prepared.shape();
  const size_t frames = prepared.frame_count();
  if (frames > UINT32_MAX || shape.vertex_count == 0) return Status(StatusCode::kInvalidArgument, "encode: empty animation");
  const uint32_t gop_count = uint32_t((frames + s.gop - 1) / s.gop);
  const uint32_t segment_end = s.segment_end ? s.segment_end : uint32_t(frames);
  if (s.segment_first % s.gop || (segment_end % s.gop && segment_end != frames) || segment_end > frames ||
      s.segment_first >= segment_end)
    return Status(StatusCode::kInvalidArgument, "encode: --frames " + std::to_string(s.segment_first) + ":" +
                                                    std::to_string(segment_end) + " must lie on GOP boundaries (multiples of " +
                                                    std::to_string(s.gop) + ", or the end, " + std::to_string(frames) + ")");
  const bool segment = s.segment_first > 0 || segment_end < frames;
  const uint32_t first_gop = s.segment_first / s.gop, end_gop = uint32_t((segment_end + s.gop - 1) / s.gop);

  Result<Animation> frame0 = ReadSourceFrames(prepared, 0, 1);
  if (!frame0.ok()) return frame0.status();
  const BoundingBox box = FrameBoundingBox(*frame0, 0);
  const double diagonal = box.diagonal() > 0 ? box.diagonal() : 1.0;
  const std::array<float, 3> center = {float((box.min[0] + box.max[0]) / 2), float((box.min[1] + box.max[1]) / 2),
                                       float((box.min[2] + box.max[2]) / 2)};

  // Memory: what the source holds, the GOPs in flight, the remesh sample.
  const bool vertex_mode = s.mode == EncodeMode::kVertexHierarchy;
  const bool remeshed = s.mode != EncodeMode::kTemporal && !vertex_mode;
  const uint64_t budget = s.max_memory ? s.max_memory : DefaultMemoryBudget();
  rep.memory_budget_bytes = budget;
  const size_t sample_frames = std::min<size_t>(frames, kRemeshSampleFrames);
  const MemoryPlan plan = PlanMemory(s, shape, frames, input.resident_bytes(), remeshed ? sample_frames : 0, budget);
  if (!plan.status.ok()) return plan.status;
  rep.gops_in_flight = plan.gops_in_flight;

  // The signal to code and its hierarchy, in the encoder's order. The remesh
  // is built from at most kRemeshSampleFrames frames spread over the sequence.
  SemiregularMesh old_mesh;
  std::vector<float> remeshed_frames;  // the remesher's frames, when they are every frame (affine tracking)
  Animation sample;                    // modes (ii), (iii): the frames the remesh and ORIG's corrections come from
  std::vector<size_t> sample_index;
  uint32_t levels = 0;
  auto t0 = std::chrono::steady_clock::now();
  if (remeshed) {
    if (s.remesh.tracking == Tracking::kAffine && frames > kRemeshSampleFrames)
      return Status(StatusCode::kInvalidArgument, "encode: affine tracking needs every frame in the remesh; this input has " +
                                                      std::to_string(frames) + " frames (at most " +
                                                      std::to_string(kRemeshSampleFrames) + "): use surface tracking");
    Result<Animation> sampled = SampleSourceFrames(prepared, sample_frames, &sample_index);
    if (!sampled.ok()) return sampled.status();
    sample = std::move(*sampled);
    RemeshOptions ro = s.remesh;
    ro.threads = s.threads;
    Result<Remeshed> r = RemeshAnimation(sample, ro, &rep.remesh);
    if (!r.ok()) return r.status();
    old_mesh = std::move(r->mesh);
    if (s.remesh.tracking == Tracking::kAffine) remeshed_frames = std::move(r->animation.positions);
    levels = old_mesh.levels;
    rep.remesh_sample_frames = uint32_t(sample_frames);
  } else {
    old_mesh.levels = 0;
    old_mesh.level_vertices = {shape.vertex_count};
    old_mesh.level_triangles = {shape.triangles};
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
  std::vector<uint32_t> old_of_new, new_of_old;
  if (vertex_mode) old_of_new = std::move(vm.old_of_new);
  else MESHWAVE_RETURN_IF_ERROR(CanonicalOrder(old_h, h, base->input_vertex, &old_of_new));
  new_of_old.assign(h.vertex_count(), 0);
  for (uint32_t v = 0; v < h.vertex_count(); ++v) new_of_old[old_of_new[v]] = v;
  const uint32_t nv = h.vertex_count();
  GopSignal signal(&prepared, remeshed ? &old_mesh : nullptr, shape.triangles, old_of_new, center, std::move(remeshed_frames));

  const SequenceHeader head = MakeSequenceHeader(s, prepared, input.shape().vertex_count, levels,
                                                 vertex_mode ? int(vm.level_split) : -1, diagonal, center);
  // Weights: square roots of the synthesis gains, so that equal steps in every
  // block mean equal output error.
  const bool spatial = s.mode == EncodeMode::kSpatioTemporal || vertex_mode;
  const SpatialTransform low_transform = vertex_mode ? SpatialTransform{&h, vm.vh.stencils, !head.global_frame_low_band}
                                                     : MakeSpatialTransform(h, head.spatial_filter, !head.global_frame_low_band);
  const std::vector<double> sgain = vertex_mode ? SpatialLevelGains(low_transform)
                                    : spatial   ? SpatialLevelGains(h, head.spatial_filter)
                                                : std::vector<double>(levels + 1, 1.0);
  SequenceHeader weighted = head;
  SetWeights(s, frames, sgain, spatial, &weighted);

  // Chunks before the GOPs.
  ByteWriter base_payload;
  base_payload.U32(base_count);
  base_payload.U32(uint32_t(old_mesh.level_triangles[0].size()));
  base_payload.U8(uint8_t(base_with_index ? (base->order_stream ? 3 : 1) : 0));
  if (base->order_stream) base_payload.U32(uint32_t(base->bytes.size()));
  base_payload.Bytes(base->bytes);
  base_payload.Bytes(base->order);
  // ORIG: the map onto the surface (modes 2, 3) and the input's own vertex
  // list when preparation welded or split vertices.
  std::vector<uint8_t> orig_payload;
  const bool orig_map = remeshed && s.original_connectivity;
  // Preparation keeps a provenance map even when it changed nothing.
  bool changed = shape.has_provenance_map() && (shape.input_to_vertex.size() != shape.vertex_count ||
                                                shape.input_triangles != shape.triangles);
  for (size_t v = 0; v < shape.input_to_vertex.size() && !changed; ++v) changed = shape.input_to_vertex[v] != v;
  const bool orig_unweld = s.original_connectivity && (changed || s.keep_triangle_order);
  // The map's Draco mesh of the input (ORIG's map and its unweld table); the table by corners unless the order is kept.
  Result<EncodedConnectivity> map_mesh = orig_map ? EncodeConnectivity(shape.vertex_count, shape.triangles, false) : EncodedConnectivity{};
  if (!map_mesh.ok()) return map_mesh.status();
  const UnweldTable unweld = orig_unweld ? EncodeUnweldTable(shape, s.keep_triangle_order, orig_map ? &*map_mesh : nullptr,
                                                             h.level_triangles[h.levels], vm.vh.vertex_of, base->input_vertex)
                                         : UnweldTable{};
  if (orig_map || orig_unweld) {
    ByteWriter w;
    w.U8(uint8_t((orig_map ? 1 : 0) | (orig_unweld ? 2 : 0) | (unweld.by_corners ? 4 : 0)));
    if (orig_map) {
      std::vector<float> centred(sample.positions), resampled;
      for (size_t i = 0; i < centred.size(); ++i) centred[i] -= center[i % 3];
      std::vector<float> row;
      for (size_t f : sample_index) {
        MESHWAVE_RETURN_IF_ERROR(signal.Read(f, 1, &row));
        resampled.insert(resampled.end(), row.begin(), row.end());
      }
      MESHWAVE_RETURN_IF_ERROR(BuildOrigChunk(sample, *map_mesh, old_mesh, old_h, new_of_old, h, s.location_bits, centred, resampled,
                                              s.map_corrections ? float(head.step * 4) : 0.f, &prepared, center, &w));
    }
    if (orig_unweld) {
      w.U32(unweld.input_vertices);
      w.U32(unweld.input_triangles);
      w.U32(uint32_t(unweld.bytes.size()));
      w.Bytes(unweld.bytes);
    }
    orig_payload = std::move(w.bytes());
  }
  ByteWriter head_payload;
  WriteSequenceHeader(weighted, &head_payload);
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
  if (s.original_connectivity) {
    if (s.attributes)
      MESHWAVE_RETURN_IF_ERROR(AppendAttributeChunk(input.shape(), AttributeChunkOptions{s.attribute_bits, s.texture}, &prefix,
                                                    &rep.bytes_attributes, &rep.bytes_texture));
    uint64_t part_bytes = 0;
    MESHWAVE_RETURN_IF_ERROR(AppendPartChunk(input.shape(), &prefix, &part_bytes));
    rep.bytes_attributes += part_bytes;
  }
  std::vector<Triangle> output_triangles;
  MESHWAVE_RETURN_IF_ERROR(CheckHeaderChunks(prefix.bytes(), input.shape(), s.original_connectivity, nv, &output_triangles));
  if (s.original_connectivity) {
    uint64_t polygon_bytes = 0;
    MESHWAVE_RETURN_IF_ERROR(AppendPolygonChunk(input.shape(), output_triangles, &prefix, &polygon_bytes, &rep.warnings));
    rep.bytes_original += polygon_bytes;
  }
  if (segment) WriteSegmentChunk(first_gop, end_gop - first_gop, gop_count, &prefix);

  // Transform and code the GOPs, a bounded number at a time. A GOP's pass
  // bytes are kept while they fit the budget; the others keep only what the
  // allocation needs and are coded again when written (same bytes).
  t0 = std::chrono::steady_clock::now();
  GopCoder coder;
  coder.h = &h;
  coder.head = &weighted;
  coder.vertex_levels = VertexLevels(h);
  coder.low_transform = &low_transform;
  // Mode (iii)'s high bands only (mode iv's hierarchy has no parent edges to build stencils from).
  const bool high_spatial = s.mode == EncodeMode::kSpatioTemporal && head.spatial_high_bands;
  const SpatialTransform high_transform = high_spatial ? MakeSpatialTransform(h, head.spatial_filter, false) : SpatialTransform{};
  coder.high_transform = high_spatial ? &high_transform : nullptr;
  coder.spatial_first = vertex_mode;
  coder.spatial_low = spatial && !vertex_mode;
  // --quality: the slope on the input's vertices (each coded vertex stands for
  // input_vertices / nv of them).
  const double quality_lambda = s.quality >= 0 ? QualitySlope(s.quality, s.precision_bits) * double(nv) / double(shape.vertex_count)
                                               : -1;
  const uint32_t local_gops = end_gop - first_gop;
  std::vector<GopCode> gops(local_gops);
  uint64_t held = 0;  // pass bytes kept in memory by finished GOPs
  SpillFile spill(s.spill);
  std::vector<uint8_t> finished(local_gops, 0);
  double pruned_floor = 0;  // the slope floor the finished GOPs were pruned at
  std::mutex held_lock;
  // --rate: one floor for the largest target (EncodeRates gives several).
  double largest = 0;
  for (double t : targets) largest = std::max(largest, t);
  const double all_vertex_frames = double(input.shape().vertex_count) * double(segment_end - s.segment_first);
  std::unique_ptr<SlopeFloor> floor =
      largest > 0 && s.max_error <= 0 ? std::make_unique<SlopeFloor>(uint64_t(largest * all_vertex_frames / 8.0)) : nullptr;
  std::atomic<uint32_t> done{0};
  std::atomic<bool> cancelled{false};
  std::mutex error_lock;
  Status error = Status::Ok();
  auto code_gop = [&](uint32_t gi, GopCode* out) -> Status {
    const uint32_t first = (first_gop + gi) * s.gop;
    const uint32_t count = uint32_t(std::min<size_t>(s.gop, frames - first));
    std::vector<float> rows;
    MESHWAVE_RETURN_IF_ERROR(signal.Read(first, count, &rows));
    *out = coder.Code(first, count, std::move(rows));
    return Status::Ok();
  };
  ParallelFor(local_gops, int(plan.gops_in_flight), [&](size_t gi) {
    if (cancelled) return;
    GopCode& g = gops[gi];
    Status st = code_gop(uint32_t(gi), &g);
    if (!st.ok()) {
      std::lock_guard<std::mutex> lock(error_lock);
      if (error.ok()) error = st;
      cancelled = true;
      return;
    }
    {
      std::lock_guard<std::mutex> lock(held_lock);
      if (quality_lambda >= 0) {
        g.KeepOnly(KeepAt(g, quality_lambda));
      } else if (floor) {
        // --rate: the passes below the slope floor of the GOPs coded so far are never kept.
        floor->Add(g);
        const double f = floor->floor();
        g.KeepOnly(KeepAt(g, f));
        // The GOPs already finished were pruned at the last floor: again only if it rose.
        for (size_t k = 0; f > pruned_floor && k < gops.size(); ++k)
          if (finished[k] && gops[k].has_bytes) {
            held -= gops[k].byte_count();
            gops[k].KeepOnly(KeepAt(gops[k], f));
            held += gops[k].byte_count();
          }
        pruned_floor = f;
      }
      // Past the allowance: to the spill file, or (if it cannot be written) dropped and coded again.
      if (held + g.byte_count() > plan.pass_byte_allowance && !spill.Spill(&g)) g.DropBytes();
      held += g.byte_count();
      finished[gi] = 1;
    }
    const uint32_t d = ++done;
    if (s.progress && !s.progress(double(d) / local_gops)) cancelled = true;
  });
  if (!error.ok()) return error;
  if (cancelled) return Status(StatusCode::kCancelled, "encode: cancelled");
  rep.seconds_transform_coding = SecondsSince(t0);
  for (const GopCode& g : gops) rep.gops_coded_twice += g.has_bytes || g.spilled ? 0 : 1;
  for (const GopCode& g : gops) rep.gops_spilled += g.spilled ? 1 : 0;
  rep.bytes_spilled = spill.bytes_written();

  // Writes the stream of a selection; GOPs without their bytes are coded again.
  auto gop_chunks = [&](const Selection& sel, size_t first, size_t count, bool release) -> Result<std::vector<std::vector<uint8_t>>> {
    std::vector<std::vector<uint8_t>> chunks(count);
    std::atomic<bool> failed{false};
    ParallelFor(count, int(plan.gops_in_flight), [&](size_t k) {
      const size_t i = first + k;
      ByteWriter w;
      if (gops[i].has_bytes) {
        WriteChunk(kChunkGop, AssembleGop(gops[i], sel[i]), &w);
        if (release) gops[i].DropBytes();
      } else if (gops[i].spilled) {
        GopCode loaded;
        if (!spill.Load(gops[i], &loaded)) {
          failed = true;
          return;
        }
        WriteChunk(kChunkGop, AssembleGop(loaded, sel[i]), &w);
      } else {
        GopCode again;
        if (!code_gop(uint32_t(i), &again).ok()) {
          failed = true;
          return;
        }
        WriteChunk(kChunkGop, AssembleGop(again, sel[i]), &w);
      }
      chunks[k] = std::move(w.bytes());
    });
    if (failed) return Status(StatusCode::kIoError, "encode: the input or the spill file could not be read again while writing");
    return chunks;
  };
  auto assemble = [&](const Selection& sel) -> Result<std::vector<uint8_t>> {
    Result<std::vector<std::vector<uint8_t>>> chunks = gop_chunks(sel, 0, gops.size(), false);
    if (!chunks.ok()) return chunks.status();
    return AssembleStream(prefix.bytes(), *chunks);
  };
  // Writes the stream to `sink` a few GOPs at a time (the TOC_ from the exact
  // sizes), releasing each GOP's bytes once written.
  auto stream_out = [&](const Selection& sel) -> Result<uint64_t> {
    std::vector<uint64_t> sizes;
    for (size_t i = 0; i < gops.size(); ++i) sizes.push_back(GopChunkBytes(gops[i], sel[i]));
    ByteWriter head_bytes;
    head_bytes.Bytes(prefix.bytes());
    ByteWriter toc;
    WriteToc(sizes, &toc);
    WriteChunk(kChunkToc, toc.bytes(), &head_bytes);
    uint64_t total = head_bytes.size();
    sink->write(reinterpret_cast<const char*>(head_bytes.bytes().data()), std::streamsize(head_bytes.size()));
    for (size_t first = 0; first < gops.size(); first += plan.gops_in_flight) {
      const size_t count = std::min<size_t>(plan.gops_in_flight, gops.size() - first);
      Result<std::vector<std::vector<uint8_t>>> chunks = gop_chunks(sel, first, count, true);
      if (!chunks.ok()) return chunks.status();
      for (size_t k = 0; k < count; ++k) {
        if ((*chunks)[k].size() != sizes[first + k])
          return Status(StatusCode::kInvalidData, "encode: GOP " + std::to_string(first + k) + " came out at another size than its TOC_ entry");
        sink->write(reinterpret_cast<const char*>((*chunks)[k].data()), std::streamsize((*chunks)[k].size()));
        total += (*chunks)[k].size();
      }
    }
    ByteWriter end;
    WriteChunk(kChunkEnd, {}, &end);
    sink->write(reinterpret_cast<const char*>(end.bytes().data()), std::streamsize(end.size()));
    if (!*sink) return Status(StatusCode::kIoError, "encode: could not write the stream");
    return total + end.size();
  };

  RateAllocator allocator(gops, prefix.size());
  const double vertex_frames = double(input.shape().vertex_count) * double(segment_end - s.segment_first);
  const double step2 = double(head.step) * head.step;
  auto coding_rms = [&](double distortion) {
    return 100.0 * std::sqrt(distortion * step2 / (double(nv) * double(segment_end - s.segment_first))) / diagonal;
  };
  for (const double rate_target : targets) {
    t0 = std::chrono::steady_clock::now();
    EncodeReport rep_t = rep;
    Selection chosen = allocator.SelectAt(quality_lambda >= 0 ? quality_lambda : 0);  // everything (or --quality's slope)
    if (rate_target > 0) {
      // --rate is the geometry's: a carried texture image comes on top.
      const uint64_t target = uint64_t(rate_target * vertex_frames / 8.0) + rep.bytes_texture;
      const uint64_t minimum = allocator.ExactBytes(allocator.SelectAt(INFINITY));
      if (minimum > target && targets.size() > 1) {
        rep_t.below_minimum = true;
        chosen = allocator.SelectAt(INFINITY);
      } else if (minimum > target) {
        return Status(StatusCode::kInvalidArgument,
                      "encode: --rate " + RateText(rate_target) + " is below what the headers, base mesh, map and attributes need (" +
                          RateText(double(minimum - rep.bytes_texture) * 8 / vertex_frames) + " bpvf" +
                          (rep.bytes_texture ? ", the texture aside" : "") + ")" +
                          (rep.bytes_attributes > rep.bytes_texture
                               ? "; the vertex attributes and parts take " +
                                     std::to_string(rep.bytes_attributes - rep.bytes_texture) +
                                     " bytes of it (fewer --attribute-bits, or --no-attributes)"
                               : ""));
      } else {
        chosen = allocator.Allocate(target);
      }
    }
    std::vector<uint8_t> out;
    uint64_t size = 0;
    if (sink && s.max_error <= 0 && targets.size() == 1) {
      Result<uint64_t> written = stream_out(chosen);
      if (!written.ok()) return written.status();
      size = *written;
    } else if (s.max_error > 0) {
      Result<std::vector<uint8_t>> best =
          FitMaxError(s, prepared, frames, [&](double lambda) { return allocator.SelectAt(lambda); }, assemble,
                      [&](const Selection& sel) { return coding_rms(allocator.Distortion(sel)); }, &chosen, &rep_t);
      if (!best.ok()) return best.status();
      out = std::move(*best);
    } else {
      Result<std::vector<uint8_t>> bytes = assemble(chosen);
      if (!bytes.ok()) return bytes.status();
      out = std::move(*bytes);
    }
    if (!out.empty()) {
      size = out.size();
      if (sink) {
        sink->write(reinterpret_cast<const char*>(out.data()), std::streamsize(out.size()));
        if (!*sink) return Status(StatusCode::kIoError, "encode: could not write the stream");
      }
    }
    rep_t.seconds_allocation = SecondsSince(t0);
    rep_t.estimated_coding_rms = coding_rms(allocator.Distortion(chosen));
    rep_t.bytes = size;
    rep_t.bytes_gops = size - prefix.size() - 12;
    rep_t.bpvf = double(size) * 8.0 / vertex_frames;
    rep_t.mode = int(s.mode);
    rep_t.input_vertices = input.shape().vertex_count;
    rep_t.frames = uint32_t(segment_end - s.segment_first);
    rep_t.semiregular_vertices = nv;
    rep_t.base_vertices = vertex_mode ? h.base_count() : base_count;  // mode (iv): the hierarchy's base
    rep_t.period = head.period;
    rep_t.seconds = SecondsSince(start);
    rep_t.peak_memory_bytes = PeakResidentBytes();
    outs.push_back(std::move(out));
    if (reports) reports->push_back(rep_t);
  }
  return outs;
}

Result<std::vector<uint8_t>> Encoder::Encode(FrameSource& input, EncodeReport* report) const {
  std::vector<EncodeReport> reports;
  Result<std::vector<std::vector<uint8_t>>> r = settings_.auto_mode ? EncodeAuto(input, {settings_.rate_bpvf}, &reports)
                                                                     : EncodeImpl(input, {settings_.rate_bpvf}, &reports);
  if (!r.ok()) return r.status();
  if (report) *report = reports[0];
  return std::move(r->front());
}

Status Encoder::Encode(FrameSource& input, std::ostream& out, EncodeReport* report) const {
  std::vector<EncodeReport> reports;
  Result<std::vector<std::vector<uint8_t>>> r = settings_.auto_mode ? EncodeAuto(input, {settings_.rate_bpvf}, &reports, &out)
                                                                     : EncodeImpl(input, {settings_.rate_bpvf}, &reports, &out);
  if (!r.ok()) return r.status();
  if (report) *report = reports[0];
  return Status::Ok();
}

Result<std::vector<uint8_t>> Encoder::Encode(const Animation& input, EncodeReport* report) const {
  std::unique_ptr<FrameSource> source = AnimationSource(input);
  return Encode(*source, report);
}

Result<std::vector<std::vector<uint8_t>>> Encoder::EncodeRates(const Animation& input, const std::vector<double>& rates,
                                                               std::vector<EncodeReport>* reports) const {
  if (settings_.max_error > 0 || settings_.quality >= 0)
    return Status(StatusCode::kInvalidArgument, "encode: EncodeRates takes rates, not --max-error or --quality");
  for (double r : rates)
    if (!(r > 0)) return Status(StatusCode::kInvalidArgument, "encode: every rate must be positive");
  std::unique_ptr<FrameSource> source = AnimationSource(input);
  return settings_.auto_mode ? EncodeAuto(*source, rates, reports) : EncodeImpl(*source, rates, reports);
}

Status Encoder::Encode(const Animation& input, std::ostream& out, EncodeReport* report) const {
  Result<std::vector<uint8_t>> bytes = Encode(input, report);
  if (!bytes.ok()) return bytes.status();
  out.write(reinterpret_cast<const char*>(bytes->data()), std::streamsize(bytes->size()));
  if (!out) return Status(StatusCode::kIoError, "encode: could not write the stream");
  return Status::Ok();
}

}  // namespace meshwave
