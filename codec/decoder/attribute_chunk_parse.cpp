#include "attribute_chunk_parse.h"

#include <cmath>
#include <cstring>
#include <string>

#include <draco/compression/decode.h>
#include <draco/point_cloud/point_cloud.h>

#include "../common/attribute_format.h"
#include "../common/byte_io.h"

namespace meshwave {
namespace {

// Draco sizes its buffers from counts in its own header: those are checked
// first, so that what it allocates is bounded by vertex_count x components.
// The layout is that of a sequential point cloud without metadata (spec 4.7):
// "DRACO", version (2 bytes), geometry type 0, method 0, flags u16 0,
// num_points i32, one attributes decoder, one attribute (type, data type,
// components, normalized).
Status CheckDracoHeader(ByteReader* r, const uint8_t* d, uint32_t size, uint32_t vertex_count, uint32_t components,
                        const std::string& element) {
  if (size < 21 || std::memcmp(d, "DRACO", 5) != 0) return r->Error(element, "not a Draco stream");
  if (d[7] != 0 || d[8] != 0 || d[9] != 0 || d[10] != 0)
    return r->Error(element, "not a sequential Draco point cloud without metadata");
  int32_t points;
  std::memcpy(&points, d + 11, 4);
  if (points < 0 || uint32_t(points) != vertex_count)
    return r->Error(element, "Draco point cloud of " + std::to_string(points) + " points, needs " + std::to_string(vertex_count));
  if (d[15] != 1 || d[16] != 1) return r->Error(element, "Draco point cloud must hold exactly one attribute");
  if (d[18] != uint8_t(draco::DT_FLOAT32) || d[19] != components)
    return r->Error(element, "Draco attribute is not " + std::to_string(components) + " float32 components");
  return Status::Ok();
}

Status DecodeValues(ByteReader* r, const uint8_t* data, uint32_t size, uint32_t vertex_count, const std::string& element,
                    VertexAttribute* a) {
  MESHWAVE_RETURN_IF_ERROR(CheckDracoHeader(r, data, size, vertex_count, a->components, element));
  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(data), size);
  auto type = draco::Decoder::GetEncodedGeometryType(&buffer);
  if (!type.ok() || type.value() != draco::POINT_CLOUD) return r->Error(element, "not a Draco point cloud");
  draco::Decoder decoder;
  auto decoded = decoder.DecodePointCloudFromBuffer(&buffer);
  if (!decoded.ok()) return r->Error(element, "Draco: " + decoded.status().error_msg_string());
  const draco::PointCloud& pc = *decoded.value();
  if (pc.num_points() != vertex_count || pc.num_attributes() != 1)
    return r->Error(element, "Draco point cloud of " + std::to_string(pc.num_points()) + " points and " +
                                 std::to_string(pc.num_attributes()) + " attributes, needs " +
                                 std::to_string(vertex_count) + " points and 1");
  const draco::PointAttribute* att = pc.attribute(0);
  if (!att || att->num_components() != a->components || att->data_type() != draco::DT_FLOAT32)
    return r->Error(element, "Draco attribute is not " + std::to_string(a->components) + " float32 components");
  a->values.resize(size_t(vertex_count) * a->components);
  for (uint32_t v = 0; v < vertex_count; ++v) {
    if (att->mapped_index(draco::PointIndex(v)).value() >= att->size()) return r->Error(element, "Draco attribute unreadable");
    float* x = a->values.data() + size_t(v) * a->components;
    att->GetMappedValue(draco::PointIndex(v), x);
    for (uint32_t c = 0; c < a->components; ++c)
      if (!std::isfinite(x[c])) return r->Error(element, "value of vertex " + std::to_string(v) + " is not finite");
  }
  return Status::Ok();
}

}  // namespace

Status ParseAttributeChunk(const uint8_t* payload, size_t size, size_t offset, uint32_t vertex_count,
                           const DecodeLimits& limits, AttributeData* out) {
  ByteReader r(payload, size, offset);
  *out = AttributeData();
  uint8_t count;
  if (!r.U8(&count)) return r.Error("ATTR.attribute_count", "truncated");
  if (count > kMaxAttributes) return r.Error("ATTR.attribute_count", std::to_string(count) + " above " + std::to_string(kMaxAttributes));
  if (count > 0 && uint64_t(vertex_count) > limits.max_vertices)
    return Status(StatusCode::kLimitExceeded, "ATTR: " + std::to_string(vertex_count) + " vertices above the vertex limit");
  uint64_t memory = 0;
  for (uint32_t i = 0; i < count; ++i) {
    const std::string at = "ATTR.attribute[" + std::to_string(i) + "]";
    uint8_t name_length, components, bits;
    uint32_t draco_size;
    if (!r.U8(&name_length) || name_length == 0 || name_length > kMaxAttributeNameLength || r.remaining() < name_length)
      return r.Error(at + ".name_length", "missing or out of range");
    VertexAttribute a;
    a.name.assign(reinterpret_cast<const char*>(r.cursor()), name_length);
    r.Skip(name_length);
    if (!ValidAttributeName(a.name)) return r.Error(at + ".name", "not a glTF attribute name (A-Z, 0-9, _)");
    for (const VertexAttribute& b : out->attributes)
      if (b.name == a.name) return r.Error(at + ".name", a.name + " twice");
    if (!r.U8(&components) || components < 1 || components > 4) return r.Error(at + ".components", "missing or not 1-4");
    if (!r.U8(&bits) || bits > kMaxAttributeBits) return r.Error(at + ".bits", "missing or above " + std::to_string(kMaxAttributeBits));
    if (!r.U32(&draco_size) || draco_size > r.remaining()) return r.Error(at + ".draco_size", "missing or past the chunk");
    a.components = components;
    memory += uint64_t(vertex_count) * components * 4;
    if (memory > limits.max_memory_bytes)
      return Status(StatusCode::kLimitExceeded, "ATTR: attribute values above the memory limit");
    const uint8_t* draco = r.cursor();
    MESHWAVE_RETURN_IF_ERROR(DecodeValues(&r, draco, draco_size, vertex_count, at + ".draco", &a));
    r.Skip(draco_size);
    out->attributes.push_back(std::move(a));
  }
  uint8_t has_texture;
  if (!r.U8(&has_texture) || has_texture > 1) return r.Error("ATTR.has_texture", "missing or not 0/1");
  if (has_texture) {
    uint8_t mime_length;
    uint32_t image_size;
    if (!r.U8(&mime_length) || r.remaining() < mime_length) return r.Error("ATTR.texture.mime_length", "truncated");
    std::string mime(reinterpret_cast<const char*>(r.cursor()), mime_length);
    r.Skip(mime_length);
    if (!ValidTextureMime(mime)) return r.Error("ATTR.texture.mime_type", "not image/png or image/jpeg");
    if (!r.U32(&image_size) || image_size == 0 || image_size > r.remaining())
      return r.Error("ATTR.texture.size", "missing, zero or past the chunk");
    out->texture.mime_type = mime;
    out->texture.bytes.assign(r.cursor(), r.cursor() + image_size);
    r.Skip(image_size);
  }
  if (r.remaining() != 0) return r.Error("ATTR", std::to_string(r.remaining()) + " bytes after the last field");
  return Status::Ok();
}

}  // namespace meshwave
