// RemeshAnimation: motion, average frame, MAPS base domain, semiregular
// hierarchy, and every frame resampled on it.
#include <chrono>
#include <cmath>

#include "../common/parallel.h"
#include "maps.h"
#include "meshwave/remesh.h"
#include "semiregular.h"

namespace meshwave {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

Result<Remeshed> RemeshAnimation(const Animation& prepared, const RemeshOptions& options, RemeshReport* report) {
  RemeshReport local;
  RemeshReport& rep = report ? *report : local;
  if (prepared.frame_count() == 0 || prepared.triangles.empty())
    return Status(StatusCode::kInvalidArgument, "remesh: empty animation");
  if (options.levels > 8) return Status(StatusCode::kInvalidArgument, "remesh: at most 8 subdivision levels");

  auto start = std::chrono::steady_clock::now();
  MotionOptions motion_options = options.motion;
  motion_options.threads = options.threads;
  const AffineMotion motion = EstimateAffineMotion(prepared, motion_options);
  const std::vector<float> average = options.maps_on_average_frame
                                         ? AverageCompensatedFrame(prepared, motion)
                                         : std::vector<float>(prepared.frame(0), prepared.frame(0) + size_t(prepared.vertex_count) * 3);
  rep.seconds_motion = SecondsSince(start);

  start = std::chrono::steady_clock::now();
  maps::MapsOptions maps_options;
  // Default base: an eighth of the input; with 3 levels the finest mesh has
  // about 8 times the input's vertices (measured: bench/RESULTS-remesh.md).
  // Small meshes keep at least 128 base vertices: low-poly models have no flat
  // regions to spare (dolphin-md2: RMS 0.73 % with 64, 0.08 % with 128).
  maps_options.target_vertices = options.base_vertices
                                     ? options.base_vertices
                                     : std::max(prepared.vertex_count / 8, std::min(prepared.vertex_count, 128u));
  float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (size_t i = 0; i < average.size(); ++i) lo[i % 3] = std::min(lo[i % 3], average[i]), hi[i % 3] = std::max(hi[i % 3], average[i]);
  double d2 = 0;
  for (int k = 0; k < 3; ++k) d2 += double(hi[k] - lo[k]) * double(hi[k] - lo[k]);
  if (options.max_simplification_error > 0) {
    // OpenMesh's quadrics weight each face's plane by its area, so a collapse's
    // error is sum area * distance^2: the bound, in those units, is the
    // squared distance times the mean face area, which makes it a bound on the
    // sum of squared distances (each face weighted by its area relative to the
    // mean) and the same whatever the units.
    double area = 0;
    for (const Triangle& t : prepared.triangles) {
      const float* a = average.data() + size_t(t[0]) * 3;
      const float* b = average.data() + size_t(t[1]) * 3;
      const float* c = average.data() + size_t(t[2]) * 3;
      const double u[3] = {double(b[0]) - a[0], double(b[1]) - a[1], double(b[2]) - a[2]};
      const double v[3] = {double(c[0]) - a[0], double(c[1]) - a[1], double(c[2]) - a[2]};
      area += 0.5 * std::hypot(u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]);
    }
    const double mean_area = area / double(prepared.triangles.size());
    maps_options.max_quadric_error = options.max_simplification_error * options.max_simplification_error * d2 * mean_area;
  }
  maps_options.max_normal_flip_degrees = options.max_normal_flip_degrees;
  maps_options.min_aspect_ratio = options.min_aspect_ratio;
  // OpenMesh's face normals square binary32 cross products (the fourth power
  // of the edges): past about 1e9 units they overflow and below 1e-9 they
  // vanish (pcow in mode iii at 4 bpvf: KG 2.03 % at 1e12 and 6.9 % at 1e-12
  // times its size, against 0.467 %). A diagonal outside [2^-20, 2^20] is
  // scaled into [1, 2) first, by a power of two, and the base positions scaled
  // back (exact); inside it nothing changes.
  const int scale_exponent = d2 > 0 && std::isfinite(d2) ? std::ilogb(std::sqrt(d2)) : 0;
  const bool rescale = scale_exponent < -20 || scale_exponent > 20;
  std::vector<float> scaled;
  if (rescale) {
    scaled.resize(average.size());
    for (size_t i = 0; i < average.size(); ++i) scaled[i] = std::ldexp(average[i], -scale_exponent);
    maps_options.max_quadric_error = std::ldexp(maps_options.max_quadric_error, -4 * scale_exponent);  // area x distance^2
  }
  Result<maps::BaseDomain> domain =
      maps::BuildBaseDomain(prepared.vertex_count, prepared.triangles, rescale ? scaled : average, maps_options);
  if (!domain.ok()) return domain.status();
  if (rescale)
    for (double& x : domain->positions) x = std::ldexp(x, scale_exponent);
  rep.seconds_maps = SecondsSince(start);
  rep.base_vertices = uint32_t(domain->vertices.size());
  rep.base_triangles = uint32_t(domain->faces.size());
  rep.clamped_in_maps = domain->clamped_points;
  rep.collapses = domain->collapses;

