#include "maps.h"

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModAspectRatioT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>
#include <cmath>
#include <unordered_map>

#include "meshwave/topology.h"

namespace meshwave::maps {
namespace {

struct MapsTraits : public OpenMesh::DefaultTraits {
  typedef OpenMesh::Vec3d Point;
  typedef OpenMesh::Vec3d Normal;
  VertexAttributes(OpenMesh::Attributes::Status);
  FaceAttributes(OpenMesh::Attributes::Status | OpenMesh::Attributes::Normal);
  EdgeAttributes(OpenMesh::Attributes::Status);
  HalfedgeAttributes(OpenMesh::Attributes::Status | OpenMesh::Attributes::PrevHalfedge);
};
using Mesh = OpenMesh::TriMesh_ArrayKernelT<MapsTraits>;
using CollapseInfo = OpenMesh::Decimater::CollapseInfoT<Mesh>;
constexpr double kPi = 3.14159265358979323846;
// Each component keeps at least this many base vertices (all of them when smaller).
constexpr uint32_t kMinComponentBase = 128;

// A point of the parameterization: barycentric coordinates on the corners
// (current mesh vertices) of the face it lies in.
struct Located {
  int face = -1;  // -1: the point is still a vertex of the mesh
  std::array<int, 3> corners{-1, -1, -1};
  std::array<double, 3> bary{1, 0, 0};
};

// Keeps the MAPS parameterization up to date across half-edge collapses.
class Parameterization {
 public:
  Parameterization(Mesh& mesh, std::vector<uint32_t> component, std::vector<uint32_t> minimum)
      : mesh_(mesh), points_(mesh.n_vertices()), face_points_(mesh.n_faces()),
        component_(std::move(component)), minimum_(std::move(minimum)) {
    left_.assign(minimum_.size(), 0);
    members_.resize(minimum_.size());
    for (size_t v = 0; v < component_.size(); ++v) {
      ++left_[component_[v]];
      members_[component_[v]].push_back(uint32_t(v));
    }
    for (size_t c = 0; c < left_.size(); ++c)
      if (left_[c] <= minimum_[c]) Lock(uint32_t(c));
  }

  // Before v0 goes: lay its 1-ring flat (conformal map z^a) and record where
  // every point in its star lies.
  // A collapse is legal for the parameterization when the flattened 1-ring of
  // v0, re-triangulated as a fan from v1, has no flipped triangle.
  bool FanIsValid(const CollapseInfo& ci) {
    if (!Flatten(ci.v0)) return false;
    const auto& p1 = ring_pos_.at(ci.v1.idx());
    for (size_t i = 0; i < star_faces_.size(); ++i) {
      const int a = ring_[i], b = ring_[(i + 1) % ring_.size()];
      if (a == ci.v1.idx() || b == ci.v1.idx()) continue;
      const auto &pa = ring_pos_.at(a), &pb = ring_pos_.at(b);
      const double cross = (pa[0] - p1[0]) * (pb[1] - p1[1]) - (pb[0] - p1[0]) * (pa[1] - p1[1]);
      const double scale = std::hypot(pa[0] - p1[0], pa[1] - p1[1]) * std::hypot(pb[0] - p1[0], pb[1] - p1[1]);
      if (!(cross > 1e-6 * scale)) return false;
    }
    return true;
  }

  // Before v0 goes: lay its 1-ring flat (conformal map z^a) and record where
  // every point in its star lies.
  void Before(const CollapseInfo& ci) {
    pending_.clear();
    Flatten(ci.v0);
    const Mesh::VertexHandle v0 = ci.v0;
    // The removed vertex itself and every point in its star.
    pending_.push_back({uint32_t(v0.idx()), 0.0, 0.0});
    for (int f : star_faces_) {
      for (uint32_t p : face_points_[size_t(f)]) {
        const Located& l = points_[p];
        double x = 0, y = 0;
        for (int k = 0; k < 3; ++k) {
          const auto& q = ring_pos_.at(l.corners[size_t(k)]);
          x += l.bary[size_t(k)] * q[0];
          y += l.bary[size_t(k)] * q[1];
        }
        pending_.push_back({p, x, y});
      }
      face_points_[size_t(f)].clear();
    }
  }

