// Writers: OBJ/PLY/OFF frames and sequences, PC2 and MDD with the mesh beside.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "../common/polygons.h"
#include "file_bytes.h"
#include "mtl.h"

namespace meshwave {
namespace {

void AppendUint(uint64_t v, std::string* out) {
  char buf[24];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof(buf), v);
  out->append(buf, ptr);
}

// The animation's TEXCOORD_0 when it covers its vertices (u, v per vertex), else null.
const std::vector<float>* Texcoords(const Animation& a) {
  for (const VertexAttribute& at : a.attributes)
    if (at.name == "TEXCOORD_0" && at.components == 2 && at.values.size() == size_t(a.vertex_count) * 2) return &at.values;
  return nullptr;
}

// The animation's COLOR_0 when it covers its vertices with 3 or 4 components, else null.
const VertexAttribute* Colors(const Animation& a) {
  for (const VertexAttribute& at : a.attributes)
    if (at.name == "COLOR_0" && (at.components == 3 || at.components == 4) &&
        at.values.size() == size_t(a.vertex_count) * at.components)
      return &at;
  return nullptr;
}

// OBJ output with texture coordinates: one `v` line for the vertices whose
// positions are bit-identical in every frame and whose texture coordinates
// differ (a seam: the OBJ reader splits it again by vt, into the same
// vertices), numbered by their first vertex; vertices with the same texture
// coordinates keep a `v` each. position_of[v] gets vertex v's line (zero-based).
std::vector<uint32_t> SharedPositions(const Animation& a, const std::vector<float>& uv) {
  const VertexAttribute* color = Colors(a);
  const uint32_t n = a.vertex_count;
  const size_t frames = a.frame_count();
  auto bits = [&](size_t f, uint32_t v, int k) {
    uint32_t b;
    std::memcpy(&b, a.frame(f) + 3 * size_t(v) + k, 4);
    return b;
  };
  std::vector<uint64_t> hash(n, 1469598103934665603ull);
  for (size_t f = 0; f < frames; ++f)
    for (uint32_t v = 0; v < n; ++v)
      for (int k = 0; k < 3; ++k) hash[v] = (hash[v] ^ bits(f, v, k)) * 1099511628211ull;
  std::vector<uint32_t> order(n);
  for (uint32_t v = 0; v < n; ++v) order[v] = v;
  std::sort(order.begin(), order.end(), [&](uint32_t x, uint32_t y) { return hash[x] != hash[y] ? hash[x] < hash[y] : x < y; });
  std::vector<uint32_t> leader(n);
  std::vector<uint32_t> leaders, members;  // of the current run of equal hashes
  auto same_uv = [&](uint32_t x, uint32_t y) {
    return std::memcmp(&uv[2 * size_t(x)], &uv[2 * size_t(y)], 8) == 0;
  };
  for (size_t i = 0; i < n;) {
    size_t end = i + 1;
    while (end < n && hash[order[end]] == hash[order[i]]) ++end;
    leaders.clear(), members.clear();
    for (size_t j = i; j < end; ++j) {
      const uint32_t v = order[j];
      leader[v] = v;
      for (uint32_t l : leaders) {
        bool fits = true;
        for (size_t f = 0; f < frames && fits; ++f)
          for (int k = 0; k < 3 && fits; ++k) fits = bits(f, v, k) == bits(f, l, k);
        for (uint32_t m : members) fits = fits && !(leader[m] == l && same_uv(m, v));
        // One `v` line holds one colour.
        if (color) fits = fits && std::memcmp(&color->values[size_t(v) * color->components],
                                              &color->values[size_t(l) * color->components], 4 * color->components) == 0;
        if (fits) {
          leader[v] = l;
          break;
        }
      }
      if (leader[v] == v) leaders.push_back(v);
      members.push_back(v);
    }
    i = end;
  }
  std::vector<uint32_t> position_of(n);
  uint32_t next = 0;
  for (uint32_t v = 0; v < n; ++v) position_of[v] = leader[v] == v ? next++ : position_of[leader[v]];
  return position_of;
}

// The material library of an OBJ output: its file name (empty: none), each
// material's name in it, and each vertex's material (its part's; -1: none).
struct ObjMaterials {
  std::string library;
  std::vector<std::string> names;
  std::vector<int> part_of_vertex;  // -1: in no part
};

// The faces to write: the polygons when the animation's face list fits its
// triangles (Animation::polygon_corners), else each triangle. `max_corners`
// bounds a face (PLY's uchar counts): past it, the triangles too.
struct FaceList {
  std::vector<uint32_t> corners;  // flattened
  std::vector<uint32_t> counts;
};
FaceList Faces(const Animation& a, uint32_t max_corners = UINT32_MAX) {
  FaceList f;
  const bool polygons = !a.polygon_corners.empty() &&
                        *std::max_element(a.polygon_corners.begin(), a.polygon_corners.end()) <= max_corners &&
                        FacesFromFans(a.triangles, a.polygon_corners, &f.corners);
  if (polygons) {
    f.counts = a.polygon_corners;
    return f;
  }
  f.corners.clear();
  for (const Triangle& t : a.triangles) f.corners.insert(f.corners.end(), t.begin(), t.end());
  f.counts.assign(a.triangles.size(), 3);
  return f;
}

// Writes the library of the animation's materials as `mtl_path` (and the base
// color texture beside it, as <stem>_basecolor.png or .jpg) when a part uses one.
Result<ObjMaterials> WriteMaterialLibrary(const Animation& a, const std::filesystem::path& mtl_path) {
  ObjMaterials out;
  bool used = false;
  for (const InputPart& p : a.parts) used = used || (p.material >= 0 && size_t(p.material) < a.materials.size());
  if (!used) return out;
  std::string texture;
  bool textured = false;
  for (const Material& m : a.materials) textured = textured || m.base_color_texture;
  if (textured && !a.texture.empty()) {
    texture = mtl_path.stem().string() + "_basecolor" + (a.texture.mime_type == "image/jpeg" ? ".jpg" : ".png");
    const std::string bytes(a.texture.bytes.begin(), a.texture.bytes.end());
    MESHWAVE_RETURN_IF_ERROR(io::WriteFileBytes((mtl_path.parent_path() / texture).string(), bytes));
  }
  MESHWAVE_RETURN_IF_ERROR(io::WriteFileBytes(mtl_path.string(), io::MtlText(a.materials, texture, &out.names)));
  out.library = mtl_path.filename().string();
  out.part_of_vertex.assign(a.vertex_count, -1);
  for (size_t q = 0; q < a.parts.size(); ++q)
    for (uint64_t v = a.parts[q].first_vertex; v < uint64_t(a.parts[q].first_vertex) + a.parts[q].vertex_count && v < a.vertex_count; ++v)
      out.part_of_vertex[v] = int(q);
  return out;
}

// With texture coordinates, a vt per vertex (v turned back to OBJ's
// bottom-left origin), every corner naming its vertex's, and the positions
// `shared` gives (SharedPositions; null: a `v` per vertex). With a material
// library, a g (the part's name) and a usemtl wherever the triangles' part
// changes (a triangle's part is its first vertex's, format-spec 4.8), so that
// the reader finds the same parts.
std::string ObjText(const Animation& a, size_t frame, const std::vector<uint32_t>* shared = nullptr,
                    const ObjMaterials* materials = nullptr) {
  std::string out = "# meshwave\n";
  if (materials && materials->library.empty()) materials = nullptr;
  if (materials) out += "mtllib " + materials->library + "\n";
  const std::vector<float>* uv = Texcoords(a);
  const VertexAttribute* color = Colors(a);
  if (!uv) shared = nullptr;
  out.reserve(a.vertex_count * (uv ? 56 : 36) + a.triangles.size() * (uv ? 40 : 24));
  const float* p = a.frame(frame);
  uint32_t written = 0;  // `v` lines so far
  for (uint32_t v = 0; v < a.vertex_count; ++v) {
    if (shared && (*shared)[v] != written) continue;  // a later copy of a shared position
    ++written;
    out += 'v';
    for (int k = 0; k < 3; ++k) {
      out += ' ';
      io::AppendFloat(p[3 * v + k], &out);
    }
    for (uint32_t k = 0; color && k < 3; ++k) {  // as sRGB, what the reader makes linear again
      out += ' ';
      io::AppendFloat(io::LinearToSrgb(color->values[size_t(v) * color->components + k]), &out);
    }
    out += '\n';
  }
  if (uv)
    for (uint32_t v = 0; v < a.vertex_count; ++v) {
      out += "vt ";
      io::AppendFloat((*uv)[2 * size_t(v)], &out);
      out += ' ';
      io::AppendFloat(1.f - (*uv)[2 * size_t(v) + 1], &out);
      out += '\n';
    }
  int part = -2;
  const FaceList faces = Faces(a);
  const uint32_t* corner = faces.corners.data();
  for (const uint32_t count : faces.counts) {
    const uint32_t* face = corner;
    corner += count;
    if (materials && materials->part_of_vertex[face[0]] != part) {
      part = materials->part_of_vertex[face[0]];
      const InputPart* pt = part >= 0 ? &a.parts[size_t(part)] : nullptr;
      std::string name = pt ? pt->name : std::string();
      for (char& c : name) c = c == '\n' || c == '\r' ? ' ' : c;
      out += name.empty() ? std::string("g\n") : "g " + name + "\n";  // a bare g: the reader names it after its material
      const bool named = pt && pt->material >= 0 && size_t(pt->material) < materials->names.size();
      out += named ? "usemtl " + materials->names[size_t(pt->material)] + "\n" : std::string("usemtl\n");
    }
    out += 'f';
    for (const uint32_t* c = face; c != corner; ++c) {
      const uint32_t i = *c;
      out += ' ';
      AppendUint(uint64_t(shared ? (*shared)[i] : i) + 1, &out);
      if (uv) {
        out += '/';
        AppendUint(uint64_t(i) + 1, &out);
      }
    }
    out += '\n';
  }
  return out;
}

std::string OffText(const Animation& a, size_t frame) {
  const FaceList faces = Faces(a);
  // With COLOR_0 and TEXCOORD_0, Geomview's COFF, STOFF or STCOFF: r g b [a]
  // as sRGB floats (alpha linear), then s and 1 - v, what the reader undoes.
  const VertexAttribute* color = Colors(a);
  const std::vector<float>* uv = Texcoords(a);
  std::string out = std::string(uv ? "ST" : "") + (color ? "C" : "") + "OFF\n";
  AppendUint(a.vertex_count, &out);
  out += ' ';
  AppendUint(faces.counts.size(), &out);
  out += " 0\n";
  const float* p = a.frame(frame);
  for (uint32_t v = 0; v < a.vertex_count; ++v) {
    for (int k = 0; k < 3; ++k) {
      if (k) out += ' ';
      io::AppendFloat(p[3 * v + k], &out);
    }
    for (uint32_t k = 0; color && k < color->components; ++k) {
      const float x = color->values[size_t(v) * color->components + k];
      out += ' ';
      io::AppendFloat(k == 3 ? x : io::LinearToSrgb(x), &out);
    }
    if (uv) {
      out += ' ';
      io::AppendFloat((*uv)[2 * size_t(v)], &out);
      out += ' ';
      io::AppendFloat(1.f - (*uv)[2 * size_t(v) + 1], &out);
    }
    out += '\n';
  }
  const uint32_t* corner = faces.corners.data();
  for (const uint32_t count : faces.counts) {
    AppendUint(count, &out);
    for (const uint32_t* end = corner + count; corner != end; ++corner) {
      out += ' ';
      AppendUint(*corner, &out);
    }
    out += '\n';
  }
  return out;
}


// Binary little-endian PLY: float32 positions are stored bit for bit; with
// TEXCOORD_0, s and t (v turned back to 1 - v); with COLOR_0, red, green, blue
// [, alpha] as sRGB bytes (what the reader makes linear again).
std::string PlyBytes(const Animation& a, size_t frame) {
  const std::vector<float>* uv = Texcoords(a);
  const VertexAttribute* color = Colors(a);
  std::string out = "ply\nformat binary_little_endian 1.0\ncomment meshwave\nelement vertex " +
                    std::to_string(a.vertex_count) + "\nproperty float x\nproperty float y\nproperty float z\n";
  if (uv) out += "property float s\nproperty float t\n";
  if (color) out += std::string("property uchar red\nproperty uchar green\nproperty uchar blue\n") +
                    (color->components == 4 ? "property uchar alpha\n" : "");
  const FaceList faces = Faces(a, 255);
  out += "element face " + std::to_string(faces.counts.size()) + "\nproperty list uchar uint vertex_indices\nend_header\n";
  auto put = [&out](const void* p, size_t n) { out.append(static_cast<const char*>(p), n); };
  uint16_t probe = 1;
  const bool little_host = *reinterpret_cast<const unsigned char*>(&probe) == 1;
  auto put32 = [&](uint32_t bits) {
    if (!little_host) bits = __builtin_bswap32(bits);
    put(&bits, 4);
  };
  auto put_float = [&](float x) {
    uint32_t bits;
    std::memcpy(&bits, &x, 4);
    put32(bits);
  };
  const float* p = a.frame(frame);
  for (uint32_t v = 0; v < a.vertex_count; ++v) {
    for (int k = 0; k < 3; ++k) put_float(p[3 * size_t(v) + k]);
    if (uv) put_float((*uv)[2 * size_t(v)]), put_float(1.f - (*uv)[2 * size_t(v) + 1]);
    for (uint32_t k = 0; color && k < color->components; ++k) {
      const float x = color->values[size_t(v) * color->components + k];
      out += char(uint8_t(k == 3 ? std::floor(std::min(1.f, std::max(0.f, x)) * 255.f + 0.5f) : io::LinearToSrgbByte(x)));
    }
  }
  const uint32_t* corner = faces.corners.data();
  for (const uint32_t count : faces.counts) {
    out += char(uint8_t(count));
    for (const uint32_t* end = corner + count; corner != end; ++corner) put32(*corner);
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
  if (ext == ".obj") {
    Result<ObjMaterials> materials = WriteMaterialLibrary(animation, std::filesystem::path(path).replace_extension(".mtl"));
    if (!materials.ok()) return materials.status();
    return io::WriteFileBytes(path, ObjText(animation, frame, nullptr, &*materials));
  }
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
    if (const std::vector<float>* uv = ext == ".obj" ? Texcoords(animation) : nullptr) {
      const std::vector<uint32_t> shared = SharedPositions(animation, *uv);
      Result<ObjMaterials> materials = WriteMaterialLibrary(animation, std::filesystem::path(path).replace_extension(".mtl"));
      if (!materials.ok()) return materials.status();
      return io::WriteFileBytes(path, ObjText(animation, 0, &shared, &*materials));
    }
    return WriteMeshFrame(animation, 0, path);
  }
  std::error_code ec;
  const bool is_dir = std::filesystem::is_directory(path, ec);
  if (!is_dir && !(path.empty() || path.back() == '/') && !ext.empty())
    return Status(StatusCode::kUnsupported, path + ": unknown output kind '" + ext + "'");
  std::filesystem::create_directories(path, ec);
  if (ec) return Status(StatusCode::kIoError, path + ": cannot create directory: " + ec.message());
  const size_t frames = animation.frame_count();
  // OBJ frames with texture coordinates share the positions of every frame's seams.
  // OBJ frames share one material library, materials.mtl.
  const bool obj = options.sequence_format == SequenceFormat::kObj;
  const std::vector<float>* uv = obj ? Texcoords(animation) : nullptr;
  const std::vector<uint32_t> shared = uv ? SharedPositions(animation, *uv) : std::vector<uint32_t>();
  Result<ObjMaterials> materials = obj ? WriteMaterialLibrary(animation, std::filesystem::path(path) / "materials.mtl")
                                       : Result<ObjMaterials>(ObjMaterials());
  if (!materials.ok()) return materials.status();
  for (size_t f = 0; f < frames; ++f) {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%05zu%s", f, SequenceExtension(options.sequence_format));
    const std::string file = (std::filesystem::path(path) / name).string();
    MESHWAVE_RETURN_IF_ERROR(obj ? io::WriteFileBytes(file, ObjText(animation, f, uv ? &shared : nullptr, &*materials))
                                 : WriteMeshFrame(animation, f, file));
    if (options.progress && !options.progress(double(f + 1) / double(frames)))
      return Status(StatusCode::kCancelled, "writing cancelled");
  }
  return Status::Ok();
}

}  // namespace meshwave
