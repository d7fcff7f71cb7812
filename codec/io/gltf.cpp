// glTF 2.0 reader: parses with tinygltf and bakes morph-target and skinned
// animation at a fixed frame rate. For every frame time t:
//   1. every channel (translation, rotation, scale, weights) is sampled at t;
//   2. world matrices follow the node hierarchy of the scene;
//   3. joint matrix = world(joint) * inverseBindMatrix;
//   4. p' = sum_c w_c J[j_c] (p + sum_k weight_k delta_k) for skinned meshes
//      (the skinned node's own transform is ignored, as the glTF spec says),
//      p' = world(node) (p + sum_k weight_k delta_k) otherwise.
// All triangle primitives of the chosen nodes are merged, each recorded as an
// InputPart.
#include <tiny_gltf.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <charconv>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <functional>
#include <map>

#include "file_bytes.h"
#include "meshwave/frame_source.h"

namespace meshwave::io {
namespace {

using Eigen::Matrix4d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

// Images are not needed for geometry: keep them undecoded.
bool SkipImage(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;
}

class GltfBaker {
 public:
  GltfBaker(const tinygltf::Model& model, const std::string& name, const ReadOptions& options)
      : model_(model), name_(name), options_(options) {}

  Result<Animation> Bake();
  // Everything but the positions: the mesh, timing, parts; the frame count.
  Status Setup(Animation* shape, size_t* frames);
  void BakeFrame(double t, float* out) const;
  double start_time() const { return t_begin_; }
  double fps() const { return fps_; }

 private:
  struct Sampler {
    std::vector<float> times;
    std::vector<float> values;
    int components = 0;
    enum class Interp { kStep, kLinear, kCubic } interp = Interp::kLinear;
  };
  struct Channel {
    int node;
    std::string path;  // translation, rotation, scale, weights
    int sampler;       // index into samplers_
  };
  struct Primitive {
    int node, mesh, primitive;
    std::vector<float> base;                 // xyz per vertex
    std::vector<std::vector<float>> targets; // POSITION deltas per morph target
    std::vector<std::vector<float>> joints, weights;  // per JOINTS_n / WEIGHTS_n set, 4 per vertex
    std::vector<uint32_t> indices;           // triangle list
    // Static attributes carried to the stream (TEXCOORD_n, COLOR_0): components, values.
    std::map<std::string, std::pair<int, std::vector<float>>> statics;
    int material = -1;
  };
  struct NodePose {
    Vector3d t{0, 0, 0};
    Quaterniond r{1, 0, 0, 0};
    Vector3d s{1, 1, 1};
    std::vector<double> weights;
    bool has_matrix = false;
    Matrix4d matrix = Matrix4d::Identity();
  };

  Status Fail(const std::string& what) const { return Status(StatusCode::kInvalidData, name_ + ": " + what); }
  Result<std::vector<float>> ReadFloats(int accessor, int* components, const std::string& what) const;
  Result<std::vector<uint32_t>> ReadIndices(int accessor, const std::string& what) const;
  Status LoadChannels();
  Status LoadPrimitives();
  Status LoadPrimitive(int node, int mesh, int primitive);
  void MergeStatics(Animation* anim) const;
  int MaterialOf(int index, Animation* anim);
  void LoadTexture(Animation* anim) const;
  void SampleAt(const Sampler& s, double t, bool rotation, double* out) const;
  void PoseAt(double t, std::vector<NodePose>* poses) const;
  void WorldMatrices(const std::vector<NodePose>& poses, std::vector<Matrix4d>* world) const;

  const tinygltf::Model& model_;
  const std::string& name_;
  const ReadOptions& options_;
  std::vector<Sampler> samplers_;
  std::vector<Channel> channels_;
  std::vector<Primitive> prims_;
  std::vector<int> scene_nodes_;  // every node reachable from the scene, parents before children
  std::vector<int> parent_;
  std::vector<std::vector<Matrix4d>> inverse_bind_;  // per skin
  double t_begin_ = 0, t_end_ = 0;
  std::map<int, int> material_slot_;  // glTF material -> Animation::materials
  // The frame rate the chosen clips record (meshwave's own output does), 0 if none or they differ.
  double recorded_fps_ = 0;
  double fps_ = 0;  // the baking rate
};

// The rate an animation's extras record ({"meshwave": {"frame_rate": R}}, as
// WriteAnimation writes it), or 0.
double RecordedFrameRate(const tinygltf::Animation& a) {
  if (!a.extras.IsObject() || !a.extras.Has("meshwave")) return 0;
  const tinygltf::Value& m = a.extras.Get("meshwave");
  if (!m.IsObject() || !m.Has("frame_rate") || !m.Get("frame_rate").IsNumber()) return 0;
  const double r = m.Get("frame_rate").GetNumberAsDouble();
  return std::isfinite(r) && r > 0 && r <= 10000 ? r : 0;
}

int ComponentCount(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    case TINYGLTF_TYPE_MAT4: return 16;
    default: return 0;
  }
}

int ComponentBytes(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT: case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0;
  }
}

