// Validation, welding and non-manifold repair of input animations.
#include "meshwave/prepare.h"

#include <memory>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <unordered_map>

#include "../common/edge_map.h"
#include "meshwave/frame_source.h"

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

namespace {

// Frames per read in the passes over a source (bounds their memory).
constexpr size_t kChunkFrames = 16;

uint64_t CoordinateBits(float value) {
  if (value == 0.0f) value = 0.0f;  // -0 and +0 coincide
  uint32_t bits;
  std::memcpy(&bits, &value, 4);
  return bits;
}

// Serves the prepared vertex list: every prepared vertex copies its input vertex.
class PreparedSource : public FrameSource {
 public:
  PreparedSource(FrameSource& input, Animation shape, std::vector<uint32_t> origin)
      : input_(input), shape_(std::move(shape)), origin_(std::move(origin)) {}
  const Animation& shape() const override { return shape_; }
  size_t frame_count() const override { return input_.frame_count(); }
  size_t resident_bytes() const override { return input_.resident_bytes(); }
  Status Read(size_t first, size_t count, float* out) override {
    const size_t in_width = size_t(input_.shape().vertex_count) * 3, width = origin_.size() * 3;
    for (size_t done = 0; done < count;) {
      const size_t n = std::min(kChunkFrames, count - done);
      scratch_.resize(n * in_width);
      MESHWAVE_RETURN_IF_ERROR(input_.Read(first + done, n, scratch_.data()));
      for (size_t f = 0; f < n; ++f)
        for (size_t v = 0; v < origin_.size(); ++v)
          std::memcpy(out + (done + f) * width + 3 * v, scratch_.data() + f * in_width + 3 * size_t(origin_[v]), 12);
      done += n;
    }
    return Status::Ok();
  }

 private:
  FrameSource& input_;
  Animation shape_;
  std::vector<uint32_t> origin_;
  std::vector<float> scratch_;
};

// Calls fn(first_frame, frames, positions) over every frame, a chunk at a time.
template <typename Fn>
Status ForEachChunk(FrameSource& source, Fn fn) {
  const size_t width = size_t(source.shape().vertex_count) * 3;
  std::vector<float> chunk;
  for (size_t f = 0; f < source.frame_count(); f += kChunkFrames) {
    const size_t n = std::min(kChunkFrames, source.frame_count() - f);
    chunk.resize(n * width);
    MESHWAVE_RETURN_IF_ERROR(source.Read(f, n, chunk.data()));
    if (!fn(f, n, chunk.data())) break;
  }
  return Status::Ok();
}

}  // namespace

