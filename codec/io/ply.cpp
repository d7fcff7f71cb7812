// PLY reader (ascii, binary little and big endian). Vertex x, y, z, the
// vertex texture coordinates and colours (MeshFile::attributes) and the face
// list vertex_indices / vertex_index are read; every other property and element
// is parsed and skipped.
#include <algorithm>
#include <cmath>
#include <charconv>
#include <cstring>

#include "file_bytes.h"

namespace meshwave::io {
namespace {

enum class PlyType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

bool ParsePlyType(std::string_view s, PlyType* type) {
  static const struct {
    const char* names[2];
    PlyType type;
  } kTypes[] = {{{"char", "int8"}, PlyType::kInt8},       {{"uchar", "uint8"}, PlyType::kUint8},
                {{"short", "int16"}, PlyType::kInt16},    {{"ushort", "uint16"}, PlyType::kUint16},
                {{"int", "int32"}, PlyType::kInt32},      {{"uint", "uint32"}, PlyType::kUint32},
                {{"float", "float32"}, PlyType::kFloat32}, {{"double", "float64"}, PlyType::kFloat64}};
  for (const auto& t : kTypes) {
    if (s == t.names[0] || s == t.names[1]) {
      *type = t.type;
      return true;
    }
  }
  return false;
}

size_t TypeSize(PlyType t) {
  switch (t) {
    case PlyType::kInt8: case PlyType::kUint8: return 1;
    case PlyType::kInt16: case PlyType::kUint16: return 2;
    case PlyType::kInt32: case PlyType::kUint32: case PlyType::kFloat32: return 4;
    case PlyType::kFloat64: return 8;
  }
  return 0;
}

struct PlyProperty {
  std::string name;
  bool is_list = false;
  PlyType count_type = PlyType::kUint8;
  PlyType value_type = PlyType::kFloat32;
};

struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

enum class PlyFormat { kAscii, kBinaryLittle, kBinaryBig };

// Reads scalar values from the body in the file's encoding.
class PlyBody {
 public:
  PlyBody(std::string_view bytes, size_t offset, PlyFormat format, const std::string& name)
      : bytes_(bytes), pos_(offset), format_(format), name_(name) {}

  // Reads one value as double; false (with error set) on malformed or truncated data.
  bool Read(PlyType type, double* value) {
    if (format_ == PlyFormat::kAscii) return ReadAscii(value);
    size_t size = TypeSize(type);
    if (bytes_.size() - pos_ < size) return Fail("unexpected end of data");
    unsigned char raw[8];
    std::memcpy(raw, bytes_.data() + pos_, size);
    pos_ += size;
    bool little_host = [] { uint16_t one = 1; unsigned char b; std::memcpy(&b, &one, 1); return b == 1; }();
    if ((format_ == PlyFormat::kBinaryLittle) != little_host)
      for (size_t i = 0; i < size / 2; ++i) std::swap(raw[i], raw[size - 1 - i]);
    switch (type) {
      case PlyType::kInt8: { int8_t v; std::memcpy(&v, raw, 1); *value = v; break; }
      case PlyType::kUint8: { uint8_t v; std::memcpy(&v, raw, 1); *value = v; break; }
      case PlyType::kInt16: { int16_t v; std::memcpy(&v, raw, 2); *value = v; break; }
      case PlyType::kUint16: { uint16_t v; std::memcpy(&v, raw, 2); *value = v; break; }
      case PlyType::kInt32: { int32_t v; std::memcpy(&v, raw, 4); *value = v; break; }
      case PlyType::kUint32: { uint32_t v; std::memcpy(&v, raw, 4); *value = v; break; }
      case PlyType::kFloat32: { float v; std::memcpy(&v, raw, 4); *value = v; break; }
      case PlyType::kFloat64: { double v; std::memcpy(&v, raw, 8); *value = v; break; }
    }
    return true;
  }
  size_t remaining() const { return bytes_.size() - pos_; }
  size_t offset() const { return pos_; }
  const std::string& error() const { return error_; }

