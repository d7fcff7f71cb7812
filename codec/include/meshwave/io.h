// Animation readers and writers.
//
// Supported inputs:
//  - mesh sequences, one OBJ, PLY or OFF file per frame: a directory (all files
//    with one of those extensions, in natural order: frame2 before frame10) or a
//    glob pattern ("walk/*.ply");
//  - a mesh plus a point cache: NAME.pc2 or NAME.mdd, with the mesh NAME.obj /
//    NAME.ply / NAME.off beside it unless ReadOptions::mesh_path names another;
//  - glTF 2.0 (.gltf with embedded or external buffers, .glb): morph-target and
//    skinned animation, baked at ReadOptions::gltf_fps.
// A single mesh file reads as a one-frame animation.
//
// Readers check every count against the bytes present and against ReadLimits
// before allocating, and report the file, frame and element at fault.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "meshwave/animation.h"
#include "meshwave/progress.h"
#include "meshwave/status.h"

namespace meshwave {

struct ReadLimits {
  uint64_t max_vertices = 50'000'000;
  uint64_t max_triangles = 100'000'000;
  uint64_t max_frames = 1'000'000;
  uint64_t max_position_values = uint64_t(1) << 30;  // frames * vertices * 3 (4 GiB of float32)
};

struct ReadOptions {
  ReadLimits limits;
  std::string mesh_path;    // point caches: the mesh to use instead of the sibling file
  // glTF baking rate, frames per second; 0: the rate the clip records (meshwave's
  // own glTF output records it), else 30.
  double gltf_fps = 0;
  // glTF animation: index or name; "all" plays every clip together; "none" gives
  // one frame of the nodes' rest transforms; empty = the first clip.
  std::string gltf_clip;
  int gltf_node = -1;       // glTF: bake only this node's mesh; -1 = every mesh node of the scene
  ProgressCallback progress;
};

Result<Animation> ReadAnimation(const std::string& path, const ReadOptions& options = {});

// A single mesh (OBJ, PLY or OFF) as a one-frame animation.
Result<Animation> ReadMesh(const std::string& path, const ReadLimits& limits = {});

enum class SequenceFormat { kObj, kPly, kOff };

// Output kinds chosen from the path:
//  - "NAME.pc2" / "NAME.mdd": the cache plus NAME.obj beside it (the mesh of frame 0);
//  - "NAME.glb" / "NAME.gltf": glTF 2.0, the frames as morph targets of one mesh driven
//    by a weights animation, normals recomputed per frame (at most 2048 frames);
//  - a directory (existing, or ending in '/'): frame_00000.EXT ... in `sequence_format`.
struct WriteOptions {
  SequenceFormat sequence_format = SequenceFormat::kObj;
  ProgressCallback progress;
};

Status WriteAnimation(const Animation& animation, const std::string& path, const WriteOptions& options = {});

// A PC2 point cache written a frame at a time (memory: one frame); Finish()
// completes the header with the frame count and timing.
class Pc2Writer {
 public:
  Pc2Writer();
  ~Pc2Writer();
  Pc2Writer(const Pc2Writer&) = delete;
  Pc2Writer& operator=(const Pc2Writer&) = delete;
  Status Open(const std::string& path, uint32_t vertex_count);
  Status Append(const float* frame);  // vertex_count * 3 floats
  Status Finish(double frame_rate, double start_time);
  size_t frames() const { return frames_; }

 private:
  struct File;
  File* file_ = nullptr;
  std::string path_;
  uint32_t vertex_count_ = 0;
  size_t frames_ = 0;
};

// Lower-level entry points, also used by the tests.
Status WriteMeshFrame(const Animation& animation, size_t frame, const std::string& path);
Status WritePointCache2(const Animation& animation, const std::string& path);
Status WriteMdd(const Animation& animation, const std::string& path);

}  // namespace meshwave