Result<std::unique_ptr<FrameSource>> PrepareSource(FrameSource& input, const PrepareOptions& options, PrepareReport* report) {
  PrepareReport local;
  PrepareReport& rep = report ? *report : local;
  rep = PrepareReport();
  const Animation& in = input.shape();
  const size_t frames = input.frame_count();
  const uint32_t n = in.vertex_count;
  // Connectivity and frame 0, then every frame for non-finite values and the weld's hashes.
  Animation probe = EmptyLike(in);
  probe.vertex_count = n;
  probe.triangles = in.triangles;
  if (frames > 0) {
    probe.positions.resize(size_t(n) * 3);
    MESHWAVE_RETURN_IF_ERROR(input.Read(0, 1, probe.positions.data()));
  }
  ValidateOptions vo = options.validate;
  vo.min_frames = 0;
  rep.validation = ValidateAnimation(probe, vo);
  if (frames < options.validate.min_frames)
    rep.validation.errors.insert(rep.validation.errors.begin(), std::to_string(frames) + " frame(s); an animation needs at least " +
                                                                    std::to_string(options.validate.min_frames));
  bool finite = true;  // no non-finite coordinate found yet
  for (const std::string& e : rep.validation.errors) finite = finite && e.find("coordinate") == std::string::npos;
  std::vector<uint64_t> hash(n, 1469598103934665603ull);
  if (n > 0 && !in.triangles.empty()) {
    MESHWAVE_RETURN_IF_ERROR(ForEachChunk(input, [&](size_t first, size_t count, const float* p) {
      for (size_t i = 0; finite && i < count * size_t(n) * 3; ++i) {
        if (std::isfinite(p[i])) continue;
        const size_t f = first + i / (size_t(n) * 3), v = (i / 3) % n;
        rep.validation.errors.push_back("frame " + std::to_string(f) + " vertex " + std::to_string(v) + ": coordinate " +
                                        "xyz"[i % 3] + " is " + (std::isnan(p[i]) ? "NaN" : "infinite"));
        finite = false;
      }
      if (!finite || !options.weld) return finite;
      for (size_t f = 0; f < count; ++f)
        for (uint32_t v = 0; v < n; ++v)
          for (int k = 0; k < 3; ++k) hash[v] = (hash[v] ^ CoordinateBits(p[(f * n + v) * 3 + size_t(k)])) * 1099511628211ull;
      return true;
    }));
  }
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

  // The weld: vertices whose positions are bit-identical in every frame. Equal
  // hashes are checked against the first vertex of the hash (a second pass);
  // a vertex that differs somewhere keeps its own vertex.
  std::vector<uint32_t> to_welded(n);
  uint32_t welded_count = n;
  for (uint32_t v = 0; v < n; ++v) to_welded[v] = v;
  if (options.weld) {
    std::unordered_map<uint64_t, uint32_t> leader_of;
    leader_of.reserve(n);
    std::vector<uint32_t> leader(n, UINT32_MAX);
    bool any = false;
    for (uint32_t v = 0; v < n; ++v) {
      auto [it, inserted] = leader_of.emplace(hash[v], v);
      if (!inserted) leader[v] = it->second, any = true;
    }
    if (any)
      MESHWAVE_RETURN_IF_ERROR(ForEachChunk(input, [&](size_t, size_t count, const float* p) {
        for (size_t f = 0; f < count; ++f)
          for (uint32_t v = 0; v < n; ++v) {
            if (leader[v] == UINT32_MAX) continue;
            for (int k = 0; k < 3; ++k)
              if (CoordinateBits(p[(f * n + v) * 3 + size_t(k)]) != CoordinateBits(p[(f * n + leader[v]) * 3 + size_t(k)]))
                leader[v] = UINT32_MAX;
          }
        return true;
      }));
    uint32_t next = 0;
    for (uint32_t v = 0; v < n; ++v) to_welded[v] = leader[v] == UINT32_MAX ? next++ : to_welded[leader[v]];
    welded_count = next;
  }
  rep.welded_vertices = n - welded_count;

  std::vector<Triangle> triangles;
  triangles.reserve(in.triangles.size());
  for (const Triangle& t : in.triangles) {
    Triangle w = {to_welded[t[0]], to_welded[t[1]], to_welded[t[2]]};
    if (HasRepeatedIndex(w)) {
      ++rep.dropped_triangles;
      continue;
    }
    triangles.push_back(w);
  }
  std::vector<uint32_t> origin(welded_count);  // processing vertex -> input vertex
  for (uint32_t v = n; v-- > 0;) origin[to_welded[v]] = v;

  // Splitting fans removes non-manifold vertices and cuts non-manifold edges;
  // a second pass catches edges whose triangles were still joined around both ends.
  for (int pass = 0; pass < 4; ++pass) {
    uint32_t copies = SplitFans(&triangles, &origin);
    rep.split_vertices += copies;
    if (copies == 0) break;
  }
  Animation check;
  check.vertex_count = uint32_t(origin.size());
  check.triangles = triangles;
  ValidationReport after;
  FindNonManifold(check, options.validate.max_listed, &after);
  if (after.non_manifold_edges || after.non_manifold_vertices)
    return Status(StatusCode::kInvalidData, "could not repair the non-manifold input: " +
                                                std::to_string(after.non_manifold_edges) + " edge(s) and " +
                                                std::to_string(after.non_manifold_vertices) + " vertex(es) remain");

  Animation shape = EmptyLike(in);
  shape.vertex_count = uint32_t(origin.size());
  shape.triangles = std::move(triangles);
  shape.input_to_vertex = std::move(to_welded);
  shape.input_triangles = in.triangles;
  return std::unique_ptr<FrameSource>(std::make_unique<PreparedSource>(input, std::move(shape), std::move(origin)));
}

Result<Animation> PrepareAnimation(const Animation& input, const PrepareOptions& options, PrepareReport* report) {
  std::unique_ptr<FrameSource> source = AnimationSource(input);
  Result<std::unique_ptr<FrameSource>> prepared = PrepareSource(*source, options, report);
  if (!prepared.ok()) return prepared.status();
  return ReadSourceFrames(**prepared, 0, (*prepared)->frame_count());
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
