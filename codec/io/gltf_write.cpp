// glTF 2.0 writer: the animation as one mesh whose morph targets are the
// frames, driven by a weights animation (one target at full weight at each
// frame time, linear in between), with normals recomputed for every frame.
// This is how vertex caches are baked into glTF for players that skin nothing:
// three.js and Blender import it as a shape-key animation. The input's static
// attributes (TEXCOORD_n, COLOR_0) and its base color texture, when the
// animation carries them, go on the same primitive and its material. An
// animation with parts (a glTF input's primitives) gets one primitive per
// part, with the part's material, over the same buffer views.
#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <map>

#include "file_bytes.h"

namespace meshwave::io {
namespace {

// glTF needs one weight per target and key frame: frames^2 floats.
constexpr size_t kMaxGltfFrames = 2048;

void AreaWeightedNormals(const Animation& a, size_t frame, std::vector<float>* out) {
  std::vector<double> n(size_t(a.vertex_count) * 3, 0.0);
  const float* p = a.frame(frame);
  for (const Triangle& t : a.triangles) {
    double e1[3], e2[3];
    for (int k = 0; k < 3; ++k) {
      e1[k] = double(p[3 * t[1] + k]) - p[3 * t[0] + k];
      e2[k] = double(p[3 * t[2] + k]) - p[3 * t[0] + k];
    }
    const double c[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
    for (uint32_t v : t)
      for (int k = 0; k < 3; ++k) n[3 * size_t(v) + size_t(k)] += c[k];
  }
  out->resize(n.size());
  for (size_t v = 0; v < a.vertex_count; ++v) {
    const double len = std::sqrt(n[3 * v] * n[3 * v] + n[3 * v + 1] * n[3 * v + 1] + n[3 * v + 2] * n[3 * v + 2]);
    for (int k = 0; k < 3; ++k) (*out)[3 * v + size_t(k)] = len > 0 ? float(n[3 * v + size_t(k)] / len) : (k == 2 ? 1.f : 0.f);
  }
}

class Builder {
 public:
  explicit Builder(tinygltf::Model* m) : m_(m) { m_->buffers.emplace_back(); }
  // A view over raw bytes (an image), 4-byte aligned.
  int AddView(const std::vector<uint8_t>& bytes) {
    std::vector<unsigned char>& buf = m_->buffers[0].data;
    while (buf.size() % 4) buf.push_back(0);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = buf.size();
    view.byteLength = bytes.size();
    buf.insert(buf.end(), bytes.begin(), bytes.end());
    m_->bufferViews.push_back(view);
    return int(m_->bufferViews.size() - 1);
  }
  // A view over `count` elements of `components` floats, for accessors over parts of it.
  int AddFloatView(const float* data, size_t count, int components) {
    std::vector<uint8_t> bytes(count * size_t(components) * 4);
    std::memcpy(bytes.data(), data, bytes.size());
    const int view = AddView(bytes);
    m_->bufferViews[size_t(view)].target = TINYGLTF_TARGET_ARRAY_BUFFER;
    return view;
  }
  // An accessor over elements [first, first + count) of a view from AddFloatView.
  int SubAccessor(int view, const float* data, size_t first, size_t count, int components, bool min_max) {
    tinygltf::Accessor acc;
    acc.bufferView = view;
    acc.byteOffset = first * size_t(components) * 4;
    acc.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    acc.count = count;
    acc.type = components == 4 ? TINYGLTF_TYPE_VEC4 : components == 3 ? TINYGLTF_TYPE_VEC3 : TINYGLTF_TYPE_VEC2;
    if (min_max) {
      acc.minValues.assign(size_t(components), INFINITY);
      acc.maxValues.assign(size_t(components), -INFINITY);
      for (size_t i = first * size_t(components); i < (first + count) * size_t(components); ++i) {
        acc.minValues[i % size_t(components)] = std::min(acc.minValues[i % size_t(components)], double(data[i]));
        acc.maxValues[i % size_t(components)] = std::max(acc.maxValues[i % size_t(components)], double(data[i]));
      }
    }
    m_->accessors.push_back(acc);
    return int(m_->accessors.size() - 1);
  }
  // A view and an accessor over `count` elements of `components` floats (or uint32 scalars).
  int Add(const void* data, size_t count, int type, int component_type, int target, bool min_max) {
    std::vector<unsigned char>& buf = m_->buffers[0].data;
    while (buf.size() % 4) buf.push_back(0);
    const int components = type == TINYGLTF_TYPE_VEC4 ? 4 : type == TINYGLTF_TYPE_VEC3 ? 3 : type == TINYGLTF_TYPE_VEC2 ? 2 : 1;
    const size_t bytes = count * size_t(components) * 4;
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = buf.size();
    view.byteLength = bytes;
    if (target) view.target = target;
    buf.insert(buf.end(), static_cast<const unsigned char*>(data), static_cast<const unsigned char*>(data) + bytes);
    m_->bufferViews.push_back(view);
    tinygltf::Accessor acc;
    acc.bufferView = int(m_->bufferViews.size() - 1);
    acc.componentType = component_type;
    acc.count = count;
    acc.type = type;
    if (min_max && component_type == TINYGLTF_COMPONENT_TYPE_FLOAT) {
      const float* f = static_cast<const float*>(data);
      acc.minValues.assign(size_t(components), INFINITY);
      acc.maxValues.assign(size_t(components), -INFINITY);
      for (size_t i = 0; i < count * size_t(components); ++i) {
        acc.minValues[i % size_t(components)] = std::min(acc.minValues[i % size_t(components)], double(f[i]));
        acc.maxValues[i % size_t(components)] = std::max(acc.maxValues[i % size_t(components)], double(f[i]));
      }
    }
    m_->accessors.push_back(acc);
    return int(m_->accessors.size() - 1);
  }

 private:
  tinygltf::Model* m_;
};

// A primitive of the output: a block of vertices, its triangles (indices
// local to the block) and its material (-1: none).
struct PartSpan {
  uint32_t first_vertex = 0, vertex_count = 0;
  int material = -1;
  std::vector<uint32_t> indices;
};

// One primitive per part when the parts tile the vertices in order and every
// triangle lies in one of them (as a glTF input's and its decode's do); else one for all.
std::vector<PartSpan> PartSpans(const Animation& a) {
  std::vector<PartSpan> spans;
  std::vector<uint32_t> part_of(a.vertex_count, 0);
  uint32_t next = 0;
  bool tiled = !a.parts.empty();
  for (size_t k = 0; k < a.parts.size() && tiled; ++k) {
    const InputPart& p = a.parts[k];
    tiled = p.first_vertex == next && p.vertex_count > 0 && uint64_t(p.first_vertex) + p.vertex_count <= a.vertex_count &&
            p.material < int(a.materials.size());
    if (!tiled) break;
    std::fill(part_of.begin() + p.first_vertex, part_of.begin() + p.first_vertex + p.vertex_count, uint32_t(k));
    spans.push_back({p.first_vertex, p.vertex_count, p.material, {}});
    next += p.vertex_count;
  }
  tiled = tiled && next == a.vertex_count;
  for (const Triangle& t : a.triangles) {
    if (!tiled) break;
    const uint32_t k = part_of[t[0]];
    if (part_of[t[1]] != k || part_of[t[2]] != k) {
      tiled = false;
      break;
    }
    for (uint32_t v : t) spans[k].indices.push_back(v - spans[k].first_vertex);
  }
  if (tiled) {
    std::vector<PartSpan> used;  // a part without triangles has no primitive (glTF needs indices)
    for (PartSpan& p : spans)
      if (!p.indices.empty()) used.push_back(std::move(p));
    if (!used.empty()) return used;
  }
  PartSpan all;
  all.vertex_count = a.vertex_count;
  all.material = a.materials.size() == 1 ? 0 : -1;
  for (const Triangle& t : a.triangles) all.indices.insert(all.indices.end(), t.begin(), t.end());
  return {all};
}

}  // namespace

Status WriteGltf(const Animation& a, const std::string& path) {
  const size_t frames = a.frame_count();
  if (frames > kMaxGltfFrames)
    return Status(StatusCode::kInvalidArgument, path + ": " + std::to_string(frames) + " frames; a glTF morph animation holds at most " +
                                                    std::to_string(kMaxGltfFrames) +
                                                    " (one weight per frame and key): write .pc2/.mdd, or decode a range with --frames");
  if (a.triangles.empty()) return Status(StatusCode::kInvalidArgument, path + ": no triangles to write");
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.asset.generator = "meshwave";
  Builder b(&m);
  const std::vector<PartSpan> spans = PartSpans(a);
  const size_t width = size_t(a.vertex_count) * 3;
  std::vector<float> normals0, normals, delta(width);
  AreaWeightedNormals(a, 0, &normals0);

  std::vector<tinygltf::Primitive> prims(spans.size());
  for (size_t k = 0; k < spans.size(); ++k) {
    prims[k].mode = TINYGLTF_MODE_TRIANGLES;
    prims[k].indices = b.Add(spans[k].indices.data(), spans[k].indices.size(), TINYGLTF_TYPE_SCALAR,
                             TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER, false);
  }
  // Each vertex array is one view; each primitive's accessor covers its part's vertices.
  auto per_part = [&](const float* data, int components, bool min_max, const std::function<void(size_t, int)>& set) {
    const int view = b.AddFloatView(data, a.vertex_count, components);
    for (size_t k = 0; k < spans.size(); ++k)
      set(k, b.SubAccessor(view, data, spans[k].first_vertex, spans[k].vertex_count, components, min_max));
  };
  per_part(a.frame(0), 3, true, [&](size_t k, int acc) { prims[k].attributes["POSITION"] = acc; });
  per_part(normals0.data(), 3, false, [&](size_t k, int acc) { prims[k].attributes["NORMAL"] = acc; });
  bool texcoord0 = false;
  for (const VertexAttribute& at : a.attributes) {
    if (at.values.size() != size_t(a.vertex_count) * at.components || at.components < 2 || at.components > 4) continue;
    per_part(at.values.data(), int(at.components), false, [&](size_t k, int acc) { prims[k].attributes[at.name] = acc; });
    texcoord0 |= at.name == "TEXCOORD_0";
  }
  const bool textured = texcoord0 && !a.texture.empty();
  if (textured) {
    tinygltf::Image image;
    image.bufferView = b.AddView(a.texture.bytes);
    image.mimeType = a.texture.mime_type;
    m.images.push_back(image);
    tinygltf::Texture texture;
    texture.source = 0;
    m.textures.push_back(texture);
  }
  for (const Material& mat : a.materials) {
    tinygltf::Material g;
    g.name = mat.name;
    g.pbrMetallicRoughness.baseColorFactor.assign(mat.base_color.begin(), mat.base_color.end());
    g.pbrMetallicRoughness.metallicFactor = mat.metallic;
    g.pbrMetallicRoughness.roughnessFactor = mat.roughness;
    g.emissiveFactor.assign(mat.emissive.begin(), mat.emissive.end());
    g.alphaMode = mat.alpha_mode == Material::Alpha::kMask ? "MASK" : mat.alpha_mode == Material::Alpha::kBlend ? "BLEND" : "OPAQUE";
    g.alphaCutoff = mat.alpha_cutoff;
    g.doubleSided = mat.double_sided;
    if (textured && mat.base_color_texture) g.pbrMetallicRoughness.baseColorTexture.index = 0;
    m.materials.push_back(g);
  }
  if (a.materials.empty() && textured) {  // the texture without a material of the input's
    tinygltf::Material material;
    material.name = "meshwave";
    material.pbrMetallicRoughness.baseColorTexture.index = 0;
    material.pbrMetallicRoughness.metallicFactor = 0;
    material.doubleSided = true;
    m.materials.push_back(material);
    for (tinygltf::Primitive& p : prims) p.material = 0;
  }
  for (size_t k = 0; k < spans.size(); ++k)
    if (spans[k].material >= 0) prims[k].material = spans[k].material;
  // Target f - 1 moves frame 0 onto frame f.
  for (size_t f = 1; f < frames; ++f) {
    const float* p = a.frame(f);
    for (size_t i = 0; i < width; ++i) delta[i] = p[i] - a.frame(0)[i];
    std::vector<std::map<std::string, int>> target(spans.size());
    per_part(delta.data(), 3, true, [&](size_t k, int acc) { target[k]["POSITION"] = acc; });
    AreaWeightedNormals(a, f, &normals);
    for (size_t i = 0; i < width; ++i) delta[i] = normals[i] - normals0[i];
    per_part(delta.data(), 3, false, [&](size_t k, int acc) { target[k]["NORMAL"] = acc; });
    for (size_t k = 0; k < spans.size(); ++k) prims[k].targets.push_back(std::move(target[k]));
  }
  tinygltf::Mesh mesh;
  mesh.name = "meshwave";
  mesh.primitives = std::move(prims);
  mesh.weights.assign(frames - 1, 0.0);
  m.meshes.push_back(mesh);
  tinygltf::Node node;
  node.mesh = 0;
  node.name = "meshwave";
  m.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.nodes.push_back(0);
  m.scenes.push_back(scene);
  m.defaultScene = 0;
  if (frames > 1) {
    std::vector<float> times(frames), weights(frames * (frames - 1), 0.f);
    for (size_t f = 0; f < frames; ++f) {
      times[f] = float(a.start_time + double(f) / a.frame_rate);
      if (f > 0) weights[f * (frames - 1) + (f - 1)] = 1.f;
    }
    tinygltf::AnimationSampler sampler;
    sampler.input = b.Add(times.data(), frames, TINYGLTF_TYPE_SCALAR, TINYGLTF_COMPONENT_TYPE_FLOAT, 0, true);
    sampler.output = b.Add(weights.data(), weights.size(), TINYGLTF_TYPE_SCALAR, TINYGLTF_COMPONENT_TYPE_FLOAT, 0, false);
    sampler.interpolation = "LINEAR";
    tinygltf::AnimationChannel channel;
    channel.sampler = 0;
    channel.target_node = 0;
    channel.target_path = "weights";
    tinygltf::Animation anim;
    anim.name = "meshwave";
    // The rate, so that a reader bakes the keys back one frame each (ReadOptions::gltf_fps = 0).
    tinygltf::Value::Object rate{{"frame_rate", tinygltf::Value(a.frame_rate)}};
    anim.extras = tinygltf::Value(tinygltf::Value::Object{{"meshwave", tinygltf::Value(rate)}});
    anim.samplers.push_back(sampler);
    anim.channels.push_back(channel);
    m.animations.push_back(anim);
  }
  const bool binary = Extension(path) == ".glb";
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToFile(&m, path, /*embedImages=*/true, /*embedBuffers=*/true, /*prettyPrint=*/!binary, binary))
    return Status(StatusCode::kIoError, path + ": cannot write");
  return Status::Ok();
}

}  // namespace meshwave::io
