#include "draco_connectivity.h"

#include <cmath>
#include <string>

#include <draco/compression/decode.h>
#include <draco/mesh/mesh.h>

namespace meshwave {

Result<DecodedConnectivity> DecodeConnectivity(const uint8_t* data, size_t size, uint32_t expect_vertices,
                                               uint32_t expect_triangles, bool with_index, const char* element) {
  const std::string where = std::string(element) + ": ";
  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(data), size);
  auto type = draco::Decoder::GetEncodedGeometryType(&buffer);
  if (!type.ok() || type.value() != draco::TRIANGULAR_MESH)
    return Status(StatusCode::kParseError, where + "not a Draco triangle mesh");
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
  if (!decoded.ok()) return Status(StatusCode::kParseError, where + "Draco: " + decoded.status().error_msg_string());
  const draco::Mesh& mesh = *decoded.value();
  // Draco keeps only the points that triangles use: the container's other
  // vertices (isolated ones) come after Draco's, in no triangle.
  const uint32_t points = mesh.num_points();
  if (points == 0 || points > expect_vertices || mesh.num_faces() != expect_triangles)
    return Status(StatusCode::kParseError, where + "Draco mesh has " + std::to_string(points) + " vertices and " +
                                               std::to_string(mesh.num_faces()) + " triangles, the container declares " +
                                               std::to_string(expect_vertices) + " vertices (Draco's at most, the rest isolated) and " +
                                               std::to_string(expect_triangles) + " triangles");
  DecodedConnectivity out;
  out.vertex_count = expect_vertices;
  out.draco_points = points;
  out.triangles.resize(expect_triangles);
  for (uint32_t f = 0; f < expect_triangles; ++f) {
    const auto& face = mesh.face(draco::FaceIndex(f));
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = face[k].value();
      if (v >= points) return Status(StatusCode::kParseError, where + "triangle index out of range");
      out.triangles[f][size_t(k)] = v;
    }
  }
  if (with_index) {
    const draco::PointAttribute* att = mesh.GetNamedAttribute(draco::GeometryAttribute::POSITION);
    if (!att || att->num_components() != 3 || att->data_type() != draco::DT_FLOAT32)
      return Status(StatusCode::kParseError, where + "no vertex index attribute");
    out.original_index.resize(expect_vertices);
    std::vector<uint8_t> seen(expect_vertices, 0);
    for (uint32_t v = 0; v < points; ++v) {
      float p[3];
      if (att->mapped_index(draco::PointIndex(v)).value() >= att->size())
        return Status(StatusCode::kParseError, where + "vertex index attribute unreadable");
      att->GetMappedValue(draco::PointIndex(v), p);
      if (!std::isfinite(p[0]))
        return Status(StatusCode::kParseError, where + "vertex index attribute unreadable");
      const double r = std::round(double(p[0]));
      if (r < 0 || r >= double(expect_vertices) || seen[size_t(r)])
        return Status(StatusCode::kParseError, where + "vertex indices are not a permutation");
      seen[size_t(r)] = 1;
      out.original_index[v] = uint32_t(r);
    }
    // The isolated vertices: the indices no point carries, ascending.
    uint32_t k = points;
    for (uint32_t i = 0; i < expect_vertices; ++i)
      if (!seen[i]) out.original_index[k++] = i;
  }
  return out;
}

}  // namespace meshwave
