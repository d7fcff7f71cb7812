// libFuzzer harness for the file readers that work on paths: the bytes are
// written to a temporary file of the format chosen at compile time
// (MESHWAVE_FUZZ_EXT: ".pc2", ".mdd" or ".glb"); point caches get a fixed
// 4-position mesh beside them, whose texture coordinates split position 1 into
// two vertices (the cache's points expanded to the mesh's 5 vertices). With
// ".mtl" the bytes are the material library of a fixed OBJ with three usemtl
// groups, and the OBJ is read.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "meshwave/io.h"

#define MESHWAVE_STR2(x) #x
#define MESHWAVE_STR(x) MESHWAVE_STR2(x)

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string dir = [] {
    char tmpl[] = "/tmp/meshwave-fuzz-XXXXXX";
    const char* d = mkdtemp(tmpl);
    const std::string s = d ? d : "/tmp";
    if (FILE* f = std::fopen((s + "/in.obj").c_str(), "w")) {
      std::fputs("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\n"
                 "f 1/1 2/2 3/3\nf 1/4 3/3 4/1\nf 1/1 4/1 2/2\nf 2/2 4/1 3/3\n", f);
      std::fclose(f);
    }
    if (FILE* f = std::fopen((s + "/groups.obj").c_str(), "w")) {
      std::fputs("mtllib in.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvt 0 0\nvt 1 0\nvt 0 1\n"
                 "usemtl a\nf 1/1 2/2 3/3\nusemtl b\nf 1/1 3/3 4/2\nusemtl a\nf 1/1 4/2 2/2\nf 2/2 4/2 3/3\n", f);
      std::fclose(f);
    }
    return s;
  }();
  const std::string ext = MESHWAVE_STR(MESHWAVE_FUZZ_EXT);
  const std::string path = dir + "/in" + ext;
  const std::string read = ext == ".mtl" ? dir + "/groups.obj" : path;
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  meshwave::ReadOptions o;
  o.limits.max_vertices = 1 << 16;
  o.limits.max_triangles = 1 << 16;
  o.limits.max_frames = 1 << 10;
  meshwave::Result<meshwave::Animation> a = meshwave::ReadAnimation(read, o);
  if (a.ok())
    for (const auto& t : a->triangles)
      for (uint32_t v : t)
        if (v >= a->vertex_count) __builtin_trap();
  if (a.ok() && a->vertex_count > 0 && a->positions.size() % (size_t(a->vertex_count) * 3) != 0) __builtin_trap();
  if (a.ok())
    for (const auto& at : a->attributes)
      if (at.values.size() != size_t(a->vertex_count) * at.components) __builtin_trap();
  if (a.ok())
    for (const auto& p : a->parts)
      if (uint64_t(p.first_vertex) + p.vertex_count > a->vertex_count || p.material >= int(a->materials.size()))
        __builtin_trap();
  return 0;
}
