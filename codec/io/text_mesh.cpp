// OBJ and OFF readers. Written here rather than taken from OpenMesh because
// OpenMesh's readers skip faces with bad indices and duplicate the vertices of
// non-manifold faces with only a log line; meshwave must report both.
#include <charconv>
#include <algorithm>
#include <array>
#include <cmath>

#include "file_bytes.h"

namespace meshwave::io {
namespace {

// Splits text into lines and whitespace-separated tokens, tracking line numbers.
class Tokenizer {
 public:
  explicit Tokenizer(std::string_view text) : text_(text) {}

  // Advances to the next line; false at end of text.
  bool NextLine() {
    if (pos_ >= text_.size() && started_) return false;
    if (started_) {
      size_t nl = text_.find('\n', pos_);
      pos_ = nl == std::string_view::npos ? text_.size() : nl + 1;
      if (pos_ >= text_.size()) return false;
    }
    started_ = true;
    ++line_;
    size_t nl = text_.find('\n', pos_);
    line_end_ = nl == std::string_view::npos ? text_.size() : nl;
    cursor_ = pos_;
    return true;
  }
  // Next token on the current line; empty at end of line. '#' starts a comment.
  std::string_view Token() {
    while (cursor_ < line_end_ && IsSpace(text_[cursor_])) ++cursor_;
    if (cursor_ >= line_end_ || text_[cursor_] == '#') return {};
    size_t start = cursor_;
    while (cursor_ < line_end_ && !IsSpace(text_[cursor_])) ++cursor_;
    return text_.substr(start, cursor_ - start);
  }
  size_t line() const { return line_; }

 private:
  static bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }
  std::string_view text_;
  size_t pos_ = 0, line_end_ = 0, cursor_ = 0, line_ = 0;
  bool started_ = false;
};

bool ParseFloat(std::string_view token, float* value) {
  if (token.empty()) return false;
  const char* begin = token.data();
  if (*begin == '+') ++begin;
  auto [ptr, ec] = std::from_chars(begin, token.data() + token.size(), *value);
  return ec == std::errc() && ptr == token.data() + token.size();
}

template <typename Int>
bool ParseInt(std::string_view token, Int* value) {
  if (token.empty()) return false;
  auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), *value);
  return ec == std::errc() && ptr == token.data() + token.size();
}

std::string Where(const std::string& name, size_t line) { return name + " line " + std::to_string(line); }

Status CheckCounts(uint64_t vertices, uint64_t faces, const std::string& name, const ReadLimits& limits) {
  if (vertices > limits.max_vertices)
    return Status(StatusCode::kLimitExceeded, name + ": " + std::to_string(vertices) + " vertices exceed the limit of " +
                                                  std::to_string(limits.max_vertices));
  if (faces > limits.max_triangles)
    return Status(StatusCode::kLimitExceeded, name + ": " + std::to_string(faces) + " faces exceed the limit of " +
                                                  std::to_string(limits.max_triangles));
  return Status::Ok();
}

