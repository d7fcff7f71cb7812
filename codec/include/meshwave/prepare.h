// Validation and preparation of an input animation for geometry processing.
//
// ValidateAnimation reports everything wrong with an animation as read. Fatal
// problems (empty input, too few frames, indices out of range, NaN/Inf) make
// PrepareAnimation fail with a message naming the frame and element; the rest
// (degenerate triangles, non-manifold elements) are listed in the report.
//
// PrepareAnimation then welds vertices that coincide in every frame and splits
// non-manifold vertices and edges, so the result is a manifold triangle mesh.
// The map back to the input is kept in Animation::input_to_vertex /
// input_triangles, and Unweld() restores the input's own vertex list exactly.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "meshwave/animation.h"
#include "meshwave/status.h"

namespace meshwave {

struct ValidationReport {
  std::vector<std::string> errors;    // fatal: the animation cannot be processed
  std::vector<std::string> warnings;  // reported, processing continues
  uint32_t degenerate_triangles = 0;  // zero area in frame 0 or repeated index
  uint32_t repeated_index_triangles = 0;
  uint32_t non_manifold_edges = 0;    // more than two triangles, or inconsistent orientation
  uint32_t non_manifold_vertices = 0; // more than one fan of triangles around the vertex
  std::vector<std::array<uint32_t, 2>> non_manifold_edge_list;  // first few, for messages
  std::vector<uint32_t> non_manifold_vertex_list;
  bool ok() const { return errors.empty(); }
};

struct ValidateOptions {
  uint32_t min_frames = 2;
  size_t max_listed = 10;  // how many offending elements each message names
};

ValidationReport ValidateAnimation(const Animation& animation, const ValidateOptions& options = {});

enum class NonManifoldPolicy { kSplit, kReject };

struct PrepareOptions {
  ValidateOptions validate;
  bool weld = true;
  NonManifoldPolicy non_manifold = NonManifoldPolicy::kSplit;
};

struct PrepareReport {
  ValidationReport validation;
  uint32_t welded_vertices = 0;     // input vertices merged into another
  uint32_t split_vertices = 0;      // copies made to remove non-manifold elements
  uint32_t dropped_triangles = 0;   // triangles with a repeated index (kept in input_triangles)
};

Result<Animation> PrepareAnimation(const Animation& input, const PrepareOptions& options = {},
                                   PrepareReport* report = nullptr);

// Positions on the input's vertex list and triangles (inverse of PrepareAnimation).
Animation Unweld(const Animation& prepared);

}  // namespace meshwave
