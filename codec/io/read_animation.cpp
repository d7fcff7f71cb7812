// Entry point: picks the reader from the path, and reads mesh sequences.
#include <glob.h>

#include <algorithm>
#include <filesystem>

#include "file_bytes.h"

namespace meshwave::io {
namespace {

bool IsMeshExtension(const std::string& ext) { return ext == ".obj" || ext == ".ply" || ext == ".off"; }

}  // namespace

Result<std::vector<std::string>> ListSequence(const std::string& path) {
  std::vector<std::string> files;
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    for (const auto& entry : std::filesystem::directory_iterator(path, ec))
      if (entry.is_regular_file() && IsMeshExtension(Extension(entry.path().string())))
        files.push_back(entry.path().string());
    if (ec) return Status(StatusCode::kIoError, path + ": cannot list directory: " + ec.message());
    if (files.empty()) return Status(StatusCode::kInvalidData, path + ": no .obj, .ply or .off files in the directory");
  } else {
    glob_t g{};
    int rc = ::glob(path.c_str(), 0, nullptr, &g);
    for (size_t i = 0; rc == 0 && i < g.gl_pathc; ++i) files.push_back(g.gl_pathv[i]);
    globfree(&g);
    if (files.empty()) return Status(StatusCode::kIoError, path + ": no file matches");
  }
  // One extension per sequence: mixing formats is almost always a mistake.
  std::string ext = Extension(files[0]);
  for (const std::string& f : files)
    if (Extension(f) != ext)
      return Status(StatusCode::kInvalidData, path + ": mixes " + ext + " and " + Extension(f) + " files (" + f + ")");
  std::sort(files.begin(), files.end(), NaturalLess);
  return files;
}

Status CheckSequenceFrame(const std::vector<std::string>& files, size_t f, const MeshFile& mesh, const Animation& shape) {
  if (mesh.vertex_count() != shape.vertex_count)
    return Status(StatusCode::kInvalidData, files[f] + " (frame " + std::to_string(f) + "): " +
                                                std::to_string(mesh.vertex_count()) + " vertices, frame 0 (" +
                                                files[0] + ") has " + std::to_string(shape.vertex_count));
  if (mesh.triangles.size() != shape.triangles.size())
    return Status(StatusCode::kInvalidData, files[f] + " (frame " + std::to_string(f) + "): " +
                                                std::to_string(mesh.triangles.size()) + " triangles, frame 0 has " +
                                                std::to_string(shape.triangles.size()));
  for (size_t t = 0; t < shape.triangles.size(); ++t) {
    if (mesh.triangles[t] != shape.triangles[t])
      return Status(StatusCode::kInvalidData,
                    files[f] + " (frame " + std::to_string(f) + "): connectivity differs from frame 0 at triangle " +
                        std::to_string(t) + " (" + std::to_string(mesh.triangles[t][0]) + " " +
                        std::to_string(mesh.triangles[t][1]) + " " + std::to_string(mesh.triangles[t][2]) +
                        " vs " + std::to_string(shape.triangles[t][0]) + " " + std::to_string(shape.triangles[t][1]) +
                        " " + std::to_string(shape.triangles[t][2]) + ")");
  }
  MESHWAVE_RETURN_IF_ERROR(CheckSequenceParts(files, f, mesh, shape));
  MESHWAVE_RETURN_IF_ERROR(CheckSequenceAttributes(files, f, mesh, shape));
  return Status::Ok();
}

Result<Animation> ReadMeshSequence(const std::vector<std::string>& files, const ReadOptions& options) {
  Animation anim;
  if (files.size() > options.limits.max_frames)
    return Status(StatusCode::kLimitExceeded, std::to_string(files.size()) + " frames exceed the limit of " +
                                                  std::to_string(options.limits.max_frames));
  for (size_t f = 0; f < files.size(); ++f) {
    Result<MeshFile> mesh = ReadMeshFile(files[f], options.limits);
    if (!mesh.ok()) return Status(mesh.status().code(), "frame " + std::to_string(f) + ": " + mesh.status().message());
    if (f == 0) {
      anim.vertex_count = mesh->vertex_count();
      anim.triangles = std::move(mesh->triangles);
      MESHWAVE_RETURN_IF_ERROR(ApplyMeshFile(*mesh, files[0], &anim));
      if (uint64_t(anim.vertex_count) * files.size() * 3 > options.limits.max_position_values)
        return Status(StatusCode::kLimitExceeded, files[0] + ": " + std::to_string(files.size()) + " frames of " +
                                                      std::to_string(anim.vertex_count) + " vertices exceed the limit");
      anim.positions.reserve(size_t(anim.vertex_count) * 3 * files.size());
    } else {
      MESHWAVE_RETURN_IF_ERROR(CheckSequenceFrame(files, f, *mesh, anim));
    }
    anim.positions.insert(anim.positions.end(), mesh->positions.begin(), mesh->positions.end());
    if (options.progress && !options.progress(double(f + 1) / double(files.size())))
      return Status(StatusCode::kCancelled, "reading cancelled");
  }
  return anim;
}

}  // namespace meshwave::io

namespace meshwave {

Result<Animation> ReadMesh(const std::string& path, const ReadLimits& limits) {
  Result<io::MeshFile> mesh = io::ReadMeshFile(path, limits);
  if (!mesh.ok()) return mesh.status();
  Animation anim;
  anim.vertex_count = mesh->vertex_count();
  anim.triangles = std::move(mesh->triangles);
  MESHWAVE_RETURN_IF_ERROR(io::ApplyMeshFile(*mesh, path, &anim));
  anim.positions = std::move(mesh->positions);
  return anim;
}

Result<Animation> ReadAnimation(const std::string& path, const ReadOptions& options) {
  std::error_code ec;
  const std::string ext = io::Extension(path);
  const bool pattern = path.find_first_of("*?[") != std::string::npos;
  if (pattern || std::filesystem::is_directory(path, ec)) {
    Result<std::vector<std::string>> files = io::ListSequence(path);
    if (!files.ok()) return files.status();
    return io::ReadMeshSequence(*files, options);
  }
  if (!std::filesystem::exists(path, ec)) return Status(StatusCode::kIoError, path + ": no such file or directory");
  if (ext == ".pc2" || ext == ".mdd") return io::ReadPointCache(path, options);
  if (ext == ".gltf" || ext == ".glb") return io::ReadGltf(path, options);
  if (io::IsMeshExtension(ext)) return ReadMesh(path, options.limits);
  return Status(StatusCode::kUnsupported, path + ": unknown input kind '" + ext +
                                              "' (expected a directory, a glob, .obj/.ply/.off, .pc2/.mdd, .gltf/.glb)");
}

}  // namespace meshwave
