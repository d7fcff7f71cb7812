// A mesh file's texture coordinates, parts and materials onto an animation
// (OBJ with vt, usemtl and mtllib; the other formats carry none).
#include <filesystem>

#include "file_bytes.h"
#include "mtl.h"

namespace meshwave::io {

std::string ImageMimeType(const std::vector<uint8_t>& b) {
  if (b.size() >= 8 && b[0] == 0x89 && b[1] == 'P' && b[2] == 'N' && b[3] == 'G') return "image/png";
  if (b.size() >= 3 && b[0] == 0xff && b[1] == 0xd8 && b[2] == 0xff) return "image/jpeg";
  return "";
}

Status ApplyMeshFile(const MeshFile& mesh, const std::string& path, Animation* anim) {
  anim->attributes.clear();
  anim->parts.clear();
  anim->materials.clear();
  anim->texture = TextureImage();
  anim->attributes = mesh.attributes;
  anim->polygon_corners = mesh.polygons_triangulated ? mesh.face_corners : std::vector<uint32_t>();
  if (!mesh.uv.empty()) anim->attributes.push_back(VertexAttribute{"TEXCOORD_0", 2, mesh.uv});
  if (mesh.part_materials.empty()) return Status::Ok();
  // The libraries' entries, later libraries after earlier ones (the first of a name wins).
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  std::vector<MtlEntry> entries;
  std::vector<std::string> entry_dir;  // each entry's library's directory (textures are relative to it)
  for (const std::string& lib : mesh.material_libraries) {
    const std::filesystem::path file = dir / lib;
    Result<std::string> text = ReadFileBytes(file.string());
    if (!text.ok()) continue;
    Result<std::vector<MtlEntry>> parsed = ParseMtl(*text, file.string());
    if (!parsed.ok()) return Status(parsed.status().code(), path + ": " + parsed.status().message());
    for (MtlEntry& e : *parsed) entries.push_back(std::move(e)), entry_dir.push_back(file.parent_path().string());
  }
  // One part per usemtl group; a material per name the groups use.
  std::string texture_file;
  bool one_texture = true;
  std::vector<int> material_of(mesh.part_materials.size(), -1);
  std::vector<std::string> texture_of;
  for (size_t q = 0; q < mesh.part_materials.size(); ++q) {
    const std::string& name = mesh.part_materials[q];
    if (name.empty()) continue;  // the faces before any usemtl
    for (size_t k = 0; k < anim->materials.size() && material_of[q] < 0; ++k)
      if (anim->materials[k].name == name) material_of[q] = int(k);
    if (material_of[q] >= 0) continue;
    const MtlEntry* found = nullptr;
    size_t found_at = 0;
    for (size_t k = 0; k < entries.size() && !found; ++k)
      if (entries[k].material.name == name) found = &entries[k], found_at = k;
    Material m;
    m.metallic = 0;  // as ParseMtl's default for an entry
    if (found) m = found->material;
    m.name = name;
    std::string tex;
    if (found && !found->texture.empty()) tex = (std::filesystem::path(entry_dir[found_at]) / found->texture).string();
    if (!tex.empty()) {
      one_texture = one_texture && (texture_file.empty() || texture_file == tex);
      texture_file = tex;
    }
    material_of[q] = int(anim->materials.size());
    anim->materials.push_back(m);
    texture_of.push_back(tex);
  }
  for (size_t q = 0; q < mesh.part_materials.size(); ++q) {
    InputPart p;
    p.name = mesh.part_names[q];
    p.first_vertex = mesh.part_vertex_begin[q];
    p.vertex_count = mesh.part_vertex_begin[q + 1] - mesh.part_vertex_begin[q];
    p.first_triangle = mesh.part_triangle_begin[q];
    p.triangle_count = mesh.part_triangle_begin[q + 1] - mesh.part_triangle_begin[q];
    p.material = material_of[q];
    anim->parts.push_back(p);
  }
  // The base color texture: one image for every textured material, as with glTF inputs.
  if (!texture_file.empty() && one_texture) {
    Result<std::string> bytes = ReadFileBytes(texture_file);
    if (bytes.ok()) {
      std::vector<uint8_t> b(bytes->begin(), bytes->end());
      const std::string mime = ImageMimeType(b);
      if (!mime.empty()) {
        anim->texture.mime_type = mime;
        anim->texture.bytes = std::move(b);
        for (size_t k = 0; k < anim->materials.size(); ++k) anim->materials[k].base_color_texture = !texture_of[k].empty();
      }
    }
  }
  return Status::Ok();
}

Status CheckSequenceAttributes(const std::vector<std::string>& files, size_t f, const MeshFile& mesh, const Animation& shape) {
  // The frame's attributes as ApplyMeshFile lists them (its own, then TEXCOORD_0 from vt), not copied.
  const VertexAttribute uv{"TEXCOORD_0", 2, {}};
  std::vector<std::pair<const VertexAttribute*, const std::vector<float>*>> own;
  for (const VertexAttribute& a : mesh.attributes) own.emplace_back(&a, &a.values);
  if (!mesh.uv.empty()) own.emplace_back(&uv, &mesh.uv);
  const std::string frame = files[f] + " (frame " + std::to_string(f) + "): ";
  std::string names, names0;
  for (const auto& a : own) names += (names.empty() ? "" : ", ") + a.first->name;
  for (const VertexAttribute& a : shape.attributes) names0 += (names0.empty() ? "" : ", ") + a.name;
  bool same_names = own.size() == shape.attributes.size();
  for (size_t i = 0; same_names && i < own.size(); ++i)
    same_names = own[i].first->name == shape.attributes[i].name && own[i].first->components == shape.attributes[i].components &&
                 own[i].second->size() == shape.attributes[i].values.size();
  if (!same_names)
    return Status(StatusCode::kInvalidData, frame + "vertex attributes " + (names.empty() ? "none" : names) + ", frame 0 (" +
                                                files[0] + ") has " + (names0.empty() ? "none" : names0));
  for (size_t i = 0; i < own.size(); ++i) {
    const std::vector<float>& values = *own[i].second;
    if (values == shape.attributes[i].values) continue;
    size_t k = 0;
    while (values[k] == shape.attributes[i].values[k]) ++k;
    const size_t v = k / own[i].first->components;
    const std::string position = mesh.position_of.empty() ? "" : " (position " + std::to_string(mesh.position_of[v] + 1) + ")";
    return Status(StatusCode::kInvalidData, frame + "vertex " + std::to_string(v) + position + " has another " +
                                                own[i].first->name + " than in frame 0; a sequence carries one set for every frame");
  }
  return Status::Ok();
}

Status CheckSequenceParts(const std::vector<std::string>& files, size_t f, const MeshFile& mesh, const Animation& shape) {
  bool same = mesh.part_materials.size() == shape.parts.size();
  for (size_t q = 0; same && q < mesh.part_materials.size(); ++q) {
    const int m = shape.parts[q].material;
    const std::string material = m >= 0 && size_t(m) < shape.materials.size() ? shape.materials[size_t(m)].name : "";
    same = mesh.part_names[q] == shape.parts[q].name && mesh.part_materials[q] == material &&
           mesh.part_vertex_begin[q] == shape.parts[q].first_vertex &&
           mesh.part_triangle_begin[q] == shape.parts[q].first_triangle;
  }
  if (!same)
    return Status(StatusCode::kInvalidData, files[f] + " (frame " + std::to_string(f) +
                                                "): its usemtl groups differ from frame 0's (" + files[0] + ")");
  return Status::Ok();
}

}  // namespace meshwave::io