// One component as float; normalized integers map to [0, 1] or [-1, 1] (glTF 2.0 section 3.11).
float LoadComponent(const unsigned char* p, int component_type, bool normalized) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: { float v; std::memcpy(&v, p, 4); return v; }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? float(p[0]) / 255.0f : float(p[0]);
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      int8_t v; std::memcpy(&v, p, 1);
      return normalized ? std::max(float(v) / 127.0f, -1.0f) : float(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t v; std::memcpy(&v, p, 2);
      return normalized ? float(v) / 65535.0f : float(v);
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      int16_t v; std::memcpy(&v, p, 2);
      return normalized ? std::max(float(v) / 32767.0f, -1.0f) : float(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { uint32_t v; std::memcpy(&v, p, 4); return float(v); }
  }
  return 0;
}

// Bounds-checked view of `count` elements of `element_bytes` at `offset` with `stride` in a buffer view.
const unsigned char* ViewBytes(const tinygltf::Model& m, int view_index, size_t offset, size_t count, size_t stride,
                               size_t element_bytes) {
  if (view_index < 0 || size_t(view_index) >= m.bufferViews.size()) return nullptr;
  const tinygltf::BufferView& view = m.bufferViews[size_t(view_index)];
  if (view.buffer < 0 || size_t(view.buffer) >= m.buffers.size()) return nullptr;
  const std::vector<unsigned char>& data = m.buffers[size_t(view.buffer)].data;
  if (view.byteOffset > data.size() || view.byteLength > data.size() - view.byteOffset) return nullptr;
  if (count == 0) return data.data();
  size_t need = offset + (count - 1) * stride + element_bytes;
  if (need < offset || need > view.byteLength) return nullptr;
  return data.data() + view.byteOffset + offset;
}

Result<std::vector<float>> GltfBaker::ReadFloats(int index, int* components, const std::string& what) const {
  if (index < 0 || size_t(index) >= model_.accessors.size()) return Fail(what + ": bad accessor index " + std::to_string(index));
  const tinygltf::Accessor& a = model_.accessors[size_t(index)];
  const int comps = ComponentCount(a.type), bytes = ComponentBytes(a.componentType);
  const std::string where = what + " (accessor " + std::to_string(index) + ")";
  if (comps == 0 || bytes == 0) return Fail(where + ": unsupported type or component type");
  if (a.count > options_.limits.max_position_values) return Fail(where + ": count " + std::to_string(a.count) + " too large");
  *components = comps;
  std::vector<float> out(a.count * size_t(comps), 0.0f);
  if (a.bufferView >= 0) {
    const size_t stride = size_t(a.ByteStride(model_.bufferViews.at(size_t(a.bufferView))));
    const unsigned char* p = ViewBytes(model_, a.bufferView, a.byteOffset, a.count, stride, size_t(comps * bytes));
    if (!p) return Fail(where + ": data lies outside its buffer view");
    for (size_t i = 0; i < a.count; ++i)
      for (int c = 0; c < comps; ++c)
        out[i * size_t(comps) + size_t(c)] = LoadComponent(p + i * stride + size_t(c * bytes), a.componentType, a.normalized);
  }
  if (a.sparse.isSparse) {
    const size_t n = size_t(std::max(a.sparse.count, 0));
    const int ibytes = ComponentBytes(a.sparse.indices.componentType);
    const unsigned char* ip = ViewBytes(model_, a.sparse.indices.bufferView, size_t(a.sparse.indices.byteOffset), n,
                                        size_t(ibytes), size_t(ibytes));
    const unsigned char* vp = ViewBytes(model_, a.sparse.values.bufferView, size_t(a.sparse.values.byteOffset), n,
                                        size_t(comps * bytes), size_t(comps * bytes));
    if (ibytes == 0 || !ip || !vp) return Fail(where + ": bad sparse indices or values");
    for (size_t i = 0; i < n; ++i) {
      size_t target = size_t(LoadComponent(ip + i * size_t(ibytes), a.sparse.indices.componentType, false));
      if (target >= a.count) return Fail(where + ": sparse index " + std::to_string(target) + " out of range");
      for (int c = 0; c < comps; ++c)
        out[target * size_t(comps) + size_t(c)] =
            LoadComponent(vp + (i * size_t(comps) + size_t(c)) * size_t(bytes), a.componentType, a.normalized);
    }
  }
  return out;
}

Result<std::vector<uint32_t>> GltfBaker::ReadIndices(int index, const std::string& what) const {
  if (index < 0 || size_t(index) >= model_.accessors.size()) return Fail(what + ": bad index accessor");
  const tinygltf::Accessor& a = model_.accessors[size_t(index)];
  const int bytes = ComponentBytes(a.componentType);
  if (a.type != TINYGLTF_TYPE_SCALAR || bytes == 0 || a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT ||
      a.bufferView < 0)
    return Fail(what + ": index accessor " + std::to_string(index) + " is not an unsigned integer scalar");
  if (a.count > options_.limits.max_triangles * 3) return Fail(what + ": too many indices");
  const size_t stride = size_t(a.ByteStride(model_.bufferViews.at(size_t(a.bufferView))));
  const unsigned char* p = ViewBytes(model_, a.bufferView, a.byteOffset, a.count, stride, size_t(bytes));
  if (!p) return Fail(what + ": index data lies outside its buffer view");
  std::vector<uint32_t> out(a.count);
  for (size_t i = 0; i < a.count; ++i) {
    const unsigned char* e = p + i * stride;
    if (bytes == 1) out[i] = e[0];
    else if (bytes == 2) { uint16_t v; std::memcpy(&v, e, 2); out[i] = v; }
    else std::memcpy(&out[i], e, 4);
  }
  return out;
}

