// The input's polygons (faces of more than 3 corners, spec 4.9). A reader fans
// a face of corners c_0 .. c_{k-1} into the k - 2 triangles (c_0, c_j, c_{j+1});
// the codec keeps triangles, and the POLY chunk says which of the output's
// triangles make each polygon and which of its corners is the fan's apex c_0,
// so that a decoder gives the faces back as they were read.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "meshwave/animation.h"
#include "meshwave/status.h"

namespace meshwave {

// A polygon of the output, as the encoder knows it: its triangles' indices
// in the output's triangle list in fan order, the j-th being the triangle
// (apex, c_j, c_{j+1}) of corners c_0 = apex, c_1, ... (in any rotation).
struct PolygonFan {
  std::vector<uint32_t> triangles;
  uint32_t apex = 0;
};

// POLY's payload over the output's triangles: polygon_count, then the
// range-coded segment. Each fan is
// coded from its least triangle, growing across its edges through the apex
// (spec 4.9); a fan that way cannot name (another triangle, free and earlier
// in order, holds the edge it would be found by) is left out and counted in
// *left_out. *kept: the fans coded (POLY.polygon_count; with none, write no chunk).
std::vector<uint8_t> EncodePolygons(const std::vector<Triangle>& triangles, const std::vector<PolygonFan>& fans, uint32_t* kept,
                                    uint32_t* left_out);

// The corners of the polygon that `members` (triangle indices) make around
// the vertex `apex` (apex first, then the fan's rim in order), or false when
// they are no open fan around it (each holding the apex once, their rims
// chained into one path).
bool PolygonCorners(const std::vector<Triangle>& triangles, const std::vector<uint32_t>& members, uint32_t apex,
                    std::vector<uint32_t>* corners);

// Reads POLY's payload (`offset`: its position in the stream, for messages)
// for the output's triangles, which it then lists face by face: faces in order
// of their first triangle, each polygon as its fan from the apex, the other
// triangles as they were. corners: each face's corner count (3 for a triangle).
Status DecodePolygons(const uint8_t* data, size_t size, size_t offset, std::vector<Triangle>* triangles,
                      std::vector<uint32_t>* corners);

// A face list that fits `triangles` (each face's corners - 2 triangles, in
// order, the fan of its corners): the faces' corners, flattened; false when it
// does not fit (the triangles are then the faces).
bool FacesFromFans(const std::vector<Triangle>& triangles, const std::vector<uint32_t>& corners, std::vector<uint32_t>* flat);

}  // namespace meshwave
