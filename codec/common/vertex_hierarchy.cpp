#include "vertex_hierarchy.h"

#include "huge_pages.h"

#include <algorithm>
#include <string>

namespace meshwave {
namespace {

// Room for n elements, on huge pages where the block holds whole ones, and
// its pages faulted in by one call: a large block is a fresh mapping, whose
// first touch otherwise takes a page fault per 4 KiB (common/huge_pages.h).
template <typename T>
void ReserveHuge(std::vector<T>* v, size_t n) {
  v->reserve(n);
  AdviseHugePages(v->data(), n * sizeof(T));
  PrefaultPages(v->data(), n * sizeof(T));
}

// Each vertex's faces, in one pool: vertex v's list is pool[begin[v] ..
// begin[v] + size[v]), with room up to cap[v]; a list that outgrows its room
// moves to the pool's end with twice the room. One block instead of a heap
// block per vertex: the lists are walked for every candidate of every round,
// and a first decode touches each new page once (a page fault apiece).
class FaceLists {
 public:
  void Init(const std::vector<uint32_t>& count) {
    const size_t n = count.size();
    begin_.resize(n), size_.assign(n, 0), cap_.resize(n);
    size_t total = 0;
    for (size_t v = 0; v < n; ++v) begin_[v] = uint32_t(total), cap_[v] = count[v] + 4, total += cap_[v];
    ReserveHuge(&pool_, total + total / 8);
    pool_.resize(total);
  }
  size_t vertex_count() const { return begin_.size(); }
  uint32_t size(uint32_t v) const { return size_[v]; }
  const uint32_t* begin(uint32_t v) const { return pool_.data() + begin_[v]; }
  const uint32_t* end(uint32_t v) const { return begin(v) + size_[v]; }
  void Push(uint32_t v, uint32_t f) {
    if (size_[v] == cap_[v]) {
      const uint32_t at = uint32_t(pool_.size()), cap = 2 * cap_[v];
      pool_.resize(size_t(at) + cap);
      std::copy(pool_.begin() + begin_[v], pool_.begin() + begin_[v] + size_[v], pool_.begin() + at);
      begin_[v] = at, cap_[v] = cap;
    }
    pool_[size_t(begin_[v]) + size_[v]++] = f;
  }
  // Removes one entry of f from v's list (a degenerate face is listed twice
  // at a vertex it names twice), the list's last entry moved into its place:
  // nothing the rounds derive depends on a list's order (a fan starts at its
  // least vertex or its chain's start, counts and tests are of sets).
  void Erase(uint32_t v, uint32_t f) {
    uint32_t* l = pool_.data() + begin_[v];
    uint32_t* end = l + size_[v];
    uint32_t* at = std::find(l, end, f);
    if (at == end) return;
    *at = end[-1];
    --size_[v];
  }
  void Clear(uint32_t v) { size_[v] = 0; }

 private:
  std::vector<uint32_t> begin_, size_, cap_, pool_;
};

// The mesh being simplified: faces with their corners, and each vertex's faces.
struct CollapseMesh {
  std::vector<Triangle> faces;
  std::vector<uint8_t> face_alive;
  size_t alive_count = 0;
  FaceLists faces_of;

  CollapseMesh(uint32_t n, const std::vector<Triangle>& t) {
    ReserveHuge(&faces, t.size());
    faces.assign(t.begin(), t.end());
    face_alive.assign(t.size(), 1);
    std::vector<uint32_t> count(n, 0);  // each list with room for a few collapses
    for (const Triangle& x : t)
      if (x[0] < n && x[1] < n && x[2] < n) ++count[x[0]], ++count[x[1]], ++count[x[2]];
    faces_of.Init(count);
    for (uint32_t f = 0; f < t.size(); ++f) {
      const Triangle& x = t[f];
      if (x[0] >= n || x[1] >= n || x[2] >= n) {
        face_alive[f] = 0;
        continue;
      }
      for (int k = 0; k < 3; ++k) faces_of.Push(x[size_t(k)], f);
      ++alive_count;
    }
  }

