// Frame sources: an animation in memory, a point cache read by seeking, a mesh
// sequence read file by file.
#include "meshwave/frame_source.h"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "file_bytes.h"

namespace meshwave {
namespace {

Status CheckRange(const FrameSource& s, size_t first, size_t count) {
  if (first > s.frame_count() || count > s.frame_count() - first)
    return Status(StatusCode::kInvalidArgument, "frames " + std::to_string(first) + ".." + std::to_string(first + count) +
                                                    " past the animation's " + std::to_string(s.frame_count()));
  return Status::Ok();
}

class BorrowedAnimation : public FrameSource {
 public:
  explicit BorrowedAnimation(const Animation& a) : a_(a) {
    shape_ = EmptyLike(a);
    shape_.vertex_count = a.vertex_count;
    shape_.triangles = a.triangles;
    shape_.polygon_corners = a.polygon_corners;
    shape_.input_to_vertex = a.input_to_vertex;
    shape_.input_triangles = a.input_triangles;
  }
  const Animation& shape() const override { return shape_; }
  size_t frame_count() const override { return a_.frame_count(); }
  Status Read(size_t first, size_t count, float* out) override {
    MESHWAVE_RETURN_IF_ERROR(CheckRange(*this, first, count));
    if (count) std::memcpy(out, a_.frame(first), count * size_t(a_.vertex_count) * 12);
    return Status::Ok();
  }
  size_t resident_bytes() const override { return a_.positions.size() * sizeof(float); }

 private:
  const Animation& a_;
  Animation shape_;
};

class OwnedAnimation : public BorrowedAnimation {
 public:
  explicit OwnedAnimation(std::unique_ptr<Animation> a) : BorrowedAnimation(*a), owned_(std::move(a)) {}

 private:
  std::unique_ptr<Animation> owned_;
};

class PointCacheSource : public FrameSource {
 public:
  PointCacheSource(std::string path, Animation shape, io::PointCacheLayout layout)
      : path_(std::move(path)), shape_(std::move(shape)), layout_(layout), in_(path_, std::ios::binary) {}
  Status Open() const {
    return in_ ? Status::Ok() : Status(StatusCode::kIoError, path_ + ": cannot open");
  }
  const Animation& shape() const override { return shape_; }
  size_t frame_count() const override { return layout_.frames; }
  Status Read(size_t first, size_t count, float* out) override {
    return io::ReadPointCacheFrames(in_, path_, layout_, shape_.vertex_count, first, count, out);
  }

 private:
  std::string path_;
  Animation shape_;
  io::PointCacheLayout layout_;
  std::ifstream in_;
};

class SequenceSource : public FrameSource {
 public:
  SequenceSource(std::vector<std::string> files, Animation shape, ReadLimits limits)
      : files_(std::move(files)), shape_(std::move(shape)), limits_(limits) {}
  const Animation& shape() const override { return shape_; }
  size_t frame_count() const override { return files_.size(); }
  Status Read(size_t first, size_t count, float* out) override {
    MESHWAVE_RETURN_IF_ERROR(CheckRange(*this, first, count));
    for (size_t f = first; f < first + count; ++f) {
      Result<io::MeshFile> mesh = io::ReadMeshFile(files_[f], limits_);
      if (!mesh.ok()) return Status(mesh.status().code(), "frame " + std::to_string(f) + ": " + mesh.status().message());
      if (f > 0) MESHWAVE_RETURN_IF_ERROR(io::CheckSequenceFrame(files_, f, *mesh, shape_));
      std::memcpy(out + (f - first) * size_t(shape_.vertex_count) * 3, mesh->positions.data(), mesh->positions.size() * 4);
    }
    return Status::Ok();
  }

 private:
  std::vector<std::string> files_;
  Animation shape_;
  ReadLimits limits_;
};

class Excerpt : public FrameSource {
 public:
  Excerpt(FrameSource& source, size_t first, size_t count) : source_(source), first_(first), count_(count) {
    shape_ = source.shape();
    shape_.start_time += double(first) / shape_.frame_rate;
  }
  const Animation& shape() const override { return shape_; }
  size_t frame_count() const override { return count_; }
  size_t resident_bytes() const override { return source_.resident_bytes(); }
  Status Read(size_t first, size_t count, float* out) override {
    MESHWAVE_RETURN_IF_ERROR(CheckRange(*this, first, count));
    return source_.Read(first_ + first, count, out);
  }

