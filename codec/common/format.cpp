#include "format.h"

#include <algorithm>
#include <cmath>

#include "location_model.h"
#include "vertex_hierarchy.h"

namespace meshwave {

std::string FourCCName(uint32_t type) {
  std::string s;
  for (int i = 0; i < 4; ++i) {
    const char c = char((type >> (8 * i)) & 0xFF);
    s += (c >= 32 && c < 127) ? c : '?';
  }
  return s;
}

void WriteSequenceHeader(const SequenceHeader& h, ByteWriter* w) {
  w->U8(uint8_t(h.mode));
  w->U8(uint8_t(h.temporal_filter));
  w->U8(uint8_t(h.spatial_filter));
  w->U8(uint8_t((h.spatial_high_bands ? 1 : 0) | (h.frame_rate_known ? 2 : 0) | (h.global_frame_low_band ? 4 : 0) |
                    (h.period ? 8 : 0)));
  w->U8(h.temporal_levels);
  w->U8(h.spatial_levels);
  w->U8(h.level_split);
  w->U16(h.gop_size);
  w->U32(h.frame_count);
  w->U32(h.input_vertex_count);
  w->F64(h.frame_rate);
  w->F64(h.start_time);
  w->F32(h.step);
  for (float c : h.center) w->F32(c);
  w->F32(h.reconstruction_offset);
  if (h.period) w->U16(h.period);
  for (float x : h.weights) w->F32(x);
}

Status ReadSequenceHeader(ByteReader* r, SequenceHeader* h) {
  uint8_t mode, tf, sf, flags;
  if (!r->U8(&mode) || !r->U8(&tf) || !r->U8(&sf) || !r->U8(&flags)) return r->Error("HEAD", "truncated");
  if (mode < 1 || mode > 4) return r->Error("HEAD.mode", "must be 1..4, is " + std::to_string(mode));
  if (tf > 2) return r->Error("HEAD.temporal_filter", "must be 0..2, is " + std::to_string(tf));
  if (sf > 2) return r->Error("HEAD.spatial_filter", "must be 0..2, is " + std::to_string(sf));
  if (flags & ~15u) return r->Error("HEAD.flags", "reserved bits set");
  h->mode = CodecMode(mode);
  h->temporal_filter = TemporalFilter(tf);
  h->spatial_filter = SpatialFilter(sf);
  h->spatial_high_bands = flags & 1;
  h->frame_rate_known = flags & 2;
  h->global_frame_low_band = flags & 4;
  if (!r->U8(&h->temporal_levels) || !r->U8(&h->spatial_levels) || !r->U8(&h->level_split) || !r->U16(&h->gop_size) ||
      !r->U32(&h->frame_count) || !r->U32(&h->input_vertex_count) || !r->F64(&h->frame_rate) ||
      !r->F64(&h->start_time) || !r->F32(&h->step) || !r->F32(&h->center[0]) || !r->F32(&h->center[1]) ||
      !r->F32(&h->center[2]) || !r->F32(&h->reconstruction_offset))
    return r->Error("HEAD", "truncated");
  if (h->temporal_levels > 10) return r->Error("HEAD.temporal_levels", "must be at most 10");
  const bool vertex_mode = h->mode == CodecMode::kVertexHierarchy;
  if (h->spatial_levels > (vertex_mode ? kMaxVertexLevels : 8))
    return r->Error("HEAD.spatial_levels", vertex_mode ? "must be at most 32 in mode 4" : "must be at most 8");
  if (vertex_mode && (!h->spatial_high_bands || h->spatial_filter != SpatialFilter::kLinear))
    return r->Error("HEAD.flags", "mode 4 needs spatial_high_bands set and spatial_filter 0");
  if (h->mode == CodecMode::kTemporal && h->spatial_levels != 0)
    return r->Error("HEAD.spatial_levels", "must be 0 in mode 1");
  if (h->level_split > h->spatial_levels) return r->Error("HEAD.level_split", "must be at most spatial_levels");
  if (h->gop_size == 0) return r->Error("HEAD.gop_size", "must be at least 1");
  if (h->frame_count == 0) return r->Error("HEAD.frame_count", "must be at least 1");
  if (!(h->frame_rate > 0) || !std::isfinite(h->frame_rate)) return r->Error("HEAD.frame_rate", "must be positive");
  if (!std::isfinite(h->start_time)) return r->Error("HEAD.start_time", "must be finite");
  if (!(h->step > 0) || !std::isfinite(h->step)) return r->Error("HEAD.step", "must be positive and finite");
  for (float c : h->center)
    if (!std::isfinite(c)) return r->Error("HEAD.center", "must be finite");
  if (!(h->reconstruction_offset >= 0 && h->reconstruction_offset < 1))
    return r->Error("HEAD.reconstruction_offset", "must be in [0, 1)");
  h->period = 0;
  if (flags & 8) {
    if (!r->U16(&h->period)) return r->Error("HEAD.period", "truncated");
    if (h->period == 0 || h->period >= h->gop_size)
      return r->Error("HEAD.period", "must be 1 .. gop_size - 1 (" + std::to_string(h->gop_size - 1) + "), is " +
                                         std::to_string(h->period));
  }
  h->weights.resize(h->weight_count());
  for (float& x : h->weights)
    if (!r->F32(&x)) return r->Error("HEAD.weights", "truncated");
  for (float x : h->weights)
    if (!(x > 0) || !std::isfinite(x)) return r->Error("HEAD.weights", "must be positive and finite");
  if (r->remaining() != 0) return r->Error("HEAD", "unexpected bytes after the weights");
  return Status::Ok();
}

void WriteChunk(uint32_t type, const std::vector<uint8_t>& payload, ByteWriter* out) {
  out->U32(type);
  out->U32(uint32_t(payload.size()));
  out->Bytes(payload);
  uint8_t t[4];
  for (int i = 0; i < 4; ++i) t[i] = uint8_t(type >> (8 * i));
  out->U32(Crc32c(payload.data(), payload.size(), Crc32c(t, 4)));
}

void WriteToc(const std::vector<uint64_t>& sizes, ByteWriter* w) {
  w->Varint(sizes.size());
  for (uint64_t s : sizes) w->Varint(s);
}

Status ReadToc(ByteReader* r, uint32_t expected_gops, std::vector<uint64_t>* sizes) {
  uint64_t n;
  if (!r->Varint(&n)) return r->Error("TOC_.gop_count", "truncated");
  if (n != expected_gops) return r->Error("TOC_.gop_count", std::to_string(n) + " GOPs, HEAD implies " + std::to_string(expected_gops));
  sizes->resize(size_t(n));  // n == expected_gops, a u32
  for (uint64_t& s : *sizes)
    if (!r->Varint(&s) || s < 12 || s > (uint64_t(1) << 40)) return r->Error("TOC_.gop_size", "missing or out of range");
  if (r->remaining() != 0) return r->Error("TOC_", "unexpected bytes at the end");
  return Status::Ok();
}

Status CheckTocGopSize(const std::vector<uint64_t>& sizes, size_t gop, uint64_t declared_length, uint64_t chunk_offset) {
  if (gop < sizes.size() && sizes[gop] == declared_length + 12) return Status::Ok();
  return Status(StatusCode::kParseError,
                "chunk GOP_.length at byte " + std::to_string(chunk_offset) + ": " + std::to_string(declared_length + 12) +
                    " bytes, but TOC_ gives GOP " + std::to_string(gop) + " " +
                    (gop < sizes.size() ? std::to_string(sizes[gop]) : std::string("no entry")) +
                    ": TOC_ does not match the GOP_ chunk (corrupt data)");
}

namespace {

// Adaptive models of the GOP pass table.
struct GopTableModels {
  static constexpr int kGroups = 4, kPassContexts = 12;
  BitModel top[kGroups][34];
  BitModel kept[kGroups][34];
  BitModel first_layer[kGroups][34];
  BitModel next_layer[34];
  BitModel size[kPassContexts][34];
  static int Group(uint32_t g) { return g < kGroups ? int(g) : kGroups - 1; }
  static int Pass(size_t i) { return i < kPassContexts ? int(i) : kPassContexts - 1; }
};

}  // namespace

std::vector<GopPass> GopStreamOrder(const std::vector<std::vector<GopPassEntry>>& block_passes) {
  struct Key {
    uint32_t layer, block, pass, size;
  };
  std::vector<Key> keys;
  for (uint32_t b = 0; b < block_passes.size(); ++b)
    for (uint32_t i = 0; i < block_passes[b].size(); ++i) keys.push_back({block_passes[b][i].layer, b, i, block_passes[b][i].size});
  std::sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) {
    if (a.layer != b.layer) return a.layer < b.layer;
    if (a.block != b.block) return a.block < b.block;
    return a.pass < b.pass;
  });
  std::vector<GopPass> out;
  out.reserve(keys.size());
  for (const Key& k : keys) out.push_back({k.block, k.size});
  return out;
}

