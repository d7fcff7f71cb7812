/* C API of the meshwave decoder: an opaque handle, caller-set limits, bytes
 * pushed as they arrive, frames delivered through a callback, numbered error
 * codes with a message naming the syntax element and byte offset.
 * Link: meshwave::decoder (the standard library and Draco only). */
#ifndef MESHWAVE_C_H_
#define MESHWAVE_C_H_

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Stable numbers: never renumbered. */
enum mw_status {
  MW_OK = 0,
  MW_ERROR_INVALID_ARGUMENT = 1,
  MW_ERROR_IO = 2,
  MW_ERROR_PARSE = 3,     /* the bytes break the format (corrupt or not .mwv) */
  MW_ERROR_INVALID_DATA = 4,
  MW_ERROR_LIMIT = 5,     /* a count or size is above a caller-set limit */
  MW_ERROR_UNSUPPORTED = 6,
  MW_ERROR_CANCELLED = 7, /* the frame callback asked to stop */
  MW_NEEDS_MORE_DATA = 100 /* not an error: the stream has not ended yet */
};

typedef struct mw_decoder_options {
  uint64_t max_vertices;     /* per frame, at the level decoded */
  uint64_t max_frames;
  uint64_t max_memory_bytes; /* buffered chunk and working memory */
  int32_t lod;               /* semiregular level, -1 = finest */
  uint32_t temporal_level;   /* every 2^k-th frame */
  int32_t original_connectivity; /* nonzero: output on the input's vertices */
} mw_decoder_options;

typedef struct mw_decoder mw_decoder;

/* Called for every decoded frame, in order; positions holds vertex_count * 3
 * floats, valid during the call. Return nonzero to go on, 0 to stop. */
typedef int (*mw_frame_callback)(void* user, uint32_t frame, const float* positions, uint32_t vertex_count);

void mw_decoder_options_init(mw_decoder_options* options);
/* NULL options: the defaults. Returns NULL only when out of memory. */
mw_decoder* mw_decoder_create(const mw_decoder_options* options);
void mw_decoder_destroy(mw_decoder* decoder);
/* Worker threads for each GOP's decode (0 = all cores; 1, the default, keeps
 * the decode on the calling thread). The callback always runs on the thread
 * that calls mw_decoder_push, and the frames are the same on any count. Before
 * the first push only: MW_OK, or MW_ERROR_INVALID_ARGUMENT. */
int mw_decoder_set_threads(mw_decoder* decoder, int threads);

/* Pushes size bytes (any split of the stream). MW_OK, or an error (sticky). */
int mw_decoder_push(mw_decoder* decoder, const uint8_t* data, size_t size, mw_frame_callback on_frame, void* user);
/* MW_OK when the stream has ended, MW_NEEDS_MORE_DATA before, or the error. */
int mw_decoder_finish(const mw_decoder* decoder);
/* The message of the last error ("" when none); valid until the next call. */
const char* mw_decoder_error_message(const mw_decoder* decoder);

/* Output shape, known once the first GOP is decoded (0 before). */
uint32_t mw_decoder_vertex_count(const mw_decoder* decoder);
uint32_t mw_decoder_triangle_count(const mw_decoder* decoder);
/* Copies triangle_count * 3 indices. */
int mw_decoder_triangles(const mw_decoder* decoder, uint32_t* indices);
/* With polygons (an OBJ's, PLY's or OFF's faces of more than 3 corners; POLY,
 * on the input's connectivity at the finest level), known once the first GOP
 * is decoded: the number of faces (0: every face a triangle) and each face's
 * corner count copied to out; face i is the next count - 2 triangles, the fan
 * of its corners from the first. */
uint32_t mw_decoder_face_count(const mw_decoder* decoder);
int mw_decoder_face_corners(const mw_decoder* decoder, uint32_t* out);
double mw_decoder_frame_rate(const mw_decoder* decoder);
/* The input's static vertex attributes (glTF TEXCOORD_n, COLOR_0), on the
 * input's connectivity at the finest level, known once the first GOP is
 * decoded: their number; the name of attribute i (valid until the decoder is
 * destroyed; NULL when out of range) and its components per vertex; its
 * vertex_count * components floats copied to out. */
uint32_t mw_decoder_attribute_count(const mw_decoder* decoder);
const char* mw_decoder_attribute_name(const mw_decoder* decoder, uint32_t index, uint32_t* components);
int mw_decoder_attribute_values(const mw_decoder* decoder, uint32_t index, float* out);
/* The input's base color texture when the stream carries it: its MIME type
 * ("" when none), its size in bytes, and its bytes copied to out. */
const char* mw_decoder_texture_mime_type(const mw_decoder* decoder);
size_t mw_decoder_texture_size(const mw_decoder* decoder);
int mw_decoder_texture_bytes(const mw_decoder* decoder, uint8_t* out);
/* The input's parts (a glTF input's primitives) and their materials (PART),
 * on the input's connectivity at the finest level, known once the first GOP is
 * decoded: their numbers (0: none). mw_decoder_part fills part i (its triangles
 * are triangle_count consecutive ones from first_triangle; material -1: none)
 * and returns its name, mw_decoder_material material i and its name (valid
 * until the decoder is destroyed; NULL when out of range). alpha_mode: 0
 * opaque, 1 mask, 2 blend; base_color_texture: the carried texture is its base color. */
typedef struct mw_part {
  uint32_t first_vertex, vertex_count, first_triangle, triangle_count;
  int32_t material;
} mw_part;
typedef struct mw_material {
  float base_color[4];
  float metallic, roughness;
  float emissive[3];
  uint32_t alpha_mode;
  float alpha_cutoff;
  uint32_t double_sided, base_color_texture;
} mw_material;
uint32_t mw_decoder_part_count(const mw_decoder* decoder);
const char* mw_decoder_part(const mw_decoder* decoder, uint32_t index, mw_part* out);
uint32_t mw_decoder_material_count(const mw_decoder* decoder);
const char* mw_decoder_material(const mw_decoder* decoder, uint32_t index, mw_material* out);
/* Spatial levels of the stream (lod 0 .. levels), known once the first GOP is decoded (0 before). */
uint32_t mw_decoder_level_count(const mw_decoder* decoder);

#ifdef __cplusplus
}
#endif

#endif /* MESHWAVE_C_H_ */
