// The experiment behind BASE's vertex-order stream (format-spec 3): bytes of
// the input's vertex order coded four ways on each mesh, against Draco
// carrying the indices as positions. bench/RESULTS.md quotes it.
// Usage: meshwave_vertex_order_estimate MESH.obj ...
#include <algorithm>
#include <cstdio>


#include "../codec/common/location_model.h"
#include "../codec/common/range_coder.h"
#include "../codec/common/vertex_order.h"
#include "../codec/encoder/draco_connectivity_encoder.h"
#include "meshwave/io.h"

namespace mw = meshwave;

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    mw::Result<mw::Animation> a = mw::ReadAnimation(argv[i]);
    if (!a.ok()) {
      std::fprintf(stderr, "%s\n", a.status().ToString().c_str());
      return 1;
    }
    const uint32_t n = a->vertex_count;
    mw::Result<mw::EncodedConnectivity> plain = mw::EncodeConnectivity(n, a->triangles, false);
    mw::Result<mw::EncodedConnectivity> indexed = mw::EncodeConnectivity(n, a->triangles, true);
    if (!plain.ok() || !indexed.ok()) return 1;
    const std::vector<uint32_t>& p = indexed->decoded.original_index;
    const std::vector<mw::Triangle>& t = indexed->decoded.triangles;
    const std::vector<uint32_t> latest = mw::LatestDecodedNeighbour(t, n);
    mw::Result<std::vector<uint8_t>> with_indices = mw::EncodeDraco(n, a->triangles, true);
    if (!with_indices.ok()) return 1;
    // variant 0: previous vertex; 1: latest neighbour (the format); 2, 3: three context sets.
    size_t bytes[4];
    for (int variant = 0; variant < 4; ++variant) {
      mw::RangeEncoder rc;
      mw::BitModel unary[4][34];
      int ctx = 0;
      for (uint32_t k = 0; k < n; ++k) {
        const int64_t prev = k ? int64_t(p[k - 1]) + 1 : 0;
        const int64_t pred = variant == 0 || latest[k] == UINT32_MAX ? prev : int64_t(p[latest[k]]) + 1;
        const uint64_t z = mw::ZigZag(int64_t(p[k]) - pred);
        mw::EncodeExpGolomb(rc, unary[variant >= 2 ? ctx : 0], z);
        if (variant == 2) ctx = z == 0 ? 0 : z < 4 ? 1 : z < 64 ? 2 : 3;
        if (variant == 3) ctx = (latest[k] != UINT32_MAX ? 0 : 2) + (z < 4 ? 0 : 1);
      }
      bytes[variant] = rc.Finish().size();
    }
    std::printf("%s: %u vertices; Draco with the indices %zu bytes, without %zu; vertex order: previous vertex %zu, "
                "latest neighbour %zu (the format: %zu), with contexts %zu / %zu\n",
                argv[i], n, with_indices->size(), plain->bytes.size(), bytes[0],
                bytes[1], indexed->order.size(), bytes[2], bytes[3]);
  }
  return 0;
}
