// libFuzzer: a mesh parser (chosen at compile time by MESHWAVE_FUZZ_PARSER,
// e.g. ParseObj) must return a mesh or an error for any bytes, and a mesh it
// returns must only reference vertices it has; texture coordinates (OBJ's vt)
// must cover every vertex, each vertex naming one of the file's positions, and
// per-vertex attributes (PLY's) every vertex.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "../codec/io/file_bytes.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  meshwave::ReadLimits limits;
  limits.max_vertices = 1 << 16;
  limits.max_triangles = 1 << 16;
  std::string_view bytes(reinterpret_cast<const char*>(data), size);
  auto mesh = meshwave::io::MESHWAVE_FUZZ_PARSER(bytes, "fuzz-input", limits);
  if (mesh.ok())
    for (const auto& t : mesh->triangles)
      for (uint32_t v : t)
        if (v >= mesh->vertex_count()) __builtin_trap();
  if (mesh.ok())
    for (const auto& a : mesh->attributes)
      if (a.components == 0 || a.values.size() != size_t(mesh->vertex_count()) * a.components) __builtin_trap();
  if (mesh.ok() && !mesh->uv.empty()) {
    if (mesh->uv.size() != size_t(mesh->vertex_count()) * 2 || mesh->position_of.size() != mesh->vertex_count())
      __builtin_trap();
    for (uint32_t p : mesh->position_of)
      if (p >= mesh->file_positions) __builtin_trap();
  }
  return 0;
}
