#include "attribute_chunk.h"

#include <draco/compression/encode.h>
#include <draco/point_cloud/point_cloud.h>

#include "../common/attribute_format.h"
#include "../common/byte_io.h"
#include "../common/format.h"

namespace meshwave {
namespace {

Result<std::vector<uint8_t>> EncodeValues(const VertexAttribute& a, uint32_t vertex_count, uint32_t bits) {
  draco::PointCloud pc;
  pc.set_num_points(vertex_count);
  draco::GeometryAttribute ga;
  ga.Init(draco::GeometryAttribute::GENERIC, nullptr, uint8_t(a.components), draco::DT_FLOAT32, false,
          int64_t(4 * a.components), 0);
  const int id = pc.AddAttribute(ga, true, vertex_count);
  for (uint32_t v = 0; v < vertex_count; ++v)
    pc.attribute(id)->SetAttributeValue(draco::AttributeValueIndex(v), a.values.data() + size_t(v) * a.components);
  draco::Encoder encoder;
  encoder.SetEncodingMethod(draco::POINT_CLOUD_SEQUENTIAL_ENCODING);  // keeps the point order
  encoder.SetSpeedOptions(0, 0);
  if (bits > 0) encoder.SetAttributeQuantization(draco::GeometryAttribute::GENERIC, int(bits));
  draco::EncoderBuffer buffer;
  const draco::Status s = encoder.EncodePointCloudToBuffer(pc, &buffer);
  if (!s.ok()) return Status(StatusCode::kInvalidData, "ATTR " + a.name + ": Draco: " + s.error_msg_string());
  return std::vector<uint8_t>(buffer.data(), buffer.data() + buffer.size());
}

}  // namespace

Result<std::vector<uint8_t>> EncodeAttributeChunk(const Animation& input, uint32_t vertex_count,
                                                  const AttributeChunkOptions& options, uint64_t* texture_bytes) {
  *texture_bytes = 0;
  if (options.bits > kMaxAttributeBits)
    return Status(StatusCode::kInvalidArgument, "attribute bits " + std::to_string(options.bits) + " above " +
                                                    std::to_string(kMaxAttributeBits) + " (0: float32 as is)");
  std::vector<const VertexAttribute*> kept;
  for (const VertexAttribute& a : input.attributes) {
    if (!ValidAttributeName(a.name) || a.components < 1 || a.components > 4 ||
        a.values.size() != size_t(vertex_count) * a.components)
      return Status(StatusCode::kInvalidArgument, "attribute '" + a.name + "': " + std::to_string(a.values.size()) +
                                                      " values for " + std::to_string(vertex_count) + " vertices of " +
                                                      std::to_string(a.components) + " components");
    kept.push_back(&a);
  }
  if (kept.size() > kMaxAttributes) kept.resize(kMaxAttributes);
  const bool texture = options.texture && !input.texture.empty() && ValidTextureMime(input.texture.mime_type);
  if (kept.empty() && !texture) return std::vector<uint8_t>();
  ByteWriter w;
  w.U8(uint8_t(kept.size()));
  for (const VertexAttribute* a : kept) {
    Result<std::vector<uint8_t>> draco = EncodeValues(*a, vertex_count, options.bits);
    if (!draco.ok()) return draco.status();
    w.U8(uint8_t(a->name.size()));
    w.Bytes(reinterpret_cast<const uint8_t*>(a->name.data()), a->name.size());
    w.U8(uint8_t(a->components));
    w.U8(uint8_t(options.bits));
    w.U32(uint32_t(draco->size()));
    w.Bytes(*draco);
  }
  w.U8(texture ? 1 : 0);
  if (texture) {
    *texture_bytes = input.texture.bytes.size();
    w.U8(uint8_t(input.texture.mime_type.size()));
    w.Bytes(reinterpret_cast<const uint8_t*>(input.texture.mime_type.data()), input.texture.mime_type.size());
    w.U32(uint32_t(input.texture.bytes.size()));
    w.Bytes(input.texture.bytes);
  }
  return std::move(w.bytes());
}

Status AppendAttributeChunk(const Animation& input, const AttributeChunkOptions& options, ByteWriter* prefix,
                            uint64_t* bytes, uint64_t* texture_bytes) {
  Result<std::vector<uint8_t>> attr = EncodeAttributeChunk(input, input.vertex_count, options, texture_bytes);
  if (!attr.ok()) return attr.status();
  const size_t before = prefix->size();
  if (!attr->empty()) WriteChunk(kChunkAttr, *attr, prefix);
  *bytes = prefix->size() - before;
  return Status::Ok();
}

}  // namespace meshwave
