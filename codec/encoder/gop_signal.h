// The signal the GOPs code, read a GOP at a time: prepared frames from the
// source, resampled on the remesh (modes ii, iii), in the hierarchy's vertex
// order, centred. Memory: the frames asked for, nothing more.
#pragma once

#include <array>
#include <mutex>
#include <vector>

#include "meshwave/frame_source.h"
#include "meshwave/remesh.h"

namespace meshwave {

class GopSignal {
 public:
  // mesh: the remesh (null: the prepared vertices themselves). remeshed_frames:
  // the remesher's own frames, used when they cover every frame (affine tracking).
  GopSignal(FrameSource* prepared, const SemiregularMesh* mesh, std::vector<Triangle> prepared_triangles,
            std::vector<uint32_t> old_of_new, std::array<float, 3> center, std::vector<float> remeshed_frames = {});
  // Frames [first, first + count) as count rows of vertex_count x 3 floats.
  // Safe to call from several threads (reads are serialized).
  Status Read(size_t first, size_t count, std::vector<float>* rows);
  size_t frame_count() const { return prepared_->frame_count(); }
  uint32_t vertex_count() const { return uint32_t(old_of_new_.size()); }

 private:
  FrameSource* prepared_;
  const SemiregularMesh* mesh_;
  std::vector<Triangle> triangles_;
  std::vector<uint32_t> old_of_new_;
  std::array<float, 3> center_;
  std::vector<float> remeshed_;
  std::mutex read_;
};

}  // namespace meshwave