Status GltfBaker::LoadChannels() {
  std::vector<int> clips;
  const std::string& clip = options_.gltf_clip;
  const int n = int(model_.animations.size());
  if (clip == "all") {
    for (int i = 0; i < n; ++i) clips.push_back(i);
  } else if (clip.empty()) {
    if (n > 0) clips.push_back(0);
  } else if (clip == "none") {
    // No clip: one frame of the nodes' own (rest) transforms.
  } else {
    int index = -1;
    auto [p, ec] = std::from_chars(clip.data(), clip.data() + clip.size(), index);
    bool numeric = ec == std::errc() && p == clip.data() + clip.size();
    for (int i = 0; i < n && !numeric; ++i)
      if (model_.animations[size_t(i)].name == clip) index = i;
    if (index < 0 || index >= n) {
      std::string names;
      for (int i = 0; i < n; ++i) names += (i ? ", " : "") + std::to_string(i) + " '" + model_.animations[size_t(i)].name + "'";
      return Status(StatusCode::kInvalidArgument, name_ + ": no animation '" + clip + "' (has: " + names + ")");
    }
    clips.push_back(index);
  }
  bool first = true;
  for (size_t k = 0; k < clips.size(); ++k) {
    const int c = clips[k];
    const tinygltf::Animation& anim = model_.animations[size_t(c)];
    const double recorded = RecordedFrameRate(anim);
    recorded_fps_ = k == 0 || recorded == recorded_fps_ ? recorded : 0;
    const size_t sampler_base = samplers_.size();
    for (size_t s = 0; s < anim.samplers.size(); ++s) {
      const tinygltf::AnimationSampler& src = anim.samplers[s];
      const std::string what = "animation " + std::to_string(c) + " sampler " + std::to_string(s);
      Sampler dst;
      int comps = 0;
      Result<std::vector<float>> times = ReadFloats(src.input, &comps, what + " input");
      if (!times.ok()) return times.status();
      if (comps != 1 || times->empty()) return Fail(what + ": input must be a non-empty scalar accessor");
      for (size_t i = 0; i < times->size(); ++i)
        if (!std::isfinite((*times)[i]) || (i && (*times)[i] < (*times)[i - 1]))
          return Fail(what + ": key times must be finite and increasing (key " + std::to_string(i) + ")");
      Result<std::vector<float>> values = ReadFloats(src.output, &dst.components, what + " output");
      if (!values.ok()) return values.status();
      dst.times = std::move(*times);
      dst.values = std::move(*values);
      if (src.interpolation == "STEP") dst.interp = Sampler::Interp::kStep;
      else if (src.interpolation == "CUBICSPLINE") dst.interp = Sampler::Interp::kCubic;
      const size_t per_key = dst.interp == Sampler::Interp::kCubic ? 3 : 1;
      // weights outputs are scalars: the element count per key is the number of morph targets.
      const size_t elements = dst.values.size() / size_t(dst.components);
      if (elements % (dst.times.size() * per_key) != 0)
        return Fail(what + ": output has " + std::to_string(elements) + " elements for " +
                    std::to_string(dst.times.size()) + " keys");
      dst.components = int(dst.values.size() / (dst.times.size() * per_key));
      if (first) t_begin_ = dst.times.front(), t_end_ = dst.times.back(), first = false;
      t_begin_ = std::min(t_begin_, double(dst.times.front()));
      t_end_ = std::max(t_end_, double(dst.times.back()));
      samplers_.push_back(std::move(dst));
    }
    for (const tinygltf::AnimationChannel& ch : anim.channels) {
      if (ch.target_node < 0 || size_t(ch.target_node) >= model_.nodes.size() || ch.sampler < 0 ||
          size_t(ch.sampler) >= anim.samplers.size())
        return Fail("animation " + std::to_string(c) + ": channel with bad node or sampler index");
      if (ch.target_path != "translation" && ch.target_path != "rotation" && ch.target_path != "scale" &&
          ch.target_path != "weights")
        continue;  // e.g. KHR_animation_pointer targets do not move geometry
      const Sampler& s = samplers_[sampler_base + size_t(ch.sampler)];
      const int want = ch.target_path == "rotation" ? 4 : ch.target_path == "weights" ? s.components : 3;
      if (s.components != want)
        return Fail("animation " + std::to_string(c) + ": " + ch.target_path + " channel has " +
                    std::to_string(s.components) + " values per key");
      channels_.push_back({ch.target_node, ch.target_path, int(sampler_base) + ch.sampler});
    }
  }
  return Status::Ok();
}

