#include "format.h"

#include <cmath>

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
  w->U8(uint8_t((h.spatial_high_bands ? 1 : 0) | (h.frame_rate_known ? 2 : 0) | (h.global_frame_low_band ? 4 : 0)));
  w->U8(h.temporal_levels);
  w->U8(h.spatial_levels);
  w->U16(h.gop_size);
  w->U32(h.frame_count);
  w->U32(h.input_vertex_count);
  w->F64(h.frame_rate);
  w->F64(h.start_time);
  w->F32(h.step);
  for (float c : h.center) w->F32(c);
  w->F32(h.reconstruction_offset);
  for (float x : h.weights) w->F32(x);
}

Status ReadSequenceHeader(ByteReader* r, SequenceHeader* h) {
  uint8_t mode, tf, sf, flags;
  if (!r->U8(&mode) || !r->U8(&tf) || !r->U8(&sf) || !r->U8(&flags)) return r->Error("HEAD", "truncated");
  if (mode < 1 || mode > 3) return r->Error("HEAD.mode", "must be 1, 2 or 3, is " + std::to_string(mode));
  if (tf > 2) return r->Error("HEAD.temporal_filter", "must be 0..2, is " + std::to_string(tf));
  if (sf > 2) return r->Error("HEAD.spatial_filter", "must be 0..2, is " + std::to_string(sf));
  if (flags & ~7u) return r->Error("HEAD.flags", "reserved bits set");
  h->mode = CodecMode(mode);
  h->temporal_filter = TemporalFilter(tf);
  h->spatial_filter = SpatialFilter(sf);
  h->spatial_high_bands = flags & 1;
  h->frame_rate_known = flags & 2;
  h->global_frame_low_band = flags & 4;
  if (!r->U8(&h->temporal_levels) || !r->U8(&h->spatial_levels) || !r->U16(&h->gop_size) ||
      !r->U32(&h->frame_count) || !r->U32(&h->input_vertex_count) || !r->F64(&h->frame_rate) ||
      !r->F64(&h->start_time) || !r->F32(&h->step) || !r->F32(&h->center[0]) || !r->F32(&h->center[1]) ||
      !r->F32(&h->center[2]) || !r->F32(&h->reconstruction_offset))
    return r->Error("HEAD", "truncated");
  if (h->temporal_levels > 10) return r->Error("HEAD.temporal_levels", "must be at most 10");
  if (h->spatial_levels > 8) return r->Error("HEAD.spatial_levels", "must be at most 8");
  if (h->mode == CodecMode::kTemporal && h->spatial_levels != 0)
    return r->Error("HEAD.spatial_levels", "must be 0 in mode 1");
  if (h->gop_size == 0) return r->Error("HEAD.gop_size", "must be at least 1");
  if (h->frame_count == 0) return r->Error("HEAD.frame_count", "must be at least 1");
  if (!(h->frame_rate > 0) || !std::isfinite(h->frame_rate)) return r->Error("HEAD.frame_rate", "must be positive");
  if (!std::isfinite(h->start_time)) return r->Error("HEAD.start_time", "must be finite");
  if (!(h->step > 0) || !std::isfinite(h->step)) return r->Error("HEAD.step", "must be positive and finite");
  for (float c : h->center)
    if (!std::isfinite(c)) return r->Error("HEAD.center", "must be finite");
  if (!(h->reconstruction_offset >= 0 && h->reconstruction_offset < 1))
    return r->Error("HEAD.reconstruction_offset", "must be in [0, 1)");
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
  sizes->resize(n);
  for (uint64_t& s : *sizes)
    if (!r->Varint(&s) || s < 12 || s > (uint64_t(1) << 40)) return r->Error("TOC_.gop_size", "missing or out of range");
  if (r->remaining() != 0) return r->Error("TOC_", "unexpected bytes at the end");
  return Status::Ok();
}

void WriteGopHeader(const GopHeader& g, ByteWriter* w) {
  w->Varint(g.first_frame);
  w->Varint(g.frame_count);
  for (int8_t t : g.top_plane) w->U8(uint8_t(t + 1));
  w->Varint(g.passes.size());
  for (const GopPass& p : g.passes) {
    w->Varint(p.block);
    w->Varint(p.size);
  }
}

Status ReadGopHeader(ByteReader* r, uint32_t max_frames, GopHeader* g) {
  uint64_t first, count, passes;
  if (!r->Varint(&first) || !r->Varint(&count)) return r->Error("GOP_.frames", "truncated");
  if (count == 0 || count > max_frames) return r->Error("GOP_.frame_count", "must be 1..gop_size");
  if (first > UINT32_MAX - count) return r->Error("GOP_.first_frame", "out of range");
  g->first_frame = uint32_t(first);
  g->frame_count = uint32_t(count);
  const size_t blocks = size_t(count) * 3;
  g->top_plane.resize(blocks);
  for (size_t b = 0; b < blocks; ++b) {
    uint8_t t;
    if (!r->U8(&t)) return r->Error("GOP_.top_plane", "truncated");
    if (t > kMaxPlanes) return r->Error("GOP_.top_plane", "must be at most " + std::to_string(kMaxPlanes));
    g->top_plane[b] = int8_t(int(t) - 1);
  }
  if (!r->Varint(&passes)) return r->Error("GOP_.pass_count", "truncated");
  if (passes > blocks * kMaxPlanes || passes * 2 > r->remaining())
    return r->Error("GOP_.pass_count", "more passes than the chunk can hold");
  g->passes.resize(passes);
  std::vector<uint32_t> per_block(blocks, 0);
  for (GopPass& p : g->passes) {
    uint64_t block, size;
    if (!r->Varint(&block) || !r->Varint(&size)) return r->Error("GOP_.pass", "truncated");
    if (block >= blocks) return r->Error("GOP_.pass.block", "out of range");
    if (++per_block[block] > uint32_t(g->top_plane[block] + 1))
      return r->Error("GOP_.pass.block", "more passes than planes for block " + std::to_string(block));
    if (size > r->remaining()) return r->Error("GOP_.pass.size", "larger than the chunk");
    p.block = uint32_t(block);
    p.size = uint32_t(size);
  }
  return Status::Ok();
}

}  // namespace meshwave
