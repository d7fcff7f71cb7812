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

// A polygon of the output: its triangles' indices in the output's triangle
// list, ascending, and the corner (0-2) of the first that is the apex.
struct PolygonFace {
  std::vector<uint32_t> triangles;
  uint32_t apex_corner = 0;
};

// The range-coded segment of POLY for faces of `triangle_count` triangles
// (faces in increasing order of their first triangle, none sharing one).
std::vector<uint8_t> EncodePolygons(uint32_t triangle_count, const std::vector<PolygonFace>& faces);

// The corners of the polygon that `face` makes of `triangles` (apex first, then
// the fan's rim in order), or false when its triangles are no open fan around
// the apex (each holding the apex once, their rims chained into one path).
bool PolygonCorners(const std::vector<Triangle>& triangles, const PolygonFace& face, std::vector<uint32_t>* corners);

// Reads the segment (`offset`: its position in the stream, for messages) for
// the output's triangles, which it then lists face by face: faces in order of
// their first triangle, each polygon as its fan from the apex, the other
// triangles as they were. corners: each face's corner count (3 for a triangle).
// `polygon_count` must be the number of polygons the segment gives.
Status DecodePolygons(const uint8_t* data, size_t size, size_t offset, uint32_t polygon_count, std::vector<Triangle>* triangles,
                      std::vector<uint32_t>* corners);

// A face list that fits `triangles` (each face's corners - 2 triangles, in
// order, the fan of its corners): the faces' corners, flattened; false when it
// does not fit (the triangles are then the faces).
bool FacesFromFans(const std::vector<Triangle>& triangles, const std::vector<uint32_t>& corners, std::vector<uint32_t>* flat);

}  // namespace meshwave