// Splits the positions into vertices, one per (part, position, vt) of the
// corners (see MeshFile::uv and MeshFile::parts), numbered in that order; a
// position no corner uses keeps one vertex, in part 0. `corners` are checked
// zero-based positions; `corner_vt` (empty: no texture coordinates) checked
// vt indices; `corner_part` (empty: one part) each corner's part.
void SplitCorners(const std::vector<uint32_t>& corners, const std::vector<uint32_t>& corner_vt,
                  const std::vector<uint32_t>& corner_part, const std::vector<float>& texcoords, MeshFile* mesh,
                  std::vector<uint32_t>* vertex_of_corner) {
  const uint32_t nv = mesh->vertex_count();
  using Key = std::array<uint32_t, 3>;  // part, position, vt
  auto key = [&](size_t c) {
    return Key{corner_part.empty() ? 0 : corner_part[c], corners[c], corner_vt.empty() ? 0 : corner_vt[c]};
  };
  std::vector<Key> keys(corners.size());
  std::vector<uint8_t> used(nv, 0);
  for (size_t c = 0; c < corners.size(); ++c) keys[c] = key(c), used[corners[c]] = 1;
  for (uint32_t p = 0; p < nv; ++p)
    if (!used[p]) keys.push_back(Key{0, p, UINT32_MAX});  // after any real vt of (0, p): there is none
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  std::vector<float> positions, uv;
  std::vector<uint32_t> position_of;
  positions.reserve(keys.size() * 3);
  position_of.reserve(keys.size());
  for (const Key& k : keys) {
    positions.insert(positions.end(), &mesh->positions[3 * size_t(k[1])], &mesh->positions[3 * size_t(k[1])] + 3);
    position_of.push_back(k[1]);
    if (corner_vt.empty()) continue;
    const bool none = k[2] == UINT32_MAX;
    uv.push_back(none ? 0.f : texcoords[2 * size_t(k[2])]);
    uv.push_back(none ? 1.f : 1.f - texcoords[2 * size_t(k[2]) + 1]);
  }
  vertex_of_corner->resize(corners.size());
  for (size_t c = 0; c < corners.size(); ++c)
    (*vertex_of_corner)[c] = uint32_t(std::lower_bound(keys.begin(), keys.end(), key(c)) - keys.begin());
  if (!corner_part.empty()) {
    mesh->part_vertex_begin.assign(mesh->part_materials.size() + 1, uint32_t(keys.size()));
    for (size_t i = keys.size(); i-- > 0;) mesh->part_vertex_begin[keys[i][0]] = uint32_t(i);
    for (size_t q = mesh->part_materials.size(); q-- > 0;)
      mesh->part_vertex_begin[q] = std::min(mesh->part_vertex_begin[q], mesh->part_vertex_begin[q + 1]);
  }
  mesh->file_positions = nv;
  mesh->positions = std::move(positions);
  mesh->uv = std::move(uv);
  mesh->position_of = std::move(position_of);
}

}  // namespace

