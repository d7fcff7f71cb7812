#include "part_chunk_parse.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "../common/byte_io.h"
#include "../common/part_format.h"

namespace meshwave {
namespace {

bool Name(ByteReader* r, std::string* name) {
  uint8_t n;
  if (!r->U8(&n) || n > r->remaining()) return false;
  name->assign(reinterpret_cast<const char*>(r->cursor()), n);
  r->Skip(n);
  return true;
}

bool Unit(float x) { return std::isfinite(x) && x >= 0 && x <= 1; }

}  // namespace

Status ParsePartChunk(const uint8_t* payload, size_t size, size_t offset, uint32_t vertex_count, PartData* out) {
  ByteReader r(payload, size, offset);
  *out = PartData();
  uint64_t materials = 0;
  if (!r.Varint(&materials) || materials > kMaxPartMaterials)
    return r.Error("PART.material_count", "missing or above " + std::to_string(kMaxPartMaterials));
  // Each material takes at least 42 bytes: the count cannot ask for more than the chunk holds.
  if (materials * 42 > r.remaining()) return r.Error("PART.material_count", std::to_string(materials) + " materials do not fit the chunk");
  for (uint64_t k = 0; k < materials; ++k) {
    const std::string m = "PART.material[" + std::to_string(k) + "]";
    Material mat;
    if (!Name(&r, &mat.name)) return r.Error(m + ".name", "cut");
    for (float& c : mat.base_color)
      if (!r.F32(&c) || !Unit(c)) return r.Error(m + ".base_color", "cut or outside [0, 1]");
    if (!r.F32(&mat.metallic) || !Unit(mat.metallic)) return r.Error(m + ".metallic", "cut or outside [0, 1]");
    if (!r.F32(&mat.roughness) || !Unit(mat.roughness)) return r.Error(m + ".roughness", "cut or outside [0, 1]");
    for (float& e : mat.emissive)
      if (!r.F32(&e) || !std::isfinite(e) || e < 0) return r.Error(m + ".emissive", "cut, negative or not finite");
    uint8_t alpha, flags;
    if (!r.U8(&alpha) || alpha > 2) return r.Error(m + ".alpha_mode", "cut or not 0, 1 or 2");
    mat.alpha_mode = Material::Alpha(alpha);
    if (!r.F32(&mat.alpha_cutoff) || !std::isfinite(mat.alpha_cutoff) || mat.alpha_cutoff < 0)
      return r.Error(m + ".alpha_cutoff", "cut, negative or not finite");
    if (!r.U8(&flags) || (flags & ~(kMaterialDoubleSided | kMaterialBaseColorTexture)) != 0)
      return r.Error(m + ".flags", "cut or reserved bits set");
    mat.double_sided = (flags & kMaterialDoubleSided) != 0;
    mat.base_color_texture = (flags & kMaterialBaseColorTexture) != 0;
    out->materials.push_back(std::move(mat));
  }
  uint64_t parts = 0;
  if (!r.Varint(&parts) || parts == 0 || parts > kMaxParts || parts > vertex_count)
    return r.Error("PART.part_count", "missing, 0, or above " + std::to_string(std::min<uint64_t>(kMaxParts, vertex_count)));
  if (parts * 3 > r.remaining()) return r.Error("PART.part_count", std::to_string(parts) + " parts do not fit the chunk");
  uint64_t next = 0;
  for (uint64_t k = 0; k < parts; ++k) {
    const std::string e = "PART.part[" + std::to_string(k) + "]";
    InputPart p;
    uint64_t count = 0, material = 0;
    if (!Name(&r, &p.name)) return r.Error(e + ".name", "cut");
    if (!r.Varint(&count) || count == 0 || count > vertex_count - next)
      return r.Error(e + ".vertex_count", "cut, 0, or past the input's " + std::to_string(vertex_count) + " vertices");
    if (!r.Varint(&material) || material > materials)
      return r.Error(e + ".material", "cut or above the " + std::to_string(materials) + " materials");
    p.first_vertex = uint32_t(next);
    p.vertex_count = uint32_t(count);
    p.material = int(material) - 1;
    next += count;
    out->parts.push_back(std::move(p));
  }
  if (next != vertex_count)
    return r.Error("PART.part", "the parts hold " + std::to_string(next) + " of the input's " + std::to_string(vertex_count) + " vertices");
  if (r.remaining() != 0) return r.Error("PART", std::to_string(r.remaining()) + " bytes after the last part");
  return Status::Ok();
}

void GroupTrianglesByPart(std::vector<Triangle>* triangles, std::vector<InputPart>* parts) {
  if (parts->empty()) return;
  auto part_of = [&](uint32_t v) {
    // Parts are in vertex order: the last whose first vertex is at most v.
    auto it = std::upper_bound(parts->begin(), parts->end(), v, [](uint32_t x, const InputPart& p) { return x < p.first_vertex; });
    return size_t(it - parts->begin()) - 1;
  };
  std::vector<uint32_t> count(parts->size() + 1, 0);
  std::vector<uint32_t> which(triangles->size());
  for (size_t t = 0; t < triangles->size(); ++t) ++count[(which[t] = uint32_t(part_of((*triangles)[t][0]))) + 1];
  for (size_t k = 1; k < count.size(); ++k) count[k] += count[k - 1];
  for (size_t k = 0; k < parts->size(); ++k) (*parts)[k].first_triangle = count[k], (*parts)[k].triangle_count = count[k + 1] - count[k];
  std::vector<Triangle> sorted(triangles->size());
  for (size_t t = 0; t < triangles->size(); ++t) sorted[count[which[t]]++] = (*triangles)[t];
  triangles->swap(sorted);
}

}  // namespace meshwave
