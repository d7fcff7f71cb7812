// Whole-file reads and small parsing helpers shared by the readers.
#pragma once

#include <cstdint>
#include <istream>
#include <string>
#include <string_view>
#include <vector>

#include "meshwave/animation.h"
#include "meshwave/io.h"
#include "meshwave/frame_source.h"
#include <memory>
#include "meshwave/status.h"

namespace meshwave::io {

Result<std::string> ReadFileBytes(const std::string& path);
Status WriteFileBytes(const std::string& path, std::string_view bytes);
// The shortest text that reads back as the same float32, appended to `out`.
void AppendFloat(float v, std::string* out);

// One mesh file as read: positions (x, y, z per vertex) and triangles.
struct MeshFile {
  std::vector<float> positions;
  std::vector<Triangle> triangles;
  uint32_t polygons_triangulated = 0;  // faces with more than 3 corners, fanned
  std::vector<uint32_t> face_corners;  // each face's corner count, in file order
  // An OBJ whose every face corner names a texture coordinate (vt): one vertex
  // per distinct (position, vt) pair, by position index then vt index (a
  // position no face uses keeps one vertex, at u = v = 0). uv: u and 1 - v of
  // each vertex (glTF's TEXCOORD_0, whose origin is the top left); position_of:
  // each vertex's position index in the file; file_positions: the file's
  // number of `v` lines (what a point cache beside it holds). Empty otherwise.
  std::vector<float> uv;
  std::vector<uint32_t> position_of;
  // Per-vertex attributes of a PLY: TEXCOORD_0 from (u, v), (s, t),
  // (texture_u, texture_v) or (texture_s, texture_t), v turned to 1 - v as
  // OBJ's; COLOR_0 from red, green, blue [, alpha] (integers read as sRGB and
  // made linear, floats as they are). An OBJ's COLOR_0 from `v x y z r g b`
  // on every v line (sRGB floats, made linear), on its vertices after the split.
  std::vector<VertexAttribute> attributes;
  uint32_t file_positions = 0;
  // An OBJ whose faces `usemtl` a material: one part per usemtl statement that
  // faces follow, in file order (faces before the first: a part of material
  // ""), named after the latest g or o (else its material); its triangles
  // contiguous (part_triangle_begin, one more than parts) and its vertices too
  // (part_vertex_begin): a position used by several parts is split as by vt,
  // vertices numbered by (part, position, vt). Empty otherwise.
  std::vector<std::string> part_materials, part_names;
  std::vector<uint32_t> part_vertex_begin, part_triangle_begin;
  std::vector<std::string> material_libraries;  // mtllib names, as written (relative to the file)
  uint32_t vertex_count() const { return uint32_t(positions.size() / 3); }
};

Result<MeshFile> ParseObj(std::string_view text, const std::string& name, const ReadLimits& limits);
Result<MeshFile> ParseOff(std::string_view text, const std::string& name, const ReadLimits& limits);
Result<MeshFile> ParsePly(std::string_view bytes, const std::string& name, const ReadLimits& limits);
// sRGB and linear colour channels, each clamped to [0, 1] first; LinearToSrgbByte:
// the sRGB byte a PLY holds (0 .. 255, as a float).
float SrgbToLinear(float srgb);
float LinearToSrgb(float linear);
float LinearToSrgbByte(float linear);
Result<MeshFile> ReadMeshFile(const std::string& path, const ReadLimits& limits);

Result<Animation> ReadPointCache(const std::string& path, const ReadOptions& options);
// A point cache's header checked against the file's size and its mesh; *shape
// gets the mesh and timing (no positions). Frames are then read by seeking.
struct PointCacheLayout {
  uint64_t data_offset = 0;
  size_t frames = 0;
  bool little_endian = true;
  uint32_t points = 0;                // per frame in the file
  std::vector<uint32_t> position_of;  // the mesh's vertices' points (MeshFile::position_of); empty: the identity
};
Result<PointCacheLayout> OpenPointCache(const std::string& path, const ReadOptions& options, Animation* shape);
// Frames [first, first + count) as the mesh's `vertices` vertices each.
Status ReadPointCacheFrames(std::istream& in, const std::string& path, const PointCacheLayout& layout, uint32_t vertices,
                            size_t first, size_t count, float* out);
// What a mesh file gives an animation besides positions and triangles: TEXCOORD_0
// from an OBJ's vt (MeshFile::uv); its usemtl groups as parts, their materials
// from the mtllib libraries beside `path` (a library that cannot be read leaves
// the materials at their defaults, named; a malformed one is an error), and the
// base color texture when every textured material names the same PNG or JPEG.
Status ApplyMeshFile(const MeshFile& mesh, const std::string& path, Animation* anim);
// Frame f's attributes against frame 0's (`shape`): one set serves every frame.
Status CheckSequenceAttributes(const std::vector<std::string>& files, size_t f, const MeshFile& mesh, const Animation& shape);
// Frame f's parts against frame 0's (`shape`): the same usemtl groups.
Status CheckSequenceParts(const std::vector<std::string>& files, size_t f, const MeshFile& mesh, const Animation& shape);
// "image/png" or "image/jpeg" from a file's first bytes, else "".
std::string ImageMimeType(const std::vector<uint8_t>& bytes);
// Frame f of a sequence against frame 0's vertex count and triangles.
Status CheckSequenceFrame(const std::vector<std::string>& files, size_t f, const MeshFile& mesh, const Animation& shape);
// The mesh sequence's files, in frame order (a directory or a glob).
Result<std::vector<std::string>> ListSequence(const std::string& path);
Result<Animation> ReadMeshSequence(const std::vector<std::string>& files, const ReadOptions& options);
Result<Animation> ReadGltf(const std::string& path, const ReadOptions& options);
// glTF 2.0 (.glb binary, .gltf with the buffer embedded): frames as morph targets.
Status WriteGltf(const Animation& animation, const std::string& path);
// glTF as a frame source: each frame is baked when it is read.
Result<std::unique_ptr<FrameSource>> OpenGltf(const std::string& path, const ReadOptions& options);

// Lower-case extension with the dot (".obj"), empty if none.
std::string Extension(const std::string& path);
// Natural order: digit runs compare by value ("f2" < "f10").
bool NaturalLess(const std::string& a, const std::string& b);

// Adds a face (polygon with `count` corners, already 0-based) as a fan of triangles.
// `index_base` (0 or 1) is only used to print indices as the file wrote them.
Status AddPolygon(const uint32_t* corners, size_t count, uint32_t vertex_count, MeshFile* mesh,
                  const std::string& where, int index_base);

}  // namespace meshwave::io
