// Sequence-level errors: surface distance per frame, KG error, STED.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>

#include "../common/edge_map.h"
#include "../common/parallel.h"
#include "meshwave/metrics.h"

namespace meshwave {
namespace {

Status CheckSameVertices(const Animation& ref, const Animation& test) {
  if (ref.vertex_count != test.vertex_count || ref.frame_count() != test.frame_count())
    return Status(StatusCode::kInvalidArgument, "needs the same vertices and frames: reference has " +
                                                    std::to_string(ref.vertex_count) + " vertices x " +
                                                    std::to_string(ref.frame_count()) + " frames, test has " +
                                                    std::to_string(test.vertex_count) + " x " +
                                                    std::to_string(test.frame_count()));
  return Status::Ok();
}

double Length(const float* a, const float* b) {
  double s = 0;
  for (int k = 0; k < 3; ++k) s += (double(a[k]) - b[k]) * (double(a[k]) - b[k]);
  return std::sqrt(s);
}

// Edges of each vertex's neighbourhood: the edges incident to the vertices
// within rings - 1 steps of it (rings = 1: the edges at the vertex).
std::vector<std::vector<uint32_t>> Neighbourhoods(const Animation& a, int rings,
                                                  std::vector<std::array<uint32_t, 2>>* edges) {
  std::vector<std::vector<uint32_t>> vertex_edges(a.vertex_count);
  std::vector<uint64_t> keys;
  for (const Triangle& t : a.triangles)
    for (int k = 0; k < 3; ++k)
      if (t[k] != t[(k + 1) % 3]) keys.push_back(EdgeKey(t[k], t[(k + 1) % 3]));
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  for (uint64_t key : keys) {
    const uint32_t u = uint32_t(key >> 32), v = uint32_t(key & 0xffffffffu);
    vertex_edges[u].push_back(uint32_t(edges->size()));
    vertex_edges[v].push_back(uint32_t(edges->size()));
    edges->push_back({u, v});
  }
  if (rings <= 1) return vertex_edges;
  std::vector<std::vector<uint32_t>> out = VertexRings(a.vertex_count, a.triangles, rings - 1);
  for (std::vector<uint32_t>& hood : out) {
    std::vector<uint32_t> ids;
    for (uint32_t u : hood) ids.insert(ids.end(), vertex_edges[u].begin(), vertex_edges[u].end());
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    hood.swap(ids);
  }
  return out;
}

}  // namespace

Result<double> KarniGotsmanError(const Animation& ref, const Animation& test) {
  MESHWAVE_RETURN_IF_ERROR(CheckSameVertices(ref, test));
  double num = 0, den = 0;
  for (size_t f = 0; f < ref.frame_count(); ++f) {
    const float* a = ref.frame(f);
    const float* b = test.frame(f);
    double centroid[3] = {0, 0, 0};
    for (uint32_t v = 0; v < ref.vertex_count; ++v)
      for (int k = 0; k < 3; ++k) centroid[k] += a[3 * v + k];
    for (double& c : centroid) c /= double(ref.vertex_count);
    for (uint32_t v = 0; v < ref.vertex_count; ++v)
      for (int k = 0; k < 3; ++k) {
        double d = double(a[3 * v + k]) - b[3 * v + k], e = a[3 * v + k] - centroid[k];
        num += d * d;
        den += e * e;
      }
  }
  if (!(den > 0)) return Status(StatusCode::kInvalidData, "KG error undefined: every frame collapses to its centroid");
  return 100.0 * std::sqrt(num / den);
}

Result<StedResult> SpatioTemporalEdgeDifference(const Animation& ref, const Animation& test, const StedOptions& options) {
  MESHWAVE_RETURN_IF_ERROR(CheckSameVertices(ref, test));
  if (ref.triangles != test.triangles)
    return Status(StatusCode::kInvalidArgument, "STED needs the same connectivity in both animations");
  std::vector<std::array<uint32_t, 2>> edges;
  const auto hoods = Neighbourhoods(ref, options.neighbourhood_rings, &edges);
  const size_t frames = ref.frame_count();
  StedResult r;

  // Spatial: edge-length-weighted standard deviation of the relative edge
  // length change over each vertex's neighbourhood, averaged over vertices and frames.
  std::vector<double> rel(edges.size()), len(edges.size());
  double spatial_sum = 0;
  size_t spatial_count = 0;
  for (size_t f = 0; f < frames; ++f) {
    for (size_t e = 0; e < edges.size(); ++e) {
      len[e] = Length(ref.vertex(f, edges[e][0]), ref.vertex(f, edges[e][1]));
      double l2 = Length(test.vertex(f, edges[e][0]), test.vertex(f, edges[e][1]));
      rel[e] = len[e] > 0 ? (l2 - len[e]) / len[e] : 0.0;
    }
    for (uint32_t v = 0; v < ref.vertex_count; ++v) {
      double w = 0, mean = 0;
      for (uint32_t e : hoods[v]) w += len[e], mean += len[e] * rel[e];
      if (!(w > 0)) continue;
      mean /= w;
      double var = 0;
      for (uint32_t e : hoods[v]) var += len[e] * (rel[e] - mean) * (rel[e] - mean);
      spatial_sum += std::sqrt(var / w);
      ++spatial_count;
    }
  }
  r.spatial = spatial_count ? spatial_sum / double(spatial_count) : 0.0;

  // Temporal: relative change of each temporal edge (vertex v from frame f to
  // f + 1, with a time component), RMS over all of them.
  const double dt = 1.0 / ref.frame_rate;
  const double time_length = options.speed_scale * FrameBoundingBox(ref, 0).diagonal() * dt;
  double temporal_sum = 0;
  size_t temporal_count = 0;
  for (size_t f = 0; f + 1 < frames; ++f)
    for (uint32_t v = 0; v < ref.vertex_count; ++v) {
      double a = Length(ref.vertex(f, v), ref.vertex(f + 1, v));
      double b = Length(test.vertex(f, v), test.vertex(f + 1, v));
      double ta = std::sqrt(a * a + time_length * time_length), tb = std::sqrt(b * b + time_length * time_length);
      if (!(ta > 0)) continue;
      double d = (tb - ta) / ta;
      temporal_sum += d * d;
      ++temporal_count;
    }
  r.temporal = temporal_count ? std::sqrt(temporal_sum / double(temporal_count)) : 0.0;
  r.sted = std::sqrt(r.spatial * r.spatial + options.temporal_weight * options.temporal_weight * r.temporal * r.temporal);
  return r;
}

Result<AnimationError> CompareAnimations(const Animation& ref, const Animation& test, const AnimationErrorOptions& options) {
  if (ref.frame_count() == 0 || ref.frame_count() != test.frame_count())
    return Status(StatusCode::kInvalidArgument, "frame counts differ: reference " + std::to_string(ref.frame_count()) +
                                                    ", test " + std::to_string(test.frame_count()));
  AnimationError out;
  out.frames = ref.frame_count();
  out.diagonal = FrameBoundingBox(ref, 0).diagonal();
  if (!(out.diagonal > 0)) return Status(StatusCode::kInvalidData, "reference frame 0 has a zero bounding-box diagonal");
  if (ref.vertex_count == test.vertex_count) {
    Result<double> kg = KarniGotsmanError(ref, test);
    if (kg.ok()) out.kg_percent = *kg;
    if (ref.triangles == test.triangles) {
      Result<StedResult> sted = SpatioTemporalEdgeDifference(ref, test, options.sted);
      if (sted.ok()) out.sted = sted->sted, out.sted_spatial = sted->spatial, out.sted_temporal = sted->temporal;
    }
  }
  if (!options.surface_distance) return out;

  const size_t step = std::max<size_t>(options.frame_step, 1);
  const size_t measured = (out.frames + step - 1) / step;
  out.per_frame.resize(measured);
  std::atomic<size_t> done{0};
  std::atomic<bool> cancelled{false};
  std::mutex progress_mutex;
  ParallelFor(measured, options.threads, [&](size_t i) {
    if (cancelled) return;
    SurfaceDistance d = FrameSurfaceDistance(ref, i * step, test, i * step, options.sampling);
    out.per_frame[i] = {100.0 * d.rms() / out.diagonal, 100.0 * d.max() / out.diagonal};
    const size_t finished = ++done;
    if (options.progress) {
      std::lock_guard<std::mutex> lock(progress_mutex);
      if (!options.progress(double(finished) / double(measured))) cancelled = true;
    }
  });
  if (cancelled) return Status(StatusCode::kCancelled, "evaluation cancelled");
  double sum2 = 0, hausdorff = 0;
  for (const FrameError& e : out.per_frame) {
    sum2 += e.rms_percent_diag * e.rms_percent_diag;
    hausdorff = std::max(hausdorff, e.hausdorff_percent_diag);
  }
  out.rms_percent_diag = std::sqrt(sum2 / double(measured));
  out.hausdorff_percent_diag = hausdorff;
  return out;
}

}  // namespace meshwave
