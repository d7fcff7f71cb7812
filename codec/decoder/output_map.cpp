#include "output_map.h"

#include <cstring>

#include "../common/location_model.h"

namespace meshwave {

OutputMap::OutputMap(const SequenceHeader& head, const Hierarchy& h, uint32_t lod, bool original, const OrigData& orig,
                     std::vector<uint32_t> out_index, bool unweld, uint32_t prepared_count)
    : head_(head), h_(h), orig_(orig), lod_(lod), original_(original), unweld_(unweld), prepared_count_(prepared_count),
      out_index_(std::move(out_index)) {
  if (!original || !orig.has_map) return;
  placed_.resize(orig.vertex_count);
  for (uint32_t k = 0; k < orig.vertex_count; ++k) {
    const OrigData::Loc& l = orig.locations[k];
    if (!l.located) continue;
    double b[3];
    placed_[k].face = Locate(l.face, l.u, l.v, orig.location_bits, lod, b);
    for (int d = 0; d < 3; ++d) placed_[k].b[d] = float(b[d]);
  }
}

void OutputMap::Write(const float* src, uint32_t frame_in_stream, float* frame_out) const {
  thread_local std::vector<float> prep;
  if (unweld_) prep.resize(size_t(prepared_count_) * 3);
  float* o = unweld_ ? prep.data() : frame_out;
  const auto& center = head_.center;
  // The center in locals: the frame's stores could alias it, and the compiler
  // would load it again for every vertex.
  const float cx = center[0], cy = center[1], cz = center[2];
  if (!original_) {
    for (size_t v = 0; v < size_t(h_.level_vertices[lod_]); ++v) {
      const float* s = src + v * 3;
      float* d = o + v * 3;
      d[0] = s[0] + cx, d[1] = s[1] + cy, d[2] = s[2] + cz;
    }
  } else if (!out_index_.empty()) {
    const uint32_t* index = out_index_.data();
    for (size_t v = 0; v < out_index_.size(); ++v) {
      const float* s = src + v * 3;
      float* d = o + size_t(index[v]) * 3;
      d[0] = s[0] + cx, d[1] = s[1] + cy, d[2] = s[2] + cz;
    }
  } else {
    const std::vector<Triangle>& faces = h_.level_triangles[lod_];
    size_t raw_i = 0;
    for (uint32_t kk = 0; kk < orig_.vertex_count; ++kk) {
      const OrigData::Loc& l = orig_.locations[kk];
      float* dv = o + size_t(orig_.input_index[kk]) * 3;
      if (!l.located) {
        const float* rv = orig_.raw.data() + (raw_i++ * head_.frame_count + frame_in_stream) * 3;
        for (int d = 0; d < 3; ++d) dv[d] = rv[d] + center[size_t(d)];
        continue;
      }
      const Placed& pl = placed_[kk];
      const Triangle& t = faces[pl.face];
      const float* p0 = src + size_t(t[0]) * 3;
      const float* p1 = src + size_t(t[1]) * 3;
      const float* p2 = src + size_t(t[2]) * 3;
      for (int d = 0; d < 3; ++d) dv[d] = pl.b[0] * p0[d] + pl.b[1] * p1[d] + pl.b[2] * p2[d] + center[size_t(d)];
    }
  }
  if (original_ && orig_.has_map && !orig_.corrections.empty()) {
    thread_local std::vector<float> fr;
    CorrectionFrames(orig_.vertex_count, orig_.triangles, orig_.correction_neighbor, o, &fr);
    for (uint32_t v = 0; v < orig_.vertex_count; ++v) {
      const float* cv = orig_.corrections.data() + size_t(v) * 3;
      const float* f = fr.data() + size_t(v) * 9;
      for (int d = 0; d < 3; ++d) o[size_t(v) * 3 + size_t(d)] += cv[0] * f[d] + cv[1] * f[3 + d] + cv[2] * f[6 + d];
    }
  }
  if (unweld_)
    for (size_t v = 0; v < orig_.input_to_vertex.size(); ++v)
      std::memcpy(frame_out + v * 3, prep.data() + size_t(orig_.input_to_vertex[v]) * 3, 12);
}

}  // namespace meshwave
