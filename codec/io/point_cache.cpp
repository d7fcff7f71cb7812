// PC2 (Point Cache 2, little endian) and MDD (big endian) vertex caches.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "file_bytes.h"

namespace meshwave::io {
namespace {

constexpr char kPc2Signature[12] = {'P', 'O', 'I', 'N', 'T', 'C', 'A', 'C', 'H', 'E', '2', '\0'};
constexpr size_t kPc2HeaderBytes = 32;
constexpr double kPc2AssumedFps = 30.0;  // PC2 stores frame numbers, not seconds

bool HostIsLittleEndian() {
  uint16_t one = 1;
  unsigned char b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

template <typename T>
T LoadScalar(const char* p, bool little_endian) {
  unsigned char raw[sizeof(T)];
  std::memcpy(raw, p, sizeof(T));
  if (little_endian != HostIsLittleEndian())
    for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(raw[i], raw[sizeof(T) - 1 - i]);
  T v;
  std::memcpy(&v, raw, sizeof(T));
  return v;
}

template <typename T>
void StoreScalar(T v, bool little_endian, std::string* out) {
  unsigned char raw[sizeof(T)];
  std::memcpy(raw, &v, sizeof(T));
  if (little_endian != HostIsLittleEndian())
    for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(raw[i], raw[sizeof(T) - 1 - i]);
  out->append(reinterpret_cast<const char*>(raw), sizeof(T));
}

Status CheckCacheCounts(int64_t points, int64_t frames, uint64_t data_offset, uint64_t file_size,
                        const std::string& name, const ReadLimits& limits) {
  if (points < 0 || frames < 0)
    return Status(StatusCode::kParseError, name + ": negative count in header (points " + std::to_string(points) +
                                               ", frames " + std::to_string(frames) + ")");
  if (frames == 0 || points == 0)
    return Status(StatusCode::kInvalidData, name + ": the header announces " + std::to_string(frames) + " frames of " +
                                                std::to_string(points) + " points: nothing to read");
  if (uint64_t(points) > limits.max_vertices || uint64_t(frames) > limits.max_frames ||
      uint64_t(points) * uint64_t(frames) * 3 > limits.max_position_values)
    return Status(StatusCode::kLimitExceeded, name + ": " + std::to_string(frames) + " frames of " +
                                                  std::to_string(points) + " points exceed the reader's limits");
  uint64_t need = data_offset + uint64_t(points) * uint64_t(frames) * 12;
  if (file_size != need)
    return Status(StatusCode::kParseError, name + ": header announces " + std::to_string(frames) + " frames of " +
                                               std::to_string(points) + " points (" + std::to_string(need) +
                                               " bytes), the file has " + std::to_string(file_size) + " bytes");
  return Status::Ok();
}

Result<std::string> SiblingMesh(const std::string& cache_path) {
  std::filesystem::path base(cache_path);
  for (const char* ext : {".obj", ".ply", ".off", ".OBJ", ".PLY", ".OFF"}) {
    std::filesystem::path candidate = base;
    candidate.replace_extension(ext);
    if (std::filesystem::exists(candidate)) return candidate.string();
  }
  return Status(StatusCode::kIoError, cache_path + ": no mesh beside it (looked for " +
                                          base.stem().string() + ".obj/.ply/.off); name one with --mesh");
}

}  // namespace

Result<PointCacheLayout> OpenPointCache(const std::string& path, const ReadOptions& options, Animation* shape) {
  std::string mesh_path = options.mesh_path;
  if (mesh_path.empty()) {
    Result<std::string> sibling = SiblingMesh(path);
    if (!sibling.ok()) return sibling.status();
    mesh_path = *sibling;
  }
  Result<MeshFile> mesh = ReadMeshFile(mesh_path, options.limits);
  if (!mesh.ok()) return mesh.status();
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status(StatusCode::kIoError, path + ": cannot open");
  std::error_code ec;
  const uint64_t file_size = std::filesystem::file_size(path, ec);
  if (ec) return Status(StatusCode::kIoError, path + ": cannot stat: " + ec.message());
  auto read_at = [&](uint64_t offset, size_t n, std::string* out) {
    out->assign(n, '\0');
    in.seekg(std::streamoff(offset));
    return bool(in.read(out->data(), std::streamsize(n)));
  };

  Animation& anim = *shape;
  anim = Animation();
  anim.triangles = std::move(mesh->triangles);
  PointCacheLayout layout;
  int64_t points = 0, frames = 0;
  std::string b;
  if (Extension(path) == ".pc2") {
    if (file_size < kPc2HeaderBytes || !read_at(0, kPc2HeaderBytes, &b) || std::memcmp(b.data(), kPc2Signature, 12) != 0)
      return Status(StatusCode::kParseError, path + ": not a PC2 file (missing POINTCACHE2 signature)");
    int32_t version = LoadScalar<int32_t>(b.data() + 12, true);
    if (version != 1)
      return Status(StatusCode::kUnsupported, path + ": PC2 version " + std::to_string(version) + ", expected 1");
    points = LoadScalar<int32_t>(b.data() + 16, true);
    float start_frame = LoadScalar<float>(b.data() + 20, true);
    float sample_rate = LoadScalar<float>(b.data() + 24, true);
    frames = LoadScalar<int32_t>(b.data() + 28, true);
    MESHWAVE_RETURN_IF_ERROR(CheckCacheCounts(points, frames, kPc2HeaderBytes, file_size, path, options.limits));
    if (!(sample_rate > 0) || !std::isfinite(start_frame))
      return Status(StatusCode::kInvalidData, path + ": bad sample rate " + std::to_string(sample_rate) +
                                                  " or start frame " + std::to_string(start_frame));
    anim.frame_rate = kPc2AssumedFps / sample_rate;
    anim.start_time = start_frame / kPc2AssumedFps;
    layout.data_offset = kPc2HeaderBytes;
  } else {  // .mdd
    layout.little_endian = false;
    if (file_size < 8 || !read_at(0, 8, &b)) return Status(StatusCode::kParseError, path + ": too short for an MDD header");
    frames = LoadScalar<int32_t>(b.data(), false);
    points = LoadScalar<int32_t>(b.data() + 4, false);
    if (frames < 0 || uint64_t(frames) > options.limits.max_frames || uint64_t(frames) * 4 > file_size)
      return Status(StatusCode::kParseError, path + ": bad frame count " + std::to_string(frames));
    layout.data_offset = 8 + uint64_t(frames) * 4;
    MESHWAVE_RETURN_IF_ERROR(CheckCacheCounts(points, frames, layout.data_offset, file_size, path, options.limits));
    if (frames >= 2 && read_at(8, 8, &b)) {
      float t0 = LoadScalar<float>(b.data(), false), t1 = LoadScalar<float>(b.data() + 4, false);
      if (t1 > t0 && std::isfinite(t1 - t0)) {
        anim.frame_rate = 1.0 / (double(t1) - double(t0));
        anim.frame_rate_known = true;
      }
      anim.start_time = std::isfinite(t0) ? t0 : 0.0;
    }
  }
  // An OBJ with texture coordinates has a vertex per (position, vt) pair; the
  // cache holds the positions.
  const uint64_t mesh_points = mesh->position_of.empty() ? mesh->vertex_count() : mesh->file_positions;
  if (uint64_t(points) != mesh_points)
    return Status(StatusCode::kInvalidData, path + ": cache has " + std::to_string(points) + " points but the mesh " +
                                                mesh_path + " has " + std::to_string(mesh_points) + " vertices");
  if (uint64_t(mesh->vertex_count()) * uint64_t(frames) * 3 > options.limits.max_position_values)
    return Status(StatusCode::kLimitExceeded, path + ": " + std::to_string(frames) + " frames of " +
                                                  std::to_string(mesh->vertex_count()) + " vertices (" + mesh_path +
                                                  "'s positions split by texture coordinates) exceed the reader's limits");
  anim.vertex_count = mesh->vertex_count();
  MESHWAVE_RETURN_IF_ERROR(ApplyMeshFile(*mesh, mesh_path, &anim));
  layout.points = uint32_t(points);
  layout.position_of = std::move(mesh->position_of);
  layout.frames = size_t(frames);
  return layout;
}

Status ReadPointCacheFrames(std::istream& in, const std::string& path, const PointCacheLayout& layout, uint32_t vertices,
                            size_t first, size_t count, float* out) {
  if (first + count > layout.frames || first + count < first)
    return Status(StatusCode::kInvalidArgument, path + ": frames " + std::to_string(first) + ".." +
                                                    std::to_string(first + count) + " past the cache's " +
                                                    std::to_string(layout.frames));
  const uint32_t points = layout.points;
  const bool split = !layout.position_of.empty();
  if ((split ? layout.position_of.size() : size_t(points)) != vertices)
    return Status(StatusCode::kInvalidArgument, path + ": " + std::to_string(vertices) + " vertices asked of a cache of " +
                                                    std::to_string(points) + " points");
  std::vector<float> file_frame(split ? size_t(points) * 3 : 0);
  in.clear();
  in.seekg(std::streamoff(layout.data_offset + uint64_t(first) * points * 12));
  // Frame by frame when the mesh's vertices repeat points, else in one read.
  for (size_t f = 0; f < (split ? count : 1); ++f) {
    const size_t values = (split ? 1 : count) * size_t(points) * 3;
    float* to = split ? file_frame.data() : out;
    if (!in.read(reinterpret_cast<char*>(to), std::streamsize(values * 4)))
      return Status(StatusCode::kIoError, path + ": read failed at frame " + std::to_string(first + f));
    if (layout.little_endian != HostIsLittleEndian())
      for (size_t i = 0; i < values; ++i) to[i] = LoadScalar<float>(reinterpret_cast<const char*>(to + i), layout.little_endian);
    if (!split) break;
    float* frame = out + f * size_t(vertices) * 3;
    for (uint32_t v = 0; v < vertices; ++v) std::memcpy(frame + 3 * size_t(v), &file_frame[3 * size_t(layout.position_of[v])], 12);
  }
  return Status::Ok();
}

Result<Animation> ReadPointCache(const std::string& path, const ReadOptions& options) {
  Animation anim;
  Result<PointCacheLayout> layout = OpenPointCache(path, options, &anim);
  if (!layout.ok()) return layout.status();
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status(StatusCode::kIoError, path + ": cannot open");
  anim.positions.resize(layout->frames * size_t(anim.vertex_count) * 3);
  MESHWAVE_RETURN_IF_ERROR(ReadPointCacheFrames(in, path, *layout, anim.vertex_count, 0, layout->frames, anim.positions.data()));
  return anim;
}

namespace {
std::string CacheHeaderPc2(uint32_t vertices, size_t frames, double frame_rate, double start_time) {
  std::string out(kPc2Signature, 12);
  StoreScalar<int32_t>(1, true, &out);
  StoreScalar<int32_t>(int32_t(vertices), true, &out);
  StoreScalar<float>(float(start_time * kPc2AssumedFps), true, &out);
  StoreScalar<float>(float(kPc2AssumedFps / frame_rate), true, &out);
  StoreScalar<int32_t>(int32_t(frames), true, &out);
  return out;
}

Status CheckWritable(const Animation& a, const std::string& path) {
  if (a.vertex_count == 0 || a.frame_count() == 0)
    return Status(StatusCode::kInvalidArgument, path + ": nothing to write (empty animation)");
  if (a.vertex_count > uint32_t(INT32_MAX) || a.frame_count() > size_t(INT32_MAX))
    return Status(StatusCode::kInvalidArgument, path + ": too many vertices or frames for a 32-bit cache header");
  return Status::Ok();
}
}  // namespace

}  // namespace meshwave::io

namespace meshwave {

// Both writers stream frame by frame: no second copy of the positions.
Status WritePointCache2(const Animation& animation, const std::string& path) {
  MESHWAVE_RETURN_IF_ERROR(io::CheckWritable(animation, path));
  Pc2Writer w;
  MESHWAVE_RETURN_IF_ERROR(w.Open(path, animation.vertex_count));
  for (size_t f = 0; f < animation.frame_count(); ++f) MESHWAVE_RETURN_IF_ERROR(w.Append(animation.frame(f)));
  return w.Finish(animation.frame_rate, animation.start_time);
}

Status WriteMdd(const Animation& animation, const std::string& path) {
  MESHWAVE_RETURN_IF_ERROR(io::CheckWritable(animation, path));
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  std::string b;
  io::StoreScalar<int32_t>(int32_t(animation.frame_count()), false, &b);
  io::StoreScalar<int32_t>(int32_t(animation.vertex_count), false, &b);
  for (size_t f = 0; f < animation.frame_count(); ++f)
    io::StoreScalar<float>(float(animation.start_time + double(f) / animation.frame_rate), false, &b);
  out.write(b.data(), std::streamsize(b.size()));
  for (size_t f = 0; f < animation.frame_count() && out; ++f) {
    b.clear();
    const float* p = animation.frame(f);
    for (size_t i = 0; i < size_t(animation.vertex_count) * 3; ++i) io::StoreScalar<float>(p[i], false, &b);
    out.write(b.data(), std::streamsize(b.size()));
  }
  out.close();
  if (out.fail()) return Status(StatusCode::kIoError, path + ": cannot write");
  return Status::Ok();
}

struct Pc2Writer::File {
  std::ofstream out;
};

Pc2Writer::Pc2Writer() = default;
Pc2Writer::~Pc2Writer() { delete file_; }

Status Pc2Writer::Open(const std::string& path, uint32_t vertex_count) {
  if (vertex_count == 0 || vertex_count > uint32_t(INT32_MAX))
    return Status(StatusCode::kInvalidArgument, path + ": bad vertex count for a PC2 header");
  path_ = path;
  vertex_count_ = vertex_count;
  frames_ = 0;
  delete file_;
  file_ = new File;
  file_->out.open(path, std::ios::binary | std::ios::trunc);
  const std::string h = io::CacheHeaderPc2(vertex_count, 0, 30.0, 0.0);  // frame count and timing completed by Finish
  file_->out.write(h.data(), std::streamsize(h.size()));
  if (!file_->out) return Status(StatusCode::kIoError, path + ": cannot write");
  return Status::Ok();
}

Status Pc2Writer::Append(const float* frame) {
  if (!file_) return Status(StatusCode::kInvalidArgument, "Pc2Writer: not open");
  if (io::HostIsLittleEndian()) {
    file_->out.write(reinterpret_cast<const char*>(frame), std::streamsize(size_t(vertex_count_) * 12));
  } else {
    std::string b;
    for (size_t i = 0; i < size_t(vertex_count_) * 3; ++i) io::StoreScalar<float>(frame[i], true, &b);
    file_->out.write(b.data(), std::streamsize(b.size()));
  }
  ++frames_;
  if (!file_->out) return Status(StatusCode::kIoError, path_ + ": write failed at frame " + std::to_string(frames_ - 1));
  return Status::Ok();
}

Status Pc2Writer::Finish(double frame_rate, double start_time) {
  if (!file_) return Status(StatusCode::kInvalidArgument, "Pc2Writer: not open");
  if (frames_ == 0 || frames_ > size_t(INT32_MAX)) return Status(StatusCode::kInvalidArgument, path_ + ": no frames written");
  const std::string h = io::CacheHeaderPc2(vertex_count_, frames_, frame_rate, start_time);
  file_->out.seekp(0);
  file_->out.write(h.data(), std::streamsize(h.size()));
  file_->out.close();
  if (file_->out.fail()) return Status(StatusCode::kIoError, path_ + ": cannot write");
  return Status::Ok();
}

}  // namespace meshwave
