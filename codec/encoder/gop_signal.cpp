// GopSignal (gop_signal.h).
#include "gop_signal.h"

#include <algorithm>

namespace meshwave {

GopSignal::GopSignal(FrameSource* prepared, const SemiregularMesh* mesh, std::vector<Triangle> prepared_triangles,
                     std::vector<uint32_t> old_of_new, std::array<float, 3> center, std::vector<float> remeshed_frames)
    : prepared_(prepared),
      mesh_(mesh),
      triangles_(std::move(prepared_triangles)),
      old_of_new_(std::move(old_of_new)),
      center_(center),
      remeshed_(std::move(remeshed_frames)) {}

Status GopSignal::Read(size_t first, size_t count, std::vector<float>* rows) {
  const size_t nv = old_of_new_.size(), width = nv * 3;
  const size_t old_width = mesh_ ? size_t(mesh_->vertex_count()) * 3 : width;
  const size_t in_width = size_t(prepared_->shape().vertex_count) * 3;
  rows->resize(count * width);
  // A few frames at a time: the buffers stay small beside the rows.
  constexpr size_t kFramesPerRead = 8;
  std::vector<float> old, in;
  for (size_t done = 0; done < count; done += kFramesPerRead) {
    const size_t n = std::min(kFramesPerRead, count - done), f0 = first + done;
    old.resize(n * old_width);
    if (!remeshed_.empty()) {
      std::copy(remeshed_.begin() + ptrdiff_t(f0 * old_width), remeshed_.begin() + ptrdiff_t((f0 + n) * old_width), old.begin());
    } else if (mesh_) {
      in.resize(n * in_width);
      {
        std::lock_guard<std::mutex> lock(read_);
        MESHWAVE_RETURN_IF_ERROR(prepared_->Read(f0, n, in.data()));
      }
      for (size_t f = 0; f < n; ++f) ResampleFrame(*mesh_, triangles_, in.data() + f * in_width, old.data() + f * old_width);
    } else {
      std::lock_guard<std::mutex> lock(read_);
      MESHWAVE_RETURN_IF_ERROR(prepared_->Read(f0, n, old.data()));
    }
    for (size_t f = 0; f < n; ++f)
      for (size_t v = 0; v < nv; ++v)
        for (size_t c = 0; c < 3; ++c)
          (*rows)[(done + f) * width + v * 3 + c] = old[f * old_width + size_t(old_of_new_[v]) * 3 + c] - center_[c];
  }
  return Status::Ok();
}

}  // namespace meshwave
