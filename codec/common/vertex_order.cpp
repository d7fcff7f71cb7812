#include "vertex_order.h"

#include <algorithm>

#include "byte_io.h"
#include "location_model.h"
#include "range_coder.h"

namespace meshwave {

std::vector<uint32_t> LatestDecodedNeighbour(const std::vector<Triangle>& triangles, uint32_t n) {
  std::vector<uint32_t> latest(n, UINT32_MAX);
  for (const Triangle& t : triangles)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        const uint32_t v = t[size_t(a)], u = t[size_t(b)];
        if (v < n && u < v && (latest[v] == UINT32_MAX || u > latest[v])) latest[v] = u;
      }
  return latest;
}

namespace {

int64_t Predict(const std::vector<uint32_t>& latest, const std::vector<uint32_t>& index, uint32_t k) {
  if (latest[k] != UINT32_MAX) return int64_t(index[latest[k]]) + 1;
  return k > 0 ? int64_t(index[k - 1]) + 1 : 0;
}

constexpr int kUnaryModels = 34;

}  // namespace

std::vector<uint8_t> EncodeVertexOrder(const std::vector<Triangle>& triangles, const std::vector<uint32_t>& input_index) {
  const uint32_t n = uint32_t(input_index.size());
  const std::vector<uint32_t> latest = LatestDecodedNeighbour(triangles, n);
  RangeEncoder rc;
  BitModel unary[kUnaryModels];
  for (uint32_t k = 0; k < n; ++k)
    EncodeExpGolomb(rc, unary, ZigZag(int64_t(input_index[k]) - Predict(latest, input_index, k)));
  return rc.Finish();
}

Status DecodeVertexOrder(const uint8_t* data, size_t size, size_t offset, const std::vector<Triangle>& triangles, uint32_t n,
                         const std::string& element, std::vector<uint32_t>* input_index) {
  ByteReader at(data, size, offset);
  const std::vector<uint32_t> latest = LatestDecodedNeighbour(triangles, n);
  RangeDecoder rc(data, size);
  BitModel unary[kUnaryModels];
  input_index->assign(n, 0);
  std::vector<uint8_t> seen(n, 0);
  for (uint32_t k = 0; k < n; ++k) {
    uint64_t z;
    if (!DecodeExpGolomb(rc, unary, &z)) return at.Error(element, "residual of vertex " + std::to_string(k) + " too long");
    const int64_t v = Predict(latest, *input_index, k) + UnZigZag(z);
    if (v < 0 || v >= int64_t(n) || seen[size_t(v)])
      return at.Error(element, "vertex " + std::to_string(k) + ": not a permutation of the " + std::to_string(n) + " vertices");
    seen[size_t(v)] = 1;
    (*input_index)[k] = uint32_t(v);
  }
  return Status::Ok();
}

}  // namespace meshwave