Result<MeshFile> ParseObj(std::string_view text, const std::string& name, const ReadLimits& limits) {
  MeshFile mesh;
  Tokenizer tok(text);
  // Faces may reference vertices defined later, so indices are checked at the end.
  struct PendingFace {
    size_t line;
    size_t first, count;
  };
  std::vector<int64_t> corners, corner_vt;  // corner_vt 0: the corner names no vt
  std::vector<PendingFace> faces;
  std::vector<float> texcoords;  // u, v of every vt line
  bool every_corner_vt = true;
  std::vector<float> colors;  // r, g, b of the v lines, while every one so far has a colour
  // usemtl groups: each usemtl followed by faces starts a part (the faces
  // before the first one are a part of material ""), named after the latest
  // g or o, else after its material.
  std::vector<uint32_t> face_part;
  uint32_t part = UINT32_MAX;  // the current part; UINT32_MAX: the next face starts one
  std::string material, group;
  bool any_usemtl = false;
  // The rest of the line as one name (material and file names may hold spaces).
  auto rest_of_line = [&]() {
    std::string out;
    for (std::string_view t = tok.Token(); !t.empty(); t = tok.Token()) out += (out.empty() ? "" : " ") + std::string(t);
    return out;
  };
  while (tok.NextLine()) {
    std::string_view kw = tok.Token();
    if (kw == "usemtl") {
      material = rest_of_line();
      any_usemtl = true;
      part = UINT32_MAX;
    } else if (kw == "g" || kw == "o") {
      group = rest_of_line();
    } else if (kw == "mtllib") {
      const std::string lib = rest_of_line();
      if (!lib.empty()) mesh.material_libraries.push_back(lib);
    } else if (kw == "v") {
      float xyz[3];
      for (float& c : xyz) {
        std::string_view t = tok.Token();
        if (!ParseFloat(t, &c))
          return Status(StatusCode::kParseError, Where(name, tok.line()) + ": bad vertex coordinate '" + std::string(t) + "'");
      }
      mesh.positions.insert(mesh.positions.end(), xyz, xyz + 3);
      if (mesh.positions.size() / 3 > limits.max_vertices)
        return CheckCounts(mesh.positions.size() / 3, 0, name, limits);
      // "v x y z r g b" (MeshLab, Open3D): a colour; one more number alone is w.
      float rgb[3];
      int extra = 0;
      for (std::string_view t = tok.Token(); !t.empty() && extra < 3 && ParseFloat(t, &rgb[extra]); t = tok.Token()) ++extra;
      if (extra == 3 && colors.size() + 3 == mesh.positions.size()) colors.insert(colors.end(), rgb, rgb + 3);
    } else if (kw == "vt") {
      float uv[2] = {0, 0};  // v is optional (1D textures), w is ignored
      for (int k = 0; k < 2; ++k) {
        std::string_view t = tok.Token();
        if (k == 1 && t.empty()) break;
        if (!ParseFloat(t, &uv[k]))
          return Status(StatusCode::kParseError, Where(name, tok.line()) + ": bad texture coordinate '" + std::string(t) + "'");
      }
      texcoords.insert(texcoords.end(), uv, uv + 2);
      if (texcoords.size() / 2 > limits.max_vertices)
        return Status(StatusCode::kLimitExceeded, name + ": more than " + std::to_string(limits.max_vertices) +
                                                      " texture coordinates, the vertex limit");
    } else if (kw == "f") {
      PendingFace face{tok.line(), corners.size(), 0};
      for (std::string_view t = tok.Token(); !t.empty(); t = tok.Token()) {
        const size_t slash = t.find('/');
        std::string_view index = t.substr(0, slash);  // "7/3/2" -> position index 7, vt 3
        int64_t i;
        if (!ParseInt(index, &i) || i == 0)
          return Status(StatusCode::kParseError, Where(name, tok.line()) + ": bad face index '" + std::string(t) + "'");
        int64_t vt = 0;
        if (slash != std::string_view::npos) {
          std::string_view rest = t.substr(slash + 1);
          rest = rest.substr(0, rest.find('/'));
          if (!rest.empty() && (!ParseInt(rest, &vt) || vt == 0))
            return Status(StatusCode::kParseError, Where(name, tok.line()) + ": bad texture coordinate index in '" +
                                                       std::string(t) + "'");
        }
        every_corner_vt &= vt != 0;
        corners.push_back(i);
        corner_vt.push_back(vt);
        ++face.count;
      }
      if (part == UINT32_MAX) {
        part = uint32_t(mesh.part_materials.size());
        mesh.part_materials.push_back(material);
        mesh.part_names.push_back(group.empty() ? material : group);
      }
      faces.push_back(face);
      face_part.push_back(part);
      if (faces.size() > limits.max_triangles) return CheckCounts(0, faces.size(), name, limits);
    }
    // Other statements (vn, s, l, p) do not affect the geometry.
  }
  const uint32_t nv = mesh.vertex_count();
  const int64_t nt = int64_t(texcoords.size() / 2);
  // Texture coordinates only when every corner names one (a mesh with some
  // untextured faces has no UVs to give them).
  const bool textured = nt > 0 && every_corner_vt && !faces.empty();
  std::vector<uint32_t> zero_based(corners.size()), zero_based_vt(textured ? corners.size() : 0);
  for (const PendingFace& f : faces)
    for (size_t k = 0; k < f.count; ++k) {
      const size_t c = f.first + k;
      const int64_t i = corners[c];
      const int64_t z = i > 0 ? i - 1 : int64_t(nv) + i;  // negative: relative to the end
      if (z < 0 || z >= int64_t(nv))
        return Status(StatusCode::kInvalidData, Where(name, f.line) + ": vertex index " + std::to_string(i) +
                                                    " out of range, the file has " + std::to_string(nv) + " vertices");
      zero_based[c] = uint32_t(z);
      if (!textured) continue;
      const int64_t t = corner_vt[c], zt = t > 0 ? t - 1 : nt + t;
      if (zt < 0 || zt >= nt)
        return Status(StatusCode::kInvalidData, Where(name, f.line) + ": texture coordinate index " + std::to_string(t) +
                                                    " out of range, the file has " + std::to_string(nt));
      zero_based_vt[c] = uint32_t(zt);
    }
  // Parts only where a usemtl names a material (a file of one unnamed group has none).
  const bool parted = any_usemtl && !faces.empty();
  if (!parted) mesh.part_materials.clear(), mesh.part_names.clear();
  std::vector<uint32_t> corner_part;
  if (parted) {
    corner_part.resize(corners.size());
    for (size_t f = 0; f < faces.size(); ++f)
      for (size_t k = 0; k < faces[f].count; ++k) corner_part[faces[f].first + k] = face_part[f];
  }
  std::vector<uint32_t> vertex_of_corner;
  if (textured || parted) {
    SplitCorners(zero_based, zero_based_vt, corner_part, texcoords, &mesh, &vertex_of_corner);
    MESHWAVE_RETURN_IF_ERROR(CheckCounts(mesh.vertex_count(), 0, name, limits));
  }
  const std::vector<uint32_t>& vertex = textured || parted ? vertex_of_corner : zero_based;
  // Colours only when every v line has one; each vertex its position's.
  if (nv > 0 && colors.size() == size_t(nv) * 3) {
    VertexAttribute c{"COLOR_0", 3, {}};
    c.values.reserve(size_t(mesh.vertex_count()) * 3);
    for (uint32_t v = 0; v < mesh.vertex_count(); ++v) {
      const uint32_t p = mesh.position_of.empty() ? v : mesh.position_of[v];
      for (int k = 0; k < 3; ++k) c.values.push_back(SrgbToLinear(colors[3 * size_t(p) + size_t(k)]));
    }
    mesh.attributes.push_back(std::move(c));
  }
  // The triangles part by part, each part's faces in file order.
  const uint32_t parts = parted ? uint32_t(mesh.part_materials.size()) : 1;
  for (uint32_t q = 0; q < parts; ++q) {
    if (parted) mesh.part_triangle_begin.push_back(uint32_t(mesh.triangles.size()));
    for (size_t f = 0; f < faces.size(); ++f)
      if (!parted || face_part[f] == q)
        MESHWAVE_RETURN_IF_ERROR(
            AddPolygon(vertex.data() + faces[f].first, faces[f].count, mesh.vertex_count(), &mesh, Where(name, faces[f].line), 1));
  }
  if (parted) mesh.part_triangle_begin.push_back(uint32_t(mesh.triangles.size()));
  return mesh;
}

