#include "semiregular.h"

#include "../common/edge_map.h"
#include "../metrics/triangle_bvh.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace meshwave::semiregular {
namespace {

using Vec2 = Eigen::Vector2d;
using Bary = std::array<double, 3>;


// A face of some level: its corners (semiregular vertices), its base face and
// the barycentric coordinates of its corners in that base face.
struct DomainFace {
  Triangle corners;
  uint32_t base;
  std::array<Bary, 3> bary;
};

Bary Mid(const Bary& a, const Bary& b) { return {(a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2}; }

// 2D layouts of the base faces around each base face, for point location.
class BaseLayouts {
 public:
  explicit BaseLayouts(const maps::BaseDomain& d) : d_(d) {
    for (uint32_t f = 0; f < d.faces.size(); ++f)
      for (int k = 0; k < 3; ++k) edge_faces_[EdgeKey(d.faces[f][k], d.faces[f][(k + 1) % 3])].push_back(f);
  }

  // 2D positions of the base vertices of every face that shares a vertex with
  // `face`, unfolded edge by edge into `face`'s plane. Each vertex is placed
  // once, so faces that share it agree on where it is.
  // `depth` receives 0 for the face's corners, 1 for the far corners of its
  // edge neighbours (laid out exactly) and 2 for the rest (laid out around a vertex).
  std::unordered_map<uint32_t, Vec2> Layout(uint32_t face, std::unordered_map<uint32_t, int>* depth) const {
    std::unordered_map<uint32_t, Vec2> pos;
    depth->clear();
    const Triangle& t = d_.faces[face];
    const double l01 = Length(t[0], t[1]), l02 = Length(t[0], t[2]), l12 = Length(t[1], t[2]);
    pos[t[0]] = Vec2(0, 0);
    pos[t[1]] = Vec2(l01, 0);
    pos[t[2]] = Apex(Vec2(0, 0), Vec2(l01, 0), l02, l12, Vec2(0, -1));
    for (uint32_t c : t) (*depth)[c] = 0;
    auto touches = [&](uint32_t f) {
      for (uint32_t x : d_.faces[f])
        for (uint32_t y : t)
          if (x == y) return true;
      return false;
    };
    std::vector<uint32_t> queue{face};
    std::unordered_map<uint32_t, bool> seen{{face, true}};
    for (size_t qi = 0; qi < queue.size(); ++qi) {
      const Triangle& ft = d_.faces[queue[qi]];
      for (int k = 0; k < 3; ++k) {
        const uint32_t a = ft[k], b = ft[(k + 1) % 3], opposite = ft[(k + 2) % 3];
        auto it = edge_faces_.find(EdgeKey(a, b));
        if (it == edge_faces_.end()) continue;
        for (uint32_t g : it->second) {
          if (seen.count(g) || !touches(g)) continue;
          seen[g] = true;
          const Triangle& gt = d_.faces[g];
          for (uint32_t c : gt)
            if (c != a && c != b && !pos.count(c)) {
              pos[c] = Apex(pos[a], pos[b], Length(a, c), Length(b, c), pos[opposite]);
              (*depth)[c] = queue[qi] == face ? 1 : 2;
            }
          queue.push_back(g);
        }
      }
    }
    return pos;
  }

  // Position of a domain point in a layout; false when a corner it depends on is not laid out.
  // `depth` is raised to the largest depth of the corners the point depends on.
  bool Place(const std::unordered_map<uint32_t, Vec2>& layout, const std::unordered_map<uint32_t, int>& depths,
             const maps::DomainPoint& p, Vec2* out, int* depth) const {
    *out = Vec2(0, 0);
    const Triangle& t = d_.faces[p.face];
    for (int k = 0; k < 3; ++k) {
      if (p.bary[k] == 0) continue;
      auto it = layout.find(t[k]);
      if (it == layout.end()) return false;
      *out += p.bary[k] * it->second;
      *depth = std::max(*depth, depths.at(t[k]));
    }
    return true;
  }

 private:
  double Length(uint32_t a, uint32_t b) const {
    double s = 0;
    for (int k = 0; k < 3; ++k) s += (d_.positions[3 * a + k] - d_.positions[3 * b + k]) * (d_.positions[3 * a + k] - d_.positions[3 * b + k]);
    return std::sqrt(s);
  }
  // The point at distances la from a and lb from b, on the side of ab away from `avoid`.
  static Vec2 Apex(const Vec2& a, const Vec2& b, double la, double lb, const Vec2& avoid) {
    const Vec2 ab = b - a;
    const double d = std::max(ab.norm(), 1e-300);
    const double x = (la * la - lb * lb + d * d) / (2 * d);
    const double y = std::sqrt(std::max(la * la - x * x, 0.0));
    const Vec2 u = ab / d, n(-u.y(), u.x());
    const double side = (avoid - a).dot(n) > 0 ? -1.0 : 1.0;
    return a + x * u + side * std::max(y, 1e-9 * d) * n;
  }

  const maps::BaseDomain& d_;
  std::unordered_map<uint64_t, std::vector<uint32_t>> edge_faces_;
};

// Barycentric score (smallest coordinate) below which a vertex counts as not located.
constexpr double kLostScore = -0.01;

Bary Barycentric2D(const std::array<Vec2, 3>& t, const Vec2& p) {
  const Vec2 e1 = t[1] - t[0], e2 = t[2] - t[0], q = p - t[0];
  const double det = e1.x() * e2.y() - e2.x() * e1.y();
  if (std::fabs(det) < 1e-300) return {-1e300, -1e300, -1e300};
  const double l1 = (q.x() * e2.y() - e2.x() * q.y()) / det, l2 = (e1.x() * q.y() - q.x() * e1.y()) / det;
  return {1 - l1 - l2, l1, l2};
}

Eigen::Vector3d InputPoint(const std::vector<float>& positions, uint32_t v) {
  return Eigen::Vector3d(positions[3 * v], positions[3 * v + 1], positions[3 * v + 2]);
}

// Where semiregular vertex v lies on the input mesh posed by `positions`.
Eigen::Vector3d SourcePoint(const Animation& input, const std::vector<float>& positions,
                            const std::vector<uint32_t>& source_triangle,
                            const std::vector<std::array<float, 3>>& source_bary, uint32_t v) {
  const Triangle& t = input.triangles[source_triangle[v]];
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) p += double(source_bary[v][k]) * InputPoint(positions, t[k]);
  return p;
}

// Barycentric coordinates of q (a point on triangle abc) by least squares on
// the triangle's plane, clamped into the triangle.
Bary PointBarycentric(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                      const Eigen::Vector3d& q) {
  Eigen::Matrix<double, 3, 2> basis;
  basis << b - a, c - a;
  const Eigen::Vector2d uv = basis.colPivHouseholderQr().solve(q - a);
  double u = std::clamp(uv[0], 0.0, 1.0), w = std::clamp(uv[1], 0.0, 1.0);
  if (u + w > 1) u /= (u + w), w = 1 - u;
  return {std::max(1 - u - w, 0.0), u, w};  // round-off may leave -1e-16
}

// Vertices the parameterization could not place (outside every candidate) go,
// coarse to fine, to the input-surface point nearest the midpoint of their parents.
uint32_t PlaceLost(const Animation& input, const std::vector<float>& positions, uint32_t base_count,
                   const std::vector<std::array<uint32_t, 2>>& parents, std::vector<uint32_t>* lost,
                   std::vector<uint32_t>* source_triangle, std::vector<std::array<float, 3>>* source_bary) {
  Animation average = EmptyLike(input);
  average.vertex_count = input.vertex_count;
  average.triangles = input.triangles;
  average.positions = positions;
  const metrics::TriangleBvh bvh(average, 0);
  std::sort(lost->begin(), lost->end());  // parents (lower indices) are placed before their children
  int hint = -1;
  uint32_t moved = 0;
  for (uint32_t v : *lost) {
    if (v < base_count) continue;
    const auto& e = parents[v - base_count];
    const Eigen::Vector3d mid = 0.5 * (SourcePoint(input, positions, *source_triangle, *source_bary, e[0]) +
                                       SourcePoint(input, positions, *source_triangle, *source_bary, e[1]));
    ++moved;
    Eigen::Vector3d closest;
    bvh.SquaredDistance(mid, &closest, &hint);
    if (hint < 0) continue;
    const Triangle& t = input.triangles[uint32_t(hint)];
    const Bary bc = PointBarycentric(InputPoint(positions, t[0]), InputPoint(positions, t[1]),
                                     InputPoint(positions, t[2]), closest);
    (*source_triangle)[v] = uint32_t(hint);
    (*source_bary)[v] = {float(bc[0]), float(bc[1]), float(bc[2])};
  }
  return moved;
}

// One round of tangential relaxation: every non-base vertex off the boundary
// moves halfway to the centroid of its neighbours and back onto the input
// surface, searching the input triangles around its current one.
void Relax(const Animation& input, const std::vector<float>& positions, uint32_t base_count, SemiregularMesh& m) {
  const uint32_t n = m.vertex_count();
  auto at = [&](uint32_t v) { return InputPoint(positions, v); };
  std::vector<Eigen::Vector3d> p(n);
  for (uint32_t v = 0; v < n; ++v) p[v] = SourcePoint(input, positions, m.source_triangle, m.source_bary, v);
  std::vector<std::vector<uint32_t>> neighbours(n);
  std::unordered_map<uint64_t, int> edge_uses;
  for (const Triangle& t : m.finest())
    for (int k = 0; k < 3; ++k) {
      neighbours[t[k]].push_back(t[(k + 1) % 3]);
      ++edge_uses[EdgeKey(t[k], t[(k + 1) % 3])];
    }
  std::vector<uint8_t> boundary(n, 0);
  for (const auto& [key, uses] : edge_uses)
    if (uses == 1) boundary[key >> 32] = boundary[key & 0xffffffffu] = 1;
  std::vector<std::vector<uint32_t>> input_faces_of_vertex(input.vertex_count);
  for (uint32_t t = 0; t < input.triangles.size(); ++t)
    for (uint32_t c : input.triangles[t]) input_faces_of_vertex[c].push_back(t);
  for (uint32_t v = base_count; v < n; ++v) {
    if (boundary[v] || neighbours[v].empty()) continue;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (uint32_t w : neighbours[v]) centroid += p[w];
    centroid /= double(neighbours[v].size());
    const Eigen::Vector3d target = 0.5 * (p[v] + centroid);
    double best = 1e300;
    for (uint32_t c : input.triangles[m.source_triangle[v]])
      for (uint32_t t : input_faces_of_vertex[c]) {
        const Triangle& tri = input.triangles[t];
        const Eigen::Vector3d q = metrics::ClosestPointOnTriangle(target, at(tri[0]), at(tri[1]), at(tri[2]));
        const double d = (q - target).squaredNorm();
        if (d >= best) continue;
        best = d;
        const Bary b = PointBarycentric(at(tri[0]), at(tri[1]), at(tri[2]), q);
        m.source_triangle[v] = t;
        m.source_bary[v] = {float(b[0]), float(b[1]), float(b[2])};
      }
  }
}

// Locates input vertex v (at p) in finest face f, with corners t at sr, when
// f's closest point to p is nearer than *best (which it then lowers).
void LocateIfCloser(const Eigen::Vector3d& p, uint32_t f, const Triangle& t, const std::vector<Eigen::Vector3d>& sr,
                    uint32_t v, double* best, SemiregularMesh& m) {
  const Eigen::Vector3d q = metrics::ClosestPointOnTriangle(p, sr[t[0]], sr[t[1]], sr[t[2]]);
  const double d = (q - p).squaredNorm();
  if (d >= *best) return;
  *best = d;
  const Bary b = PointBarycentric(sr[t[0]], sr[t[1]], sr[t[2]], q);
  m.original_face[v] = f;
  m.original_bary[v] = {float(b[0]), float(b[1]), float(b[2])};
}

// The grid cell of an input vertex is where the parameterization puts it; where
// the semiregular vertices around it were placed less exactly, a finest face of
// the same or a neighbouring base face may pass closer to the vertex. Take the
// closest point among those faces (average frame) when it beats the grid cell.
void RefineInverseMap(const maps::BaseDomain& domain, const std::vector<DomainFace>& faces, const Animation& input,
                      const std::vector<float>& positions, SemiregularMesh& m) {
  std::vector<Eigen::Vector3d> sr(m.vertex_count());
  for (uint32_t v = 0; v < m.vertex_count(); ++v) sr[v] = SourcePoint(input, positions, m.source_triangle, m.source_bary, v);
  std::vector<std::vector<uint32_t>> finest_of_base(domain.faces.size()), bases_of_vertex(domain.vertices.size());
  for (uint32_t fi = 0; fi < faces.size(); ++fi) finest_of_base[faces[fi].base].push_back(fi);
  for (uint32_t f = 0; f < domain.faces.size(); ++f)
    for (uint32_t c : domain.faces[f]) bases_of_vertex[c].push_back(f);
  std::vector<uint32_t> near;
  for (uint32_t v = 0; v < input.vertex_count; ++v) {
    if (m.original_face[v] == UINT32_MAX) continue;
    const Eigen::Vector3d p = InputPoint(positions, v);
    const Triangle& cell = m.finest()[m.original_face[v]];
    Eigen::Vector3d current = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) current += double(m.original_bary[v][k]) * sr[cell[k]];
    double best = (current - p).squaredNorm();
    near.clear();
    for (uint32_t c : domain.faces[domain.points[v].face]) near.insert(near.end(), bases_of_vertex[c].begin(), bases_of_vertex[c].end());
    std::sort(near.begin(), near.end());
    near.erase(std::unique(near.begin(), near.end()), near.end());
    for (uint32_t base : near)
      for (uint32_t fi : finest_of_base[base]) LocateIfCloser(p, fi, faces[fi].corners, sr, v, &best, m);
  }
}

