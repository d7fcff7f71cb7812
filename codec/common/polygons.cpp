#include "polygons.h"

#include <algorithm>
#include <array>
#include <utility>

#include "byte_io.h"
#include "location_model.h"
#include "range_coder.h"

namespace meshwave {
namespace {

constexpr int kUnaryModels = 34;

struct PolygonModels {
  BitModel polygon;              // the triangle starts a polygon
  BitModel extra[kUnaryModels];  // its triangles beyond the second (Exp-Golomb)
  BitModel edge[2];              // the edge of the first triangle the second lies across: 0?, else 1 or 2
  BitModel apex;                 // the apex is that edge's end (else its start)
  BitModel forward;              // each further triangle: past the rim's end (else before its start)
};

// Each directed edge of the triangles with its triangle, sorted: the
// triangles holding a -> b are one range.
class EdgeIndex {
 public:
  explicit EdgeIndex(const std::vector<Triangle>& t) {
    edges_.reserve(t.size() * 3);
    for (uint32_t i = 0; i < t.size(); ++i)
      for (size_t k = 0; k < 3; ++k) edges_.push_back({t[i][k], t[i][(k + 1) % 3], i});
    std::sort(edges_.begin(), edges_.end());
  }
  // The first triangle after `after` that is no polygon's yet and holds a -> b.
  uint32_t Next(uint32_t a, uint32_t b, uint32_t after, const std::vector<uint8_t>& taken) const {
    auto it = std::upper_bound(edges_.begin(), edges_.end(), std::array<uint32_t, 3>{a, b, after});
    for (; it != edges_.end() && (*it)[0] == a && (*it)[1] == b; ++it)
      if (!taken[(*it)[2]]) return (*it)[2];
    return UINT32_MAX;
  }

