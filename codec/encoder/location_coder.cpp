#include "location_coder.h"

#include <algorithm>

#include "../common/location_model.h"


namespace meshwave {

std::vector<uint8_t> EncodeLocations(const std::vector<uint32_t>& input_index, const std::vector<SurfaceLocation>& locations,
                                     const std::vector<uint32_t>& reference) {
  LocationModels m;
  RangeEncoder rc;
  for (size_t k = 0; k < locations.size(); ++k) {
    const SurfaceLocation& l = locations[k];
    const uint32_t r = reference[k];
    const int64_t predicted = r == UINT32_MAX ? 0 : int64_t(input_index[r]) + 1;
    EncodeExpGolomb(rc, m.index_unary, ZigZag(int64_t(input_index[k]) - predicted));
    const SurfaceLocation prev = r == UINT32_MAX ? SurfaceLocation() : locations[r];
    rc.Encode(m.located, l.located);
    if (!l.located) continue;
    const bool same = prev.located && l.base_face == prev.base_face;
    rc.Encode(m.same_face, same);
    if (!same) EncodeExpGolomb(rc, m.face_unary, ZigZag(int64_t(l.base_face) - int64_t(prev.base_face)));
    const uint32_t ref_u = same ? prev.u : 0, ref_v = same ? prev.v : 0;
    EncodeExpGolomb(rc, m.coord_unary[same][0], ZigZag(int64_t(l.u) - int64_t(ref_u)));
    EncodeExpGolomb(rc, m.coord_unary[same][1], ZigZag(int64_t(l.v) - int64_t(ref_v)));
  }
  return rc.Finish();
}

std::vector<uint8_t> EncodeUnweld(const std::vector<uint32_t>& input_to_vertex, const std::vector<Triangle>& input_triangles,
                                  uint32_t prepared_count, const std::vector<Triangle>& prepared_triangles) {
  UnweldModels m;
  RangeEncoder rc;
  // Each input vertex's prepared vertex, against the largest so far + 1
  // (CesiumMan: 11.3 kB for the whole table, 11.6 kB against the previous + 1).
  int64_t top = -1;
  for (uint32_t v : input_to_vertex) {
    EncodeExpGolomb(rc, m.map_unary, ZigZag(int64_t(v) - (top + 1)));
    top = std::max<int64_t>(top, v);
  }
  const UnweldContext ctx = MakeUnweldContext(prepared_count, prepared_triangles, input_to_vertex);
  int64_t last = 0;
  for (const Triangle& t : input_triangles) {
    const uint32_t p[3] = {input_to_vertex[t[0]], input_to_vertex[t[1]], input_to_vertex[t[2]]};
    EncodeExpGolomb(rc, m.first_unary, ZigZag(int64_t(p[0]) - last));
    last = p[0];
    const uint32_t* nb = ctx.nb.data() + ctx.nb_begin[p[0]];
    const uint32_t degree = ctx.nb_begin[p[0] + 1] - ctx.nb_begin[p[0]];
    for (int c = 1; c < 3; ++c) {
      const uint32_t at = uint32_t(std::lower_bound(nb, nb + degree, p[c]) - nb);
      const bool found = at < degree && nb[at] == p[c];
      EncodeExpGolomb(rc, m.ring_unary[c - 1], found ? at : degree);
      if (!found) EncodeExpGolomb(rc, m.escape_unary, ZigZag(int64_t(p[c]) - int64_t(p[0])));
    }
    for (int c = 0; c < 3; ++c) {
      const uint32_t* copies = ctx.copies.data() + ctx.copy_begin[p[c]];
      const uint32_t k = ctx.copy_begin[p[c] + 1] - ctx.copy_begin[p[c]];
      if (k > 1) EncodeExpGolomb(rc, m.rank_unary, uint64_t(std::lower_bound(copies, copies + k, t[size_t(c)]) - copies));
    }
  }
  return rc.Finish();
}

}  // namespace meshwave