 private:
  FrameSource& source_;
  size_t first_, count_;
  Animation shape_;
};

}  // namespace

std::unique_ptr<FrameSource> ExcerptSource(FrameSource& source, size_t first, size_t count) {
  first = std::min(first, source.frame_count());
  return std::make_unique<Excerpt>(source, first, std::min(count, source.frame_count() - first));
}

std::unique_ptr<FrameSource> AnimationSource(const Animation& animation) {
  return std::make_unique<BorrowedAnimation>(animation);
}

std::unique_ptr<FrameSource> OwnedAnimationSource(Animation animation) {
  return std::make_unique<OwnedAnimation>(std::make_unique<Animation>(std::move(animation)));
}

Result<std::unique_ptr<FrameSource>> OpenFrameSource(const std::string& path, const ReadOptions& options) {
  std::error_code ec;
  const std::string ext = io::Extension(path);
  const bool pattern = path.find_first_of("*?[") != std::string::npos;
  if ((ext == ".pc2" || ext == ".mdd") && !pattern && std::filesystem::is_regular_file(path, ec)) {
    Animation shape;
    Result<io::PointCacheLayout> layout = io::OpenPointCache(path, options, &shape);
    if (!layout.ok()) return layout.status();
    auto source = std::make_unique<PointCacheSource>(path, std::move(shape), *layout);
    MESHWAVE_RETURN_IF_ERROR(source->Open());
    return std::unique_ptr<FrameSource>(std::move(source));
  }
  if (pattern || std::filesystem::is_directory(path, ec)) {
    Result<std::vector<std::string>> files = io::ListSequence(path);
    if (!files.ok()) return files.status();
    if (files->size() > options.limits.max_frames)
      return Status(StatusCode::kLimitExceeded, std::to_string(files->size()) + " frames exceed the limit of " +
                                                    std::to_string(options.limits.max_frames));
    Result<io::MeshFile> first = io::ReadMeshFile(files->front(), options.limits);
    if (!first.ok()) return Status(first.status().code(), "frame 0: " + first.status().message());
    Animation shape;
    shape.vertex_count = first->vertex_count();
    shape.triangles = std::move(first->triangles);
    MESHWAVE_RETURN_IF_ERROR(io::ApplyMeshFile(*first, files->front(), &shape));
    if (uint64_t(shape.vertex_count) * files->size() * 3 > options.limits.max_position_values)
      return Status(StatusCode::kLimitExceeded, files->front() + ": " + std::to_string(files->size()) + " frames of " +
                                                    std::to_string(shape.vertex_count) + " vertices exceed the limit");
    return std::unique_ptr<FrameSource>(std::make_unique<SequenceSource>(std::move(*files), std::move(shape), options.limits));
  }
  if ((ext == ".gltf" || ext == ".glb") && !pattern && std::filesystem::is_regular_file(path, ec)) return io::OpenGltf(path, options);
  Result<Animation> whole = ReadAnimation(path, options);
  if (!whole.ok()) return whole.status();
  return OwnedAnimationSource(std::move(*whole));
}

Result<Animation> ReadSourceFrames(FrameSource& source, size_t first, size_t count) {
  MESHWAVE_RETURN_IF_ERROR(CheckRange(source, first, count));
  Animation out = EmptyLike(source.shape());
  out.vertex_count = source.shape().vertex_count;
  out.triangles = source.shape().triangles;
  out.polygon_corners = source.shape().polygon_corners;
  out.input_to_vertex = source.shape().input_to_vertex;
  out.input_triangles = source.shape().input_triangles;
  out.start_time = source.shape().start_time + double(first) / out.frame_rate;
  out.positions.resize(count * size_t(out.vertex_count) * 3);
  MESHWAVE_RETURN_IF_ERROR(source.Read(first, count, out.positions.data()));
  return out;
}

Result<Animation> SampleSourceFrames(FrameSource& source, size_t count, std::vector<size_t>* frames) {
  const size_t n = source.frame_count();
  if (count >= n) {
    if (frames) {
      frames->clear();
      for (size_t f = 0; f < n; ++f) frames->push_back(f);
    }
    return ReadSourceFrames(source, 0, n);
  }
  Result<Animation> out = ReadSourceFrames(source, 0, 0);
  if (!out.ok()) return out.status();
  const size_t width = size_t(out->vertex_count) * 3;
  out->positions.resize(count * width);
  if (frames) frames->clear();
  for (size_t i = 0; i < count; ++i) {
    const size_t f = count > 1 ? i * (n - 1) / (count - 1) : 0;
    MESHWAVE_RETURN_IF_ERROR(source.Read(f, 1, out->positions.data() + i * width));
    if (frames) frames->push_back(f);
  }
  return out;
}

}  // namespace meshwave
