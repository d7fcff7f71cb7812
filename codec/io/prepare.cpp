// Validation, welding and non-manifold repair of input animations.
#include "meshwave/prepare.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <unordered_map>

#include "../common/edge_map.h"

namespace meshwave {
namespace {

std::string ListIndices(const std::vector<uint32_t>& items) {
  std::string s;
  for (size_t i = 0; i < items.size(); ++i) s += (i ? ", " : "") + std::to_string(items[i]);
  return s;
}

double TriangleArea(const float* p, const Triangle& t) {
  double e1[3], e2[3];
  for (int k = 0; k < 3; ++k) {
    e1[k] = double(p[3 * t[1] + k]) - p[3 * t[0] + k];
    e2[k] = double(p[3 * t[2] + k]) - p[3 * t[0] + k];
  }
  double c[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
  return 0.5 * std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
}

void FindNonManifold(const Animation& a, size_t max_listed, ValidationReport* r) {
  const auto edges = BuildEdgeMap(a.triangles);
  for (const auto& [key, uses] : edges) {
    if (IsManifoldEdge(uses)) continue;
    ++r->non_manifold_edges;
    if (r->non_manifold_edge_list.size() < max_listed)
      r->non_manifold_edge_list.push_back({uint32_t(key >> 32), uint32_t(key & 0xffffffffu)});
  }
  std::vector<uint32_t> corner_fan, fan_count;
  VertexFans(a.vertex_count, a.triangles, edges, &corner_fan, &fan_count);
  for (uint32_t v = 0; v < a.vertex_count; ++v) {
    if (fan_count[v] <= 1) continue;
    ++r->non_manifold_vertices;
    if (r->non_manifold_vertex_list.size() < max_listed) r->non_manifold_vertex_list.push_back(v);
  }
  // Sort listed edges so messages are deterministic (the edge map is unordered).
  std::sort(r->non_manifold_edge_list.begin(), r->non_manifold_edge_list.end());
}

// Groups vertices whose positions are bit-identical in every frame.
std::vector<uint32_t> WeldMap(const Animation& a, uint32_t* welded_count) {
  const size_t frames = a.frame_count();
  std::vector<uint64_t> hash(a.vertex_count, 1469598103934665603ull);
  for (size_t f = 0; f < frames; ++f) {
    const float* p = a.frame(f);
    for (uint32_t v = 0; v < a.vertex_count; ++v) {
      for (int k = 0; k < 3; ++k) {
        float value = p[3 * v + k] == 0.0f ? 0.0f : p[3 * v + k];  // -0 and +0 coincide
        uint32_t bits;
        std::memcpy(&bits, &value, 4);
        hash[v] = (hash[v] ^ bits) * 1099511628211ull;
      }
    }
  }
  auto same = [&](uint32_t u, uint32_t v) {
    for (size_t f = 0; f < frames; ++f)
      for (int k = 0; k < 3; ++k)
        if (a.vertex(f, u)[k] != a.vertex(f, v)[k]) return false;
    return true;
  };
  std::unordered_multimap<uint64_t, uint32_t> by_hash;
  by_hash.reserve(a.vertex_count);
  std::vector<uint32_t> map(a.vertex_count);
  uint32_t next = 0;
  for (uint32_t v = 0; v < a.vertex_count; ++v) {
    uint32_t target = UINT32_MAX;
    auto range = by_hash.equal_range(hash[v]);
    for (auto it = range.first; it != range.second && target == UINT32_MAX; ++it)
      if (same(it->second, v)) target = map[it->second];
    if (target == UINT32_MAX) {
      target = next++;
      by_hash.emplace(hash[v], v);
    }
    map[v] = target;
  }
  *welded_count = next;
  return map;
}

// Gives each extra fan of a non-manifold vertex its own copy of the vertex.
// `origin` maps every vertex to the vertex it was copied from.
uint32_t SplitFans(std::vector<Triangle>* triangles, std::vector<uint32_t>* origin) {
  const uint32_t vertex_count = uint32_t(origin->size());
  const auto edges = BuildEdgeMap(*triangles);
  std::vector<uint32_t> corner_fan, fan_count;
  VertexFans(vertex_count, *triangles, edges, &corner_fan, &fan_count);
  std::vector<uint32_t> first_copy(vertex_count, 0);
  uint32_t copies = 0;
  for (uint32_t v = 0; v < vertex_count; ++v) {
    if (fan_count[v] <= 1) continue;
    first_copy[v] = uint32_t(origin->size());
    for (uint32_t k = 1; k < fan_count[v]; ++k) origin->push_back((*origin)[v]);
    copies += fan_count[v] - 1;
  }
  for (size_t t = 0; t < triangles->size(); ++t)
    for (int k = 0; k < 3; ++k) {
      uint32_t& v = (*triangles)[t][k];
      uint32_t fan = corner_fan[3 * t + k];
      if (fan != UINT32_MAX && fan > 0) v = first_copy[v] + fan - 1;
    }
  return copies;
}

}  // namespace

ValidationReport ValidateAnimation(const Animation& a, const ValidateOptions& options) {
  ValidationReport r;
  if (a.vertex_count == 0 || a.triangles.empty()) {
    r.errors.push_back("empty mesh: " + std::to_string(a.vertex_count) + " vertices, " +
                       std::to_string(a.triangles.size()) + " triangles");
    return r;
  }
  if (a.positions.size() % (size_t(a.vertex_count) * 3) != 0) {
    r.errors.push_back("position array holds a partial frame");
    return r;
  }
  const size_t frames = a.frame_count();
  if (frames < options.min_frames)
    r.errors.push_back(std::to_string(frames) + " frame(s); an animation needs at least " +
                       std::to_string(options.min_frames));
  bool indices_ok = true;
  for (size_t t = 0; t < a.triangles.size() && indices_ok; ++t)
    for (uint32_t v : a.triangles[t])
      if (v >= a.vertex_count) {
        r.errors.push_back("triangle " + std::to_string(t) + ": vertex index " + std::to_string(v) +
                           " out of range (" + std::to_string(a.vertex_count) + " vertices)");
        indices_ok = false;
        break;
      }
  for (size_t i = 0; i < a.positions.size(); ++i) {
    if (std::isfinite(a.positions[i])) continue;
    size_t f = i / (size_t(a.vertex_count) * 3), v = (i / 3) % a.vertex_count;
    r.errors.push_back("frame " + std::to_string(f) + " vertex " + std::to_string(v) + ": coordinate " +
                       "xyz"[i % 3] + " is " + (std::isnan(a.positions[i]) ? "NaN" : "infinite"));
    break;
  }
  if (!indices_ok) return r;

  std::vector<uint32_t> degenerate;
  for (size_t t = 0; t < a.triangles.size(); ++t) {
    bool repeated = HasRepeatedIndex(a.triangles[t]);
    if (repeated) ++r.repeated_index_triangles;
    if (repeated || (frames > 0 && TriangleArea(a.frame(0), a.triangles[t]) == 0.0)) {
      ++r.degenerate_triangles;
      if (degenerate.size() < options.max_listed) degenerate.push_back(uint32_t(t));
    }
  }
  if (r.degenerate_triangles)
    r.warnings.push_back(std::to_string(r.degenerate_triangles) + " degenerate triangle(s) (zero area in frame 0" +
                         std::string(r.repeated_index_triangles ? " or repeated index" : "") +
                         "), e.g. triangles " + ListIndices(degenerate));
  FindNonManifold(a, options.max_listed, &r);
  if (r.non_manifold_edges) {
    std::string list;
    for (const auto& e : r.non_manifold_edge_list)
      list += (list.empty() ? "" : ", ") + std::to_string(e[0]) + "-" + std::to_string(e[1]);
    r.warnings.push_back(std::to_string(r.non_manifold_edges) +
                         " non-manifold edge(s) (more than two triangles or inconsistent orientation): " + list);
  }
  if (r.non_manifold_vertices)
    r.warnings.push_back(std::to_string(r.non_manifold_vertices) + " non-manifold vertex(es): " +
                         ListIndices(r.non_manifold_vertex_list));
  return r;
}

Result<Animation> PrepareAnimation(const Animation& input, const PrepareOptions& options, PrepareReport* report) {
  PrepareReport local;
  PrepareReport& rep = report ? *report : local;
  rep = PrepareReport();
  rep.validation = ValidateAnimation(input, options.validate);
  if (!rep.validation.ok()) {
    std::string msg = rep.validation.errors[0];
    for (size_t i = 1; i < rep.validation.errors.size(); ++i) msg += "; " + rep.validation.errors[i];
    return Status(StatusCode::kInvalidData, msg);
  }
  if (options.non_manifold == NonManifoldPolicy::kReject &&
      (rep.validation.non_manifold_edges || rep.validation.non_manifold_vertices)) {
    std::string msg = "non-manifold input (repair with splitting or fix the mesh):";
    for (const std::string& w : rep.validation.warnings)
      if (w.find("non-manifold") != std::string::npos) msg += " " + w + ";";
    return Status(StatusCode::kInvalidData, msg);
  }

  // input vertex -> processing vertex, and processing vertex -> a representative input vertex.
  std::vector<uint32_t> to_welded(input.vertex_count);
  uint32_t welded_count = input.vertex_count;
  if (options.weld) to_welded = WeldMap(input, &welded_count);
  else
    for (uint32_t v = 0; v < input.vertex_count; ++v) to_welded[v] = v;
  rep.welded_vertices = input.vertex_count - welded_count;

  std::vector<Triangle> triangles;
  triangles.reserve(input.triangles.size());
  for (const Triangle& t : input.triangles) {
    Triangle w = {to_welded[t[0]], to_welded[t[1]], to_welded[t[2]]};
    if (HasRepeatedIndex(w)) {
      ++rep.dropped_triangles;
      continue;
    }
    triangles.push_back(w);
  }
  std::vector<uint32_t> origin(welded_count);  // processing vertex -> input vertex
  for (uint32_t v = input.vertex_count; v-- > 0;) origin[to_welded[v]] = v;

  // Splitting fans removes non-manifold vertices and cuts non-manifold edges;
  // a second pass catches edges whose triangles were still joined around both ends.
  for (int pass = 0; pass < 4; ++pass) {
    uint32_t copies = SplitFans(&triangles, &origin);
    rep.split_vertices += copies;
    if (copies == 0) break;
  }
  Animation probe;
  probe.vertex_count = uint32_t(origin.size());
  probe.triangles = triangles;
  ValidationReport after;
  FindNonManifold(probe, options.validate.max_listed, &after);
  if (after.non_manifold_edges || after.non_manifold_vertices)
    return Status(StatusCode::kInvalidData, "could not repair the non-manifold input: " +
                                                std::to_string(after.non_manifold_edges) + " edge(s) and " +
                                                std::to_string(after.non_manifold_vertices) + " vertex(es) remain");

  Animation out = EmptyLike(input);
  out.vertex_count = uint32_t(origin.size());
  out.triangles = std::move(triangles);
  const size_t frames = input.frame_count();
  out.positions.resize(frames * out.vertex_count * 3);
  for (size_t f = 0; f < frames; ++f)
    for (uint32_t v = 0; v < out.vertex_count; ++v)
      std::memcpy(out.frame(f) + 3 * size_t(v), input.vertex(f, origin[v]), 12);
  out.input_to_vertex = std::move(to_welded);
  out.input_triangles = input.triangles;
  return out;
}

Animation Unweld(const Animation& prepared) {
  if (!prepared.has_provenance_map()) return prepared;
  Animation out = EmptyLike(prepared);
  out.vertex_count = uint32_t(prepared.input_to_vertex.size());
  out.triangles = prepared.input_triangles;
  const size_t frames = prepared.frame_count();
  out.positions.resize(frames * out.vertex_count * 3);
  for (size_t f = 0; f < frames; ++f)
    for (uint32_t v = 0; v < out.vertex_count; ++v)
      std::memcpy(out.frame(f) + 3 * size_t(v), prepared.vertex(f, prepared.input_to_vertex[v]), 12);
  return out;
}

}  // namespace meshwave