  uint32_t vertex_count() const { return uint32_t(faces_of.vertex_count()); }

  // The faces alive, in face order. Branch-free: every face is copied, the
  // cursor moves past the alive ones (a slot to spare for the dead ones after).
  std::vector<Triangle> AliveFaces() const {
    std::vector<Triangle> t;
    ReserveHuge(&t, alive_count + 1);
    t.resize(alive_count + 1);
    size_t k = 0;
    for (size_t f = 0; f < faces.size(); ++f) {
      t[std::min(k, alive_count)] = faces[f];
      k += face_alive[f];
    }
    t.resize(alive_count);
    return t;
  }

  // v's ring in fan order; false unless v's faces form one manifold fan
  // (a cycle, or a chain when v is on a boundary). A cycle starts at its
  // least vertex. Only removal candidates (at most kMaxRemovalFaces faces)
  // are asked, so the fan's edges fit in fixed arrays and every test is a
  // branch-free scan: whether two corners match is what mispredicts.
  bool Fan(uint32_t v, std::vector<uint32_t>* ring, bool* boundary) const;

  bool HasFace(uint32_t u, uint32_t a, uint32_t b) const {
    for (const uint32_t* f = faces_of.begin(u); f != faces_of.end(u); ++f) {
      const Triangle& t = faces[*f];
      const bool ha = t[0] == a || t[1] == a || t[2] == a, hb = t[0] == b || t[1] == b || t[2] == b;
      if (ha && hb) return true;
    }
    return false;
  }

  void Collapse(uint32_t v, uint32_t u) {
    for (uint32_t i = 0; i < faces_of.size(v); ++i) {
      const uint32_t f = faces_of.begin(v)[i];  // v's list is not moved below: v is no target
      Triangle& t = faces[f];
      const bool has_u = t[0] == u || t[1] == u || t[2] == u;
      if (has_u) {
        face_alive[f] = 0;
        --alive_count;
        for (uint32_t x : t)
          if (x != v) faces_of.Erase(x, f);
      } else {
        for (uint32_t& x : t)
          if (x == v) x = u;
        faces_of.Push(u, f);
      }
    }
    faces_of.Clear(v);
  }
};

// Bounds that keep a round linear on any input: a vertex with more faces is
// never removed, a neighbour with more is never a target.
constexpr uint32_t kMaxRemovalFaces = 24;
constexpr size_t kMaxTargetFaces = 48;

bool CollapseMesh::Fan(uint32_t v, std::vector<uint32_t>* ring, bool* boundary) const {
  ring->clear();
  const uint32_t* fs = faces_of.begin(v);
  const size_t n = faces_of.size(v);
  if (n == 0 || n > kMaxRemovalFaces) return false;
  uint32_t a[kMaxRemovalFaces], b[kMaxRemovalFaces];  // face (v, a, b) in rotation order
  for (size_t i = 0; i < n; ++i) {
    const Triangle& t = faces[fs[i]];
    if ((t[0] == v) + (t[1] == v) + (t[2] == v) != 1) return false;
    const size_t at = t[1] == v ? 1 : t[2] == v ? 2 : 0;
    a[i] = t[(at + 1) % 3], b[i] = t[(at + 2) % 3];
  }
  // No degenerate edge, no two faces leaving v through one edge or entering
  // through one; a chain starts at the one source that is no edge's target.
  bool bad = false;
  size_t starts = 0;
  uint32_t start = UINT32_MAX, least = UINT32_MAX;
  for (size_t i = 0; i < n; ++i) {
    bool targeted = false;
    bad |= a[i] == b[i];
    for (size_t j = 0; j < n; ++j) {
      bad |= j != i && (a[i] == a[j] || b[i] == b[j]);
      targeted |= b[j] == a[i];
    }
    starts += !targeted;
    start = targeted ? start : a[i];
    least = std::min(least, a[i]);
  }
  if (bad || starts > 1) return false;
  *boundary = starts == 1;
  if (!*boundary) start = least;
  uint32_t x = start;
  for (size_t steps = 0; steps <= n; ++steps) {
    ring->push_back(x);
    uint32_t y = UINT32_MAX;
    for (size_t i = 0; i < n; ++i) y = a[i] == x ? b[i] : y;
    if (y == UINT32_MAX) break;
    x = y;
    if (!*boundary && x == start) break;
  }
  return ring->size() == n + (*boundary ? 1 : 0);  // else more than one fan
}

// The vertices one round removes, in removal order, with their fans in one pool.
struct Round {
  std::vector<uint32_t> v;          // removed vertices
  std::vector<uint8_t> boundary;    // the prediction stencil is the fan's two ends, else the whole fan
  std::vector<uint32_t> fan_begin;  // fan of removal i: fan[fan_begin[i] .. fan_begin[i + 1])
  std::vector<uint32_t> fan;        // each whole ring in fan order (input numbering; local frame)