// Snapping: onto an input vertex located in a finest face moves, when one is
// free, a corner of that face of the finest level (the nearest first, in the
// order of the barycentric weights over all input vertices): that semiregular
// vertex then sits exactly on the input vertex in every frame (surface
// tracking), so resampling the semiregular animation back onto the input's
// connectivity is exact there. Only vertices of the finest level move (no
// coarser prediction depends on them), by less than a face, and only when no
// face around them turns by more than 75 degrees from its unsnapped shape or
// degenerates (average frame). The input vertices
// located in the faces around a moved vertex are located again in those faces.
uint32_t SnapToInput(const Animation& input, const std::vector<float>& positions, SemiregularMesh& m) {
  if (m.levels == 0) return 0;
  const uint32_t first_movable = m.level_vertices[0];  // base vertices are input vertices already
  const std::vector<Triangle>& finest = m.finest();
  std::vector<std::vector<uint32_t>> faces_of(m.vertex_count());
  for (uint32_t f = 0; f < finest.size(); ++f)
    for (uint32_t c : finest[f]) faces_of[c].push_back(f);
  std::vector<uint32_t> triangle_of(input.vertex_count, UINT32_MAX);
  for (uint32_t t = 0; t < input.triangles.size(); ++t)
    for (uint32_t c : input.triangles[t])
      if (triangle_of[c] == UINT32_MAX) triangle_of[c] = t;
  std::vector<Eigen::Vector3d> sr(m.vertex_count());
  for (uint32_t v = 0; v < m.vertex_count(); ++v) sr[v] = SourcePoint(input, positions, m.source_triangle, m.source_bary, v);
  const std::vector<Eigen::Vector3d> sr0 = sr;  // faces are checked against their unsnapped shape
  struct Claim {
    float weight;
    uint32_t input, corner;  // corner 0..2 of the input vertex's face
  };
  std::vector<Claim> claims;
  for (uint32_t v = 0; v < input.vertex_count; ++v) {
    if (m.original_face[v] == UINT32_MAX || triangle_of[v] == UINT32_MAX) continue;
    const Triangle& t = finest[m.original_face[v]];
    for (uint32_t k = 0; k < 3; ++k)
      if (t[k] >= first_movable) claims.push_back({m.original_bary[v][k], v, k});
  }
  std::sort(claims.begin(), claims.end(), [](const Claim& a, const Claim& b) {
    return a.weight != b.weight ? a.weight > b.weight : a.input < b.input;
  });
  std::vector<uint8_t> taken(m.vertex_count(), 0);
  std::vector<uint8_t> relocate(finest.size(), 0);
  uint32_t snapped = 0;
  std::vector<uint32_t> snapped_input(m.vertex_count(), UINT32_MAX);
  std::vector<uint8_t> done(input.vertex_count, 0);
  for (const Claim& c : claims) {
    const uint32_t s = finest[m.original_face[c.input]][c.corner];
    if (taken[s] || done[c.input]) continue;
    const Eigen::Vector3d target = InputPoint(positions, c.input);
    bool ok = true;
    for (uint32_t f : faces_of[s]) {
      const Triangle& t = finest[f];
      Eigen::Vector3d p[3], q[3];
      for (int k = 0; k < 3; ++k) p[k] = sr0[t[size_t(k)]], q[k] = sr[t[size_t(k)]];
      for (int k = 0; k < 3; ++k)
        if (t[size_t(k)] == s) q[k] = target;
      const Eigen::Vector3d n0 = (p[1] - p[0]).cross(p[2] - p[0]), n1 = (q[1] - q[0]).cross(q[2] - q[0]);
      if (!(n0.dot(n1) > 0.1 * n0.squaredNorm())) ok = false;  // flipped, tilted or shrunk
    }
    if (!ok) continue;
    taken[s] = 1;
    done[c.input] = 1;
    sr[s] = target;
    const Triangle& it = input.triangles[triangle_of[c.input]];
    m.source_triangle[s] = triangle_of[c.input];
    for (int k = 0; k < 3; ++k) m.source_bary[s][size_t(k)] = it[size_t(k)] == c.input ? 1.f : 0.f;
    snapped_input[s] = c.input;
    for (uint32_t f : faces_of[s]) relocate[f] = 1;
    ++snapped;
  }
  // Locate again the input vertices of the faces that changed, among the faces around their face.
  for (uint32_t v = 0; v < input.vertex_count; ++v) {
    const uint32_t f0 = m.original_face[v];
    if (f0 == UINT32_MAX || !relocate[f0]) continue;
    const Triangle& t0 = finest[f0];
    bool exact = false;
    for (int k = 0; k < 3; ++k)
      if (snapped_input[t0[size_t(k)]] == v) {
        m.original_bary[v] = {0, 0, 0};
        m.original_bary[v][size_t(k)] = 1;
        exact = true;
      }
    if (exact) continue;
    const Eigen::Vector3d p = InputPoint(positions, v);
    double best = INFINITY;
    for (uint32_t corner : t0)
      for (uint32_t f : faces_of[corner]) LocateIfCloser(p, f, finest[f], sr, v, &best, m);
  }
  return snapped;
}

}  // namespace