// The table: per block, in block order, with the previous block of the same
// level group as reference (G blocks back):
//   top plane + 1 (zigzag delta), passes kept (when the top plane is not -1),
//   then per pass its layer (the first as a zigzag delta from the reference
//   block's first layer, the others as the increase over the previous pass)
//   and its size.
namespace {

// Walks the table in coding order, handing each value and the models it is
// coded with to code(models, value): the writer and the size bound share it.
template <class Code>
void WalkGopTable(uint32_t frame_count, const std::vector<int8_t>& top_plane,
                  const std::vector<std::vector<GopPassEntry>>& block_passes, GopTableModels& m, Code&& code) {
  const uint32_t groups = frame_count ? uint32_t(top_plane.size() / (size_t(frame_count) * 3)) : 1;
  std::vector<int64_t> prev_top(groups, 0), prev_layer(groups, 0);
  for (size_t b = 0; b < top_plane.size(); ++b) {
    const uint32_t grp = uint32_t(b % groups);
    const int mg = GopTableModels::Group(grp);
    const int64_t t = int64_t(top_plane[b]) + 1;
    code(m.top[mg], ZigZag(t - prev_top[grp]));
    prev_top[grp] = t;
    if (t == 0) continue;
    const std::vector<GopPassEntry>& passes = block_passes[b];
    code(m.kept[mg], passes.size());
    for (size_t i = 0; i < passes.size(); ++i) {
      if (i == 0) {
        code(m.first_layer[mg], ZigZag(int64_t(passes[0].layer) - prev_layer[grp]));
        prev_layer[grp] = passes[0].layer;
      } else {
        code(m.next_layer, passes[i].layer - passes[i - 1].layer);
      }
      code(m.size[GopTableModels::Pass(i)], passes[i].size);
    }
  }
}

uint32_t VarintBytes(uint64_t v) {
  uint32_t n = 1;
  while (v >= 0x80) v >>= 7, ++n;
  return n;
}

}  // namespace