void GltfBaker::SampleAt(const Sampler& s, double t, bool rotation, double* out) const {
  const size_t n = s.times.size(), c = size_t(s.components);
  const bool cubic = s.interp == Sampler::Interp::kCubic;
  auto value = [&](size_t key, size_t comp) { return double(s.values[(cubic ? key * 3 + 1 : key) * c + comp]); };
  size_t k = 0;
  if (t <= s.times.front() || n == 1) {
    for (size_t i = 0; i < c; ++i) out[i] = value(0, i);
    return;
  }
  if (t >= s.times.back()) {
    for (size_t i = 0; i < c; ++i) out[i] = value(n - 1, i);
    return;
  }
  k = size_t(std::upper_bound(s.times.begin(), s.times.end(), float(t)) - s.times.begin()) - 1;
  k = std::min(k, n - 2);
  const double t0 = s.times[k], t1 = s.times[k + 1], dt = t1 - t0;
  const double u = dt > 0 ? std::clamp((t - t0) / dt, 0.0, 1.0) : 0.0;
  if (s.interp == Sampler::Interp::kStep) {
    for (size_t i = 0; i < c; ++i) out[i] = value(k, i);
  } else if (cubic) {
    // Hermite spline with the key's out-tangent and the next key's in-tangent, scaled by dt.
    const double u2 = u * u, u3 = u2 * u;
    for (size_t i = 0; i < c; ++i) {
      double p0 = value(k, i), p1 = value(k + 1, i);
      double m0 = dt * s.values[(k * 3 + 2) * c + i], m1 = dt * s.values[((k + 1) * 3) * c + i];
      out[i] = (2 * u3 - 3 * u2 + 1) * p0 + (u3 - 2 * u2 + u) * m0 + (-2 * u3 + 3 * u2) * p1 + (u3 - u2) * m1;
    }
  } else if (rotation) {
    Quaterniond a(value(k, 3), value(k, 0), value(k, 1), value(k, 2));
    Quaterniond b(value(k + 1, 3), value(k + 1, 0), value(k + 1, 1), value(k + 1, 2));
    Quaterniond q = a.normalized().slerp(u, b.normalized());
    out[0] = q.x(), out[1] = q.y(), out[2] = q.z(), out[3] = q.w();
    return;
  } else {
    for (size_t i = 0; i < c; ++i) out[i] = (1 - u) * value(k, i) + u * value(k + 1, i);
  }
  if (rotation) {  // step and cubic results are renormalized
    double norm = std::sqrt(out[0] * out[0] + out[1] * out[1] + out[2] * out[2] + out[3] * out[3]);
    if (norm > 0)
      for (int i = 0; i < 4; ++i) out[i] /= norm;
  }
}

void GltfBaker::PoseAt(double t, std::vector<NodePose>* poses) const {
  poses->assign(model_.nodes.size(), NodePose());
  for (size_t i = 0; i < model_.nodes.size(); ++i) {
    const tinygltf::Node& n = model_.nodes[i];
    NodePose& p = (*poses)[i];
    if (n.matrix.size() == 16) {
      p.has_matrix = true;
      for (int k = 0; k < 16; ++k) p.matrix(k % 4, k / 4) = n.matrix[size_t(k)];  // column-major
    }
    if (n.translation.size() == 3) p.t = Vector3d(n.translation[0], n.translation[1], n.translation[2]);
    if (n.rotation.size() == 4) p.r = Quaterniond(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);
    if (n.scale.size() == 3) p.s = Vector3d(n.scale[0], n.scale[1], n.scale[2]);
    if (!n.weights.empty()) p.weights = n.weights;
    else if (n.mesh >= 0 && size_t(n.mesh) < model_.meshes.size()) p.weights = model_.meshes[size_t(n.mesh)].weights;
  }
  double v[64];
  std::vector<double> w;
  for (const Channel& ch : channels_) {
    const Sampler& s = samplers_[size_t(ch.sampler)];
    NodePose& p = (*poses)[size_t(ch.node)];
    if (ch.path == "weights") {
      w.resize(size_t(s.components));
      SampleAt(s, t, false, w.data());
      p.weights = w;
      continue;
    }
    SampleAt(s, t, ch.path == "rotation", v);
    if (ch.path == "translation") p.t = Vector3d(v[0], v[1], v[2]);
    else if (ch.path == "rotation") p.r = Quaterniond(v[3], v[0], v[1], v[2]);
    else p.s = Vector3d(v[0], v[1], v[2]);
    p.has_matrix = false;  // animated nodes use TRS (glTF 2.0 section 3.5.2)
  }
}

void GltfBaker::WorldMatrices(const std::vector<NodePose>& poses, std::vector<Matrix4d>* world) const {
  world->assign(model_.nodes.size(), Matrix4d::Identity());
  for (int node : scene_nodes_) {
    const NodePose& p = poses[size_t(node)];
    Matrix4d local = p.matrix;
    if (!p.has_matrix) {
      Eigen::Affine3d a = Eigen::Translation3d(p.t) * p.r.normalized() * Eigen::Scaling(p.s);
      local = a.matrix();
    }
    int parent = parent_[size_t(node)];
    (*world)[size_t(node)] = parent >= 0 ? Matrix4d((*world)[size_t(parent)] * local) : local;
  }
}