 private:
  std::vector<std::array<uint32_t, 3>> edges_;
};

// (apex, x, y): triangle t turned so that the apex comes first; false when it holds the apex other than once.
bool AroundApex(const Triangle& t, uint32_t apex, uint32_t* x, uint32_t* y) {
  if ((t[0] == apex) + (t[1] == apex) + (t[2] == apex) != 1) return false;
  const size_t at = t[0] == apex ? 0 : t[1] == apex ? 1 : 2;
  *x = t[(at + 1) % 3], *y = t[(at + 2) % 3];
  return true;
}

// What the segment says of one fan: the edge of its first triangle (0-2), the
// apex bit, and the growth steps; false when the decoder's rule would not find
// these very triangles.
struct FanCode {
  uint32_t edge = 0, apex_bit = 0;
  std::vector<uint8_t> forward;
};
bool CodeFan(const std::vector<Triangle>& t, const EdgeIndex& edges, const std::vector<uint8_t>& taken, const PolygonFan& fan,
             FanCode* code) {
  const std::vector<uint32_t>& f = fan.triangles;
  const size_t p = size_t(std::min_element(f.begin(), f.end()) - f.begin());
  const uint32_t first = f[p], apex = fan.apex;
  uint32_t x, y;
  if (!AroundApex(t[first], apex, &x, &y)) return false;
  // The second: the fan's next triangle (across apex -> y's reverse), else the one before (across x -> apex).
  const bool next = p + 1 < f.size();
  const uint32_t second = next ? f[p + 1] : f[p - 1];
  const uint32_t from = next ? y : apex, to = next ? apex : x;  // the edge of `first` it lies across
  code->edge = t[first][0] == from && t[first][1] == to ? 0 : t[first][1] == from && t[first][2] == to ? 1 : 2;
  if (t[first][code->edge] != from || t[first][(code->edge + 1) % 3] != to) return false;
  code->apex_bit = next ? 1 : 0;  // apex = the edge's end (to) or start (from)
  if (edges.Next(to, from, first, taken) != second) return false;
  // Then forward past the rim's end to the fan's last, then back before the rim's start to its first.
  size_t lo = next ? p : p - 1, hi = next ? p + 1 : p;
  std::vector<uint8_t> local = taken;
  local[first] = local[second] = 1;
  code->forward.clear();
  while (lo > 0 || hi + 1 < f.size()) {
    const bool fwd = hi + 1 < f.size();
    uint32_t rx, ry;
    if (!AroundApex(t[fwd ? f[hi] : f[lo]], apex, &rx, &ry)) return false;
    const uint32_t want = fwd ? f[hi + 1] : f[lo - 1];
    if ((fwd ? edges.Next(apex, ry, first, local) : edges.Next(rx, apex, first, local)) != want) return false;
    local[want] = 1;
    code->forward.push_back(fwd);
    fwd ? ++hi : --lo;
  }
  return true;
}

}  // namespace

std::vector<uint8_t> EncodePolygons(const std::vector<Triangle>& triangles, const std::vector<PolygonFan>& fans, uint32_t* kept,
                                    uint32_t* left_out) {
  *kept = *left_out = 0;
  const uint32_t n = uint32_t(triangles.size());
  std::vector<int64_t> fan_at(n, -1);
  for (size_t i = 0; i < fans.size(); ++i) fan_at[*std::min_element(fans[i].triangles.begin(), fans[i].triangles.end())] = int64_t(i);
  const EdgeIndex edges(triangles);
  std::vector<uint8_t> taken(n, 0);
  RangeEncoder rc;
  PolygonModels m;
  FanCode code;
  for (uint32_t t = 0; t < n; ++t) {
    if (taken[t]) continue;
    const bool polygon = fan_at[t] >= 0 && CodeFan(triangles, edges, taken, fans[size_t(fan_at[t])], &code);
    if (fan_at[t] >= 0 && !polygon) ++*left_out;
    rc.Encode(m.polygon, polygon);
    if (!polygon) continue;
    const PolygonFan& f = fans[size_t(fan_at[t])];
    EncodeExpGolomb(rc, m.extra, f.triangles.size() - 2);
    rc.Encode(m.edge[0], code.edge != 0);
    if (code.edge != 0) rc.Encode(m.edge[1], code.edge == 2);
    rc.Encode(m.apex, int(code.apex_bit));
    for (uint8_t fwd : code.forward) rc.Encode(m.forward, fwd);
    for (uint32_t u : f.triangles) taken[u] = 1;
    ++*kept;
  }
  ByteWriter payload;
  payload.U32(*kept);
  payload.Bytes(rc.Finish());
  return payload.bytes();
}

bool PolygonCorners(const std::vector<Triangle>& triangles, const std::vector<uint32_t>& members, uint32_t apex,
                    std::vector<uint32_t>* corners) {
  corners->clear();
  const size_t k = members.size();
  if (k < 2) return false;
  // Each triangle as (apex, x, y): its rim edge x -> y.
  std::vector<std::pair<uint32_t, uint32_t>> rim(k), by_x(k);
  std::vector<uint32_t> ys(k);
  for (size_t j = 0; j < k; ++j) {
    if (!AroundApex(triangles[members[j]], apex, &rim[j].first, &rim[j].second)) return false;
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

Status DecodePolygons(const uint8_t* data, size_t size, size_t offset, std::vector<Triangle>* triangles,
                      std::vector<uint32_t>* corners) {
  ByteReader at(data, size, offset);
  const std::vector<Triangle>& t = *triangles;
  const uint32_t n = uint32_t(t.size());
  uint32_t polygon_count;
  if (!at.U32(&polygon_count)) return at.Error("POLY.polygon_count", "truncated");
  if (polygon_count == 0 || polygon_count > n / 2)
    return at.Error("POLY.polygon_count", "must be 1 .. half the " + std::to_string(n) + " triangles");
  const EdgeIndex edges(t);
  RangeDecoder rc(at.cursor(), at.remaining());
  PolygonModels m;
  std::vector<uint8_t> taken(n, 0);
  std::vector<std::pair<uint32_t, std::vector<uint32_t>>> faces;  // first triangle, corners
  std::vector<uint32_t> members, c;
  auto fail = [&](uint32_t first, const std::string& why) {
    return at.Error("POLY.faces", "the polygon at triangle " + std::to_string(first) + ": " + why);
  };
  for (uint32_t first = 0; first < n; ++first) {
    if (taken[first] || !rc.Decode(m.polygon)) continue;
    if (faces.size() == polygon_count)
      return at.Error("POLY.faces", "more polygons than POLY.polygon_count " + std::to_string(polygon_count));
    uint64_t extra;
    if (!DecodeExpGolomb(rc, m.extra, &extra) || extra + 2 > uint64_t(n - first)) return fail(first, "more triangles than are left");
    const uint32_t e = rc.Decode(m.edge[0]) ? 1u + uint32_t(rc.Decode(m.edge[1])) : 0u;
    const uint32_t from = t[first][e], to = t[first][(e + 1) % 3];
    taken[first] = 1;
    const uint32_t second = edges.Next(to, from, first, taken);
    if (second == UINT32_MAX) return fail(first, "no free triangle across its edge " + std::to_string(e));
    taken[second] = 1;
    const uint32_t apex = rc.Decode(m.apex) ? to : from;
    members.assign({first, second});
    // The rim so far: the two triangles' (apex, x, y) chained.
    uint32_t x1, y1, x2, y2;
    if (!AroundApex(t[first], apex, &x1, &y1) || !AroundApex(t[second], apex, &x2, &y2) || (y1 != x2 && y2 != x1))
      return fail(first, "no fan around its apex");
    uint32_t rim_start = y1 == x2 ? x1 : x2, rim_end = y1 == x2 ? y2 : y1;
    for (uint64_t j = 0; j < extra; ++j) {
      const bool fwd = rc.Decode(m.forward);
      const uint32_t u = fwd ? edges.Next(apex, rim_end, first, taken) : edges.Next(rim_start, apex, first, taken);
      uint32_t x, y;
      if (u == UINT32_MAX || !AroundApex(t[u], apex, &x, &y)) return fail(first, "no free triangle to grow its fan by");
      taken[u] = 1;
      members.push_back(u);
      (fwd ? rim_end : rim_start) = fwd ? y : x;
    }
    if (!PolygonCorners(t, members, apex, &c)) return fail(first, "no open fan around its apex");
    faces.emplace_back(first, c);
  }
  if (faces.size() != polygon_count)
    return at.Error("POLY.faces", std::to_string(faces.size()) + " polygons, POLY.polygon_count says " + std::to_string(polygon_count));
  // Faces in order of their first triangles.
  std::vector<Triangle> out;
  out.reserve(n);
  corners->clear();
  size_t next_face = 0;
  for (uint32_t u = 0; u < n; ++u) {
    if (next_face < faces.size() && faces[next_face].first == u) {
      const std::vector<uint32_t>& fc = faces[next_face++].second;
      for (size_t j = 1; j + 1 < fc.size(); ++j) out.push_back({fc[0], fc[j], fc[j + 1]});
      corners->push_back(uint32_t(fc.size()));
    } else if (!taken[u]) {
      out.push_back(t[u]);
      corners->push_back(3);
    }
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
