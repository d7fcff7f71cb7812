#include "stream_info.h"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <vector>

#include "../common/format.h"
#include "../decoder/stages.h"
#include "commands.h"
#include "file_output.h"
#include "meshwave/decoder.h"

namespace meshwave::cli {

bool IsStreamFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[8] = {};
  if (!in.read(magic, sizeof(magic))) return false;
  return std::memcmp(magic, kMagic.data(), kMagic.size()) == 0;
}

int RunStreamInfo(const std::string& path, bool json) {
  Result<std::vector<uint8_t>> read = ReadStream(path);  // "-": a stream from stdin
  if (!read.ok()) return ReportError(read.status());
  const std::vector<uint8_t> bytes = std::move(*read);
  auto named = [&](const Status& st) { return ReportError(Status(st.code(), path + ": " + st.message())); };
  std::vector<ChunkRef> chunks;
  bool ended = false;
  Status st = ReadContainer(bytes.data(), bytes.size(), &chunks, &ended);
  if (!st.ok()) return named(st);
  DecodeInfo info;
  st = Decoder().Inspect(bytes.data(), bytes.size(), &info);
  if (!st.ok()) return named(st);

  static const char* const kModeWhat[] = {"?", "temporal wavelet on the input mesh", "temporal wavelet on the remesh",
                                          "spatio-temporal wavelets on the remesh",
                                          "spatio-temporal wavelets on the input mesh (vertex hierarchy)"};
  const int mode = info.mode >= 1 && info.mode <= 4 ? info.mode : 0;
  // Chunks by type, in the order they first appear.
  nlohmann::ordered_json chunk_list = nlohmann::ordered_json::array();
  std::map<uint32_t, size_t> slot;
  size_t cut = 0;
  for (const ChunkRef& c : chunks) {
    if (!c.complete) ++cut;
    auto [it, fresh] = slot.emplace(c.type, chunk_list.size());
    if (fresh) chunk_list.push_back({{"type", FourCCName(c.type)}, {"count", 0}, {"bytes", 0}});
    nlohmann::ordered_json& e = chunk_list[it->second];
    e["count"] = e["count"].get<size_t>() + 1;
    e["bytes"] = e["bytes"].get<size_t>() + c.size + 12;  // with the chunk's framing
  }
  const double vertex_frames = double(info.input_vertex_count) * double(info.frames_in_stream);
  nlohmann::ordered_json j;
  j["input"] = path;
  j["bytes"] = bytes.size();
  j["complete"] = ended;
  j["mode"] = ModeName(mode);
  j["frames"] = info.frames_in_stream;
  j["frame_rate"] = info.frame_rate;
  j["input_vertices"] = info.input_vertex_count;
  j["base_vertices"] = info.base_vertices;
  j["levels"] = info.levels;
  j["level_vertices"] = info.level_vertices;
  j["original_connectivity"] = info.has_original_connectivity;
  j["bpvf"] = vertex_frames > 0 ? double(bytes.size()) * 8.0 / vertex_frames : 0.0;
  j["chunks"] = chunk_list;
  if (json) {
    std::printf("%s\n", j.dump(2).c_str());
    return kExitOk;
  }
  std::printf("stream       %s, %zu bytes, %s\n", path.c_str(), bytes.size(),
              ended ? "complete (ends with END_)"
                    : (cut ? "a prefix (its last chunk is cut; decode reads what it holds)" : "a prefix (no END_ yet)"));
  std::printf("mode         %s: %s\n", ModeName(mode), kModeWhat[mode]);
  std::printf("frames       %u at %.6g fps, %.6g s\n", info.frames_in_stream, info.frame_rate,
              info.frames_in_stream > 1 && info.frame_rate > 0 ? double(info.frames_in_stream - 1) / info.frame_rate : 0.0);
  const uint32_t finest = info.level_vertices.empty() ? 0 : info.level_vertices.back();
  std::printf("vertices     %u of the input", info.input_vertex_count);
  if (mode == 4 && finest != info.input_vertex_count) std::printf(" (%u once its seams are welded)", finest);
  std::printf("; %s %u base vertices, %u levels (", mode == 4 ? "hierarchy over them:" : "remesh:", info.base_vertices, info.levels);
  for (size_t l = 0; l < info.level_vertices.size(); ++l) std::printf("%s%u", l ? " " : "", info.level_vertices[l]);
  std::printf(" vertices per level)\n");
  std::printf("connectivity %s\n", info.has_original_connectivity
                                       ? "the input's (decode --original-connectivity gives its vertices and triangles)"
                                       : "the remesh's only (encoded without the input's connectivity)");
  std::printf("rate         %.4g bits per input vertex per frame\n", j["bpvf"].get<double>());
  for (const auto& c : chunk_list)
    std::printf("chunk        %s: %zu, %zu bytes\n", c["type"].get<std::string>().c_str(), c["count"].get<size_t>(),
                c["bytes"].get<size_t>());
  return kExitOk;
}

}  // namespace meshwave::cli
