// The unweld table by corners (format-spec 4, ORIG flags bit 2): the input's
// vertex list restored without coding its triangles again. The output's
// triangles are the prepared mesh's, in the order the decoder holds them
// (BASE's), each corner the input copy the input's own triangle used there.
#pragma once

#include <cstdint>
#include <vector>

#include "draco_connectivity_encoder.h"
#include "meshwave/animation.h"

namespace meshwave {

// canonical: the prepared mesh as the decoder builds it (prepared numbering).
// Empty when the input's triangles are not exactly the canonical ones, with
// the same orientation (say, triangles preparation dropped or split): then the
// per-triangle table (EncodeUnweld) applies, which also keeps their order.
std::vector<uint8_t> EncodeUnweldByCorners(const std::vector<uint32_t>& input_to_vertex,
                                           const std::vector<Triangle>& input_triangles, uint32_t prepared_count,
                                           const std::vector<Triangle>& canonical);

// ORIG's unweld table for a prepared animation `shape` (its provenance map):
// per triangle (EncodeUnweld) with keep_order or when the input's triangles do
// not allow the corner form, else by corners over the prepared mesh the
// decoder holds: with a map (modes 2, 3) `map_mesh`, the map's Draco mesh of
// shape's triangles (ORIG's, as BuildOrigChunk writes it); without (modes 1, 4)
// `finest`, the hierarchy's finest triangles (hierarchy numbering; vertex_of:
// hierarchy vertex -> Draco vertex, empty for the identity; input_vertex:
// Draco vertex -> prepared vertex).
struct UnweldTable {
  std::vector<uint8_t> bytes;
  bool by_corners = false;  // ORIG flags bit 2
  // The input's vertex and triangle counts the table restores (ORIG's unweld
  // header).
  uint32_t input_vertices = 0, input_triangles = 0;
};
// A shape without a provenance map (preparation changed nothing) gets the
// identity one: with keep_order, the table then carries the input's triangle
// order alone (EncoderSettings::keep_triangle_order).
UnweldTable EncodeUnweldTable(const Animation& shape, bool keep_order, const EncodedConnectivity* map_mesh, const std::vector<Triangle>& finest,
                              const std::vector<uint32_t>& vertex_of, const std::vector<uint32_t>& input_vertex);

}  // namespace meshwave