Status GltfBaker::LoadPrimitive(int node, int mesh_index, int prim_index) {
  const tinygltf::Primitive& src = model_.meshes[size_t(mesh_index)].primitives[size_t(prim_index)];
  if (src.mode != TINYGLTF_MODE_TRIANGLES && src.mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
      src.mode != TINYGLTF_MODE_TRIANGLE_FAN && src.mode != -1)
    return Status::Ok();  // points and lines carry no surface
  const std::string what = "mesh " + std::to_string(mesh_index) + " primitive " + std::to_string(prim_index);
  Primitive prim{node, mesh_index, prim_index, {}, {}, {}, {}, {}, {}, src.material};
  auto attr = src.attributes.find("POSITION");
  if (attr == src.attributes.end()) return Fail(what + ": no POSITION attribute");
  int comps = 0;
  Result<std::vector<float>> base = ReadFloats(attr->second, &comps, what + " POSITION");
  if (!base.ok()) return base.status();
  if (comps != 3) return Fail(what + ": POSITION is not VEC3");
  prim.base = std::move(*base);
  const size_t nv = prim.base.size() / 3;
  for (size_t k = 0; k < src.targets.size(); ++k) {
    auto it = src.targets[k].find("POSITION");
    if (it == src.targets[k].end()) {
      prim.targets.emplace_back(nv * 3, 0.0f);
      continue;
    }
    Result<std::vector<float>> d = ReadFloats(it->second, &comps, what + " target " + std::to_string(k));
    if (!d.ok()) return d.status();
    if (comps != 3 || d->size() != nv * 3) return Fail(what + " target " + std::to_string(k) + ": wrong size");
    prim.targets.push_back(std::move(*d));
  }
  for (int set = 0;; ++set) {
    auto j = src.attributes.find("JOINTS_" + std::to_string(set));
    auto w = src.attributes.find("WEIGHTS_" + std::to_string(set));
    if (j == src.attributes.end() || w == src.attributes.end()) break;
    int jc = 0, wc = 0;
    Result<std::vector<float>> joints = ReadFloats(j->second, &jc, what + " JOINTS");
    if (!joints.ok()) return joints.status();
    Result<std::vector<float>> weights = ReadFloats(w->second, &wc, what + " WEIGHTS");
    if (!weights.ok()) return weights.status();
    if (jc != 4 || wc != 4 || joints->size() != nv * 4 || weights->size() != nv * 4)
      return Fail(what + ": JOINTS/WEIGHTS set " + std::to_string(set) + " is not VEC4 per vertex");
    prim.joints.push_back(std::move(*joints));
    prim.weights.push_back(std::move(*weights));
  }
  for (const auto& [name, accessor] : src.attributes) {
    const bool texcoord = name.rfind("TEXCOORD_", 0) == 0 && name.size() > 9 &&
                          name.find_first_not_of("0123456789", 9) == std::string::npos;
    if (!texcoord && name != "COLOR_0") continue;
    int c = 0;
    Result<std::vector<float>> values = ReadFloats(accessor, &c, what + " " + name);
    if (!values.ok()) return values.status();
    if ((texcoord && c != 2) || (!texcoord && c != 3 && c != 4) || values->size() != nv * size_t(c))
      return Fail(what + ": " + name + " has " + std::to_string(c) + " components for " + std::to_string(nv) + " vertices");
    for (float x : *values)
      if (!std::isfinite(x)) return Fail(what + ": " + name + " holds a value that is not finite");
    prim.statics[name] = {c, std::move(*values)};
  }
  std::vector<uint32_t> idx;
  if (src.indices >= 0) {
    Result<std::vector<uint32_t>> r = ReadIndices(src.indices, what);
    if (!r.ok()) return r.status();
    idx = std::move(*r);
  } else {
    idx.resize(nv);
    for (size_t i = 0; i < nv; ++i) idx[i] = uint32_t(i);
  }
  for (uint32_t i : idx)
    if (i >= nv) return Fail(what + ": index " + std::to_string(i) + " out of range (" + std::to_string(nv) + " vertices)");
  if (src.mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
    for (size_t i = 2; i < idx.size(); ++i) {
      if (i % 2 == 0) prim.indices.insert(prim.indices.end(), {idx[i - 2], idx[i - 1], idx[i]});
      else prim.indices.insert(prim.indices.end(), {idx[i - 1], idx[i - 2], idx[i]});
    }
  } else if (src.mode == TINYGLTF_MODE_TRIANGLE_FAN) {
    for (size_t i = 2; i < idx.size(); ++i) prim.indices.insert(prim.indices.end(), {idx[0], idx[i - 1], idx[i]});
  } else {
    if (idx.size() % 3 != 0) return Fail(what + ": index count " + std::to_string(idx.size()) + " is not a multiple of 3");
    prim.indices = std::move(idx);
  }
  if (model_.nodes[size_t(node)].skin >= 0 && prim.joints.empty())
    return Fail(what + ": the node has a skin but the primitive has no JOINTS_0/WEIGHTS_0");
  prims_.push_back(std::move(prim));
  return Status::Ok();
}

