#include "file_bytes.h"

#include <algorithm>
#include <charconv>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace meshwave::io {

Result<std::string> ReadFileBytes(const std::string& path) {
  // A directory opens as a stream whose end is at 2^63 - 1: refused by name.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return Status(StatusCode::kIoError, path + ": a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status(StatusCode::kIoError, path + ": cannot open: " + std::strerror(errno));
  in.seekg(0, std::ios::end);
  std::streamoff size = in.tellg();
  if (size < 0) return Status(StatusCode::kIoError, path + ": cannot determine size");
  in.seekg(0, std::ios::beg);
  std::string bytes;
  try {
    bytes.assign(size_t(size), '\0');
  } catch (const std::exception&) {  // bad_alloc, length_error
    return Status(StatusCode::kLimitExceeded, path + ": " + std::to_string(size) + " bytes do not fit in memory");
  }
  if (size > 0 && !in.read(bytes.data(), size)) return Status(StatusCode::kIoError, path + ": read failed");
  return bytes;
}

void AppendFloat(float v, std::string* out) {
  char buf[32];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof(buf), v);
  out->append(buf, ptr);
}

Status WriteFileBytes(const std::string& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return Status(StatusCode::kIoError, path + ": cannot create: " + std::strerror(errno));
  out.write(bytes.data(), std::streamsize(bytes.size()));
  out.close();
  if (!out) return Status(StatusCode::kIoError, path + ": write failed");
  return Status::Ok();
}

std::string Extension(const std::string& path) {
  size_t slash = path.find_last_of('/');
  size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

bool NaturalLess(const std::string& a, const std::string& b) {
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit((unsigned char)a[i]) && std::isdigit((unsigned char)b[j])) {
      size_t i0 = i, j0 = j;
      while (i < a.size() && a[i] == '0') ++i;
      while (j < b.size() && b[j] == '0') ++j;
      size_t is = i, js = j;
      while (i < a.size() && std::isdigit((unsigned char)a[i])) ++i;
      while (j < b.size() && std::isdigit((unsigned char)b[j])) ++j;
      if (i - is != j - js) return i - is < j - js;
      int c = a.compare(is, i - is, b, js, j - js);
      if (c != 0) return c < 0;
      if (i - i0 != j - j0) return i - i0 < j - j0;  // fewer leading zeros first
    } else {
      if (a[i] != b[j]) return (unsigned char)a[i] < (unsigned char)b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

Status AddPolygon(const uint32_t* corners, size_t count, uint32_t vertex_count, MeshFile* mesh,
                  const std::string& where, int index_base) {
  if (count < 3)
    return Status(StatusCode::kParseError, where + ": face with " + std::to_string(count) + " corners");
  for (size_t k = 0; k < count; ++k) {
    if (corners[k] >= vertex_count)
      return Status(StatusCode::kInvalidData, where + ": vertex index " + std::to_string(uint64_t(corners[k]) + uint64_t(index_base)) +
                                                  " out of range, the file has " +
                                                  std::to_string(vertex_count) + " vertices");
  }
  for (size_t k = 1; k + 1 < count; ++k) mesh->triangles.push_back({corners[0], corners[k], corners[k + 1]});
  if (count > 3) ++mesh->polygons_triangulated;
  mesh->face_corners.push_back(uint32_t(count));
  return Status::Ok();
}

Result<MeshFile> ReadMeshFile(const std::string& path, const ReadLimits& limits) {
  std::string ext = Extension(path);
  if (ext != ".obj" && ext != ".off" && ext != ".ply")
    return Status(StatusCode::kUnsupported, path + ": not a mesh file (expected .obj, .ply or .off)");
  Result<std::string> bytes = ReadFileBytes(path);
  if (!bytes.ok()) return bytes.status();
  if (ext == ".obj") return ParseObj(*bytes, path, limits);
  if (ext == ".off") return ParseOff(*bytes, path, limits);
  return ParsePly(*bytes, path, limits);
}

}  // namespace meshwave::io
