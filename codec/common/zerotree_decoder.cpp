#include "zerotree.h"

#include <algorithm>
#include <cmath>

namespace meshwave {

std::vector<uint8_t> VertexLevels(const Hierarchy& h) {
  std::vector<uint8_t> levels(h.vertex_count());
  uint8_t j = 0;
  for (uint32_t v = 0; v < h.vertex_count(); ++v) {
    while (v >= h.level_vertices[j]) ++j;
    levels[v] = j;
  }
  return levels;
}

Status DecodeZerotreeBlock(const Hierarchy& h, const std::vector<uint8_t>& levels, LevelBand band, int top_plane,
                           const std::vector<PassSpan>& passes, float offset, ZerotreeWorkspace* ws,
                           std::vector<uint32_t>* out_vertices, std::vector<float>* out_values) {
  const uint32_t n = h.vertex_count();
  out_vertices->clear();
  out_values->clear();
  if (passes.empty() || top_plane < 0) return Status::Ok();
  if (top_plane > kMaxPlanes || passes.size() > size_t(top_plane) + 1)
    return Status(StatusCode::kParseError, "zerotree block: more passes than planes");
  ZerotreeModels m;
  if (ws->significant.size() != n) {
    ws->significant.assign(n, 0);
    ws->significant_children.assign(n, 0);
  }
  uint8_t* significant = ws->significant.data();
  // Significant children per vertex, so that a coefficient's significant
  // siblings (all children of its parent but itself, which is not yet
  // significant when asked) are one load, not a scan of the parent's children.
  uint8_t* significant_children = ws->significant_children.data();
  const uint32_t* tree_parent = h.tree_parent.data();
  std::vector<uint32_t>& lip = ws->lip;
  std::vector<uint32_t>& lis = ws->lis;
  // The significant coefficients in the order they became so, with their
  // magnitudes and signs beside them: the refinement pass walks them in order.
  std::vector<uint32_t>& lsp = ws->lsp;
  std::vector<uint32_t>& mag = ws->mag;
  std::vector<uint8_t>& negative = ws->negative;
  lsp.clear();
  mag.clear();
  negative.clear();
  size_t refined_count = 0;  // the first ones, refined at least once
  InitialZerotreeLists(h, levels, band, &lip, &lis);
  int plane = top_plane;
  for (const PassSpan& span : passes) {
    RangeDecoder rc(span.data, span.size);
    const uint32_t bit = 1u << plane;
    const size_t old_lsp = lsp.size();
    auto become_significant = [&](uint32_t v, int cl) {
      significant[v] = 1;
      mag.push_back(bit);
      negative.push_back(uint8_t(rc.DecodeFlat(m.sign[cl])));
      lsp.push_back(v);
      const uint32_t p = tree_parent[v];
      if (p != UINT32_MAX) significant_children[p] = uint8_t(std::min(significant_children[p] + 1, 2));
    };
    size_t keep = 0;
    for (size_t i = 0; i < lip.size(); ++i) {
      const uint32_t v = lip[i];
      const int cl = ContextLevel(h, levels[v]);
      const uint32_t p = tree_parent[v];
      BitModel& model = p == UINT32_MAX ? m.significance[cl][2][0]
                                        : m.significance[cl][significant[p]][significant_children[p]];
      if (rc.Decode(model))
        become_significant(v, cl);
      else
        lip[keep++] = v;
    }
    lip.resize(keep);
    keep = 0;
    for (size_t i = 0; i < lis.size(); ++i) {
      const uint32_t v = lis[i];
      const int cl = ContextLevel(h, levels[v]);
      if (!rc.Decode(m.descendants[cl][significant[v]])) {
        lis[keep++] = v;
        continue;
      }
      int found = 0;
      for (uint32_t c = h.child_begin[v]; c < h.child_begin[v + 1]; ++c) {
        const uint32_t child = h.child_list[c];
        if (levels[child] >= band.lo) {
          const int ccl = ContextLevel(h, levels[child]);
          if (rc.Decode(m.child_significance[ccl][significant[v]][found < 2 ? found : 2]))
            become_significant(child, ccl), ++found;
          else
            lip.push_back(child);
        }
        if (HasBandDescendants(h, levels, band, child)) lis.push_back(child);
      }
    }
    lis.resize(keep);  // opened sets leave; sets queued in this pass were tested in it
    // Refinement and sign bits are near 1/2: decoded without a branch on them.
    for (size_t i = 0; i < refined_count; ++i) mag[i] |= bit & (0u - uint32_t(rc.DecodeFlat(m.refinement[1])));
    for (size_t i = refined_count; i < old_lsp; ++i)  // significant since the plane before
      mag[i] |= bit & (0u - uint32_t(rc.DecodeFlat(m.refinement[0])));
    refined_count = old_lsp;
    --plane;
  }
  const float step = float(1u << (plane + 1));  // the last decoded plane's weight
  out_vertices->reserve(lsp.size());
  out_values->reserve(lsp.size());
  for (size_t i = 0; i < lsp.size(); ++i) {
    const uint32_t v = lsp[i];
    const float value = float(mag[i]) + offset * step;
    out_vertices->push_back(v);
    out_values->push_back(negative[i] ? -value : value);
    significant[v] = 0;
    if (tree_parent[v] != UINT32_MAX) significant_children[tree_parent[v]] = 0;
  }
  return Status::Ok();
}

Status DecodeZerotreeBlock(const Hierarchy& h, const std::vector<uint8_t>& levels, LevelBand band, int top_plane,
                           const std::vector<PassSpan>& passes, float offset, float* out) {
  ZerotreeWorkspace ws;
  std::vector<uint32_t> vertices;
  std::vector<float> values;
  MESHWAVE_RETURN_IF_ERROR(DecodeZerotreeBlock(h, levels, band, top_plane, passes, offset, &ws, &vertices, &values));
  std::fill(out, out + h.vertex_count(), 0.f);
  for (size_t i = 0; i < vertices.size(); ++i) out[vertices[i]] = values[i];
  return Status::Ok();
}

}  // namespace meshwave