 private:
  bool ReadAscii(double* value) {
    while (pos_ < bytes_.size() && std::strchr(" \t\r\n", bytes_[pos_])) ++pos_;
    size_t start = pos_;
    while (pos_ < bytes_.size() && !std::strchr(" \t\r\n", bytes_[pos_])) ++pos_;
    if (start == pos_) return Fail("unexpected end of data");
    auto [ptr, ec] = std::from_chars(bytes_.data() + start, bytes_.data() + pos_, *value);
    if (ec != std::errc() || ptr != bytes_.data() + pos_)
      return Fail("bad number '" + std::string(bytes_.substr(start, pos_ - start)) + "'");
    return true;
  }
  bool Fail(const std::string& what) {
    error_ = name_ + " byte " + std::to_string(pos_) + ": " + what;
    return false;
  }
  std::string_view bytes_;
  size_t pos_;
  PlyFormat format_;
  const std::string& name_;
  std::string error_;
};

Status ParseHeader(std::string_view bytes, const std::string& name, PlyFormat* format,
                   std::vector<PlyElement>* elements, size_t* body_offset) {
  if (bytes.substr(0, 3) != "ply") return Status(StatusCode::kParseError, name + ": missing 'ply' magic");
  size_t pos = 0, line_no = 0;
  bool have_format = false;
  for (;;) {
    size_t nl = bytes.find('\n', pos);
    if (nl == std::string_view::npos) return Status(StatusCode::kParseError, name + ": header has no end_header");
    std::string line(bytes.substr(pos, nl - pos));
    pos = nl + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::vector<std::string> words;
    for (size_t i = 0; i < line.size();) {
      while (i < line.size() && line[i] == ' ') ++i;
      size_t j = i;
      while (j < line.size() && line[j] != ' ') ++j;
      if (j > i) words.push_back(line.substr(i, j - i));
      i = j;
    }
    std::string where = name + " header line " + std::to_string(line_no);
    if (words.empty() || words[0] == "ply" || words[0] == "comment" || words[0] == "obj_info") continue;
    if (words[0] == "end_header") break;
    if (words[0] == "format") {
      if (words.size() < 2) return Status(StatusCode::kParseError, where + ": bad format line");
      if (words[1] == "ascii") *format = PlyFormat::kAscii;
      else if (words[1] == "binary_little_endian") *format = PlyFormat::kBinaryLittle;
      else if (words[1] == "binary_big_endian") *format = PlyFormat::kBinaryBig;
      else return Status(StatusCode::kUnsupported, where + ": unknown format '" + words[1] + "'");
      have_format = true;
    } else if (words[0] == "element") {
      PlyElement e;
      if (words.size() != 3) return Status(StatusCode::kParseError, where + ": bad element line");
      e.name = words[1];
      auto [p, ec] = std::from_chars(words[2].data(), words[2].data() + words[2].size(), e.count);
      if (ec != std::errc() || p != words[2].data() + words[2].size())
        return Status(StatusCode::kParseError, where + ": bad element count '" + words[2] + "'");
      elements->push_back(e);
    } else if (words[0] == "property") {
      if (elements->empty()) return Status(StatusCode::kParseError, where + ": property before any element");
      PlyProperty prop;
      bool ok;
      if (words.size() == 5 && words[1] == "list") {
        prop.is_list = true;
        ok = ParsePlyType(words[2], &prop.count_type) && ParsePlyType(words[3], &prop.value_type);
        prop.name = words[4];
      } else {
        ok = words.size() == 3 && ParsePlyType(words[1], &prop.value_type);
        prop.name = words.size() == 3 ? words[2] : "";
      }
      if (!ok) return Status(StatusCode::kParseError, where + ": bad property line '" + line + "'");
      elements->back().properties.push_back(prop);
    } else {
      return Status(StatusCode::kParseError, where + ": unknown header keyword '" + words[0] + "'");
    }
  }
  if (!have_format) return Status(StatusCode::kParseError, name + ": header has no format line");
  *body_offset = pos;
  return Status::Ok();
}


// The vertex properties read as attributes: a texture coordinate pair, and
// red, green, blue (and alpha) as COLOR_0.
struct PlyAttributes {
  int uv[2] = {-1, -1};
  int color[4] = {-1, -1, -1, -1};
  PlyType color_type = PlyType::kUint8;
};

PlyAttributes FindAttributes(const PlyElement& e) {
  PlyAttributes a;
  static const char* kPairs[][2] = {{"u", "v"}, {"s", "t"}, {"texture_u", "texture_v"}, {"texture_s", "texture_t"}};
  for (const auto& pair : kPairs) {
    int found[2] = {-1, -1};
    for (size_t p = 0; p < e.properties.size(); ++p)
      for (int k = 0; k < 2; ++k)
        if (!e.properties[p].is_list && e.properties[p].name == pair[k]) found[k] = int(p);
    if (found[0] >= 0 && found[1] >= 0 && a.uv[0] < 0) a.uv[0] = found[0], a.uv[1] = found[1];
  }
  static const char* kColors[] = {"red", "green", "blue", "alpha"};
  for (size_t p = 0; p < e.properties.size(); ++p)
    for (int k = 0; k < 4; ++k)
      if (!e.properties[p].is_list && e.properties[p].name == kColors[k]) a.color[k] = int(p);
  if (a.color[0] < 0 || a.color[1] < 0 || a.color[2] < 0) a.color[0] = a.color[1] = a.color[2] = a.color[3] = -1;
  // One type for all channels, else no colours (a file that mixes them is not one we can scale).
  if (a.color[0] >= 0) {
    a.color_type = e.properties[size_t(a.color[0])].value_type;
    for (int k = 1; k < 4; ++k)
      if (a.color[k] >= 0 && e.properties[size_t(a.color[k])].value_type != a.color_type) a.color[0] = a.color[1] = a.color[2] = a.color[3] = -1;
  }
  return a;
}

// A colour channel in [0, 1]: integers over their range, read as sRGB and
// made linear (glTF's COLOR_0); floats as they are, clamped.
float ChannelValue(double v, PlyType t, bool alpha) {
  double x;
  switch (t) {
    case PlyType::kUint8: x = v / 255.0; break;
    case PlyType::kUint16: x = v / 65535.0; break;
    case PlyType::kFloat32: case PlyType::kFloat64: return float(std::min(1.0, std::max(0.0, std::isnan(v) ? 0.0 : v)));
    default: x = v / 255.0; break;
  }
  x = std::min(1.0, std::max(0.0, x));
  return alpha ? float(x) : SrgbToLinear(float(x));
}

}  // namespace

float SrgbToLinear(float srgb) {
  const double x = std::min(1.0, std::max(0.0, double(srgb)));
  return float(x <= 0.04045 ? x / 12.92 : std::pow((x + 0.055) / 1.055, 2.4));
}

float LinearToSrgb(float linear) {
  const double x = std::min(1.0, std::max(0.0, double(linear)));
  return float(x <= 0.0031308 ? x * 12.92 : 1.055 * std::pow(x, 1 / 2.4) - 0.055);
}

float LinearToSrgbByte(float linear) { return float(std::floor(double(LinearToSrgb(linear)) * 255.0 + 0.5)); }

Result<MeshFile> ParsePly(std::string_view bytes, const std::string& name, const ReadLimits& limits) {
  PlyFormat format = PlyFormat::kAscii;
  std::vector<PlyElement> elements;
  size_t body_offset = 0;
  MESHWAVE_RETURN_IF_ERROR(ParseHeader(bytes, name, &format, &elements, &body_offset));
  PlyBody body(bytes, body_offset, format, name);
  MeshFile mesh;
  std::vector<uint32_t> corners;
  bool have_vertices = false;
  for (const PlyElement& e : elements) {
    // Every element takes at least one byte per record: reject impossible counts before allocating.
    if (e.count > body.remaining() || (e.name == "vertex" && e.count > limits.max_vertices) ||
        (e.name == "face" && e.count > limits.max_triangles))
      return Status(e.count > body.remaining() ? StatusCode::kParseError : StatusCode::kLimitExceeded,
                    name + ": element '" + e.name + "' count " + std::to_string(e.count) +
                        " exceeds what the file holds or the reader's limit");
    const bool is_vertex = e.name == "vertex";
    const bool is_face = e.name == "face";
    int coord[3] = {-1, -1, -1};
    int index_list = -1;
    for (size_t p = 0; p < e.properties.size(); ++p) {
      const PlyProperty& prop = e.properties[p];
      if (is_vertex && !prop.is_list) {
        if (prop.name == "x") coord[0] = int(p);
        if (prop.name == "y") coord[1] = int(p);
        if (prop.name == "z") coord[2] = int(p);
      }
      if (is_face && prop.is_list && (prop.name == "vertex_indices" || prop.name == "vertex_index")) index_list = int(p);
    }
    PlyAttributes attr;
    std::vector<float> uv, color;
    int color_components = 0;
    if (is_vertex) {
      if (coord[0] < 0 || coord[1] < 0 || coord[2] < 0)
        return Status(StatusCode::kParseError, name + ": vertex element lacks x, y or z");
      if (have_vertices) return Status(StatusCode::kParseError, name + ": a second vertex element");
      mesh.positions.resize(e.count * 3);
      have_vertices = true;
      attr = FindAttributes(e);
      if (attr.uv[0] >= 0) uv.resize(e.count * 2);
      color_components = attr.color[0] < 0 ? 0 : attr.color[3] < 0 ? 3 : 4;
      color.resize(e.count * size_t(color_components));
    }
    if (is_face && index_list < 0) return Status(StatusCode::kParseError, name + ": face element has no vertex_indices list");
    if (is_face && !have_vertices) return Status(StatusCode::kParseError, name + ": face element before vertex element");
    for (uint64_t r = 0; r < e.count; ++r) {
      for (size_t p = 0; p < e.properties.size(); ++p) {
        const PlyProperty& prop = e.properties[p];
        double value = 0;
        if (!prop.is_list) {
          if (!body.Read(prop.value_type, &value)) return Status(StatusCode::kParseError, body.error());
          if (!is_vertex) continue;
          for (int k = 0; k < 3; ++k)
            if (coord[k] == int(p)) mesh.positions[r * 3 + k] = float(value);
          // Texture coordinates with v turned to glTF's top-left origin, as OBJ's.
          if (attr.uv[0] == int(p)) uv[r * 2] = float(value);
          if (attr.uv[1] == int(p)) uv[r * 2 + 1] = 1.f - float(value);
          for (int k = 0; k < color_components; ++k)
            if (attr.color[k] == int(p)) color[r * size_t(color_components) + size_t(k)] = ChannelValue(value, attr.color_type, k == 3);
          continue;
        }
        double count_value = 0;
        if (!body.Read(prop.count_type, &count_value)) return Status(StatusCode::kParseError, body.error());
        // Range before the cast: converting an out-of-range or NaN double is undefined.
        if (!(count_value >= 0 && count_value <= 1024) || count_value != std::floor(count_value))
          return Status(StatusCode::kParseError, name + ": " + e.name + " " + std::to_string(r) + ": bad list length " +
                                                     std::to_string(count_value));
        uint32_t count = uint32_t(count_value);
        const bool indices = is_face && index_list == int(p);
        corners.resize(count);
        for (uint32_t k = 0; k < count; ++k) {
          if (!body.Read(prop.value_type, &value)) return Status(StatusCode::kParseError, body.error());
          if (!indices) continue;
          if (!(value >= 0 && value < 4294967296.0) || value != std::floor(value))
            return Status(StatusCode::kInvalidData, name + ": face " + std::to_string(r) + ": bad vertex index " +
                                                        std::to_string(value));
          corners[k] = uint32_t(value);
        }
        if (indices)
          MESHWAVE_RETURN_IF_ERROR(AddPolygon(corners.data(), count, mesh.vertex_count(), &mesh,
                                              name + ": face " + std::to_string(r), 0));
      }
    }
    if (!uv.empty()) mesh.attributes.push_back(VertexAttribute{"TEXCOORD_0", 2, std::move(uv)});
    if (color_components) mesh.attributes.push_back(VertexAttribute{"COLOR_0", uint32_t(color_components), std::move(color)});
  }
  return mesh;
}

}  // namespace meshwave::io
