#include "meshwave/animation.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace meshwave {

double BoundingBox::diagonal() const {
  double s = 0;
  for (int k = 0; k < 3; ++k) s += (max[k] - min[k]) * (max[k] - min[k]);
  return std::sqrt(s);
}

BoundingBox FrameBoundingBox(const Animation& animation, size_t frame) {
  BoundingBox box;
  if (animation.vertex_count == 0 || frame >= animation.frame_count()) return box;
  for (int k = 0; k < 3; ++k) {
    box.min[k] = std::numeric_limits<double>::infinity();
    box.max[k] = -std::numeric_limits<double>::infinity();
  }
  const float* p = animation.frame(frame);
  for (uint32_t v = 0; v < animation.vertex_count; ++v) {
    for (int k = 0; k < 3; ++k) {
      box.min[k] = std::min(box.min[k], double(p[3 * v + k]));
      box.max[k] = std::max(box.max[k], double(p[3 * v + k]));
    }
  }
  return box;
}

Animation EmptyLike(const Animation& source) {
  Animation out;
  out.frame_rate = source.frame_rate;
  out.frame_rate_known = source.frame_rate_known;
  out.start_time = source.start_time;
  out.parts = source.parts;
  out.materials = source.materials;
  out.attributes = source.attributes;
  out.texture = source.texture;
  return out;
}

Animation ExtractFrames(const Animation& animation, size_t first, size_t count) {
  Animation out = EmptyLike(animation);
  out.vertex_count = animation.vertex_count;
  out.triangles = animation.triangles;
  out.polygon_corners = animation.polygon_corners;
  out.input_to_vertex = animation.input_to_vertex;
  out.input_triangles = animation.input_triangles;
  const size_t frames = animation.frame_count();
  first = std::min(first, frames);
  count = std::min(count, frames - first);
  out.start_time = animation.start_time + double(first) / animation.frame_rate;
  const size_t stride = size_t(animation.vertex_count) * 3;
  out.positions.assign(animation.positions.begin() + long(first * stride),
                       animation.positions.begin() + long((first + count) * stride));
  return out;
}

}  // namespace meshwave