Status GltfBaker::LoadPrimitives() {
  parent_.assign(model_.nodes.size(), -1);
  const int scene = model_.defaultScene >= 0 ? model_.defaultScene : 0;
  std::vector<int> roots;
  if (size_t(scene) < model_.scenes.size()) roots = model_.scenes[size_t(scene)].nodes;
  else
    for (size_t i = 0; i < model_.nodes.size(); ++i) roots.push_back(int(i));  // no scene: every node is a root
  std::vector<uint8_t> seen(model_.nodes.size(), 0);
  std::function<Status(int, int)> visit = [&](int node, int parent) -> Status {
    if (node < 0 || size_t(node) >= model_.nodes.size()) return Fail("bad node index " + std::to_string(node));
    if (seen[size_t(node)]) return parent < 0 ? Status::Ok() : Fail("node " + std::to_string(node) + " has two parents or is in a cycle");
    seen[size_t(node)] = 1;
    parent_[size_t(node)] = parent;
    scene_nodes_.push_back(node);
    for (int child : model_.nodes[size_t(node)].children) MESHWAVE_RETURN_IF_ERROR(visit(child, node));
    return Status::Ok();
  };
  for (int r : roots) MESHWAVE_RETURN_IF_ERROR(visit(r, -1));
  for (int node : scene_nodes_) {
    const tinygltf::Node& n = model_.nodes[size_t(node)];
    if (n.mesh < 0 || (options_.gltf_node >= 0 && node != options_.gltf_node)) continue;
    if (size_t(n.mesh) >= model_.meshes.size()) return Fail("node " + std::to_string(node) + ": bad mesh index");
    for (size_t p = 0; p < model_.meshes[size_t(n.mesh)].primitives.size(); ++p)
      MESHWAVE_RETURN_IF_ERROR(LoadPrimitive(node, n.mesh, int(p)));
  }
  if (prims_.empty())
    return Fail(options_.gltf_node >= 0 ? "node " + std::to_string(options_.gltf_node) + " has no triangle mesh in the scene"
                                        : "the scene has no triangle mesh");
  inverse_bind_.resize(model_.skins.size());
  for (size_t s = 0; s < model_.skins.size(); ++s) {
    const tinygltf::Skin& skin = model_.skins[s];
    for (int j : skin.joints)
      if (j < 0 || size_t(j) >= model_.nodes.size()) return Fail("skin " + std::to_string(s) + ": bad joint index");
    inverse_bind_[s].assign(skin.joints.size(), Matrix4d::Identity());
    if (skin.inverseBindMatrices < 0) continue;
    int comps = 0;
    Result<std::vector<float>> m = ReadFloats(skin.inverseBindMatrices, &comps, "skin " + std::to_string(s) + " inverseBindMatrices");
    if (!m.ok()) return m.status();
    if (comps != 16 || m->size() != skin.joints.size() * 16)
      return Fail("skin " + std::to_string(s) + ": inverseBindMatrices has the wrong count");
    for (size_t j = 0; j < skin.joints.size(); ++j)
      for (int k = 0; k < 16; ++k) inverse_bind_[s][j](k % 4, k / 4) = (*m)[j * 16 + size_t(k)];
  }
  for (const Primitive& p : prims_)
    for (const auto& set : p.joints)
      for (float j : set) {
        const tinygltf::Skin& skin = model_.skins[size_t(model_.nodes[size_t(p.node)].skin)];
        if (j < 0 || size_t(j) >= skin.joints.size())
          return Fail("mesh " + std::to_string(p.mesh) + ": joint index " + std::to_string(j) + " outside the skin");
      }
  return Status::Ok();
}

void GltfBaker::BakeFrame(double t, float* out) const {
  std::vector<NodePose> poses;
  std::vector<Matrix4d> world;
  PoseAt(t, &poses);
  WorldMatrices(poses, &world);
  std::vector<Matrix4d> joint_matrix;
  for (const Primitive& prim : prims_) {
    const tinygltf::Node& node = model_.nodes[size_t(prim.node)];
    const std::vector<double>& w = poses[size_t(prim.node)].weights;
    const size_t nv = prim.base.size() / 3;
    if (node.skin >= 0) {
      const tinygltf::Skin& skin = model_.skins[size_t(node.skin)];
      joint_matrix.resize(skin.joints.size());
      for (size_t j = 0; j < skin.joints.size(); ++j)
        joint_matrix[j] = world[size_t(skin.joints[j])] * inverse_bind_[size_t(node.skin)][j];
    }
    for (size_t v = 0; v < nv; ++v) {
      Vector3d p(prim.base[3 * v], prim.base[3 * v + 1], prim.base[3 * v + 2]);
      for (size_t k = 0; k < prim.targets.size() && k < w.size(); ++k)
        p += w[k] * Vector3d(prim.targets[k][3 * v], prim.targets[k][3 * v + 1], prim.targets[k][3 * v + 2]);
      Vector3d q;
      if (node.skin >= 0) {
        // Weights are normalized to sum 1, as glTF requires and as importers
        // (Blender, three.js) enforce: some assets (CesiumMan) store sums of 0.2.
        Matrix4d m = Matrix4d::Zero();
        double total = 0;
        for (size_t set = 0; set < prim.joints.size(); ++set)
          for (int c = 0; c < 4; ++c) {
            double weight = prim.weights[set][4 * v + size_t(c)];
            total += weight;
            if (weight != 0) m += weight * joint_matrix[size_t(prim.joints[set][4 * v + size_t(c)])];
          }
        q = total > 0 ? Vector3d((m * p.homogeneous()).head<3>() / total) : p;
      } else {
        q = (world[size_t(prim.node)] * p.homogeneous()).head<3>();
      }
      for (int k = 0; k < 3; ++k) *out++ = float(q[k]);
    }
  }
}