SemiregularMesh Build(const maps::BaseDomain& domain, uint32_t levels, const Animation& input,
                      const std::vector<float>& positions, uint32_t smoothing_iterations, bool snap_input_vertices,
                      uint32_t* located_outside) {
  const uint32_t input_vertex_count = input.vertex_count;
  const std::vector<Triangle>& input_triangles = input.triangles;
  SemiregularMesh m;
  m.levels = levels;
  m.base_components = domain.components;
  // Vertex parameters: base face and barycentric coordinates.
  std::vector<uint32_t> vertex_base;
  std::vector<Bary> vertex_bary;
  std::vector<DomainFace> faces;
  const uint32_t base_count = uint32_t(domain.vertices.size());
  vertex_base.resize(base_count, UINT32_MAX);
  vertex_bary.resize(base_count);
  for (uint32_t f = 0; f < domain.faces.size(); ++f) {
    DomainFace df{domain.faces[f], f, {Bary{1, 0, 0}, Bary{0, 1, 0}, Bary{0, 0, 1}}};
    for (int k = 0; k < 3; ++k)
      if (vertex_base[df.corners[k]] == UINT32_MAX) vertex_base[df.corners[k]] = f, vertex_bary[df.corners[k]] = df.bary[k];
    faces.push_back(df);
  }
  m.level_vertices.push_back(base_count);
  m.level_triangles.emplace_back(domain.faces);
  for (uint32_t level = 0; level < levels; ++level) {
    std::unordered_map<uint64_t, uint32_t> midpoint;
    midpoint.reserve(faces.size() * 2);
    std::vector<DomainFace> next;
    next.reserve(faces.size() * 4);
    auto mid = [&](const DomainFace& f, int i, int j) {
      const uint32_t a = f.corners[i], b = f.corners[j];
      auto [it, fresh] = midpoint.emplace(EdgeKey(a, b), uint32_t(vertex_base.size()));
      if (fresh) {
        vertex_base.push_back(f.base);
        vertex_bary.push_back(Mid(f.bary[i], f.bary[j]));
        m.parent_edge.push_back({a, b});
      }
      return it->second;
    };
    for (const DomainFace& f : faces) {
      const uint32_t ab = mid(f, 0, 1), bc = mid(f, 1, 2), ca = mid(f, 2, 0);
      const Bary mab = Mid(f.bary[0], f.bary[1]), mbc = Mid(f.bary[1], f.bary[2]), mca = Mid(f.bary[2], f.bary[0]);
      next.push_back({{f.corners[0], ab, ca}, f.base, {f.bary[0], mab, mca}});
      next.push_back({{ab, f.corners[1], bc}, f.base, {mab, f.bary[1], mbc}});
      next.push_back({{ca, bc, f.corners[2]}, f.base, {mca, mbc, f.bary[2]}});
      next.push_back({{ab, bc, ca}, f.base, {mab, mbc, mca}});
    }
    faces.swap(next);
    m.level_vertices.push_back(uint32_t(vertex_base.size()));
    std::vector<Triangle> tris(faces.size());
    for (size_t i = 0; i < faces.size(); ++i) tris[i] = faces[i].corners;
    m.level_triangles.push_back(std::move(tris));
  }

  // Locate every semiregular vertex on the input mesh, base face by base face:
  // the input triangles touching the face are laid out in its plane.
  const uint32_t vertex_count = uint32_t(vertex_base.size());
  m.source_triangle.assign(vertex_count, 0);
  m.source_bary.assign(vertex_count, {1, 0, 0});
  std::vector<std::vector<uint32_t>> vertices_of_face(domain.faces.size()), triangles_of_face(domain.faces.size());
  for (uint32_t v = 0; v < vertex_count; ++v) vertices_of_face[vertex_base[v]].push_back(v);
  // An input triangle is a candidate for every base face its corners touch: a
  // corner on a base vertex touches all faces around it, one on a base edge both faces.
  std::vector<std::vector<uint32_t>> faces_of_vertex(domain.vertices.size());
  std::unordered_map<uint64_t, std::vector<uint32_t>> faces_of_edge;
  for (uint32_t f = 0; f < domain.faces.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      faces_of_vertex[domain.faces[f][k]].push_back(f);
      faces_of_edge[EdgeKey(domain.faces[f][k], domain.faces[f][(k + 1) % 3])].push_back(f);
    }
  std::vector<uint32_t> touched;
  for (uint32_t t = 0; t < input_triangles.size(); ++t) {
    touched.clear();
    for (int k = 0; k < 3; ++k) {
      const maps::DomainPoint& p = domain.points[input_triangles[t][k]];
      if (p.face == UINT32_MAX) continue;
      const Triangle& ft = domain.faces[p.face];
      int nonzero = 0, first = -1, second = -1;
      for (int j = 0; j < 3; ++j)
        if (p.bary[j] != 0) (nonzero++ == 0 ? first : second) = j;
      if (nonzero == 1) touched.insert(touched.end(), faces_of_vertex[ft[first]].begin(), faces_of_vertex[ft[first]].end());
      else if (nonzero == 2) {
        const auto& e = faces_of_edge[EdgeKey(ft[first], ft[second])];
        touched.insert(touched.end(), e.begin(), e.end());
      } else touched.push_back(p.face);
    }
    std::sort(touched.begin(), touched.end());
    touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
    for (uint32_t f : touched) triangles_of_face[f].push_back(t);
  }
  BaseLayouts layouts(domain);
  std::vector<uint32_t> lost;
  struct Candidate {
    uint32_t triangle;
    std::array<Vec2, 3> corners;
    int depth;
  };
  std::vector<Candidate> near, wide;
  std::unordered_map<uint32_t, int> depth;
  std::vector<uint32_t> gathered;
  auto collect = [&](const std::vector<uint32_t>& triangles, const std::unordered_map<uint32_t, Vec2>& layout,
                     std::vector<Candidate>* out) {
    out->clear();
    for (uint32_t t : triangles) {
      Candidate c{t, {}, 0};
      bool ok = true;
      for (int k = 0; k < 3 && ok; ++k)
        ok = layouts.Place(layout, depth, domain.points[input_triangles[t][k]], &c.corners[k], &c.depth);
      if (ok) out->push_back(c);
    }
    // Where the layout around a vertex overlaps itself, the exactly laid out triangles win.
    std::stable_sort(out->begin(), out->end(), [](const Candidate& a, const Candidate& b) { return a.depth < b.depth; });
  };
  auto search = [](const std::vector<Candidate>& candidates, const Vec2& q, double* best_score, Bary* best,
                   uint32_t* best_t) {
    for (const Candidate& c : candidates) {
      const Bary l = Barycentric2D(c.corners, q);
      const double score = std::min({l[0], l[1], l[2]});
      if (score > *best_score) *best_score = score, *best = l, *best_t = c.triangle;
      if (score >= -1e-12) return;
    }
  };
  for (uint32_t f = 0; f < domain.faces.size(); ++f) {
    if (vertices_of_face[f].empty()) continue;
    const auto layout = layouts.Layout(f, &depth);
    collect(triangles_of_face[f], layout, &near);
    bool have_wide = false;
    const Triangle& ft = domain.faces[f];
    for (uint32_t v : vertices_of_face[f]) {
      const Bary& b = vertex_bary[v];
      const Vec2 q = b[0] * layout.at(ft[0]) + b[1] * layout.at(ft[1]) + b[2] * layout.at(ft[2]);
      double best_score = -1e300;
      Bary best{1, 0, 0};
      uint32_t best_t = near.empty() ? 0 : near[0].triangle;
      search(near, q, &best_score, &best, &best_t);
      if (best_score < -1e-9) {
        // Not covered by the triangles touching the face: try those of the faces around its corners,
        // taking one only if it contains the point.
        if (!have_wide) {
          gathered.clear();
          for (uint32_t corner : ft)
            for (uint32_t g : faces_of_vertex[corner])
              gathered.insert(gathered.end(), triangles_of_face[g].begin(), triangles_of_face[g].end());
          std::sort(gathered.begin(), gathered.end());
          gathered.erase(std::unique(gathered.begin(), gathered.end()), gathered.end());
          collect(gathered, layout, &wide);
          have_wide = true;
        }
        double wide_score = -1e300;
        Bary wide_best{1, 0, 0};
        uint32_t wide_t = 0;
        search(wide, q, &wide_score, &wide_best, &wide_t);
        if (wide_score >= -1e-9) best_score = wide_score, best = wide_best, best_t = wide_t;
      }
      // Just outside the nearest candidate (round-off on a boundary or base edge):
      // clamp onto it. Clearly outside every candidate: placed from its parents below.
      if (best_score < kLostScore) lost.push_back(v);
      // Stored coordinates are exact barycentrics: round-off below zero is clamped.
      double sum = 0;
      for (double& x : best) sum += (x = std::max(x, 0.0));
      for (double& x : best) x = sum > 0 ? x / sum : 1.0 / 3;
      m.source_triangle[v] = best_t;
      m.source_bary[v] = {float(best[0]), float(best[1]), float(best[2])};
    }
  }
  const uint32_t moved = PlaceLost(input, positions, base_count, m.parent_edge, &lost, &m.source_triangle, &m.source_bary);
  if (located_outside) *located_outside = moved;
  for (uint32_t i = 0; i < smoothing_iterations; ++i) Relax(input, positions, base_count, m);

  // Inverse map: the finest faces of each base face form a regular grid of
  // n = 2^levels steps; an input vertex's barycentric coordinates pick its cell.
  const uint32_t n = 1u << levels;
  auto grid = [n](const Bary& b) {
    return std::array<int64_t, 2>{std::llround(b[1] * n), std::llround(b[2] * n)};
  };
  auto cell_key = [](uint32_t base, int64_t i, int64_t j, int up) {
    return (uint64_t(base) << 32) | (uint64_t(i) << 17) | (uint64_t(j) << 1) | uint64_t(up);
  };
  std::unordered_map<uint64_t, uint32_t> cells;
  cells.reserve(faces.size());
  for (uint32_t fi = 0; fi < faces.size(); ++fi) {
    const DomainFace& f = faces[fi];
    std::array<std::array<int64_t, 2>, 3> g{grid(f.bary[0]), grid(f.bary[1]), grid(f.bary[2])};
    const int64_t i = std::min({g[0][0], g[1][0], g[2][0]}), j = std::min({g[0][1], g[1][1], g[2][1]});
    bool has_origin = false;
    for (const auto& c : g) has_origin |= c[0] == i && c[1] == j;
    cells[cell_key(f.base, i, j, has_origin ? 0 : 1)] = fi;
  }
  m.original_face.assign(input_vertex_count, UINT32_MAX);
  m.original_bary.assign(input_vertex_count, {1, 0, 0});
  for (uint32_t v = 0; v < input_vertex_count; ++v) {
    const maps::DomainPoint& p = domain.points[v];
    if (p.face == UINT32_MAX) continue;
    const double u = std::clamp(p.bary[1], 0.0, 1.0) * n, w = std::clamp(p.bary[2], 0.0, 1.0) * n;
    int64_t i = int64_t(std::floor(u)), j = int64_t(std::floor(w));
    double fu = u - double(i), fw = w - double(j);
    while (i + j >= int64_t(n)) {  // on the far edge: step back into a cell
      if (i > 0) --i, fu += 1;
      else --j, fw += 1;
    }
    const bool up = fu + fw <= 1 || i + j + 1 >= int64_t(n);  // no inverted cell touches the far edge
    auto it = cells.find(cell_key(p.face, i, j, up ? 0 : 1));
    if (it == cells.end()) continue;
    // Barycentric coordinates on the cell's grid corners, then in the face's corner order.
    std::array<std::array<int64_t, 2>, 3> corner;
    Bary w3;
    if (up) corner = {{{i, j}, {i + 1, j}, {i, j + 1}}}, w3 = {1 - fu - fw, fu, fw};
    else corner = {{{i + 1, j + 1}, {i, j + 1}, {i + 1, j}}}, w3 = {fu + fw - 1, 1 - fu, 1 - fw};
    for (double& x : w3) x = std::max(x, 0.0);  // round-off on the cell's border
    const DomainFace& f = faces[it->second];
    std::array<float, 3> out{0, 0, 0};
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c)
        if (grid(f.bary[k]) == corner[c]) out[k] = float(w3[c]);
    m.original_face[v] = it->second;
    m.original_bary[v] = out;
  }
  RefineInverseMap(domain, faces, input, positions, m);
  if (snap_input_vertices) m.snapped_vertices = SnapToInput(input, positions, m);
  return m;
}

}  // namespace meshwave::semiregular
