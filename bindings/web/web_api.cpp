// The WebAssembly face of the decoder: the C API (meshwave_c.h) with its frame
// callback turned into a call of the JavaScript side (meshwave.mjs), which
// routes it to the decoder object it belongs to. Limits travel as doubles (exact
// below 2^53), since JavaScript numbers cannot carry a u64.
#include <emscripten/emscripten.h>

#include <cstdint>

#include "meshwave/meshwave_c.h"

// Module.meshwaveFrame(id, frame, positions, vertex_count): nonzero to go on.
EM_JS(int, meshwave_deliver_frame, (int id, uint32_t frame, const float* positions, uint32_t vertex_count), {
  return Module.meshwaveFrame(id, frame, positions, vertex_count);
});

namespace {

int OnFrame(void* user, uint32_t frame, const float* positions, uint32_t vertex_count) {
  return meshwave_deliver_frame(int(reinterpret_cast<intptr_t>(user)), frame, positions, vertex_count);
}

uint64_t Limit(double v, uint64_t fallback) {
  if (!(v > 0)) return fallback;
  return v >= 1.8e19 ? UINT64_MAX : uint64_t(v);
}

}  // namespace

extern "C" {

// Default limits: 0 = max_vertices, 1 = max_frames, 2 = max_memory_bytes.
EMSCRIPTEN_KEEPALIVE double meshwave_default_limit(int which) {
  mw_decoder_options o;
  mw_decoder_options_init(&o);
  return which == 0 ? double(o.max_vertices) : which == 1 ? double(o.max_frames) : double(o.max_memory_bytes);
}

// Limits <= 0 keep the defaults. NULL when out of memory.
EMSCRIPTEN_KEEPALIVE mw_decoder* meshwave_create(int original_connectivity, int lod, uint32_t temporal_level,
                                                 double max_vertices, double max_frames, double max_memory_bytes) {
  mw_decoder_options o;
  mw_decoder_options_init(&o);
  o.original_connectivity = original_connectivity;
  o.lod = lod;
  o.temporal_level = temporal_level;
  o.max_vertices = Limit(max_vertices, o.max_vertices);
  o.max_frames = Limit(max_frames, o.max_frames);
  o.max_memory_bytes = Limit(max_memory_bytes, o.max_memory_bytes);
  return mw_decoder_create(&o);
}

EMSCRIPTEN_KEEPALIVE int meshwave_push(mw_decoder* d, const uint8_t* data, uint32_t size, int id) {
  return mw_decoder_push(d, data, size, &OnFrame, reinterpret_cast<void*>(intptr_t(id)));
}

EMSCRIPTEN_KEEPALIVE int meshwave_finish(const mw_decoder* d) { return mw_decoder_finish(d); }
EMSCRIPTEN_KEEPALIVE const char* meshwave_error_message(const mw_decoder* d) { return mw_decoder_error_message(d); }
EMSCRIPTEN_KEEPALIVE uint32_t meshwave_vertex_count(const mw_decoder* d) { return mw_decoder_vertex_count(d); }
EMSCRIPTEN_KEEPALIVE uint32_t meshwave_triangle_count(const mw_decoder* d) { return mw_decoder_triangle_count(d); }
EMSCRIPTEN_KEEPALIVE int meshwave_triangles(const mw_decoder* d, uint32_t* out) { return mw_decoder_triangles(d, out); }
// With polygons (POLY): the face count (0: every face a triangle) and each face's corner count.
EMSCRIPTEN_KEEPALIVE uint32_t meshwave_face_count(const mw_decoder* d) { return mw_decoder_face_count(d); }
EMSCRIPTEN_KEEPALIVE int meshwave_face_corners(const mw_decoder* d, uint32_t* out) { return mw_decoder_face_corners(d, out); }
EMSCRIPTEN_KEEPALIVE double meshwave_frame_rate(const mw_decoder* d) { return mw_decoder_frame_rate(d); }
EMSCRIPTEN_KEEPALIVE uint32_t meshwave_attribute_count(const mw_decoder* d) { return mw_decoder_attribute_count(d); }
EMSCRIPTEN_KEEPALIVE const char* meshwave_attribute_name(const mw_decoder* d, uint32_t i) {
  return mw_decoder_attribute_name(d, i, nullptr);
}
EMSCRIPTEN_KEEPALIVE uint32_t meshwave_attribute_components(const mw_decoder* d, uint32_t i) {
  uint32_t c = 0;
  return mw_decoder_attribute_name(d, i, &c) ? c : 0;
}
EMSCRIPTEN_KEEPALIVE int meshwave_attribute_values(const mw_decoder* d, uint32_t i, float* out) {
  return mw_decoder_attribute_values(d, i, out);
}
EMSCRIPTEN_KEEPALIVE const char* meshwave_texture_mime_type(const mw_decoder* d) { return mw_decoder_texture_mime_type(d); }
EMSCRIPTEN_KEEPALIVE uint32_t meshwave_texture_size(const mw_decoder* d) { return uint32_t(mw_decoder_texture_size(d)); }
EMSCRIPTEN_KEEPALIVE int meshwave_texture_bytes(const mw_decoder* d, uint8_t* out) { return mw_decoder_texture_bytes(d, out); }
EMSCRIPTEN_KEEPALIVE uint32_t meshwave_part_count(const mw_decoder* d) { return mw_decoder_part_count(d); }
// Part i's name; its first_vertex, vertex_count, first_triangle, triangle_count and material (int32) to out[0..4].
EMSCRIPTEN_KEEPALIVE const char* meshwave_part(const mw_decoder* d, uint32_t i, int32_t* out) {
  mw_part p;
  const char* name = mw_decoder_part(d, i, &p);
  if (name && out) {
    out[0] = int32_t(p.first_vertex), out[1] = int32_t(p.vertex_count), out[2] = int32_t(p.first_triangle);
    out[3] = int32_t(p.triangle_count), out[4] = p.material;
  }
  return name;
}
EMSCRIPTEN_KEEPALIVE uint32_t meshwave_material_count(const mw_decoder* d) { return mw_decoder_material_count(d); }
// Material i's name; its mw_material fields to out (13 floats-or-uint32 slots, in the struct's order).
EMSCRIPTEN_KEEPALIVE const char* meshwave_material(const mw_decoder* d, uint32_t i, mw_material* out) {
  return mw_decoder_material(d, i, out);
}
EMSCRIPTEN_KEEPALIVE uint32_t meshwave_level_count(const mw_decoder* d) { return mw_decoder_level_count(d); }
EMSCRIPTEN_KEEPALIVE void meshwave_destroy(mw_decoder* d) { mw_decoder_destroy(d); }

}  // extern "C"