Status GltfBaker::Setup(Animation* shape, size_t* frame_count) {
  MESHWAVE_RETURN_IF_ERROR(LoadChannels());
  MESHWAVE_RETURN_IF_ERROR(LoadPrimitives());
  Animation& anim = *shape;
  anim = Animation();
  material_slot_.clear();
  for (const Primitive& p : prims_) {
    InputPart part;
    part.name = "node " + std::to_string(p.node) + " '" + model_.nodes[size_t(p.node)].name + "' mesh " +
                std::to_string(p.mesh) + " primitive " + std::to_string(p.primitive);
    part.first_vertex = anim.vertex_count;
    part.vertex_count = uint32_t(p.base.size() / 3);
    part.first_triangle = uint32_t(anim.triangles.size());
    part.triangle_count = uint32_t(p.indices.size() / 3);
    part.material = p.material >= 0 && size_t(p.material) < model_.materials.size() ? MaterialOf(p.material, &anim) : -1;
    for (size_t i = 0; i < p.indices.size(); i += 3)
      anim.triangles.push_back({p.indices[i] + part.first_vertex, p.indices[i + 1] + part.first_vertex,
                                p.indices[i + 2] + part.first_vertex});
    anim.vertex_count += part.vertex_count;
    anim.parts.push_back(part);
  }
  MergeStatics(&anim);
  LoadTexture(&anim);
  // The carried texture is every part's base color texture (LoadTexture keeps one only then).
  for (Material& m : anim.materials) m.base_color_texture = !anim.texture.empty();
  // 0: the rate the clips record, else 30.
  const double fps = options_.gltf_fps == 0 ? (recorded_fps_ > 0 ? recorded_fps_ : 30.0) : options_.gltf_fps;
  if (!(fps > 0) || fps > 10000) return Status(StatusCode::kInvalidArgument, name_ + ": bad baking rate " + std::to_string(fps));
  fps_ = fps;
  // Key times are float32: an end key meant to lie on the grid of frames may
  // fall short of it by an ulp of each end's time (59 frames written at 30 fps
  // end at float(58 / 30) = 1.93333328, 57.9999985 frames after 0).
  const double slack = 1e-6 + 4.0 * double(FLT_EPSILON) * (std::fabs(t_begin_) + std::fabs(t_end_)) * fps;
  const double frames_d = std::floor((t_end_ - t_begin_) * fps + slack) + 1;
  if (frames_d > double(options_.limits.max_frames) ||
      frames_d * anim.vertex_count * 3 > double(options_.limits.max_position_values))
    return Status(StatusCode::kLimitExceeded, name_ + ": " + std::to_string(frames_d) + " frames of " +
                                                  std::to_string(anim.vertex_count) + " vertices exceed the limits");
  const size_t frames = size_t(frames_d);
  anim.frame_rate = fps;
  anim.frame_rate_known = true;
  anim.start_time = t_begin_;
  *frame_count = frames;
  return Status::Ok();
}

// glTF material `index` as a Material of `anim` (added on first use); its index there.
int GltfBaker::MaterialOf(int index, Animation* anim) {
  auto [it, fresh] = material_slot_.emplace(index, int(anim->materials.size()));
  if (!fresh) return it->second;
  const tinygltf::Material& g = model_.materials[size_t(index)];
  Material m;
  m.name = g.name;
  auto unit = [](double x) { return std::isfinite(x) ? float(std::clamp(x, 0.0, 1.0)) : 0.f; };
  const std::vector<double>& c = g.pbrMetallicRoughness.baseColorFactor;
  for (size_t k = 0; k < 4 && k < c.size(); ++k) m.base_color[k] = unit(c[k]);
  m.metallic = unit(g.pbrMetallicRoughness.metallicFactor);
  m.roughness = unit(g.pbrMetallicRoughness.roughnessFactor);
  for (size_t k = 0; k < 3 && k < g.emissiveFactor.size(); ++k)
    m.emissive[k] = std::isfinite(g.emissiveFactor[k]) ? float(std::max(g.emissiveFactor[k], 0.0)) : 0.f;
  m.alpha_mode = g.alphaMode == "MASK" ? Material::Alpha::kMask : g.alphaMode == "BLEND" ? Material::Alpha::kBlend : Material::Alpha::kOpaque;
  m.alpha_cutoff = std::isfinite(g.alphaCutoff) ? float(std::max(g.alphaCutoff, 0.0)) : 0.5f;
  m.double_sided = g.doubleSided;
  anim->materials.push_back(m);
  return it->second;
}

// An attribute is kept when every primitive has it with the same component count.
void GltfBaker::MergeStatics(Animation* anim) const {
  for (const auto& [name, first] : prims_[0].statics) {
    VertexAttribute a;
    a.name = name;
    a.components = uint32_t(first.first);
    bool everywhere = true;
    for (const Primitive& p : prims_) {
      auto it = p.statics.find(name);
      if (it == p.statics.end() || it->second.first != first.first) {
        everywhere = false;
        break;
      }
      a.values.insert(a.values.end(), it->second.second.begin(), it->second.second.end());
    }
    if (everywhere) anim->attributes.push_back(std::move(a));
  }
}