  // After the collapse the surviving star faces fan around v1: put every
  // recorded point in the one containing it (or the nearest, clamped).
  void After(const CollapseInfo& ci) {
    struct Fan {
      int face;
      std::array<int, 3> corners;
    };
    std::vector<Fan> fan;
    for (int f : star_faces_) {
      const Mesh::FaceHandle fh = mesh_.face_handle(f);
      if (mesh_.status(fh).deleted()) continue;
      Fan entry{f, {-1, -1, -1}};
      int k = 0;
      for (Mesh::FaceVertexIter it = mesh_.fv_iter(fh); it.is_valid() && k < 3; ++it) entry.corners[size_t(k++)] = it->idx();
      fan.push_back(entry);
    }
    for (const Pending& p : pending_) {
      double best_score = -1e300;
      Located best;
      for (const Fan& f : fan) {
        std::array<double, 3> b;
        if (!Barycentric(f.corners, p.x, p.y, &b)) continue;
        const double score = std::min({b[0], b[1], b[2]});
        if (score > best_score) {
          best_score = score;
          best = {f.face, f.corners, b};
        }
        if (score >= 0) break;
      }
      if (best.face < 0) {  // degenerate fan: attach to v1
        best = {fan.empty() ? -1 : fan[0].face, fan.empty() ? std::array<int, 3>{-1, -1, -1} : fan[0].corners, {0, 0, 0}};
        for (int k = 0; k < 3; ++k)
          if (best.corners[size_t(k)] == ci.v1.idx()) best.bary[size_t(k)] = 1;
      }
      if (best_score < 0) {
        if (best_score < -1e-6) ++clamped_;  // below that it is round-off on an edge
        double sum = 0;
        for (double& b : best.bary) sum += (b = std::max(b, 0.0));
        for (double& b : best.bary) b = sum > 0 ? b / sum : 1.0 / 3;
      }
      points_[p.point] = best;
      if (best.face >= 0) face_points_[size_t(best.face)].push_back(p.point);
    }
    const uint32_t c = component_[size_t(ci.v0.idx())];
    if (--left_[c] <= minimum_[c]) Lock(c);
  }

  const Located& point(size_t v) const { return points_[v]; }
  uint32_t clamped() const { return clamped_; }

 private:
  struct Pending {
    uint32_t point;
    double x, y;
  };

  // Ring of v0 (ring_), its star faces (star_faces_: face i spans v0, ring_[i],
  // ring_[i + 1]) and the ring laid flat with v0 at the origin (ring_pos_).
  bool Flatten(Mesh::VertexHandle v0) {
    ring_.clear();
    ring_pos_.clear();
    star_faces_.clear();
    const bool boundary = mesh_.is_boundary(v0);
    const Mesh::HalfedgeHandle start = mesh_.halfedge_handle(v0);
    const Mesh::HalfedgeHandle first = boundary ? mesh_.ccw_rotated_halfedge_handle(start) : start;
    std::vector<Mesh::HalfedgeHandle> hs;
    Mesh::HalfedgeHandle h = first;
    do {
      hs.push_back(h);
      h = mesh_.ccw_rotated_halfedge_handle(h);
    } while (h != first && hs.size() < 4096);
    for (Mesh::HalfedgeHandle oh : hs) ring_.push_back(mesh_.to_vertex_handle(oh).idx());
    const size_t faces = boundary ? hs.size() - 1 : hs.size();
    const Mesh::Point c = mesh_.point(v0);
    std::vector<double> angle(faces);
    double total = 0;
    for (size_t i = 0; i < faces; ++i) {
      Mesh::Point a = mesh_.point(mesh_.vertex_handle(ring_[i])) - c;
      Mesh::Point b = mesh_.point(mesh_.vertex_handle(ring_[(i + 1) % ring_.size()])) - c;
      double cosang = OpenMesh::dot(a, b) / std::max(a.norm() * b.norm(), 1e-300);
      angle[i] = std::acos(std::clamp(cosang, -1.0, 1.0));
      total += angle[i];
      star_faces_.push_back(mesh_.face_handle(hs[i]).idx());
    }
    if (!(total > 1e-12)) return false;
    const double scale = (boundary ? kPi : 2 * kPi) / total;
    double phi = 0;
    for (size_t i = 0; i < ring_.size(); ++i) {
      double r = std::pow(std::max((mesh_.point(mesh_.vertex_handle(ring_[i])) - c).norm(), 1e-300), scale);
      ring_pos_[ring_[i]] = {r * std::cos(phi), r * std::sin(phi)};
      if (i < faces) phi += scale * angle[i];
    }
    ring_pos_[v0.idx()] = {0.0, 0.0};
    return true;
  }