void WriteGopHeader(const GopHeader& g, ByteWriter* w) {
  w->Varint(g.first_frame);
  w->Varint(g.frame_count);
  GopTableModels m;
  RangeEncoder rc;
  WalkGopTable(g.frame_count, g.top_plane, g.block_passes, m,
               [&](BitModel* models, uint64_t x) { EncodeExpGolomb(rc, models, x); });
  const std::vector<uint8_t> table = rc.Finish();
  w->Varint(table.size());
  w->Bytes(table);
}

uint64_t GopHeaderBound(uint32_t first_frame, uint32_t frame_count, const std::vector<int8_t>& top_plane,
                        const std::vector<std::vector<GopPassEntry>>& block_passes) {
  GopTableModels m;
  uint64_t bits = 0;
  WalkGopTable(frame_count, top_plane, block_passes, m, [&](BitModel*, uint64_t x) { bits += ExpGolombBits(x); });
  const uint64_t table = bits / 8 + 2;
  return table + VarintBytes(first_frame) + VarintBytes(frame_count) + VarintBytes(table);
}

Status ReadGopHeader(ByteReader* r, uint32_t max_frames, uint32_t level_groups, GopHeader* g) {
  uint64_t first, count, table_size;
  if (!r->Varint(&first) || !r->Varint(&count)) return r->Error("GOP_.frames", "truncated");
  if (count == 0 || count > max_frames) return r->Error("GOP_.frame_count", "must be 1..gop_size");
  if (first > UINT32_MAX - count) return r->Error("GOP_.first_frame", "out of range");
  g->first_frame = uint32_t(first);
  g->frame_count = uint32_t(count);
  if (!r->Varint(&table_size)) return r->Error("GOP_.table_size", "truncated");
  if (table_size > r->remaining()) return r->Error("GOP_.table_size", "larger than the chunk");
  const size_t blocks = size_t(count) * 3 * level_groups;
  g->top_plane.assign(blocks, -1);
  g->block_passes.assign(blocks, {});
  RangeDecoder rc(r->cursor(), size_t(table_size));
  GopTableModels m;
  std::vector<int64_t> prev_top(level_groups, 0), prev_layer(level_groups, 0);
  for (size_t b = 0; b < blocks; ++b) {
    const uint32_t grp = uint32_t(b % level_groups);
    const int mg = GopTableModels::Group(grp);
    uint64_t z;
    if (!DecodeExpGolomb(rc, m.top[mg], &z)) return r->Error("GOP_.top_plane", "bad value");
    const int64_t t = prev_top[grp] + UnZigZag(z);
    if (t < 0 || t > kMaxPlanes)
      return r->Error("GOP_.top_plane", "block " + std::to_string(b) + ": must be -1.." + std::to_string(kMaxPlanes - 1));
    prev_top[grp] = t;
    g->top_plane[b] = int8_t(t - 1);
    if (t == 0) continue;
    uint64_t kept;
    if (!DecodeExpGolomb(rc, m.kept[mg], &kept) || kept > uint64_t(t))
      return r->Error("GOP_.pass_count", "block " + std::to_string(b) + ": more passes than planes");
    std::vector<GopPassEntry>& passes = g->block_passes[b];
    passes.resize(size_t(kept));
    for (size_t i = 0; i < passes.size(); ++i) {
      int64_t layer;
      if (i == 0) {
        if (!DecodeExpGolomb(rc, m.first_layer[mg], &z)) return r->Error("GOP_.pass.layer", "bad value");
        layer = prev_layer[grp] + UnZigZag(z);
        prev_layer[grp] = layer;
      } else {
        if (!DecodeExpGolomb(rc, m.next_layer, &z)) return r->Error("GOP_.pass.layer", "bad value");
        layer = int64_t(passes[i - 1].layer) + int64_t(std::min<uint64_t>(z, kMaxLayer + 1));
      }
      if (layer < 0 || layer > int64_t(kMaxLayer))
        return r->Error("GOP_.pass.layer", "block " + std::to_string(b) + ": must be 0.." + std::to_string(kMaxLayer));
      uint64_t size;
      if (!DecodeExpGolomb(rc, m.size[GopTableModels::Pass(i)], &size)) return r->Error("GOP_.pass.size", "bad value");
      if (size > UINT32_MAX) return r->Error("GOP_.pass.size", "out of range");
      passes[i] = {uint32_t(layer), uint32_t(size)};
    }
  }
  r->Skip(size_t(table_size));
  g->passes = GopStreamOrder(g->block_passes);
  return Status::Ok();
}

}  // namespace meshwave
