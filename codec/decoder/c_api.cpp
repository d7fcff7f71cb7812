#include <cstring>
#include <new>
#include <string>

#include "meshwave/decoder.h"
#include "meshwave/meshwave_c.h"

struct mw_decoder {
  meshwave::DecodeOptions options;
  meshwave::StreamDecoder stream;
  meshwave::Status status;
  std::string message;
  bool pushed = false;
  explicit mw_decoder(const meshwave::DecodeOptions& o) : options(o), stream(o) {}
};

namespace {

int Code(const meshwave::Status& s) { return s.ok() ? MW_OK : int(s.code()); }

}  // namespace

extern "C" {

void mw_decoder_options_init(mw_decoder_options* o) {
  if (!o) return;
  const meshwave::DecodeLimits d;
  o->max_vertices = d.max_vertices;
  o->max_frames = d.max_frames;
  o->max_memory_bytes = d.max_memory_bytes;
  o->lod = -1;
  o->temporal_level = 0;
  o->original_connectivity = 0;
}

mw_decoder* mw_decoder_create(const mw_decoder_options* options) {
  mw_decoder_options o;
  mw_decoder_options_init(&o);
  if (options) o = *options;
  meshwave::DecodeOptions d;
  d.limits.max_vertices = o.max_vertices;
  d.limits.max_frames = o.max_frames;
  d.limits.max_memory_bytes = o.max_memory_bytes;
  d.lod = o.lod;
  d.temporal_level = o.temporal_level;
  d.original_connectivity = o.original_connectivity != 0;
  d.threads = 1;
  return new (std::nothrow) mw_decoder(d);
}

void mw_decoder_destroy(mw_decoder* decoder) { delete decoder; }

int mw_decoder_set_threads(mw_decoder* decoder, int threads) {
  if (!decoder || decoder->pushed || threads < 0) return MW_ERROR_INVALID_ARGUMENT;
  decoder->options.threads = threads;
  decoder->stream = meshwave::StreamDecoder(decoder->options);
  return MW_OK;
}

int mw_decoder_push(mw_decoder* decoder, const uint8_t* data, size_t size, mw_frame_callback on_frame, void* user) {
  if (!decoder || (!data && size > 0) || !on_frame) return MW_ERROR_INVALID_ARGUMENT;
  decoder->pushed = true;
  try {
    const meshwave::StreamDecoder& s = decoder->stream;
    decoder->status = decoder->stream.Push(data, size, [&](uint32_t frame, const float* p) {
      return on_frame(user, frame, p, s.vertex_count()) != 0;
    });
  } catch (const std::bad_alloc&) {
    decoder->status = meshwave::Status(meshwave::StatusCode::kLimitExceeded, "out of memory");
  }
  return Code(decoder->status);
}

int mw_decoder_finish(const mw_decoder* decoder) {
  if (!decoder) return MW_ERROR_INVALID_ARGUMENT;
  if (!decoder->status.ok()) return Code(decoder->status);
  return decoder->stream.ended() ? MW_OK : MW_NEEDS_MORE_DATA;
}

const char* mw_decoder_error_message(const mw_decoder* decoder) {
  if (!decoder) return "no decoder";
  mw_decoder* d = const_cast<mw_decoder*>(decoder);
  d->message = decoder->status.ok() ? std::string() : decoder->status.ToString();
  return d->message.c_str();
}

uint32_t mw_decoder_vertex_count(const mw_decoder* decoder) {
  return decoder && decoder->stream.shape() ? decoder->stream.shape()->vertex_count : 0;
}

uint32_t mw_decoder_triangle_count(const mw_decoder* decoder) {
  return decoder && decoder->stream.shape() ? uint32_t(decoder->stream.shape()->triangles.size()) : 0;
}

int mw_decoder_triangles(const mw_decoder* decoder, uint32_t* indices) {
  if (!decoder || !indices) return MW_ERROR_INVALID_ARGUMENT;
  const meshwave::Animation* shape = decoder->stream.shape();
  if (!shape) return MW_NEEDS_MORE_DATA;
  std::memcpy(indices, shape->triangles.data(), shape->triangles.size() * sizeof(meshwave::Triangle));
  return MW_OK;
}

uint32_t mw_decoder_face_count(const mw_decoder* decoder) {
  return decoder && decoder->stream.shape() ? uint32_t(decoder->stream.shape()->polygon_corners.size()) : 0;
}

int mw_decoder_face_corners(const mw_decoder* decoder, uint32_t* out) {
  if (!decoder || !out) return MW_ERROR_INVALID_ARGUMENT;
  const meshwave::Animation* shape = decoder->stream.shape();
  if (!shape) return MW_NEEDS_MORE_DATA;
  std::copy(shape->polygon_corners.begin(), shape->polygon_corners.end(), out);
  return MW_OK;
}

double mw_decoder_frame_rate(const mw_decoder* decoder) {
  return decoder && decoder->stream.shape() ? decoder->stream.shape()->frame_rate : 0.0;
}

uint32_t mw_decoder_attribute_count(const mw_decoder* decoder) {
  return decoder && decoder->stream.shape() ? uint32_t(decoder->stream.shape()->attributes.size()) : 0;
}

const char* mw_decoder_attribute_name(const mw_decoder* decoder, uint32_t index, uint32_t* components) {
  if (index >= mw_decoder_attribute_count(decoder)) return nullptr;
  const meshwave::VertexAttribute& a = decoder->stream.shape()->attributes[index];
  if (components) *components = a.components;
  return a.name.c_str();
}

int mw_decoder_attribute_values(const mw_decoder* decoder, uint32_t index, float* out) {
  if (!out || index >= mw_decoder_attribute_count(decoder)) return MW_ERROR_INVALID_ARGUMENT;
  const meshwave::VertexAttribute& a = decoder->stream.shape()->attributes[index];
  std::memcpy(out, a.values.data(), a.values.size() * sizeof(float));
  return MW_OK;
}

const char* mw_decoder_texture_mime_type(const mw_decoder* decoder) {
  return decoder && decoder->stream.shape() ? decoder->stream.shape()->texture.mime_type.c_str() : "";
}

size_t mw_decoder_texture_size(const mw_decoder* decoder) {
  return decoder && decoder->stream.shape() ? decoder->stream.shape()->texture.bytes.size() : 0;
}

int mw_decoder_texture_bytes(const mw_decoder* decoder, uint8_t* out) {
  if (!decoder || !out) return MW_ERROR_INVALID_ARGUMENT;
  const meshwave::Animation* shape = decoder->stream.shape();
  if (!shape) return MW_NEEDS_MORE_DATA;
  std::memcpy(out, shape->texture.bytes.data(), shape->texture.bytes.size());
  return MW_OK;
}

uint32_t mw_decoder_part_count(const mw_decoder* decoder) {
  return decoder && decoder->stream.shape() ? uint32_t(decoder->stream.shape()->parts.size()) : 0;
}

const char* mw_decoder_part(const mw_decoder* decoder, uint32_t index, mw_part* out) {
  if (index >= mw_decoder_part_count(decoder)) return nullptr;
  const meshwave::InputPart& p = decoder->stream.shape()->parts[index];
  if (out) *out = {p.first_vertex, p.vertex_count, p.first_triangle, p.triangle_count, int32_t(p.material)};
  return p.name.c_str();
}

uint32_t mw_decoder_material_count(const mw_decoder* decoder) {
  return decoder && decoder->stream.shape() ? uint32_t(decoder->stream.shape()->materials.size()) : 0;
}

const char* mw_decoder_material(const mw_decoder* decoder, uint32_t index, mw_material* out) {
  if (index >= mw_decoder_material_count(decoder)) return nullptr;
  const meshwave::Material& m = decoder->stream.shape()->materials[index];
  if (out) {
    std::memcpy(out->base_color, m.base_color.data(), sizeof(out->base_color));
    out->metallic = m.metallic, out->roughness = m.roughness;
    std::memcpy(out->emissive, m.emissive.data(), sizeof(out->emissive));
    out->alpha_mode = uint32_t(m.alpha_mode);
    out->alpha_cutoff = m.alpha_cutoff;
    out->double_sided = m.double_sided, out->base_color_texture = m.base_color_texture;
  }
  return m.name.c_str();
}

uint32_t mw_decoder_level_count(const mw_decoder* decoder) { return decoder ? decoder->stream.levels() : 0; }

}  // extern "C"
