// Remeshing an animation into a semiregular animation (DESIGN.md 1.2-1.5):
// affine motion estimation and compensation, the average frame, MAPS on the
// average frame (QSlim half-edge collapses, MAPS parameterization, 1-to-4
// subdivision), then every frame resampled on the semiregular mesh.
//
// Input: a prepared animation (PrepareAnimation: welded, manifold).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "meshwave/animation.h"
#include "meshwave/progress.h"
#include "meshwave/status.h"

namespace meshwave {

// Per vertex and frame, the affine map (3x4, row-major) taking the vertex's
// neighbourhood in frame 0 to frame t, fitted by regularized least squares.
struct AffineMotion {
  uint32_t vertex_count = 0;
  size_t frame_count = 0;
  std::vector<double> matrices;  // [(t * vertex_count + v) * 12 + 4 * row + col]
  const double* at(size_t t, uint32_t v) const { return matrices.data() + (t * vertex_count + v) * 12; }
};

struct MotionOptions {
  int rings = 1;                  // neighbourhood: the vertex and its k-ring
  double regularization = 1e-3;   // pull of the linear part towards the identity, relative to the ring's spread
  int threads = 0;                // 0 = all cores
};

AffineMotion EstimateAffineMotion(const Animation& animation, const MotionOptions& options = {});

// Frame t of every vertex mapped back to frame 0's pose by the inverse of its
// affine motion, averaged over the frames: one mesh for the whole sequence.
std::vector<float> AverageCompensatedFrame(const Animation& animation, const AffineMotion& motion);

enum class Tracking { kSurface = 0, kAffine = 1 };

struct RemeshOptions {
  uint32_t levels = 3;               // 1-to-4 subdivision levels above the base mesh
  uint32_t base_vertices = 0;        // target base size; 0 = max(input vertices / 8, 128)
  // Simplification stops before the target where a collapse's quadric error
  // (the sum of squared distances to the planes of the input faces merged into
  // the vertex, each weighted by its area over the mean face area, so that it
  // does not depend on the units) would exceed (this x the bounding-box
  // diagonal)^2; 0: no bound. Measured (bench/RESULTS-remesh.md): pcow (a
  // coarse mesh) keeps 654 base vertices instead of 363, KG after resampling
  // 0.294 % -> 0.023 %; horse and samba are unchanged.
  double max_simplification_error = 0.02;
  Tracking tracking = Tracking::kSurface;
  // MAPS runs on the motion-compensated average frame (the paper's choice), or on frame 0.
  bool maps_on_average_frame = true;
  // Rounds of tangential relaxation of the semiregular vertices on the input surface.
  uint32_t smoothing_iterations = 0;
  // Move each input vertex's nearest finest-level semiregular vertex onto it
  // (when free and no face flips): resampling onto the input is then exact there.
  bool snap_input_vertices = true;
  MotionOptions motion;
  double max_normal_flip_degrees = 60;  // per collapse
  double min_aspect_ratio = 0.05;       // per new triangle (shortest height / longest edge)
  int threads = 0;
  ProgressCallback progress;
};

// The semiregular hierarchy and its maps to and from the input.
struct SemiregularMesh {
  uint32_t levels = 0;
  // Vertices are level-major: the vertices of level j are the first level_vertices[j].
  std::vector<uint32_t> level_vertices;
  std::vector<std::vector<Triangle>> level_triangles;  // faces of every level, 0 = base mesh
  // For vertices from base_count on: the two vertices of the coarser edge it splits.
  std::vector<std::array<uint32_t, 2>> parent_edge;
  // Each semiregular vertex lies in input triangle source_triangle[v] at barycentric source_bary[v].
  std::vector<uint32_t> source_triangle;
  std::vector<std::array<float, 3>> source_bary;
  // Each input vertex lies in finest face original_face[i] at barycentric original_bary[i].
  std::vector<uint32_t> original_face;
  std::vector<std::array<float, 3>> original_bary;
  uint32_t base_components = 0;
  uint32_t snapped_vertices = 0;  // input vertices that a semiregular vertex sits on exactly
  uint32_t vertex_count() const { return level_vertices.empty() ? 0 : level_vertices.back(); }
  const std::vector<Triangle>& finest() const { return level_triangles.back(); }
};

struct RemeshReport {
  uint32_t base_vertices = 0, base_triangles = 0;
  std::vector<uint32_t> level_vertices;
  // Semiregular vertices outside every candidate triangle of the parameterization:
  // snapped to the input surface point nearest their parents' midpoint.
  uint32_t located_outside = 0;
  uint32_t clamped_in_maps = 0;  // parameterization points clamped during the collapses
  uint32_t collapses = 0;
  uint32_t snapped_vertices = 0;  // input vertices a finest-level vertex was moved onto
  double seconds_motion = 0, seconds_maps = 0, seconds_subdivision = 0, seconds_frames = 0;
};

struct Remeshed {
  SemiregularMesh mesh;
  Animation animation;  // the semiregular animation (finest level), every frame
};

Result<Remeshed> RemeshAnimation(const Animation& prepared, const RemeshOptions& options = {},
                                 RemeshReport* report = nullptr);

// One frame of the input (prepared vertices) resampled on the semiregular
// vertices by surface tracking: what RemeshAnimation gives with Tracking::kSurface.
void ResampleFrame(const SemiregularMesh& mesh, const std::vector<Triangle>& input_triangles, const float* frame,
                   float* out);

// Positions of `semiregular` (vertices of mesh) resampled on the input's vertices
// through the inverse map: an animation with the input's connectivity.
Animation ResampleOnInput(const SemiregularMesh& mesh, const Animation& semiregular, const Animation& prepared);

}  // namespace meshwave
