#include "peers.h"

#include <meshoptimizer.h>
#include <zstd.h>

#include "meshwave/topology.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

namespace peers {
namespace {

double Now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

uint32_t ZigZag(int32_t x) { return (uint32_t(x) << 1) ^ uint32_t(x >> 31); }
int32_t UnZigZag(uint32_t z) { return int32_t(z >> 1) ^ -int32_t(z & 1); }

bool Zstd(const std::vector<uint8_t>& in, std::vector<uint8_t>* out) {
  ZSTD_CCtx* c = ZSTD_createCCtx();
  ZSTD_CCtx_setParameter(c, ZSTD_c_compressionLevel, 19);
  ZSTD_CCtx_setParameter(c, ZSTD_c_enableLongDistanceMatching, 1);
  out->resize(ZSTD_compressBound(in.size()));
  const size_t n = ZSTD_compress2(c, out->data(), out->size(), in.data(), in.size());
  ZSTD_freeCCtx(c);
  if (ZSTD_isError(n)) return false;
  out->resize(n);
  return true;
}

bool Unzstd(const std::vector<uint8_t>& in, size_t size, std::vector<uint8_t>* out) {
  out->resize(size);
  ZSTD_DCtx* d = ZSTD_createDCtx();
  ZSTD_DCtx_setParameter(d, ZSTD_d_windowLogMax, 31);
  const size_t n = ZSTD_decompressDCtx(d, out->data(), size, in.data(), in.size());
  ZSTD_freeDCtx(d);
  return !ZSTD_isError(n) && n == size;
}

void PutLane(uint8_t* vertex, int d, size_t lane, uint32_t x) {
  if (lane == 2) {
    const uint16_t y = uint16_t(x);
    std::memcpy(vertex + size_t(d) * 2, &y, 2);
  } else {
    std::memcpy(vertex + size_t(d) * 4, &x, 4);
  }
}

uint32_t GetLane(const uint8_t* vertex, int d, size_t lane) {
  if (lane == 2) {
    uint16_t y;
    std::memcpy(&y, vertex + size_t(d) * 2, 2);
    return y;
  }
  uint32_t x;
  std::memcpy(&x, vertex + size_t(d) * 4, 4);
  return x;
}

}  // namespace

std::string Name(DeltaCoder c) {
  switch (c) {
    case DeltaCoder::kZstd: return "quantize-delta-zstd";
    case DeltaCoder::kMeshopt: return "meshopt";
    case DeltaCoder::kMeshoptZstd: return "meshopt-zstd";
  }
  return "?";
}

bool RunDeltaPeer(const meshwave::Animation& a, int bits, DeltaCoder coder, PeerResult* r, meshwave::Animation* decoded) {
  const size_t n = a.vertex_count, frames = a.frame_count(), count = n * frames * 3;
  float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (size_t i = 0; i < count; ++i) lo[i % 3] = std::min(lo[i % 3], a.positions[i]), hi[i % 3] = std::max(hi[i % 3], a.positions[i]);
  const double levels = double((1u << bits) - 1);
  double scale[3];
  for (int d = 0; d < 3; ++d) scale[d] = hi[d] > lo[d] ? levels / (double(hi[d]) - lo[d]) : 1.0;
  const double t0 = Now();
  std::vector<int32_t> q(count);
  for (size_t i = 0; i < count; ++i) q[i] = int32_t(std::lround((double(a.positions[i]) - lo[i % 3]) * scale[i % 3]));
  // Deltas: frame 0 as is, then frame t - frame t-1 (exact, so the error is the quantizer's).
  std::vector<uint32_t> z(count);
  for (size_t i = 0; i < count; ++i) z[i] = ZigZag(i < n * 3 ? q[i] : q[i] - q[i - n * 3]);
  // Header (box, bits) and the triangles, stored once.
  std::vector<uint8_t> file(sizeof(lo) + sizeof(hi) + 1);
  std::memcpy(file.data(), lo, sizeof(lo));
  std::memcpy(file.data() + sizeof(lo), hi, sizeof(hi));
  file.back() = uint8_t(bits);
  std::vector<uint32_t> indices;
  for (const meshwave::Triangle& t : a.triangles) indices.insert(indices.end(), t.begin(), t.end());
  std::vector<uint8_t> payload;
  size_t index_bytes = 0;
  const size_t lane = bits <= 15 ? 2 : 4, stride = 4 * lane;
  std::vector<size_t> frame_bytes;
  if (coder == DeltaCoder::kZstd) {
    // Axis-planar, then byte planes (all low bytes first).
    const int planes = bits + 1 > 16 ? 3 : bits + 1 > 8 ? 2 : 1;
    payload.resize(indices.size() * 4);
    std::memcpy(payload.data(), indices.data(), payload.size());
    index_bytes = payload.size();
    for (int plane = 0; plane < planes; ++plane)
      for (int d = 0; d < 3; ++d)
        for (size_t f = 0; f < frames; ++f)
          for (size_t v = 0; v < n; ++v) payload.push_back(uint8_t(z[(f * n + v) * 3 + size_t(d)] >> (8 * plane)));
  } else {
    std::vector<uint8_t> ib(meshopt_encodeIndexBufferBound(indices.size(), n));
    ib.resize(meshopt_encodeIndexBuffer(ib.data(), ib.size(), indices.data(), indices.size()));
    index_bytes = ib.size();
    payload = ib;
    // Per frame, 4 lanes per vertex (meshoptimizer wants a multiple of 4 bytes;
    // the pad lane is constant): uint16 lanes while the zigzag deltas fit.
    std::vector<uint8_t> vb(n * stride, 0);
    std::vector<uint8_t> enc(meshopt_encodeVertexBufferBound(n, stride));
    for (size_t f = 0; f < frames; ++f) {
      for (size_t v = 0; v < n; ++v)
        for (int d = 0; d < 3; ++d) PutLane(vb.data() + v * stride, d, lane, z[(f * n + v) * 3 + size_t(d)]);
      const size_t m = meshopt_encodeVertexBuffer(enc.data(), enc.size(), vb.data(), n, stride);
      if (m == 0) return false;
      frame_bytes.push_back(m);
      payload.insert(payload.end(), enc.begin(), enc.begin() + ptrdiff_t(m));
    }
  }
  const size_t raw_payload = payload.size();
  if (coder != DeltaCoder::kMeshopt) {
    std::vector<uint8_t> packed;
    if (!Zstd(payload, &packed)) return false;
    payload = std::move(packed);
  }
  // Sizes a real file would carry: payload size, index bytes, per-frame sizes (4 bytes each).
  r->bytes = file.size() + 12 + payload.size() + frame_bytes.size() * 4;
  r->encode_s = Now() - t0;

  // Decode.
  const double t1 = Now();
  std::vector<uint8_t> raw;
  if (coder != DeltaCoder::kMeshopt) {
    if (!Unzstd(payload, raw_payload, &raw)) return false;
  } else {
    raw = payload;
  }
  std::vector<uint32_t> zd(count), tri(indices.size());
  if (coder == DeltaCoder::kZstd) {
    std::memcpy(tri.data(), raw.data(), index_bytes);
    const int planes = bits + 1 > 16 ? 3 : bits + 1 > 8 ? 2 : 1;
    size_t at = index_bytes;
    for (int plane = 0; plane < planes; ++plane)
      for (int d = 0; d < 3; ++d)
        for (size_t f = 0; f < frames; ++f)
          for (size_t v = 0; v < n; ++v) zd[(f * n + v) * 3 + size_t(d)] |= uint32_t(raw[at++]) << (8 * plane);
  } else {
    if (meshopt_decodeIndexBuffer(tri.data(), tri.size(), 4, raw.data(), index_bytes) != 0) return false;
    size_t at = index_bytes;
    std::vector<uint8_t> vb(n * stride);
    for (size_t f = 0; f < frames; ++f) {
      if (meshopt_decodeVertexBuffer(vb.data(), n, stride, raw.data() + at, frame_bytes[f]) != 0) return false;
      at += frame_bytes[f];
      for (size_t v = 0; v < n; ++v)
        for (int d = 0; d < 3; ++d) zd[(f * n + v) * 3 + size_t(d)] = GetLane(vb.data() + v * stride, d, lane);
    }
  }
  decoded->vertex_count = uint32_t(n);
  decoded->frame_rate = a.frame_rate;
  decoded->triangles.resize(a.triangles.size());
  for (size_t t = 0; t < tri.size(); ++t) decoded->triangles[t / 3][t % 3] = tri[t];
  decoded->positions.resize(count);
  std::vector<int32_t> qd(count);
  for (size_t i = 0; i < count; ++i) {
    qd[i] = UnZigZag(zd[i]) + (i < n * 3 ? 0 : qd[i - n * 3]);
    decoded->positions[i] = float(double(qd[i]) / scale[i % 3] + lo[i % 3]);
  }
  r->decode_s = Now() - t1;
  // meshoptimizer's index codec may rotate a triangle's corners (winding kept).
  if (!meshwave::SameTriangleSet(decoded->triangles, a.triangles)) {
    std::fprintf(stderr, "%s: the triangles did not round-trip\n", Name(coder).c_str());
    return false;
  }
  return true;
}

}  // namespace peers
