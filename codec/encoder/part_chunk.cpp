#include "part_chunk.h"

#include <cmath>

#include "../common/format.h"
#include "../common/part_format.h"

namespace meshwave {
namespace {

void Name(const std::string& name, ByteWriter* w) {
  // At most 255 bytes; a longer name is cut at a UTF-8 character boundary.
  size_t n = std::min<size_t>(name.size(), kMaxPartNameBytes);
  while (n < name.size() && n > 0 && (uint8_t(name[n]) & 0xC0) == 0x80) --n;
  w->U8(uint8_t(n));
  w->Bytes(reinterpret_cast<const uint8_t*>(name.data()), n);
}

bool Unit(float x) { return std::isfinite(x) && x >= 0 && x <= 1; }

}  // namespace

Result<std::vector<uint8_t>> EncodePartChunk(const Animation& input) {
  if (input.parts.size() < 2 && input.materials.empty()) return std::vector<uint8_t>();
  uint64_t next = 0;
  for (const InputPart& p : input.parts) {
    if (p.first_vertex != next || p.vertex_count == 0) return std::vector<uint8_t>();  // not a tiling: nothing to say
    next += p.vertex_count;
  }
  if (next != input.vertex_count || input.parts.empty()) return std::vector<uint8_t>();
  if (input.parts.size() > kMaxParts || input.materials.size() > kMaxPartMaterials)
    return Status(StatusCode::kInvalidArgument, "PART: " + std::to_string(input.parts.size()) + " parts and " +
                                                    std::to_string(input.materials.size()) + " materials (at most " +
                                                    std::to_string(kMaxParts) + " and " + std::to_string(kMaxPartMaterials) + ")");
  ByteWriter w;
  w.Varint(input.materials.size());
  for (size_t k = 0; k < input.materials.size(); ++k) {
    const Material& m = input.materials[k];
    bool ok = std::isfinite(m.alpha_cutoff) && m.alpha_cutoff >= 0 && uint8_t(m.alpha_mode) <= 2 && Unit(m.metallic) &&
              Unit(m.roughness);
    for (float c : m.base_color) ok = ok && Unit(c);
    for (float e : m.emissive) ok = ok && std::isfinite(e) && e >= 0;
    if (!ok) return Status(StatusCode::kInvalidArgument, "material " + std::to_string(k) + " '" + m.name + "': a factor out of range");
    Name(m.name, &w);
    for (float c : m.base_color) w.F32(c);
    w.F32(m.metallic);
    w.F32(m.roughness);
    for (float e : m.emissive) w.F32(e);
    w.U8(uint8_t(m.alpha_mode));
    w.F32(m.alpha_cutoff);
    w.U8(uint8_t((m.double_sided ? kMaterialDoubleSided : 0) | (m.base_color_texture ? kMaterialBaseColorTexture : 0)));
  }
  w.Varint(input.parts.size());
  for (size_t k = 0; k < input.parts.size(); ++k) {
    const InputPart& p = input.parts[k];
    if (p.material < -1 || p.material >= int(input.materials.size()))
      return Status(StatusCode::kInvalidArgument, "part " + std::to_string(k) + " '" + p.name + "': material " +
                                                      std::to_string(p.material) + " of " + std::to_string(input.materials.size()));
    Name(p.name, &w);
    w.Varint(p.vertex_count);
    w.Varint(uint64_t(p.material + 1));
  }
  return std::move(w.bytes());
}

Status AppendPartChunk(const Animation& input, ByteWriter* prefix, uint64_t* bytes) {
  Result<std::vector<uint8_t>> part = EncodePartChunk(input);
  if (!part.ok()) return part.status();
  const size_t before = prefix->size();
  if (!part->empty()) WriteChunk(kChunkPart, *part, prefix);
  *bytes = prefix->size() - before;
  return Status::Ok();
}

}  // namespace meshwave
