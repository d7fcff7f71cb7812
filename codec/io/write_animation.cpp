// Writers: OBJ/PLY/OFF frames and sequences, PC2 and MDD with the mesh beside.
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "file_bytes.h"

namespace meshwave {
namespace {

// Shortest text that reads back as the same float32 (round trips exactly).
void AppendFloat(float v, std::string* out) {
  char buf[32];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof(buf), v);
  out->append(buf, ptr);
}

void AppendUint(uint64_t v, std::string* out) {
  char buf[24];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof(buf), v);
  out->append(buf, ptr);
}

std::string ObjText(const Animation& a, size_t frame) {
  std::string out = "# meshwave\n";
  out.reserve(a.vertex_count * 36 + a.triangles.size() * 24);
  const float* p = a.frame(frame);
  for (uint32_t v = 0; v < a.vertex_count; ++v) {
    out += 'v';
    for (int k = 0; k < 3; ++k) {
      out += ' ';
      AppendFloat(p[3 * v + k], &out);
    }
    out += '\n';
  }
  for (const Triangle& t : a.triangles) {
    out += 'f';
    for (uint32_t i : t) {
      out += ' ';
      AppendUint(uint64_t(i) + 1, &out);
    }
    out += '\n';
  }
  return out;
}

std::string OffText(const Animation& a, size_t frame) {
  std::string out = "OFF\n";
  AppendUint(a.vertex_count, &out);
  out += ' ';
  AppendUint(a.triangles.size(), &out);
  out += " 0\n";
  const float* p = a.frame(frame);
  for (uint32_t v = 0; v < a.vertex_count; ++v) {
    for (int k = 0; k < 3; ++k) {
      if (k) out += ' ';
      AppendFloat(p[3 * v + k], &out);
    }
    out += '\n';
  }
  for (const Triangle& t : a.triangles) {
    out += '3';
    for (uint32_t i : t) {
      out += ' ';
      AppendUint(i, &out);
    }
    out += '\n';
  }
  return out;
}

// Binary little-endian PLY: float32 positions are stored bit for bit.
std::string PlyBytes(const Animation& a, size_t frame) {
  std::string out = "ply\nformat binary_little_endian 1.0\ncomment meshwave\nelement vertex " +
                    std::to_string(a.vertex_count) + "\nproperty float x\nproperty float y\nproperty float z\n" +
                    "element face " + std::to_string(a.triangles.size()) +
                    "\nproperty list uchar uint vertex_indices\nend_header\n";
  auto put = [&out](const void* p, size_t n) { out.append(static_cast<const char*>(p), n); };
  uint16_t probe = 1;
  const bool little_host = *reinterpret_cast<const unsigned char*>(&probe) == 1;
  auto put32 = [&](uint32_t bits) {
    if (!little_host) bits = __builtin_bswap32(bits);
    put(&bits, 4);
  };
  const float* p = a.frame(frame);
  for (size_t i = 0; i < size_t(a.vertex_count) * 3; ++i) {
    uint32_t bits;
    std::memcpy(&bits, &p[i], 4);
    put32(bits);
  }
  for (const Triangle& t : a.triangles) {
    out += char(3);
    for (uint32_t i : t) put32(i);
  }
  return out;
}

const char* SequenceExtension(SequenceFormat f) {
  switch (f) {
    case SequenceFormat::kObj: return ".obj";
    case SequenceFormat::kPly: return ".ply";
    case SequenceFormat::kOff: return ".off";
  }
  return ".obj";
}

}  // namespace

Status WriteMeshFrame(const Animation& animation, size_t frame, const std::string& path) {
  if (frame >= animation.frame_count())
    return Status(StatusCode::kInvalidArgument, path + ": frame " + std::to_string(frame) + " does not exist (" +
                                                    std::to_string(animation.frame_count()) + " frames)");
  const std::string ext = io::Extension(path);
  if (ext == ".obj") return io::WriteFileBytes(path, ObjText(animation, frame));
  if (ext == ".off") return io::WriteFileBytes(path, OffText(animation, frame));
  if (ext == ".ply") return io::WriteFileBytes(path, PlyBytes(animation, frame));
  return Status(StatusCode::kUnsupported, path + ": unknown mesh extension '" + ext + "' (use .obj, .ply or .off)");
}

Status WriteAnimation(const Animation& animation, const std::string& path, const WriteOptions& options) {
  if (animation.frame_count() == 0) return Status(StatusCode::kInvalidArgument, path + ": the animation has no frames");
  const std::string ext = io::Extension(path);
  if (ext == ".pc2" || ext == ".mdd") {
    MESHWAVE_RETURN_IF_ERROR(ext == ".pc2" ? WritePointCache2(animation, path) : WriteMdd(animation, path));
    std::filesystem::path mesh(path);
    mesh.replace_extension(".obj");
    return WriteMeshFrame(animation, 0, mesh.string());
  }
  if (ext == ".glb" || ext == ".gltf") return io::WriteGltf(animation, path);
  if (ext == ".obj" || ext == ".ply" || ext == ".off") {
    if (animation.frame_count() != 1)
      return Status(StatusCode::kInvalidArgument, path + ": a single mesh file holds one frame, the animation has " +
                                                      std::to_string(animation.frame_count()) +
                                                      "; give a directory, a .pc2/.mdd point cache or a .glb/.gltf file");
    return WriteMeshFrame(animation, 0, path);
  }
  std::error_code ec;
  const bool is_dir = std::filesystem::is_directory(path, ec);
  if (!is_dir && !(path.empty() || path.back() == '/') && !ext.empty())
    return Status(StatusCode::kUnsupported, path + ": unknown output kind '" + ext + "'");
  std::filesystem::create_directories(path, ec);
  if (ec) return Status(StatusCode::kIoError, path + ": cannot create directory: " + ec.message());
  const size_t frames = animation.frame_count();
  for (size_t f = 0; f < frames; ++f) {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%05zu%s", f, SequenceExtension(options.sequence_format));
    MESHWAVE_RETURN_IF_ERROR(WriteMeshFrame(animation, f, (std::filesystem::path(path) / name).string()));
    if (options.progress && !options.progress(double(f + 1) / double(frames)))
      return Status(StatusCode::kCancelled, "writing cancelled");
  }
  return Status::Ok();
}

}  // namespace meshwave
