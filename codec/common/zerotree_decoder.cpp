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
    for (std::vector<uint32_t>* list : {&ws->lip, &ws->lis, &ws->lsp, &ws->mag}) list->resize(n);
    ws->negative.resize(n);
  }
  uint8_t* significant = ws->significant.data();
  // Significant children per vertex, so that a coefficient's significant
  // siblings (all children of its parent but itself, which is not yet
  // significant when asked) are one load, not a scan of the parent's children.
  uint8_t* significant_children = ws->significant_children.data();
  const uint32_t* tree_parent = h.tree_parent.data();
  // The lists as arrays and counts held in locals: through vectors, every
  // append would store and reload their ends, since the other stores may alias
  // them. A vertex is in each list at most once (it enters the LIP when it
  // turns visible, the LIS when its parent's set opens, the LSP once), so n
  // entries are room enough; the checks below only guard that reasoning.
  uint32_t* lip = ws->lip.data();
  uint32_t* lis = ws->lis.data();
  // The significant coefficients in the order they became so, with their
  // magnitudes and signs beside them: the refinement pass walks them in order.
  uint32_t* lsp = ws->lsp.data();
  uint32_t* mag = ws->mag.data();
  uint8_t* negative = ws->negative.data();
  const ZerotreeListCounts initial = InitialZerotreeLists(h, levels, band, lip, lis);
  size_t lip_count = initial.lip, lis_count = initial.lis, lsp_count = 0;
  size_t refined_count = 0;  // the first ones, refined at least once
  int plane = top_plane;
  bool overflow = false;
  for (const PassSpan& span : passes) {
    RangeDecoder rc(span.data, span.size);
    const uint32_t bit = 1u << plane;
    const size_t old_lsp = lsp_count;
    auto become_significant = [&](uint32_t v, int cl) {
      if (lsp_count == n) {
        overflow = true;
        return;
      }
      significant[v] = 1;
      mag[lsp_count] = bit;
      negative[lsp_count] = uint8_t(rc.DecodeFlat(m.sign[cl]));
      lsp[lsp_count++] = v;
      const uint32_t p = tree_parent[v];
      if (p != UINT32_MAX) significant_children[p] = uint8_t(std::min(significant_children[p] + 1, 2));
    };
    size_t keep = 0;
    for (size_t i = 0; i < lip_count; ++i) {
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
    lip_count = keep;
    keep = 0;
    for (size_t i = 0; i < lis_count; ++i) {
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
          else if (lip_count < n)
            lip[lip_count++] = child;
          else
            overflow = true;
        }
        if (HasBandDescendants(h, levels, band, child)) {
          if (lis_count < n)
            lis[lis_count++] = child;
          else
            overflow = true;
        }
      }
    }
    lis_count = keep;  // opened sets leave; sets queued in this pass were tested in it
    if (overflow) break;
    // Refinement and sign bits are near 1/2: decoded without a branch on them.
    for (size_t i = 0; i < refined_count; ++i) mag[i] |= bit & (0u - uint32_t(rc.DecodeFlat(m.refinement[1])));
    for (size_t i = refined_count; i < old_lsp; ++i)  // significant since the plane before
      mag[i] |= bit & (0u - uint32_t(rc.DecodeFlat(m.refinement[0])));
    refined_count = old_lsp;
    --plane;
  }
  const float step = float(1u << (plane + 1));  // the last decoded plane's weight
  out_vertices->resize(lsp_count);
  out_values->resize(lsp_count);
  uint32_t* vertices = out_vertices->data();
  float* values = out_values->data();
  for (size_t i = 0; i < lsp_count; ++i) {
    const uint32_t v = lsp[i];
    const float value = float(mag[i]) + offset * step;
    vertices[i] = v;
    values[i] = negative[i] ? -value : value;
    significant[v] = 0;
    if (tree_parent[v] != UINT32_MAX) significant_children[tree_parent[v]] = 0;
  }
  if (overflow) {
    out_vertices->clear();
    out_values->clear();
    return Status(StatusCode::kParseError, "zerotree block: a list outgrew the hierarchy's vertices");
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
