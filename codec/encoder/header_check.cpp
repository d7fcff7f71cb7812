#include "header_check.h"

#include <string>

#include "../common/format.h"
#include "../decoder/prepared_stream.h"
#include "meshwave/topology.h"

namespace meshwave {

Status CheckHeaderChunks(const std::vector<uint8_t>& prefix, const Animation& input, bool original_connectivity,
                         uint32_t coded_vertices, std::vector<Triangle>* output_triangles) {
  auto failed = [](const std::string& what) {
    return Status(StatusCode::kInvalidData, "encode: internal error, the stream's header chunks " + what);
  };
  std::vector<ChunkRef> chunks;
  bool ended = false;
  Status st = ReadContainer(prefix.data(), prefix.size(), &chunks, &ended);
  if (!st.ok()) return failed("do not parse: " + st.message());
  DecodeOptions o;
  o.original_connectivity = original_connectivity;
  o.huge_pages = false;  // the encoder's memory, reused (DecodeOptions::huge_pages)
  PreparedStream prep;
  std::vector<const ChunkRef*> gops;
  st = PrepareStream(prefix.data(), chunks, o, &prep, &gops);
  if (!st.ok()) return failed("do not decode: " + st.message());
  const uint32_t want = original_connectivity ? input.vertex_count : coded_vertices;
  if (prep.out_vertices != want)
    return failed("decode to " + std::to_string(prep.out_vertices) + " vertices, not " + std::to_string(want));
  if (original_connectivity && !SameTriangleSet(prep.triangles, input.triangles))
    return failed("decode to other triangles than the input's");
  *output_triangles = std::move(prep.triangles);
  return Status::Ok();
}

}  // namespace meshwave
