// Frames read on demand, so that the encoder's memory does not grow with the
// number of frames.
//
// A FrameSource knows the animation's shape (vertex count, triangles, timing,
// provenance) up front and hands out frames in ranges. OpenFrameSource reads
// point caches (PC2, MDD) by seeking, OBJ/PLY/OFF sequences file by file and
// glTF frame by frame (the model stays in memory, each frame is baked when read).
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "meshwave/animation.h"
#include "meshwave/io.h"
#include "meshwave/prepare.h"
#include "meshwave/status.h"

namespace meshwave {

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // Everything but the positions (Animation::positions is empty).
  virtual const Animation& shape() const = 0;
  virtual size_t frame_count() const = 0;
  // Frames [first, first + count) into out (count * vertex_count * 3 floats).
  // Not safe to call concurrently.
  virtual Status Read(size_t first, size_t count, float* out) = 0;
  // Bytes the source itself keeps in memory (an in-memory animation's positions).
  virtual size_t resident_bytes() const { return 0; }
};

// Serves an animation held by the caller (no copy; it must outlive the source).
std::unique_ptr<FrameSource> AnimationSource(const Animation& animation);

// Takes the animation over.
std::unique_ptr<FrameSource> OwnedAnimationSource(Animation animation);

// Frames [first, first + count) of `source` (which must outlive it), as a source.
std::unique_ptr<FrameSource> ExcerptSource(FrameSource& source, size_t first, size_t count);

// Any input ReadAnimation reads; point caches and mesh sequences stay on disk.
Result<std::unique_ptr<FrameSource>> OpenFrameSource(const std::string& path, const ReadOptions& options = {});

// Frames [first, first + count) of a source as an animation.
Result<Animation> ReadSourceFrames(FrameSource& source, size_t first, size_t count);
// `count` frames spread evenly over the source (all of them when it has no more),
// always including the first; their indices in *frames.
Result<Animation> SampleSourceFrames(FrameSource& source, size_t count, std::vector<size_t>* frames = nullptr);

// PrepareAnimation (prepare.h) on a source, in passes over its frames that
// hold one chunk of frames at a time: validation, the weld, fan splitting. The
// result serves prepared frames from `input` (which must outlive it).
Result<std::unique_ptr<FrameSource>> PrepareSource(FrameSource& input, const PrepareOptions& options = {},
                                                   PrepareReport* report = nullptr);

}  // namespace meshwave
