#include "polygons.h"

#include <algorithm>
#include <utility>

#include "byte_io.h"
#include "location_model.h"
#include "range_coder.h"

namespace meshwave {
namespace {

constexpr int kUnaryModels = 34;

struct PolygonModels {
  BitModel polygon;               // the triangle starts a polygon
  BitModel extra[kUnaryModels];   // its triangles beyond the second (Exp-Golomb)
  BitModel gap[kUnaryModels];     // each further triangle's index - the previous one's - 1
  BitModel apex[2];               // corner 0?, else corner 1 or 2
};

}  // namespace

std::vector<uint8_t> EncodePolygons(uint32_t triangle_count, const std::vector<PolygonFace>& faces) {
  std::vector<int64_t> face_at(triangle_count, -1);
  std::vector<uint8_t> later(triangle_count, 0);  // a polygon's triangle after its first
  for (size_t i = 0; i < faces.size(); ++i) {
    face_at[faces[i].triangles[0]] = int64_t(i);
    for (size_t j = 1; j < faces[i].triangles.size(); ++j) later[faces[i].triangles[j]] = 1;
  }
  RangeEncoder rc;
  PolygonModels m;
  for (uint32_t t = 0; t < triangle_count; ++t) {
    if (later[t]) continue;
    rc.Encode(m.polygon, face_at[t] >= 0);
    if (face_at[t] < 0) continue;
    const PolygonFace& f = faces[size_t(face_at[t])];
    EncodeExpGolomb(rc, m.extra, f.triangles.size() - 2);
    for (size_t j = 1; j < f.triangles.size(); ++j) EncodeExpGolomb(rc, m.gap, f.triangles[j] - f.triangles[j - 1] - 1);
    rc.Encode(m.apex[0], f.apex_corner != 0);
    if (f.apex_corner != 0) rc.Encode(m.apex[1], f.apex_corner == 2);
  }
  return rc.Finish();
}

bool PolygonCorners(const std::vector<Triangle>& triangles, const PolygonFace& face, std::vector<uint32_t>* corners) {
  corners->clear();
  const size_t k = face.triangles.size();
  if (k < 2 || face.apex_corner > 2) return false;
  const uint32_t apex = triangles[face.triangles[0]][face.apex_corner];
  // Each triangle as (apex, x, y): its rim edge x -> y.
  std::vector<std::pair<uint32_t, uint32_t>> rim(k), by_x(k);
  std::vector<uint32_t> ys(k);
  for (size_t j = 0; j < k; ++j) {
    const Triangle& t = triangles[face.triangles[j]];
    const int at = t[0] == apex ? 0 : t[1] == apex ? 1 : t[2] == apex ? 2 : -1;
    if (at < 0 || (t[0] == apex) + (t[1] == apex) + (t[2] == apex) != 1) return false;
    rim[j] = {t[size_t(at + 1) % 3], t[size_t(at + 2) % 3]};
    by_x[j] = {rim[j].first, uint32_t(j)};
    ys[j] = rim[j].second;
  }
  std::sort(by_x.begin(), by_x.end());
  std::sort(ys.begin(), ys.end());
  for (size_t j = 1; j < k; ++j)
    if (by_x[j].first == by_x[j - 1].first || ys[j] == ys[j - 1]) return false;  // two edges from or to one vertex
  // The chain starts at the one edge whose start is no edge's end.
  size_t start = k;
  for (size_t j = 0; j < k; ++j)
    if (!std::binary_search(ys.begin(), ys.end(), rim[j].first)) {
      if (start != k) return false;
      start = j;
    }
  if (start == k) return false;  // a closed fan: no rim to cut
  corners->push_back(apex);
  corners->push_back(rim[start].first);
  size_t j = start, visited = 0;
  for (;;) {
    corners->push_back(rim[j].second);
    ++visited;
    auto next = std::lower_bound(by_x.begin(), by_x.end(), std::make_pair(rim[j].second, uint32_t(0)));
    if (next == by_x.end() || next->first != rim[j].second) break;
    j = next->second;
  }
  if (visited != k) {
    corners->clear();
    return false;  // more than one chain
  }
  return true;
}

Status DecodePolygons(const uint8_t* data, size_t size, size_t offset, uint32_t polygon_count, std::vector<Triangle>* triangles,
                      std::vector<uint32_t>* corners) {
  ByteReader at(data, size, offset);
  const uint32_t n = uint32_t(triangles->size());
  RangeDecoder rc(data, size);
  PolygonModels m;
  std::vector<uint8_t> later(n, 0);
  std::vector<PolygonFace> faces;
  std::vector<int64_t> face_at(n, -1);
  for (uint32_t t = 0; t < n; ++t) {
    if (later[t] || !rc.Decode(m.polygon)) continue;
    if (faces.size() == polygon_count)
      return at.Error("POLY.faces", "more polygons than POLY.polygon_count " + std::to_string(polygon_count));
    PolygonFace f;
    f.triangles.push_back(t);
    uint64_t extra;
    if (!DecodeExpGolomb(rc, m.extra, &extra) || extra + 2 > uint64_t(n - t))
      return at.Error("POLY.faces", "polygon at triangle " + std::to_string(t) + ": more triangles than are left");
    for (uint64_t j = 0; j < extra + 1; ++j) {
      uint64_t gap;
      if (!DecodeExpGolomb(rc, m.gap, &gap) || gap >= uint64_t(n) - f.triangles.back() - 1)
        return at.Error("POLY.faces", "polygon at triangle " + std::to_string(t) + ": a triangle past the last");
      const uint32_t next = f.triangles.back() + 1 + uint32_t(gap);
      if (later[next]) return at.Error("POLY.faces", "triangle " + std::to_string(next) + " in two polygons");
      later[next] = 1;
      f.triangles.push_back(next);
    }
    f.apex_corner = rc.Decode(m.apex[0]) ? 1u + uint32_t(rc.Decode(m.apex[1])) : 0u;
    face_at[t] = int64_t(faces.size());
    faces.push_back(std::move(f));
  }
  if (faces.size() != polygon_count)
    return at.Error("POLY.faces", std::to_string(faces.size()) + " polygons, POLY.polygon_count says " + std::to_string(polygon_count));
  std::vector<Triangle> out;
  out.reserve(n);
  corners->clear();
  std::vector<uint32_t> c;
  for (uint32_t t = 0; t < n; ++t) {
    if (face_at[t] < 0) {
      if (later[t]) continue;
      out.push_back((*triangles)[t]);
      corners->push_back(3);
      continue;
    }
    if (!PolygonCorners(*triangles, faces[size_t(face_at[t])], &c))
      return at.Error("POLY.faces", "the polygon at triangle " + std::to_string(t) + " is no open fan of its triangles");
    for (size_t j = 1; j + 1 < c.size(); ++j) out.push_back({c[0], c[j], c[j + 1]});
    corners->push_back(uint32_t(c.size()));
  }
  triangles->swap(out);
  return Status::Ok();
}

bool FacesFromFans(const std::vector<Triangle>& triangles, const std::vector<uint32_t>& corners, std::vector<uint32_t>* flat) {
  flat->clear();
  size_t t = 0;
  for (uint32_t c : corners) {
    if (c < 3 || t + (c - 2) > triangles.size()) return false;
    const Triangle& first = triangles[t++];
    flat->insert(flat->end(), first.begin(), first.end());
    for (uint32_t j = 3; j < c; ++j) {
      const Triangle& next = triangles[t++];
      if (next[0] != first[0] || next[1] != flat->back()) return false;
      flat->push_back(next[2]);
    }
  }
  return t == triangles.size();
}

}  // namespace meshwave
