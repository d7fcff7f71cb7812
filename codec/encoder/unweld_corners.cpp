#include "unweld_corners.h"

#include <algorithm>
#include <array>
#include <map>

#include "../common/location_model.h"
#include "../common/range_coder.h"
#include "draco_connectivity_encoder.h"
#include "location_coder.h"

namespace meshwave {

std::vector<uint8_t> EncodeUnweldByCorners(const std::vector<uint32_t>& input_to_vertex,
                                           const std::vector<Triangle>& input_triangles, uint32_t prepared_count,
                                           const std::vector<Triangle>& canonical) {
  if (input_triangles.size() != canonical.size()) return {};
  // The input's triangles by their prepared vertices (as a set).
  std::map<std::array<uint32_t, 3>, std::vector<uint32_t>> by_vertices;
  for (uint32_t i = 0; i < input_triangles.size(); ++i) {
    std::array<uint32_t, 3> key;
    for (int c = 0; c < 3; ++c) key[size_t(c)] = input_to_vertex[input_triangles[i][size_t(c)]];
    std::sort(key.begin(), key.end());
    by_vertices[key].push_back(i);
  }
  // Each canonical corner's input copy: the corner of a matching input
  // triangle, turned so that the cycles agree (a flipped one does not match).
  std::vector<Triangle> out(canonical.size());
  for (size_t t = 0; t < canonical.size(); ++t) {
    std::array<uint32_t, 3> key = canonical[t];
    std::sort(key.begin(), key.end());
    auto it = by_vertices.find(key);
    if (it == by_vertices.end() || it->second.empty()) return {};
    const Triangle& in = input_triangles[it->second.back()];
    it->second.pop_back();
    int turn = -1;
    for (int r = 0; r < 3 && turn < 0; ++r) {
      bool same = true;
      for (int c = 0; c < 3; ++c) same &= input_to_vertex[in[size_t((r + c) % 3)]] == canonical[t][size_t(c)];
      if (same) turn = r;
    }
    if (turn < 0) return {};
    for (int c = 0; c < 3; ++c) out[t][size_t(c)] = in[size_t((turn + c) % 3)];
  }
  UnweldModels m;
  RangeEncoder rc;
  int64_t top = -1;  // as the per-triangle table: each input vertex against the largest so far + 1
  for (uint32_t v : input_to_vertex) {
    EncodeExpGolomb(rc, m.map_unary, ZigZag(int64_t(v) - (top + 1)));
    top = std::max<int64_t>(top, v);
  }
  const UnweldContext ctx = MakeUnweldContext(prepared_count, canonical, input_to_vertex);
  for (size_t t = 0; t < canonical.size(); ++t)
    for (int c = 0; c < 3; ++c) {
      const uint32_t p = canonical[t][size_t(c)];
      const uint32_t* copies = ctx.copies.data() + ctx.copy_begin[p];
      const uint32_t k = ctx.copy_begin[p + 1] - ctx.copy_begin[p];
      if (k > 1) EncodeExpGolomb(rc, m.rank_unary, uint64_t(std::lower_bound(copies, copies + k, out[t][size_t(c)]) - copies));
    }
  return rc.Finish();
}

UnweldTable EncodeUnweldTable(const Animation& shape, bool keep_order, const EncodedConnectivity* map_mesh, const std::vector<Triangle>& finest,
                              const std::vector<uint32_t>& vertex_of, const std::vector<uint32_t>& input_vertex) {
  UnweldTable out;
  std::vector<uint32_t> identity;
  if (!shape.has_provenance_map()) {
    identity.resize(shape.vertex_count);
    for (uint32_t v = 0; v < shape.vertex_count; ++v) identity[v] = v;
  }
  const std::vector<uint32_t>& input_to_vertex = shape.has_provenance_map() ? shape.input_to_vertex : identity;
  const std::vector<Triangle>& input_triangles = shape.has_provenance_map() ? shape.input_triangles : shape.triangles;
  out.input_vertices = uint32_t(input_to_vertex.size());
  out.input_triangles = uint32_t(input_triangles.size());
  // The prepared mesh as the decoder builds it, in prepared numbering.
  std::vector<Triangle> canonical;
  if (map_mesh) {  // ParseMap's triangles
    canonical = map_mesh->decoded.triangles;
    for (Triangle& t : canonical)
      for (uint32_t& x : t) x = map_mesh->input_vertex[x];
  } else {  // ParseOrig's input mesh: BASE's finest level in input numbering
    canonical = finest;
    for (Triangle& t : canonical)
      for (uint32_t& x : t) x = input_vertex[vertex_of.empty() ? x : vertex_of[x]];
  }
  if (!keep_order && !canonical.empty()) {
    out.bytes = EncodeUnweldByCorners(input_to_vertex, input_triangles, shape.vertex_count, canonical);
    out.by_corners = !out.bytes.empty();
  }
  if (!out.by_corners) out.bytes = EncodeUnweld(input_to_vertex, input_triangles, shape.vertex_count, shape.triangles);
  return out;
}

}  // namespace meshwave
