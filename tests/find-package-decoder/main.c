/* Decodes a .mwv file through the C API, pushing it in 1000-byte pieces. */
#include <stdio.h>
#include <stdlib.h>

#include "meshwave/meshwave_c.h"

static int count_frame(void* user, uint32_t frame, const float* positions, uint32_t vertex_count) {
  (void)positions;
  uint32_t* frames = (uint32_t*)user;
  if (frame != *frames || vertex_count == 0) return 0;
  ++*frames;
  return 1;
}

int main(int argc, char** argv) {
  if (argc != 3) return 2;
  FILE* f = fopen(argv[1], "rb");
  if (!f) return 2;
  static uint8_t bytes[1 << 24];
  const size_t size = fread(bytes, 1, sizeof(bytes), f);
  fclose(f);
  mw_decoder_options options;
  mw_decoder_options_init(&options);
  options.original_connectivity = 1;
  mw_decoder* d = mw_decoder_create(&options);
  if (mw_decoder_set_threads(d, 2) != MW_OK) return 1;
  uint32_t frames = 0;
  for (size_t pos = 0; pos < size; pos += 1000) {
    const size_t n = size - pos < 1000 ? size - pos : 1000;
    const int rc = mw_decoder_push(d, bytes + pos, n, count_frame, &frames);
    if (rc != MW_OK) {
      fprintf(stderr, "error %d: %s\n", rc, mw_decoder_error_message(d));
      return 1;
    }
  }
  const int done = mw_decoder_finish(d);
  printf("frames %u, vertices %u, triangles %u\n", frames, mw_decoder_vertex_count(d), mw_decoder_triangle_count(d));
  const int ok = done == MW_OK && frames == (uint32_t)atoi(argv[2]);
  /* A truncated stream says it needs more data, not an error. */
  mw_decoder* t = mw_decoder_create(NULL);
  uint32_t some = 0;
  const int rc = mw_decoder_push(t, bytes, size / 2, count_frame, &some);
  /* Threads are set before the first push only. */
  const int truncated_ok = rc == MW_OK && mw_decoder_finish(t) == MW_NEEDS_MORE_DATA &&
                           mw_decoder_set_threads(t, 2) == MW_ERROR_INVALID_ARGUMENT;
  mw_decoder_destroy(t);
  mw_decoder_destroy(d);
  return ok && truncated_ok ? 0 : 1;
}
