#include "orig_chunk_parse.h"

#include <algorithm>
#include <cmath>

#include "../common/location_model.h"
#include "../common/range_coder.h"
#include "draco_connectivity.h"

namespace meshwave {

// Counts after subdivision (Euler): V' = V + E, E' = 2E + 3F, F' = 4F.
bool LevelCounts(uint64_t v, uint64_t e, uint64_t f, uint32_t levels, uint64_t limit, std::vector<uint64_t>* out) {
  out->push_back(v);
  for (uint32_t j = 0; j < levels; ++j) {
    v += e;
    e = 2 * e + 3 * f;
    f = 4 * f;
    if (v > limit) return false;
    out->push_back(v);
  }
  return true;
}

namespace {

Status ParseMap(ByteReader& r, uint32_t frames, uint32_t levels, uint32_t base_faces, uint64_t max_vertices, OrigData* o) {
  uint32_t tri_count, draco_size;
  if (!r.U32(&o->vertex_count) || !r.U32(&tri_count) || !r.U32(&draco_size)) return r.Error("ORIG", "truncated");
  if (o->vertex_count == 0) return r.Error("ORIG.vertex_count", "0");
  if (o->vertex_count > max_vertices)
    return Status(StatusCode::kLimitExceeded, "ORIG.vertex_count " + std::to_string(o->vertex_count) + " at byte " +
                                                  std::to_string(r.offset()) + ": above the vertex limit " + std::to_string(max_vertices));
  if (tri_count == 0 || tri_count > 4 * uint64_t(o->vertex_count) + 16)
    return r.Error("ORIG.triangle_count", "implausible for the vertex count");
  if (draco_size > r.remaining()) return r.Error("ORIG.draco_size", "larger than the chunk");
  Result<DecodedConnectivity> conn = DecodeConnectivity(r.cursor(), draco_size, o->vertex_count, tri_count, false, "ORIG.draco");
  if (!conn.ok()) return conn.status();
  r.Skip(draco_size);
  uint8_t bits;
  uint32_t loc_size;
  if (!r.U8(&bits) || !r.U32(&loc_size)) return r.Error("ORIG.locations", "truncated");
  if (bits > 16) return r.Error("ORIG.location_bits", "must be at most 16");
  if (loc_size > r.remaining()) return r.Error("ORIG.location_size", "larger than the chunk");
  o->location_bits = uint32_t(bits) + levels;
  const int64_t one = int64_t(1) << o->location_bits;
  RangeDecoder rc(r.cursor(), loc_size);
  r.Skip(loc_size);
  LocationModels m;
  o->locations.resize(o->vertex_count);
  uint32_t unlocated = 0;
  const std::vector<uint32_t> reference = LocationReferences(o->vertex_count, conn->triangles);
  o->input_index.resize(o->vertex_count);
  std::vector<uint8_t> seen(o->vertex_count, 0);
  for (uint32_t k = 0; k < o->vertex_count; ++k) {
    OrigData::Loc& l = o->locations[k];
    const uint32_t ref = reference[k];
    const OrigData::Loc prev = ref == UINT32_MAX ? OrigData::Loc{false, 0, 0, 0} : o->locations[ref];
    uint64_t zi;
    if (!DecodeExpGolomb(rc, m.index_unary, &zi)) return r.Error("ORIG.locations.index", "bad index delta");
    const int64_t index = (ref == UINT32_MAX ? 0 : int64_t(o->input_index[ref]) + 1) + UnZigZag(zi);
    if (index < 0 || index >= int64_t(o->vertex_count) || seen[size_t(index)])
      return r.Error("ORIG.locations.index", "vertex indices are not a permutation");
    seen[size_t(index)] = 1;
    o->input_index[k] = uint32_t(index);
    l.located = rc.Decode(m.located);
    if (!l.located) {
      ++unlocated;
      continue;
    }
    const bool same = rc.Decode(m.same_face);
    if (same && !prev.located) return r.Error("ORIG.locations", "same-face flag without a previous vertex");
    l.face = prev.face;
    if (!same) {
      uint64_t z;
      if (!DecodeExpGolomb(rc, m.face_unary, &z)) return r.Error("ORIG.locations", "bad face delta");
      const int64_t f = int64_t(prev.face) + UnZigZag(z);
      if (f < 0 || f >= int64_t(base_faces)) return r.Error("ORIG.locations", "base face out of range");
      l.face = uint32_t(f);
    }
    const int64_t ref_u = same ? prev.u : 0, ref_v = same ? prev.v : 0;
    uint64_t zu, zv;
    if (!DecodeExpGolomb(rc, m.coord_unary[same][0], &zu) || !DecodeExpGolomb(rc, m.coord_unary[same][1], &zv))
      return r.Error("ORIG.locations", "bad coordinate");
    const int64_t u = ref_u + UnZigZag(zu), v = ref_v + UnZigZag(zv);
    if (u < 0 || v < 0 || u + v > one) return r.Error("ORIG.locations", "barycentric coordinate out of range");
    l.u = uint32_t(u);
    l.v = uint32_t(v);
  }
  o->triangles.resize(conn->triangles.size());
  for (size_t t = 0; t < conn->triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) o->triangles[t][size_t(k)] = o->input_index[conn->triangles[t][size_t(k)]];
  const uint64_t raw = uint64_t(unlocated) * frames * 3;
  if (raw > r.remaining() / 4) return r.Error("ORIG.raw", "shorter than the unlocated vertices need");
  o->raw.resize(size_t(raw));  // at most the chunk's bytes / 4
  for (float& x : o->raw)
    if (!r.F32(&x) || !std::isfinite(x)) return r.Error("ORIG.raw", "not a finite number");
  float cstep;
  if (!r.F32(&cstep)) return r.Error("ORIG.correction_step", "truncated");
  if (!(cstep >= 0) || !std::isfinite(cstep)) return r.Error("ORIG.correction_step", "must be 0 or positive");
  if (cstep > 0) {
    uint32_t size;
    if (!r.U32(&size) || size > r.remaining()) return r.Error("ORIG.corrections", "size beyond the chunk");
    RangeDecoder cr(r.cursor(), size);
    r.Skip(size);
    CorrectionModels cm;
    o->corrections.assign(size_t(o->vertex_count) * 3, 0.f);
    for (uint32_t k = 0; k < o->vertex_count; ++k)
      for (int j = 0; j < 3; ++j) {
        uint64_t z;
        if (!DecodeExpGolomb(cr, cm.unary[j], &z)) return r.Error("ORIG.corrections", "bad value");
        o->corrections[size_t(o->input_index[k]) * 3 + size_t(j)] = float(double(UnZigZag(z)) * cstep);
      }
    o->correction_neighbor = CorrectionNeighbors(o->vertex_count, o->triangles);
  }
  return Status::Ok();
}

// by_corners (flags bit 2): the triangles are the prepared ones, each corner's copy coded.
Status ParseUnweld(ByteReader& r, uint32_t prepared_count, const std::vector<Triangle>& prepared_triangles,
                   uint64_t max_vertices, bool by_corners, OrigData* o) {
  uint32_t n, tris, size;
  if (!r.U32(&n) || !r.U32(&tris) || !r.U32(&size)) return r.Error("ORIG.unweld", "truncated");
  if (n == 0) return r.Error("ORIG.unweld.vertex_count", "0");
  if (n > max_vertices)
    return Status(StatusCode::kLimitExceeded, "ORIG.unweld.vertex_count " + std::to_string(n) + " at byte " + std::to_string(r.offset()) +
                                                  ": above the vertex limit " + std::to_string(max_vertices));
  if (tris > 4 * uint64_t(n) + 16) return r.Error("ORIG.unweld.triangle_count", "implausible for the vertex count");
  if (size != r.remaining()) return r.Error("ORIG.unweld.size", "does not match the chunk");
  RangeDecoder rc(r.cursor(), size);
  UnweldModels m;
  o->input_to_vertex.resize(n);
  int64_t top = -1;  // the largest prepared vertex so far
  for (uint32_t& v : o->input_to_vertex) {
    uint64_t z;
    if (!DecodeExpGolomb(rc, m.map_unary, &z)) return r.Error("ORIG.unweld.map", "bad delta");
    const int64_t x = top + 1 + UnZigZag(z);
    if (x < 0 || x >= int64_t(prepared_count)) return r.Error("ORIG.unweld.map", "vertex out of range");
    v = uint32_t(x);
    top = std::max(top, x);
  }
  const UnweldContext ctx = MakeUnweldContext(prepared_count, prepared_triangles, o->input_to_vertex);
  if (by_corners) {
    if (tris != prepared_triangles.size())
      return r.Error("ORIG.unweld.triangle_count", std::to_string(tris) + ", the prepared mesh has " +
                                                       std::to_string(prepared_triangles.size()));
    o->input_triangles.resize(tris);
    for (size_t t = 0; t < prepared_triangles.size(); ++t)
      for (int c = 0; c < 3; ++c) {
        const uint32_t p = prepared_triangles[t][size_t(c)];
        if (p >= prepared_count) return r.Error("ORIG.unweld.corners", "a prepared vertex out of range");
        const uint32_t k = ctx.copy_begin[p + 1] - ctx.copy_begin[p];
        if (k == 0) return r.Error("ORIG.unweld.corners", "a corner whose prepared vertex no input vertex maps to");
        uint64_t rank = 0;
        if (k > 1 && (!DecodeExpGolomb(rc, m.rank_unary, &rank) || rank >= k))
          return r.Error("ORIG.unweld.corners", "copy rank out of range");
        o->input_triangles[t][size_t(c)] = ctx.copies[ctx.copy_begin[p] + size_t(rank)];  // rank < k
      }
    r.Skip(size);
    o->has_unweld = true;
    return Status::Ok();
  }
  // Triangles, through the prepared mesh (format-spec 4.3).
  o->input_triangles.resize(tris);
  int64_t last = 0;
  for (Triangle& t : o->input_triangles) {
    uint64_t z;
    if (!DecodeExpGolomb(rc, m.first_unary, &z)) return r.Error("ORIG.unweld.triangles", "bad first corner");
    const int64_t first = last + UnZigZag(z);
    if (first < 0 || first >= int64_t(prepared_count)) return r.Error("ORIG.unweld.triangles", "first corner out of range");
    last = first;
    uint32_t p[3] = {uint32_t(first), 0, 0};
    const uint32_t degree = ctx.nb_begin[p[0] + 1] - ctx.nb_begin[p[0]];
    for (int c = 1; c < 3; ++c) {
      uint64_t at;
      if (!DecodeExpGolomb(rc, m.ring_unary[c - 1], &at) || at > degree)
        return r.Error("ORIG.unweld.triangles", "neighbour index out of range");
      if (at < degree) {
        p[c] = ctx.nb[ctx.nb_begin[p[0]] + size_t(at)];  // at < degree
        continue;
      }
      if (!DecodeExpGolomb(rc, m.escape_unary, &z)) return r.Error("ORIG.unweld.triangles", "bad corner");
      const int64_t x = first + UnZigZag(z);
      if (x < 0 || x >= int64_t(prepared_count)) return r.Error("ORIG.unweld.triangles", "corner out of range");
      p[c] = uint32_t(x);
    }
    for (int c = 0; c < 3; ++c) {
      const uint32_t k = ctx.copy_begin[p[c] + 1] - ctx.copy_begin[p[c]];
      if (k == 0) return r.Error("ORIG.unweld.triangles", "a corner whose prepared vertex no input vertex maps to");
      uint64_t rank = 0;
      if (k > 1 && (!DecodeExpGolomb(rc, m.rank_unary, &rank) || rank >= k))
        return r.Error("ORIG.unweld.triangles", "copy rank out of range");
      t[size_t(c)] = ctx.copies[ctx.copy_begin[p[c]] + size_t(rank)];  // rank < k
    }
  }
  r.Skip(size);
  o->has_unweld = true;
  return Status::Ok();
}

}  // namespace

Status ParseOrig(const ChunkRef& c, const uint8_t* file, uint32_t frames, uint32_t levels, uint32_t base_count,
                 uint32_t base_faces, bool mode_one, uint64_t max_vertices, const std::vector<Triangle>& input_mesh,
                 OrigData* o) {
  ByteReader r(file + c.offset, c.size, c.offset);
  uint8_t flags;
  if (!r.U8(&flags)) return r.Error("ORIG.flags", "truncated");
  if (flags & ~7u) return r.Error("ORIG.flags", "reserved bits set");
  if ((flags & 6) == 4) return r.Error("ORIG.flags", "the corner form (bit 2) without an unweld table (bit 1)");
  if (mode_one == bool(flags & 1)) return r.Error("ORIG.flags", mode_one ? "no map in mode 1" : "modes 2 and 3 need the map");
  if (flags & 1) {
    MESHWAVE_RETURN_IF_ERROR(ParseMap(r, frames, levels, base_faces, max_vertices, o));
    o->has_map = true;
  }
  if (flags & 2)
    MESHWAVE_RETURN_IF_ERROR(ParseUnweld(r, o->has_map ? o->vertex_count : base_count, o->has_map ? o->triangles : input_mesh,
                                         max_vertices, flags & 4, o));
  if (r.remaining() != 0) return r.Error("ORIG", "unexpected bytes at the end");
  return Status::Ok();
}

}  // namespace meshwave