Result<MeshFile> ParseOff(std::string_view text, const std::string& name, const ReadLimits& limits) {
  MeshFile mesh;
  Tokenizer tok(text);
  // Collect tokens across lines (OFF allows free layout), keeping line numbers.
  std::string_view t;
  auto next = [&]() -> std::string_view {
    for (;;) {
      std::string_view token = tok.Token();
      if (!token.empty()) return token;
      if (!tok.NextLine()) return {};
    }
  };
  if (!tok.NextLine()) return Status(StatusCode::kParseError, name + ": empty file");
  t = next();
  // Geomview's header [ST][C][N][4][n]OFF: per vertex, after x y z, a normal
  // (N, skipped), a colour (C: r g b [a], integers 0-255 or floats 0-1, as
  // sRGB, into COLOR_0) and texture coordinates (ST: s t, into TEXCOORD_0 with
  // t turned to 1 - t, as OBJ's vt).
  const std::string header(t);
  std::string_view kind = t;
  const bool has_st = kind.substr(0, 2) == "ST";
  if (has_st) kind.remove_prefix(2);
  const bool has_color = !kind.empty() && kind[0] == 'C';
  if (has_color) kind.remove_prefix(1);
  const bool has_normal = !kind.empty() && kind[0] == 'N';
  if (has_normal) kind.remove_prefix(1);
  if (kind == "4OFF" || kind == "nOFF" || kind == "4nOFF")
    return Status(StatusCode::kUnsupported,
                  name + " line 1: '" + std::string(t) + "' has other than 3 coordinates a vertex");
  if (kind != "OFF")
    return Status(StatusCode::kParseError,
                  name + " line 1: expected 'OFF' (or COFF, NOFF, STOFF, ...), found '" + std::string(t) + "'");
  uint64_t nv = 0, nf = 0, ne = 0;
  if (!ParseInt(next(), &nv) || !ParseInt(next(), &nf) || !ParseInt(next(), &ne))
    return Status(StatusCode::kParseError, Where(name, tok.line()) + ": expected vertex, face and edge counts");
  MESHWAVE_RETURN_IF_ERROR(CheckCounts(nv, nf, name, limits));
  // Each vertex needs at least 6 bytes ("0 0 0\n"): reject counts the file cannot hold before allocating.
  if (nv * 6 > text.size()) return Status(StatusCode::kParseError, name + ": header claims " + std::to_string(nv) +
                                                                       " vertices, more than the file can hold");
  mesh.positions.resize(nv * 3);
  std::vector<float> colors, st, rest;  // colours as read (color_components a vertex), texture coordinates
  uint32_t color_components = 0;
  bool color_bytes = false;  // some component above 1: the colours are 0-255
  for (uint64_t v = 0; v < nv; ++v) {
    for (int k = 0; k < 3; ++k) {
      t = next();
      if (!ParseFloat(t, &mesh.positions[v * 3 + k]))
        return Status(StatusCode::kParseError, Where(name, tok.line()) + ": bad coordinate '" + std::string(t) +
                                                   "' of vertex " + std::to_string(v));
    }
    // The rest of the line: ignored in a plain OFF or NOFF (a colour there too, say).
    if (!has_color && !has_st) {
      while (!tok.Token().empty()) {
      }
      continue;
    }
    rest.clear();
    for (std::string_view x = tok.Token(); !x.empty(); x = tok.Token()) {
      float f = 0;
      if (!ParseFloat(x, &f))
        return Status(StatusCode::kParseError,
                      Where(name, tok.line()) + ": bad value '" + std::string(x) + "' of vertex " + std::to_string(v));
      rest.push_back(f);
    }
    const size_t fixed = (has_normal ? 3 : 0) + (has_st ? 2 : 0);
    const size_t c = rest.size() >= fixed ? rest.size() - fixed : 0;
    if (rest.size() < fixed || (has_color && c != 3 && c != 4) || (!has_color && c != 0) ||
        (has_color && color_components && c != color_components)) {
      std::string wants = has_normal ? "nx ny nz" : "";
      if (has_color) wants += std::string(wants.empty() ? "" : ", ") + "r g b [a] (as many on every vertex)";
      if (has_st) wants += std::string(wants.empty() ? "" : ", ") + "s t";
      return Status(StatusCode::kParseError, Where(name, tok.line()) + ": vertex " + std::to_string(v) + " has " +
                                                 std::to_string(rest.size()) + " values after x y z; " + header +
                                                 " wants " + wants);
    }
    const size_t at = has_normal ? 3 : 0;
    if (has_color) {
      color_components = uint32_t(c);
      for (size_t k = 0; k < c; ++k) colors.push_back(rest[at + k]), color_bytes = color_bytes || rest[at + k] > 1.f;
    }
    if (has_st) st.push_back(rest[at + c]), st.push_back(1.f - rest[at + c + 1]);
  }
  if (has_color && nv > 0) {
    VertexAttribute a{"COLOR_0", color_components, {}};
    a.values.resize(colors.size());
    for (size_t i = 0; i < colors.size(); ++i) {
      const float x = color_bytes ? colors[i] / 255.f : colors[i];
      a.values[i] = i % color_components == 3 ? std::clamp(x, 0.f, 1.f) : SrgbToLinear(x);  // alpha is linear
    }
    mesh.attributes.push_back(std::move(a));
  }
  if (has_st && nv > 0) mesh.attributes.push_back(VertexAttribute{"TEXCOORD_0", 2, std::move(st)});
  std::vector<uint32_t> corners;
  for (uint64_t f = 0; f < nf; ++f) {
    uint32_t count = 0;
    t = next();
    size_t line = tok.line();
    if (!ParseInt(t, &count) || count > 1024)
      return Status(StatusCode::kParseError, Where(name, line) + ": bad corner count '" + std::string(t) + "' of face " +
                                                 std::to_string(f));
    corners.resize(count);
    for (uint32_t k = 0; k < count; ++k) {
      t = tok.Token();
      if (!ParseInt(t, &corners[k]))
        return Status(StatusCode::kParseError, Where(name, line) + ": bad index '" + std::string(t) + "' in face " +
                                                   std::to_string(f));
    }
    while (!tok.Token().empty()) {
    }
    MESHWAVE_RETURN_IF_ERROR(AddPolygon(corners.data(), count, uint32_t(nv), &mesh, Where(name, line), 0));
  }
  return mesh;
}

}  // namespace meshwave::io