  bool Barycentric(const std::array<int, 3>& corners, double x, double y, std::array<double, 3>* b) const {
    auto pa = ring_pos_.find(corners[0]), pb = ring_pos_.find(corners[1]), pc = ring_pos_.find(corners[2]);
    if (pa == ring_pos_.end() || pb == ring_pos_.end() || pc == ring_pos_.end()) return false;
    const auto &a = pa->second, &bb = pb->second, &c = pc->second;
    const double det = (bb[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (bb[1] - a[1]);
    if (std::fabs(det) < 1e-300) return false;
    const double l1 = ((x - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (y - a[1])) / det;
    const double l2 = ((bb[0] - a[0]) * (y - a[1]) - (x - a[0]) * (bb[1] - a[1])) / det;
    *b = {1 - l1 - l2, l1, l2};
    return true;
  }

  void Lock(uint32_t c) {
    for (uint32_t v : members_[c]) mesh_.status(mesh_.vertex_handle(int(v))).set_locked(true);
  }

  Mesh& mesh_;
  std::vector<Located> points_;
  std::vector<std::vector<uint32_t>> face_points_;
  std::vector<uint32_t> component_, minimum_, left_;
  std::vector<std::vector<uint32_t>> members_;
  std::vector<int> ring_, star_faces_;
  std::unordered_map<int, std::array<double, 2>> ring_pos_;
  std::vector<Pending> pending_;
  uint32_t clamped_ = 0;
};

// A binary decimater module that only forwards collapses to the parameterization.
class ModMaps : public OpenMesh::Decimater::ModBaseT<Mesh> {
 public:
  typedef OpenMesh::Decimater::ModHandleT<ModMaps> Handle;
  explicit ModMaps(Mesh& mesh) : OpenMesh::Decimater::ModBaseT<Mesh>(mesh, true) {}
  const std::string& name() const override {
    static const std::string kName("MAPS parameterization");
    return kName;
  }
  float collapse_priority(const CollapseInfo& ci) override {
    return param_->FanIsValid(ci) ? float(LEGAL_COLLAPSE) : float(ILLEGAL_COLLAPSE);
  }
  void preprocess_collapse(const CollapseInfo& ci) override { param_->Before(ci); }
  void postprocess_collapse(const CollapseInfo& ci) override { param_->After(ci); }
  void set_parameterization(Parameterization* p) { param_ = p; }

 private:
  Parameterization* param_ = nullptr;
};

// Smallest vertex count a component may keep: a closed genus-g surface needs
// ceil((7 + sqrt(1 + 48 g)) / 2) vertices; boundaries need room too.
uint32_t MinimumVertices(int64_t genus, uint32_t boundary_loops) {
  const double g = double(std::max<int64_t>(genus, 0));
  uint32_t closed = uint32_t(std::ceil((7 + std::sqrt(1 + 48 * g)) / 2));
  return std::max<uint32_t>(4, closed + 3 * boundary_loops);
}

}  // namespace

Result<BaseDomain> BuildBaseDomain(uint32_t vertex_count, const std::vector<Triangle>& triangles,
                                   const std::vector<float>& positions, const MapsOptions& options) {
  Mesh mesh;
  for (uint32_t v = 0; v < vertex_count; ++v)
    mesh.add_vertex(Mesh::Point(positions[3 * v], positions[3 * v + 1], positions[3 * v + 2]));
  for (size_t t = 0; t < triangles.size(); ++t) {
    const Triangle& tri = triangles[t];
    Mesh::FaceHandle f = mesh.add_face(mesh.vertex_handle(int(tri[0])), mesh.vertex_handle(int(tri[1])),
                                       mesh.vertex_handle(int(tri[2])));
    if (!f.is_valid())
      return Status(StatusCode::kInvalidData, "MAPS: triangle " + std::to_string(t) +
                                                  " cannot join the half-edge mesh (non-manifold or inconsistently "
                                                  "oriented); prepare the animation first");
  }
  mesh.update_face_normals();

  // Components with their own minimum size; isolated vertices are locked.
  uint32_t component_count = 0;
  std::vector<uint32_t> tri_comp = TriangleComponents(vertex_count, triangles, &component_count);
  std::vector<uint32_t> vertex_comp(vertex_count, component_count);
  std::vector<std::vector<Triangle>> comp_tris(component_count);
  for (size_t t = 0; t < triangles.size(); ++t) {
    for (uint32_t v : triangles[t]) vertex_comp[v] = tri_comp[t];
    comp_tris[tri_comp[t]].push_back(triangles[t]);
  }
  std::vector<uint32_t> minimum(component_count + 1, UINT32_MAX);  // last slot: isolated vertices
  // Every component keeps at least its share of the target and kMinComponentBase
  // vertices: QSlim alone crushes small parts first (chickenCrossing's 28-vertex
  // claws became tetrahedra, 11 % of the diagonal off).
  std::vector<uint32_t> component_size(component_count, 0);
  for (uint32_t v = 0; v < vertex_count; ++v)
    if (vertex_comp[v] < component_count) ++component_size[vertex_comp[v]];
  const double share = std::min(1.0, double(options.target_vertices) / std::max<uint32_t>(vertex_count, 1));
  for (uint32_t c = 0; c < component_count; ++c) {
    TopologyStats s = ComputeTopology(vertex_count, comp_tris[c]);
    const uint32_t by_share = uint32_t(std::ceil(share * component_size[c]));
    minimum[c] = std::max({MinimumVertices(s.genus, s.boundary_loops), by_share,
                           std::min(component_size[c], kMinComponentBase)});
  }

  Parameterization param(mesh, vertex_comp, minimum);
  OpenMesh::Decimater::DecimaterT<Mesh> decimater(mesh);
  OpenMesh::Decimater::ModQuadricT<Mesh>::Handle quadric;
  OpenMesh::Decimater::ModNormalFlippingT<Mesh>::Handle flips;
  OpenMesh::Decimater::ModAspectRatioT<Mesh>::Handle aspect;
  ModMaps::Handle maps;
  decimater.add(quadric);
  decimater.add(flips);
  decimater.add(aspect);
  decimater.add(maps);
  if (options.max_quadric_error > 0)
    decimater.module(quadric).set_max_err(options.max_quadric_error, false);
  else
    decimater.module(quadric).unset_max_err();
  decimater.module(flips).set_max_normal_deviation(options.max_normal_flip_degrees);
  decimater.module(aspect).set_aspect_ratio(float(1.0 / std::max(options.min_aspect_ratio, 1e-6)));
  decimater.module(maps).set_parameterization(&param);
  if (!decimater.initialize()) return Status(StatusCode::kInvalidData, "MAPS: the decimater did not initialize");
  BaseDomain out;
  out.collapses = uint32_t(decimater.decimate_to(std::max<uint32_t>(options.target_vertices, 1)));
  out.components = component_count;
  out.clamped_points = param.clamped();

  // Base vertices and faces in input order.
  std::vector<uint32_t> base_index(vertex_count, UINT32_MAX);
  for (uint32_t v = 0; v < vertex_count; ++v) {
    Mesh::VertexHandle vh = mesh.vertex_handle(int(v));
    if (mesh.status(vh).deleted() || vertex_comp[v] == component_count) continue;
    base_index[v] = uint32_t(out.vertices.size());
    out.vertices.push_back(v);
    const Mesh::Point& p = mesh.point(vh);
    out.positions.insert(out.positions.end(), {p[0], p[1], p[2]});
  }
  std::vector<uint32_t> face_index(mesh.n_faces(), UINT32_MAX);
  std::vector<uint32_t> vertex_face(out.vertices.size(), UINT32_MAX);
  std::vector<uint8_t> vertex_corner(out.vertices.size(), 0);
  for (Mesh::FaceHandle fh : mesh.faces()) {
    if (mesh.status(fh).deleted()) continue;
    Triangle t{};
    int k = 0;
    for (Mesh::FaceVertexIter it = mesh.fv_iter(fh); it.is_valid() && k < 3; ++it, ++k) {
      t[size_t(k)] = base_index[size_t(it->idx())];
      if (vertex_face[t[size_t(k)]] == UINT32_MAX) {
        vertex_face[t[size_t(k)]] = uint32_t(out.faces.size());
        vertex_corner[t[size_t(k)]] = uint8_t(k);
      }
    }
    face_index[size_t(fh.idx())] = uint32_t(out.faces.size());
    out.faces.push_back(t);
  }
  out.points.resize(vertex_count);
  for (uint32_t v = 0; v < vertex_count; ++v) {
    DomainPoint& d = out.points[v];
    if (base_index[v] != UINT32_MAX) {
      d.face = vertex_face[base_index[v]];
      d.bary = {0, 0, 0};
      d.bary[vertex_corner[base_index[v]]] = 1;
      continue;
    }
    const Located& l = param.point(v);
    if (l.face < 0 || face_index[size_t(l.face)] == UINT32_MAX) {
      d.face = UINT32_MAX;  // isolated vertex: not on any surface
      continue;
    }
    d.face = face_index[size_t(l.face)];
    // Reorder the barycentric coordinates to the base face's corner order.
    const Triangle& t = out.faces[d.face];
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 3; ++j)
        if (base_index[size_t(l.corners[size_t(j)])] == t[size_t(k)]) d.bary[size_t(k)] = l.bary[size_t(j)];
  }
  return out;
}

}  // namespace meshwave::maps
