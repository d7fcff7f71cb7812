// Where the bytes of ORIG's unweld table (format-spec 4) go on seamed glTF
// inputs: each input vertex's prepared vertex, the input triangles coded again
// through the prepared mesh (to keep their order), and the copy ranks of seam
// corners. The estimate for an unweld table that codes only what differs.
// Usage: meshwave_unweld_estimate MESH.gltf ...   (two frames are enough)
#include <algorithm>
#include <cstdio>
#include "meshwave/io.h"
#include "meshwave/prepare.h"
#include "../codec/common/location_model.h"
#include "../codec/common/range_coder.h"
namespace mw = meshwave;
int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    auto in = mw::ReadAnimation(argv[i]);
    if (!in.ok()) { std::printf("%s\n", in.status().ToString().c_str()); return 1; }
    in->positions.resize(size_t(in->vertex_count) * 3 * 2);
    auto pr = mw::PrepareAnimation(*in);
    if (!pr.ok()) { printf("%s\n", pr.status().ToString().c_str()); continue; }
    const auto& itv = pr->input_to_vertex; const auto& it = pr->input_triangles;
    mw::UnweldModels m;
    size_t part[3];
    { mw::RangeEncoder rc; int64_t top = -1; for (uint32_t v : itv) { mw::EncodeExpGolomb(rc, m.map_unary, mw::ZigZag(int64_t(v) - (top + 1))); top = std::max<int64_t>(top, v); } part[0] = rc.Finish().size(); }
    const mw::UnweldContext ctx = mw::MakeUnweldContext(pr->vertex_count, pr->triangles, itv);
    { mw::RangeEncoder rc; int64_t last = 0;
      for (auto& t : it) { const uint32_t p[3] = {itv[t[0]], itv[t[1]], itv[t[2]]};
        mw::EncodeExpGolomb(rc, m.first_unary, mw::ZigZag(int64_t(p[0]) - last)); last = p[0];
        const uint32_t* nb = ctx.nb.data() + ctx.nb_begin[p[0]]; const uint32_t degree = ctx.nb_begin[p[0] + 1] - ctx.nb_begin[p[0]];
        for (int c = 1; c < 3; ++c) { const uint32_t at = uint32_t(std::lower_bound(nb, nb + degree, p[c]) - nb); const bool found = at < degree && nb[at] == p[c];
          mw::EncodeExpGolomb(rc, m.ring_unary[c - 1], found ? at : degree); if (!found) mw::EncodeExpGolomb(rc, m.escape_unary, mw::ZigZag(int64_t(p[c]) - int64_t(p[0]))); } }
      part[1] = rc.Finish().size(); }
    { mw::RangeEncoder rc; size_t corners = 0;
      for (auto& t : it) { const uint32_t p[3] = {itv[t[0]], itv[t[1]], itv[t[2]]};
        for (int c = 0; c < 3; ++c) { const uint32_t* copies = ctx.copies.data() + ctx.copy_begin[p[c]]; const uint32_t k = ctx.copy_begin[p[c] + 1] - ctx.copy_begin[p[c]];
          if (k > 1) { ++corners; mw::EncodeExpGolomb(rc, m.rank_unary, uint64_t(std::lower_bound(copies, copies + k, t[size_t(c)]) - copies)); } } }
      part[2] = rc.Finish().size(); printf("  (%zu corners with copies)\n", corners); }
    bool same_order = pr->triangles.size() == it.size();
    for (size_t t = 0; t < it.size() && same_order; ++t) for (int c = 0; c < 3; ++c) same_order &= pr->triangles[t][c] == itv[it[t][c]];
    printf("%s: %u input vertices -> %u prepared, %zu triangles; input_to_vertex %zu B, triangles %zu B, copy ranks %zu B; prepared triangles = input's mapped, same order: %d\n",
           argv[i], in->vertex_count, pr->vertex_count, it.size(), part[0], part[1], part[2], same_order);
  }
}
