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

}  // namespace meshwave