  Round() : fan_begin(1, 0) {}
  size_t size() const { return v.size(); }
  bool empty() const { return v.empty(); }
  void Add(uint32_t x, bool on_boundary, const std::vector<uint32_t>& ring) {
    v.push_back(x);
    boundary.push_back(on_boundary);
    fan.insert(fan.end(), ring.begin(), ring.end());
    fan_begin.push_back(uint32_t(fan.size()));
  }
  const uint32_t* FanBegin(size_t i) const { return fan.data() + fan_begin[i]; }
  const uint32_t* FanEnd(size_t i) const { return fan.data() + fan_begin[i + 1]; }
  size_t FanSize(size_t i) const { return fan_begin[i + 1] - fan_begin[i]; }
  size_t StencilSize(size_t i) const { return boundary[i] ? 2 : FanSize(i); }
  uint32_t Stencil(size_t i, size_t k) const {
    return boundary[i] ? (k == 0 ? FanBegin(i)[0] : FanEnd(i)[-1]) : FanBegin(i)[k];
  }
};

// Marks of the neighbours of one vertex at a time: x is marked when mark[x] == stamp.
struct NeighbourMarks {
  std::vector<uint32_t> mark;
  uint32_t stamp = 0;
  // Marks the neighbours of u (the other corners of its faces) and returns their number.
  size_t Mark(const CollapseMesh& m, uint32_t u) {
    if (mark.size() != m.vertex_count() || ++stamp == 0) mark.assign(m.vertex_count(), 0), stamp = 1;
    // Branch-free (whether a corner is new is a coin toss): u is marked
    // first, so that it is never counted; callers test x == u themselves.
    mark[u] = stamp;
    size_t count = 0;
    for (const uint32_t* f = m.faces_of.begin(u); f != m.faces_of.end(u); ++f)
      for (uint32_t x : m.faces[*f]) {
        count += mark[x] != stamp;
        mark[x] = stamp;
      }
    return count;
  }
  bool Marked(uint32_t x) const { return mark[x] == stamp; }
};

// Each vertex's valence (its distinct neighbours, as NeighbourMarks::Mark
// counts them) while its faces stay as they are. A collapse of v into u
// changes the neighbours of u and of u's fan neighbours in v's ring alone, and
// by counts known without a scan: the link test leaves u and v no common
// neighbour but those (prev, next), so u trades v for the k - 1 other ring
// vertices, of which it had prev and next already; prev and next lose v and
// keep u (a face of v's fan joins each to u after the collapse, the fan having
// at least 3 vertices); every other ring vertex trades v for u.
struct ValenceCache {
  static constexpr uint32_t kUnknown = UINT32_MAX;
  std::vector<uint32_t> valence;
  uint32_t Get(const CollapseMesh& m, uint32_t u, NeighbourMarks* marks) {
    if (valence[u] == kUnknown) valence[u] = uint32_t(marks->Mark(m, u));
    return valence[u];
  }
  // After the collapse of v (ring of k vertices) into u, which had a known valence.
  void Collapsed(uint32_t v, uint32_t u, size_t k, uint32_t prev, uint32_t next) {
    const uint32_t shared = (prev != UINT32_MAX) + (next != UINT32_MAX);
    valence[u] = valence[u] - 1 + uint32_t(k - 1) - shared;
    valence[v] = kUnknown;
    for (const uint32_t x : {prev, next})
      if (x != UINT32_MAX && valence[x] != kUnknown) --valence[x];
  }
};

// The neighbours of ring[i] in v's fan (UINT32_MAX past a boundary fan's ends).
void FanNeighbours(const std::vector<uint32_t>& ring, size_t i, bool boundary, uint32_t* prev, uint32_t* next) {
  const size_t k = ring.size();
  *prev = i > 0 ? ring[i - 1] : (boundary ? UINT32_MAX : ring[k - 1]);
  *next = i + 1 < k ? ring[i + 1] : (boundary ? UINT32_MAX : ring[0]);
}

// The ring index of v's collapse target, or SIZE_MAX: the valid neighbour of
// least valence, the first in ring order among equals. The candidates are
// tested in that order, so the first that passes is the answer and the rest
// are not tested (their valences come from the cache).
size_t ChooseTarget(const CollapseMesh& m, const std::vector<uint32_t>& ring, bool boundary, NeighbourMarks* marks,
                      ValenceCache* valences) {
  const size_t k = ring.size();
  struct Candidate {
    uint32_t valence, i;
  };
  Candidate order[kMaxRemovalFaces + 1];
  size_t count = 0;
  for (size_t i = 0; i < k; ++i) {
    if (boundary && i != 0 && i != k - 1) continue;
    const uint32_t u = ring[i];
    if (m.faces_of.size(u) > kMaxTargetFaces) continue;
    const Candidate c{valences->Get(m, u, marks), uint32_t(i)};
    size_t at = count++;  // insertion by (valence, ring index)
    for (; at > 0 && order[at - 1].valence > c.valence; --at) order[at] = order[at - 1];
    order[at] = c;
  }
  for (size_t o = 0; o < count; ++o) {
    const size_t i = order[o].i;
    const uint32_t u = ring[i];
    // Fan neighbours of u in v's ring: they must be the only vertices common to both rings.
    uint32_t prev, next;
    FanNeighbours(ring, i, boundary, &prev, &next);
    marks->Mark(m, u);
    size_t common = 0;
    bool ok = true;
    for (uint32_t x : ring) {
      if (x == u || !marks->Marked(x)) continue;
      ++common;
      if (x != prev && x != next) ok = false;
    }
    const size_t expected = (prev != UINT32_MAX) + (next != UINT32_MAX);
    if (!ok || common != expected) continue;
    // No face after the collapse may exist already (a tetrahedron's last
    // vertex). Such a face (u, a, b) makes a and b common neighbours, so only
    // a ring edge between prev and next can have one.
    for (size_t j = 0; j + 1 < k + (boundary ? 0 : 1) && ok; ++j) {
      const uint32_t a = ring[j], b = ring[(j + 1) % k];
      const bool both_common = (a == prev || a == next) && (b == prev || b == next);
      if (both_common && a != u && b != u && m.HasFace(u, a, b)) ok = false;
    }
    if (ok) return i;
  }
  return SIZE_MAX;
}

// One round: the independent set removed, in removal order.
Round RemovalRound(CollapseMesh* m, const std::vector<uint8_t>& alive, ValenceCache* valences) {
  const uint32_t n = m->vertex_count();
  // Vertices by (valence measure, index), those above kMaxRemovalFaces left
  // out: a counting sort on the measure, each bucket in index order.
  auto measure = [&](uint32_t v) -> size_t {  // 0: not a candidate
    const size_t valence = m->faces_of.size(v);
    return alive[v] && valence <= kMaxRemovalFaces ? valence : 0;
  };
  std::vector<uint32_t> first(kMaxRemovalFaces + 2, 0), order;
  for (uint32_t v = 0; v < n; ++v)
    if (const size_t k = measure(v)) ++first[k + 1];
  for (uint32_t k = 1; k < first.size(); ++k) first[k] += first[k - 1];
  order.resize(first.back());
  for (uint32_t v = 0; v < n; ++v)
    if (const size_t k = measure(v)) order[first[k]++] = v;
  std::vector<uint8_t> locked(n, 0);
  Round out;
  std::vector<uint32_t> ring;
  NeighbourMarks marks;
  for (const uint32_t v : order) {
    if (locked[v]) continue;
    bool boundary = false;
    if (!m->Fan(v, &ring, &boundary)) continue;
    if (ring.size() < 3) continue;  // a lone triangle stays
    const size_t i = ChooseTarget(*m, ring, boundary, &marks, valences);
    if (i == SIZE_MAX) continue;
    const uint32_t u = ring[i];
    out.Add(v, boundary, ring);
    locked[v] = 1;
    for (uint32_t x : ring) locked[x] = 1;
    m->Collapse(v, u);
    uint32_t prev, next;
    FanNeighbours(ring, i, boundary, &prev, &next);
    valences->Collapsed(v, u, ring.size(), prev, next);
  }
  return out;
}

}  // namespace

Status BuildVertexHierarchy(uint32_t n, const std::vector<Triangle>& triangles, uint32_t levels, uint32_t max_base,
                            VertexHierarchy* out, const char* element, bool between_triangles) {
  CollapseMesh m(n, triangles);
  ValenceCache valences;
  valences.valence.assign(n, ValenceCache::kUnknown);
  std::vector<uint8_t> alive(n, 1);
  std::vector<Round> rounds;
  std::vector<std::vector<Triangle>> meshes;  // mesh before each round, then the base mesh
  uint32_t left = n;
  const bool choose = levels == kChooseVertexLevels;
  const uint32_t limit = choose ? kMaxVertexLevels : levels;
  while (rounds.size() < limit) {
    if (choose && left <= max_base) break;
    // The mesh before each round is level L - round's; the finest always.
    std::vector<Triangle> before = rounds.empty() || between_triangles ? m.AliveFaces() : std::vector<Triangle>();
    Round r = RemovalRound(&m, alive, &valences);
    if (r.empty() || (choose && r.size() * 100 < left)) {
      if (!choose) return Status(StatusCode::kParseError, std::string(element) + ": the connectivity allows only " +
                                                             std::to_string(rounds.size()) + " levels");
      // Undo is not needed: a round this small is still valid; keep it only if it removed anything.
      if (!r.empty()) {
        for (uint32_t x : r.v) alive[x] = 0;
        left -= uint32_t(r.size());
        meshes.push_back(std::move(before));
        rounds.push_back(std::move(r));
      }
      break;
    }
    for (uint32_t x : r.v) alive[x] = 0;
    left -= uint32_t(r.size());
    meshes.push_back(std::move(before));
    rounds.push_back(std::move(r));
  }
  meshes.push_back(m.AliveFaces());
  const uint32_t L = uint32_t(rounds.size());

  // Coarse-to-fine numbering.
  VertexHierarchy& vh = *out;
  vh = VertexHierarchy();
  Hierarchy& h = vh.h;
  h.levels = L;
  h.context_base = L > kVertexContextLevels ? L - kVertexContextLevels : 0;
  std::vector<uint32_t> index_of(n, UINT32_MAX);
  vh.vertex_of.reserve(n);
  for (uint32_t v = 0; v < n; ++v)
    if (alive[v]) index_of[v] = uint32_t(vh.vertex_of.size()), vh.vertex_of.push_back(v);
  h.level_vertices.push_back(uint32_t(vh.vertex_of.size()));
  for (uint32_t j = 1; j <= L; ++j) {
    for (uint32_t x : rounds[L - j].v) index_of[x] = uint32_t(vh.vertex_of.size()), vh.vertex_of.push_back(x);
    h.level_vertices.push_back(uint32_t(vh.vertex_of.size()));
  }
  // Level j's mesh is the one before round L - j + 1 (index L - j); the base is the last.
  h.level_triangles.resize(L + 1);
  for (uint32_t j = 0; j <= L; ++j) {
    std::vector<Triangle>& t = h.level_triangles[j];
    t = std::move(meshes[L - j]);
    for (Triangle& x : t)
      for (uint32_t& c : x) c = index_of[c];
  }
  const uint32_t base = h.base_count();
  h.tree_parent.assign(n, UINT32_MAX);
  vh.stencils.begin.assign(1, 0);
  vh.stencils.fan_begin.assign(1, 0);
  size_t ring_total = 0, fan_total = 0;
  for (const Round& round : rounds) {
    fan_total += round.fan.size();
    for (size_t i = 0; i < round.size(); ++i) ring_total += round.StencilSize(i);
  }
  ReserveHuge(&vh.stencils.index, ring_total);
  ReserveHuge(&vh.stencils.weight, ring_total);
  ReserveHuge(&vh.stencils.fan, fan_total);
  vh.stencils.begin.reserve(n + 1);
  vh.stencils.fan_begin.reserve(n + 1);
  for (uint32_t j = 1; j <= L; ++j) {
    const Round& r = rounds[L - j];
    for (size_t i = 0; i < r.size(); ++i) {
      const uint32_t v = index_of[r.v[i]];
      // Zerotree parent: the finest vertex of the fan (measured against the
      // collapse target, horse at 2 / 4 bpvf KG 0.279 / 0.101 % against 0.286 / 0.104 %).
      if (j >= 2) {
        uint32_t finest = 0;
        for (const uint32_t* x = r.FanBegin(i); x != r.FanEnd(i); ++x) finest = std::max(finest, index_of[*x]);
        h.tree_parent[v] = finest;
      }
      const float w = 1.f / float(r.StencilSize(i));
      for (size_t k = 0; k < r.StencilSize(i); ++k) {
        const uint32_t x = r.Stencil(i, k);
        vh.stencils.index.push_back(index_of[x]);
        vh.stencils.weight.push_back(w);
      }
      vh.stencils.begin.push_back(uint32_t(vh.stencils.index.size()));
      for (const uint32_t* x = r.FanBegin(i); x != r.FanEnd(i); ++x) vh.stencils.fan.push_back(index_of[*x]);
      vh.stencils.fan_begin.push_back(uint32_t(vh.stencils.fan.size()));
    }
  }
  vh.stencils.fan_first = h.level_vertices[std::min(kVertexGlobalFrameLevels, L)] - base;
  // Update step: the wavelet of each removed vertex gets a zero integral, with
  // the least-norm update of its stencil's vertices (integrals start at 1 on
  // the input and move to the coarser level through the prediction weights).
  std::vector<double> integral(n, 1.0);
  Stencils& st = vh.stencils;
  ReserveHuge(&st.update, st.weight.size());
  st.update.assign(st.weight.size(), 0.f);
  for (uint32_t j = L; j >= 1; --j) {
    const uint32_t lo = h.level_vertices[j - 1] - base, hi = h.level_vertices[j] - base;
    for (uint32_t i = lo; i < hi; ++i)
      for (uint32_t k = st.begin[i]; k < st.begin[i + 1]; ++k) integral[st.index[k]] += st.weight[k] * integral[base + i];
    for (uint32_t i = lo; i < hi; ++i) {
      double norm = 0;
      for (uint32_t k = st.begin[i]; k < st.begin[i + 1]; ++k) norm += integral[st.index[k]] * integral[st.index[k]];
      for (uint32_t k = st.begin[i]; k < st.begin[i + 1]; ++k)
        st.update[k] = float(integral[base + i] * integral[st.index[k]] / norm);
    }
  }
  BuildChildLists(&h);
  return Status::Ok();
}

}  // namespace meshwave
