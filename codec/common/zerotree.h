// Embedded zerotree coding of one block of scalar coefficients over the
// semiregular hierarchy (Hierarchy::tree_parent / children), bitplane by
// bitplane from the top plane down, one range-coder segment per bitplane.
//
// Each plane is a set-partitioning pass: (1) every visible coefficient not yet
// significant gets a significance bit (then a sign bit when significant);
// (2) every visible coefficient whose descendants are still unopened gets a
// bit saying whether any descendant is significant at this plane; when one is,
// its children become visible and get their significance bits at once, and
// those with children are queued for (2) in the same plane; (3) coefficients
// significant before this plane get their next magnitude bit. Roots (base and
// level-1 vertices) are visible from the start.
//
// A block may code only the coefficients of levels lo..hi (a LevelBand), so
// that a decoder of a coarser level of detail can skip the finer blocks. The
// tree is then cut below level hi, and the tree nodes of levels under lo are
// virtual: they carry no significance bit, only the descendant test of their
// set, which opens straight into their children. Blocks are independent: a
// virtual node counts as insignificant in every context.
//
// Contexts: the level of the coefficient and whether its tree parent is
// significant (significance), whether the coefficient itself is significant
// (descendant test), the level (sign), and first or later refinement.
#pragma once

#include <cstdint>
#include <vector>

#include "hierarchy.h"
#include "range_coder.h"
#include "meshwave/status.h"

namespace meshwave {

constexpr int kMaxPlanes = 31;
constexpr int kContextLevels = 8;

struct ZerotreeModels {
  // [level][parent: insignificant, significant, none (root)][significant siblings: 0, 1, 2+]
  BitModel significance[kContextLevels][3][3];
  // When the parent's set opens: [level][parent significant?][siblings found significant so far: 0, 1, 2+]
  BitModel child_significance[kContextLevels][2][3];
  BitModel descendants[kContextLevels][2];
  BitModel sign[kContextLevels];
  BitModel refinement[2];
};

inline int ContextLevel(const Hierarchy& h, uint8_t level) {
  const uint32_t l = level > h.context_base ? level - h.context_base : 0;
  return l < kContextLevels ? int(l) : kContextLevels - 1;
}

// Levels lo..hi of the hierarchy, both included.
struct LevelBand {
  uint32_t lo = 0, hi = UINT32_MAX;
  bool Contains(uint32_t level) const { return level >= lo && level <= hi; }
};

// Whether v's set of descendants is coded in `band`: v has children, and they
// are at most at level hi.
inline bool HasBandDescendants(const Hierarchy& h, const std::vector<uint8_t>& levels, LevelBand band, uint32_t v) {
  return levels[v] < band.hi && h.child_begin[v + 1] > h.child_begin[v];
}

// The lists a block starts from: the roots of the band's levels are visible
// (LIP), and the roots with descendants in the band have an unopened set (LIS).
// The roots are the base and level-1 vertices, the first level_vertices[1].
// Writes them to lip and lis (room for ZerotreeRoots(h) each) and returns
// their counts.
inline uint32_t ZerotreeRoots(const Hierarchy& h) { return h.level_vertices[h.levels >= 1 ? 1 : 0]; }
struct ZerotreeListCounts {
  size_t lip = 0, lis = 0;
};
inline ZerotreeListCounts InitialZerotreeLists(const Hierarchy& h, const std::vector<uint8_t>& levels, LevelBand band,
                                               uint32_t* lip, uint32_t* lis) {
  ZerotreeListCounts c;
  const uint32_t roots = ZerotreeRoots(h);
  for (uint32_t v = 0; v < roots; ++v) {
    if (band.Contains(levels[v])) lip[c.lip++] = v;
    if (HasBandDescendants(h, levels, band, v)) lis[c.lis++] = v;
  }
  return c;
}
inline void InitialZerotreeLists(const Hierarchy& h, const std::vector<uint8_t>& levels, LevelBand band,
                                 std::vector<uint32_t>* lip, std::vector<uint32_t>* lis) {
  lip->resize(ZerotreeRoots(h));
  lis->resize(ZerotreeRoots(h));
  const ZerotreeListCounts c = InitialZerotreeLists(h, levels, band, lip->data(), lis->data());
  lip->resize(c.lip);
  lis->resize(c.lis);
}

// Per-vertex level (capped for contexts) of a hierarchy.
std::vector<uint8_t> VertexLevels(const Hierarchy& h);

struct PassSpan {
  const uint8_t* data;
  size_t size;
};

// Scratch state of the decoder, reused from block to block (every vector
// sized to the hierarchy's vertex count n on first use; only the entries a
// block touches are reset after it). The decoder uses the lists as arrays of n
// entries with their counts in locals (zerotree_decoder.cpp).
struct ZerotreeWorkspace {
  std::vector<uint8_t> significant;
  std::vector<uint8_t> significant_children;  // capped at 2
  std::vector<uint32_t> lip, lis, lsp;
  std::vector<uint32_t> mag;      // of lsp[i]
  std::vector<uint8_t> negative;  // of lsp[i]
};

// Decodes the first passes.size() planes of the block of `band` whose top
// plane is top_plane. The nonzero coefficients, in units of the quantizer step,
// are returned as (vertex, value) in significant and values: each is the point
// at `reconstruction_offset` in [0, 1) of the interval its known bits leave.
// Segments are read as if followed by zeros, so any bytes decode to some
// coefficients; integrity is the container's CRC's job.
Status DecodeZerotreeBlock(const Hierarchy& h, const std::vector<uint8_t>& levels, LevelBand band, int top_plane,
                           const std::vector<PassSpan>& passes, float reconstruction_offset, ZerotreeWorkspace* ws,
                           std::vector<uint32_t>* significant, std::vector<float>* values);

// Dense form: every coefficient (vertex_count values, zeros included) to out.
Status DecodeZerotreeBlock(const Hierarchy& h, const std::vector<uint8_t>& levels, LevelBand band, int top_plane,
                           const std::vector<PassSpan>& passes, float reconstruction_offset, float* out);

}  // namespace meshwave