  start = std::chrono::steady_clock::now();
  Remeshed out;
  out.mesh = semiregular::Build(*domain, options.levels, prepared, average, options.smoothing_iterations,
                                options.snap_input_vertices, &rep.located_outside);
  rep.level_vertices = out.mesh.level_vertices;
  rep.snapped_vertices = out.mesh.snapped_vertices;
  rep.seconds_subdivision = SecondsSince(start);

  start = std::chrono::steady_clock::now();
  const SemiregularMesh& m = out.mesh;
  Animation& a = out.animation;
  a = EmptyLike(prepared);
  a.vertex_count = m.vertex_count();
  a.triangles = m.finest();
  const size_t frames = prepared.frame_count();
  a.positions.resize(frames * a.vertex_count * 3);
  // Affine tracking moves each vertex's average-frame position by the
  // barycentric blend of its triangle's affine motions (the paper's method);
  // surface tracking blends the triangle's positions in the frame directly.
  std::vector<double> rest(size_t(a.vertex_count) * 3, 0.0);
  for (uint32_t v = 0; v < a.vertex_count; ++v)
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c)
        rest[3 * v + size_t(c)] += m.source_bary[v][size_t(k)] * average[3 * prepared.triangles[m.source_triangle[v]][size_t(k)] + size_t(c)];
  ParallelFor(frames, options.threads, [&](size_t f) {
    float* dst = a.frame(f);
    if (options.tracking == Tracking::kSurface) return ResampleFrame(m, prepared.triangles, prepared.frame(f), dst);
    for (uint32_t v = 0; v < a.vertex_count; ++v) {
      const Triangle& t = prepared.triangles[m.source_triangle[v]];
      const std::array<float, 3>& b = m.source_bary[v];
      double p[3] = {0, 0, 0};
      for (int k = 0; k < 3; ++k) {
        const double* mat = motion.at(f, t[size_t(k)]);
        for (int r = 0; r < 3; ++r)
          p[r] += b[size_t(k)] * (mat[4 * r] * rest[3 * v] + mat[4 * r + 1] * rest[3 * v + 1] +
                                  mat[4 * r + 2] * rest[3 * v + 2] + mat[4 * r + 3]);
      }
      for (int c = 0; c < 3; ++c) dst[3 * v + c] = float(p[c]);
    }
  });
  rep.seconds_frames = SecondsSince(start);
  return out;
}

void ResampleFrame(const SemiregularMesh& m, const std::vector<Triangle>& input_triangles, const float* frame, float* out) {
  for (uint32_t v = 0; v < m.vertex_count(); ++v) {
    const Triangle& t = input_triangles[m.source_triangle[v]];
    const std::array<float, 3>& b = m.source_bary[v];
    double p[3] = {0, 0, 0};
    for (int k = 0; k < 3; ++k) {
      const float* q = frame + 3 * size_t(t[size_t(k)]);
      for (int c = 0; c < 3; ++c) p[c] += b[size_t(k)] * q[c];
    }
    for (int c = 0; c < 3; ++c) out[3 * size_t(v) + size_t(c)] = float(p[c]);
  }
}

Animation ResampleOnInput(const SemiregularMesh& mesh, const Animation& semiregular, const Animation& prepared) {
  Animation out = prepared;
  const std::vector<Triangle>& finest = mesh.finest();
  for (size_t f = 0; f < prepared.frame_count(); ++f) {
    float* dst = out.frame(f);
    for (uint32_t v = 0; v < prepared.vertex_count; ++v) {
      const uint32_t face = mesh.original_face[v];
      if (face == UINT32_MAX) continue;  // isolated input vertex: kept as it was
      double p[3] = {0, 0, 0};
      for (int k = 0; k < 3; ++k) {
        const float* q = semiregular.vertex(f, finest[face][size_t(k)]);
        for (int c = 0; c < 3; ++c) p[c] += mesh.original_bary[v][size_t(k)] * q[c];
      }
      for (int c = 0; c < 3; ++c) dst[3 * v + c] = float(p[c]);
    }
  }
  return out;
}

}  // namespace meshwave
