// The in-memory animation: one triangle list shared by every frame, float32
// positions per frame, the frame rate, and where the vertices came from.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace meshwave {

using Triangle = std::array<uint32_t, 3>;

// A contiguous block of vertices and triangles that came from one input part
// (a glTF primitive of a node); empty for single-part inputs.
struct InputPart {
  std::string name;
  uint32_t first_vertex = 0;
  uint32_t vertex_count = 0;
  uint32_t first_triangle = 0;
  uint32_t triangle_count = 0;
  int material = -1;  // index into Animation::materials, -1: none
};

// A part's material, as glTF 2.0's metallic-roughness model states it (the
// factors; of the textures only the base color one, which is the animation's
// `texture` when base_color_texture is set).
struct Material {
  std::string name;
  std::array<float, 4> base_color{1, 1, 1, 1};  // linear RGBA
  float metallic = 1, roughness = 1;
  std::array<float, 3> emissive{0, 0, 0};
  enum class Alpha : uint8_t { kOpaque = 0, kMask = 1, kBlend = 2 } alpha_mode = Alpha::kOpaque;
  float alpha_cutoff = 0.5f;
  bool double_sided = false;
  bool base_color_texture = false;
  bool operator==(const Material& o) const {
    return name == o.name && base_color == o.base_color && metallic == o.metallic && roughness == o.roughness &&
           emissive == o.emissive && alpha_mode == o.alpha_mode && alpha_cutoff == o.alpha_cutoff &&
           double_sided == o.double_sided && base_color_texture == o.base_color_texture;
  }
};

// A static per-vertex attribute of the input (glTF TEXCOORD_n, COLOR_0):
// `components` floats for every vertex of the input as read (the domain of
// input_to_vertex when there is one), in the input's vertex order.
struct VertexAttribute {
  std::string name;  // the glTF semantic: TEXCOORD_0, TEXCOORD_1, ..., COLOR_0
  uint32_t components = 0;
  std::vector<float> values;
  bool operator==(const VertexAttribute& o) const {
    return name == o.name && components == o.components && values == o.values;
  }
};

// The base color texture of the input's material, as its encoded file bytes.
struct TextureImage {
  std::string mime_type;  // image/png or image/jpeg; empty: none
  std::vector<uint8_t> bytes;
  bool empty() const { return bytes.empty(); }
};

struct Animation {
  uint32_t vertex_count = 0;
  std::vector<Triangle> triangles;
  // Frame-major: x, y, z of vertex v in frame f at positions[(f * vertex_count + v) * 3].
  std::vector<float> positions;
  double frame_rate = 30.0;  // frames per second
  bool frame_rate_known = false;  // false when the input format does not store one
  double start_time = 0.0;   // seconds, time of frame 0
  // Faces of more than 3 corners in the mesh file, each fanned into triangles
  // as read: then the corner count of every face in order, face i being the
  // next (corners - 2) entries of `triangles`, the fan (c_0, c_j, c_{j+1}) of
  // its corners; empty when every face is a triangle. The writers of OBJ, PLY
  // and OFF write such faces whole; a decode on the input's connectivity gives
  // them back (the POLY chunk, spec 4.9).
  std::vector<uint32_t> polygon_corners;

  // Provenance. input_to_vertex maps each vertex of the input (as read) to its
  // vertex here; empty means identity. It is filled when vertices are welded or
  // split, so the input's own vertex list can be restored exactly (Unweld).
  std::vector<uint32_t> input_to_vertex;
  std::vector<Triangle> input_triangles;  // the input's triangles when welded/split
  std::vector<InputPart> parts;
  std::vector<Material> materials;  // the parts' (glTF inputs)
  // Static attributes of the input's vertices and its texture (glTF inputs).
  std::vector<VertexAttribute> attributes;
  TextureImage texture;

  // The faces of more than 3 corners (polygon_corners).
  uint32_t polygon_count() const {
    uint32_t n = 0;
    for (uint32_t c : polygon_corners) n += c > 3;
    return n;
  }
  size_t frame_count() const {
    return vertex_count == 0 ? 0 : positions.size() / (size_t(vertex_count) * 3);
  }
  float* frame(size_t f) { return positions.data() + f * size_t(vertex_count) * 3; }
  const float* frame(size_t f) const { return positions.data() + f * size_t(vertex_count) * 3; }
  const float* vertex(size_t f, uint32_t v) const { return frame(f) + size_t(v) * 3; }
  bool has_provenance_map() const { return !input_to_vertex.empty(); }
};

struct BoundingBox {
  std::array<double, 3> min{0, 0, 0};
  std::array<double, 3> max{0, 0, 0};
  double diagonal() const;
};

BoundingBox FrameBoundingBox(const Animation& animation, size_t frame);

// An animation with no geometry that carries `source`'s timing (frame rate,
// start time) and input parts: the starting point of derived animations.
Animation EmptyLike(const Animation& source);

// Frames [first, first + count) of `animation` (clamped to the frames it has),
// with everything else copied; start_time moves to the first kept frame.
Animation ExtractFrames(const Animation& animation, size_t first, size_t count);

}  // namespace meshwave
