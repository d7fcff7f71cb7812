#include "zerotree_encoder.h"

#include <algorithm>
#include <cmath>

namespace meshwave {

CodedBlock EncodeZerotreeBlock(const Hierarchy& h, const std::vector<uint8_t>& levels, LevelBand band,
                               const float* c, float offset, int min_plane) {
  CodedBlock out;
  const uint32_t n = h.vertex_count();
  std::vector<uint32_t> mag(n);
  std::vector<uint8_t> negative(n);
  uint32_t max_mag = 0;
  for (uint32_t v = 0; v < n; ++v) {
    if (!band.Contains(levels[v])) continue;  // stays 0
    const double a = std::fabs(double(c[v]));
    out.initial_distortion += a * a;
    mag[v] = a >= double(1u << kMaxPlanes) ? (1u << kMaxPlanes) - 1 : uint32_t(a);
    negative[v] = c[v] < 0;
    max_mag = std::max(max_mag, mag[v]);
  }
  if (max_mag == 0) return out;
  int top = 0;
  while ((max_mag >> (top + 1)) != 0) ++top;
  out.top_plane = top;
  // Largest magnitude among each vertex's strict descendants in the band
  // (children come after parents; outside the band mag is 0).
  std::vector<uint32_t> below(n, 0);
  for (uint32_t v = n; v-- > 0;) {
    const uint32_t p = h.tree_parent[v];
    if (p != UINT32_MAX && levels[v] <= band.hi) below[p] = std::max(below[p], std::max(mag[v], below[v]));
  }
  ZerotreeModels m;
  RangeEncoder rc;
  std::vector<uint8_t> significant(n, 0), refined(n, 0);
  // Significant children per vertex (capped at 2), as the decoder keeps them:
  // a coefficient's significant siblings are its parent's count, the
  // coefficient itself not yet significant when asked.
  std::vector<uint8_t> significant_children(n, 0);
  std::vector<uint32_t> lip, lis, lsp;
  InitialZerotreeLists(h, levels, band, &lip, &lis);
  auto error2 = [&](uint32_t v, double recon) {
    const double e = std::fabs(double(c[v])) - recon;
    return e * e;
  };
  for (int plane = top; plane >= min_plane; --plane) {
    const uint32_t bit = 1u << plane;
    const double step = double(bit);
    double drop = 0;
    const size_t old_lsp = lsp.size();
    auto become_significant = [&](uint32_t v, int cl) {
      significant[v] = 1;
      const uint32_t p = h.tree_parent[v];
      if (p != UINT32_MAX) significant_children[p] = uint8_t(std::min(significant_children[p] + 1, 2));
      rc.Encode(m.sign[cl], negative[v]);
      lsp.push_back(v);
      const double recon = double(mag[v] & ~(bit - 1)) + offset * step;
      drop += double(c[v]) * double(c[v]) - error2(v, recon);
    };
    size_t keep = 0;
    for (size_t i = 0; i < lip.size(); ++i) {
      const uint32_t v = lip[i];
      const int cl = ContextLevel(h, levels[v]);
      const int s = (mag[v] & ~(bit - 1)) != 0;
      const uint32_t p = h.tree_parent[v];
      BitModel& model =
          p == UINT32_MAX ? m.significance[cl][2][0] : m.significance[cl][significant[p]][significant_children[p]];
      rc.Encode(model, s);
      if (s)
        become_significant(v, cl);
      else
        lip[keep++] = v;
    }
    lip.resize(keep);
    keep = 0;
    for (size_t i = 0; i < lis.size(); ++i) {
      const uint32_t v = lis[i];
      const int cl = ContextLevel(h, levels[v]);
      const int open = below[v] >= bit;
      rc.Encode(m.descendants[cl][significant[v]], open);
      if (!open) {
        lis[keep++] = v;
        continue;
      }
      int found = 0;
      for (uint32_t k = h.child_begin[v]; k < h.child_begin[v + 1]; ++k) {
        const uint32_t child = h.child_list[k];
        if (levels[child] >= band.lo) {
          const int ccl = ContextLevel(h, levels[child]);
          const int s = (mag[child] & ~(bit - 1)) != 0;
          rc.Encode(m.child_significance[ccl][significant[v]][found < 2 ? found : 2], s);
          if (s)
            become_significant(child, ccl), ++found;
          else
            lip.push_back(child);
        }
        if (HasBandDescendants(h, levels, band, child)) lis.push_back(child);
      }
    }
    lis.resize(keep);
    for (size_t i = 0; i < old_lsp; ++i) {
      const uint32_t v = lsp[i];
      rc.Encode(m.refinement[refined[v]], (mag[v] & bit) != 0);
      refined[v] = 1;
      const double before = double(mag[v] & ~(2 * bit - 1)) + offset * 2 * step;
      const double after = double(mag[v] & ~(bit - 1)) + offset * step;
      drop += error2(v, before) - error2(v, after);
    }
    out.passes.push_back(rc.Finish());
    out.distortion_drop.push_back(drop);
  }
  return out;
}

}  // namespace meshwave