// The base color texture, when every primitive's material uses the same
// image, held in a buffer view or in a file beside the glTF.
void GltfBaker::LoadTexture(Animation* anim) const {
  int image = -1;
  for (const Primitive& p : prims_) {
    if (p.material < 0 || size_t(p.material) >= model_.materials.size()) return;
    const int tex = model_.materials[size_t(p.material)].pbrMetallicRoughness.baseColorTexture.index;
    if (tex < 0 || size_t(tex) >= model_.textures.size()) return;
    const int source = model_.textures[size_t(tex)].source;
    if (source < 0 || size_t(source) >= model_.images.size() || (image >= 0 && source != image)) return;
    image = source;
  }
  const tinygltf::Image& img = model_.images[size_t(image)];
  std::vector<uint8_t> bytes;
  if (img.bufferView >= 0) {
    const unsigned char* p = ViewBytes(model_, img.bufferView, 0, 1, 0, 0);
    if (!p) return;
    const tinygltf::BufferView& view = model_.bufferViews[size_t(img.bufferView)];
    bytes.assign(p, p + view.byteLength);
  } else if (!img.uri.empty() && img.uri.rfind("data:", 0) != 0) {
    const size_t slash = name_.find_last_of('/');
    const std::string path = (slash == std::string::npos ? std::string() : name_.substr(0, slash + 1)) + img.uri;
    Result<std::string> file = ReadFileBytes(path);
    if (!file.ok()) return;
    bytes.assign(file->begin(), file->end());
  } else {
    return;  // data URIs are not carried
  }
  std::string mime = ImageMimeType(bytes);
  if (mime.empty()) mime = img.mimeType;
  if (mime != "image/png" && mime != "image/jpeg") return;
  anim->texture.mime_type = mime;
  anim->texture.bytes = std::move(bytes);
}

Result<Animation> GltfBaker::Bake() {
  Animation anim;
  size_t frames = 0;
  MESHWAVE_RETURN_IF_ERROR(Setup(&anim, &frames));
  anim.positions.resize(frames * anim.vertex_count * 3);
  for (size_t f = 0; f < frames; ++f) {
    BakeFrame(t_begin_ + double(f) / fps_, anim.frame(f));
    if (options_.progress && !options_.progress(double(f + 1) / double(frames)))
      return Status(StatusCode::kCancelled, "baking cancelled");
  }
  return anim;
}

// Frames baked when they are read: the model, the skins and the morph targets
// stay in memory, the positions of one range at a time.
class GltfSource : public FrameSource {
 public:
  GltfSource(std::unique_ptr<tinygltf::Model> model, std::string name, ReadOptions options)
      : model_(std::move(model)), name_(std::move(name)), options_(std::move(options)), baker_(*model_, name_, options_) {}
  Status Setup() { return baker_.Setup(&shape_, &frames_); }
  const Animation& shape() const override { return shape_; }
  size_t frame_count() const override { return frames_; }
  Status Read(size_t first, size_t count, float* out) override {
    if (first > frames_ || count > frames_ - first)
      return Status(StatusCode::kInvalidArgument, name_ + ": frames " + std::to_string(first) + ".." +
                                                      std::to_string(first + count) + " past the animation's " + std::to_string(frames_));
    for (size_t f = 0; f < count; ++f)
      baker_.BakeFrame(baker_.start_time() + double(first + f) / baker_.fps(), out + f * size_t(shape_.vertex_count) * 3);
    return Status::Ok();
  }

 private:
  std::unique_ptr<tinygltf::Model> model_;
  std::string name_;
  ReadOptions options_;
  GltfBaker baker_;
  Animation shape_;
  size_t frames_ = 0;
};

}  // namespace

Result<std::unique_ptr<FrameSource>> OpenGltf(const std::string& path, const ReadOptions& options) {
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(SkipImage, nullptr);
  auto model = std::make_unique<tinygltf::Model>();
  std::string err, warn;
  const bool binary = Extension(path) == ".glb";
  bool ok = binary ? loader.LoadBinaryFromFile(model.get(), &err, &warn, path)
                   : loader.LoadASCIIFromFile(model.get(), &err, &warn, path);
  if (!ok) return Status(StatusCode::kParseError, path + ": " + (err.empty() ? "cannot parse glTF" : err));
  ReadOptions lazy = options;
  lazy.progress = nullptr;
  auto source = std::make_unique<GltfSource>(std::move(model), path, lazy);
  MESHWAVE_RETURN_IF_ERROR(source->Setup());
  return std::unique_ptr<FrameSource>(std::move(source));
}

Result<Animation> ReadGltf(const std::string& path, const ReadOptions& options) {
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(SkipImage, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  const bool binary = Extension(path) == ".glb";
  bool ok = binary ? loader.LoadBinaryFromFile(&model, &err, &warn, path)
                   : loader.LoadASCIIFromFile(&model, &err, &warn, path);
  if (!ok) return Status(StatusCode::kParseError, path + ": " + (err.empty() ? "cannot parse glTF" : err));
  GltfBaker baker(model, path, options);
  return baker.Bake();
}

}  // namespace meshwave::io
