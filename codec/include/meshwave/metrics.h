// Distortion metrics between a reference animation and a test animation.
//
//  - Surface distance (MESH/Metro style): both surfaces are sampled (all
//    vertices plus deterministic area-uniform points), each sample's exact
//    closest point on the other surface is found through a bounding-volume
//    hierarchy; RMS and max per direction, the symmetric value is the larger of
//    the two directions. Works for any two connectivities.
//  - KG error (Karni-Gotsman): 100 * ||A - A'||_F / ||A - E(A)||_F with E(A) the
//    per-frame vertex centroid; needs the same vertex list.
//  - STED (Vasa-Skala 2011): see StedOptions; needs the same connectivity.
// Distances are given in percent of the bounding-box diagonal of the
// reference's frame 0.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "meshwave/animation.h"
#include "meshwave/progress.h"
#include "meshwave/status.h"

namespace meshwave {

struct SurfaceSamplingOptions {
  double samples_per_triangle = 4.0;  // area-uniform samples, on average, besides the vertices
  bool include_vertices = true;
};

struct OneSidedDistance {
  double rms = 0;   // absolute units
  double max = 0;
  double mean = 0;
  size_t samples = 0;
};

struct SurfaceDistance {
  OneSidedDistance ref_to_test;
  OneSidedDistance test_to_ref;
  double rms() const;  // max of the two directions
  double max() const;
};

// Distance between frame `ref_frame` of `ref` and frame `test_frame` of `test`.
SurfaceDistance FrameSurfaceDistance(const Animation& ref, size_t ref_frame, const Animation& test,
                                     size_t test_frame, const SurfaceSamplingOptions& options = {});

struct StedOptions {
  // Spatial part: neighbourhood of each vertex = its edges up to this
  // topological distance (1 = the 1-ring's edges).
  int neighbourhood_rings = 1;
  // Temporal edges have length sqrt(|dp|^2 + (speed_scale * dt)^2); speed_scale
  // in bounding-box diagonals per second, dt = 1 / frame_rate of the reference.
  double speed_scale = 1.0;
  double temporal_weight = 1.0;  // c in sqrt(STED_s^2 + c^2 STED_t^2)
};

struct AnimationErrorOptions {
  SurfaceSamplingOptions sampling;
  StedOptions sted;
  bool surface_distance = true;
  size_t frame_step = 1;  // surface distance on frames 0, step, 2 step, ... (KG and STED use every frame)
  int threads = 0;  // 0 = hardware concurrency
  ProgressCallback progress;
};

struct FrameError {
  double rms_percent_diag = 0;
  double hausdorff_percent_diag = 0;
};

struct AnimationError {
  size_t frames = 0;
  double diagonal = 0;  // of the reference's frame 0
  std::vector<FrameError> per_frame;  // frames 0, frame_step, 2 frame_step, ...
  std::optional<double> rms_percent_diag;        // RMS over frames of the per-frame RMS
  std::optional<double> hausdorff_percent_diag;  // max over frames
  std::optional<double> kg_percent;              // same vertex count only
  std::optional<double> sted;                    // same connectivity only
  std::optional<double> sted_spatial;
  std::optional<double> sted_temporal;
};

// Compares frame f of ref with frame f of test; both need the same frame count.
Result<AnimationError> CompareAnimations(const Animation& ref, const Animation& test,
                                         const AnimationErrorOptions& options = {});

// Individual metrics (same vertex count / same connectivity required; checked).
Result<double> KarniGotsmanError(const Animation& ref, const Animation& test);
struct StedResult {
  double sted = 0, spatial = 0, temporal = 0;
};
Result<StedResult> SpatioTemporalEdgeDifference(const Animation& ref, const Animation& test,
                                                const StedOptions& options = {});

}  // namespace meshwave
