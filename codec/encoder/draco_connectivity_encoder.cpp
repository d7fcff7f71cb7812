#include "draco_connectivity_encoder.h"

#include <cmath>

#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>

#include "../common/vertex_order.h"

namespace meshwave {

Result<std::vector<uint8_t>> EncodeDraco(uint32_t vertex_count, const std::vector<Triangle>& triangles, bool with_index,
                                         int speed) {
  draco::Mesh mesh;
  mesh.set_num_points(vertex_count);
  draco::GeometryAttribute ga;
  ga.Init(draco::GeometryAttribute::POSITION, nullptr, 3, draco::DT_FLOAT32, false, 12, 0);
  const int id = mesh.AddAttribute(ga, true, vertex_count);
  for (uint32_t v = 0; v < vertex_count; ++v) {
    const float p[3] = {with_index ? float(v) : 0.f, 0.f, 0.f};
    mesh.attribute(id)->SetAttributeValue(draco::AttributeValueIndex(v), p);
  }
  for (const Triangle& t : triangles) {
    draco::Mesh::Face f;
    for (int k = 0; k < 3; ++k) f[k] = draco::PointIndex(t[size_t(k)]);
    mesh.AddFace(f);
  }
  draco::Encoder encoder;
  encoder.SetEncodingMethod(draco::MESH_EDGEBREAKER_ENCODING);
  // Speed 0 predicts the index attribute best. Without indices the positions
  // are constant: speed 3 keeps the valence edgebreaker (so the same face
  // order), and they are not predicted at all (not the constrained
  // multi-parallelogram of speed 0 or the plain one of speed 3, which have
  // nothing to predict here): fewer bytes and a faster decode (bench/RESULTS.md).
  if (speed < 0) speed = with_index ? 0 : 3;
  encoder.SetSpeedOptions(speed, speed);
  if (!with_index) encoder.SetAttributePredictionScheme(draco::GeometryAttribute::POSITION, draco::PREDICTION_NONE);
  // Indices up to vertex_count - 1 come back exactly when the step is below 1/2.
  int bits = 1;
  while (bits < 30 && double((1u << bits) - 1) < 2.0 * double(vertex_count)) ++bits;
  encoder.SetAttributeQuantization(draco::GeometryAttribute::POSITION, with_index ? bits : 1);
  draco::EncoderBuffer buffer;
  const draco::Status s = encoder.EncodeMeshToBuffer(mesh, &buffer);
  if (!s.ok()) return Status(StatusCode::kInvalidData, "Draco connectivity encoding: " + s.error_msg_string());
  return std::vector<uint8_t>(buffer.data(), buffer.data() + buffer.size());
}

Result<EncodedConnectivity> EncodeConnectivity(uint32_t vertex_count, const std::vector<Triangle>& triangles,
                                               bool with_index) {
  const uint32_t tri_count = uint32_t(triangles.size());
  Result<std::vector<uint8_t>> indexed = EncodeDraco(vertex_count, triangles, true);
  if (!indexed.ok()) return indexed.status();
  Result<DecodedConnectivity> with = DecodeConnectivity(indexed->data(), indexed->size(), vertex_count, tri_count, true,
                                                        "Draco connectivity check");
  if (!with.ok()) return Status(StatusCode::kInvalidData, "Draco does not keep this connectivity: " + with.status().message());
  EncodedConnectivity out;
  out.input_vertex = with->original_index;
  Result<std::vector<uint8_t>> plain = EncodeDraco(vertex_count, triangles, false);
  if (!plain.ok()) return plain.status();
  Result<DecodedConnectivity> without = DecodeConnectivity(plain->data(), plain->size(), vertex_count, tri_count, false,
                                                           "Draco connectivity check");
  if (!without.ok()) return Status(StatusCode::kInvalidData, "Draco does not keep this connectivity: " + without.status().message());
  if (with_index) {
    if (without->triangles == with->triangles) {
      out.order = EncodeVertexOrder(with->triangles, with->original_index);
      std::vector<uint32_t> check;
      if (!DecodeVertexOrder(out.order.data(), out.order.size(), 0, with->triangles, vertex_count, "vertex order check", &check).ok() ||
          check != with->original_index)
        return Status(StatusCode::kInvalidData, "encode: the vertex order does not decode to itself");
      out.order_stream = true;
      out.bytes = std::move(*plain);
    } else {
      out.bytes = std::move(*indexed);  // Draco's order depends on the positions: the indices go inside
    }
    out.decoded = std::move(*with);
    return out;
  }
  if (without->triangles != with->triangles) {  // the order depends on more than connectivity: send the indices
    out.bytes = std::move(*indexed);
    out.decoded = std::move(*with);
    out.decoded.original_index.clear();
    return out;
  }
  out.bytes = std::move(*plain);
  out.decoded = std::move(*without);
  return out;
}

}  // namespace meshwave
