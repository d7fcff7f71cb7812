#include "polygon_chunk.h"

#include <algorithm>
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "../common/format.h"
#include "../common/polygons.h"

namespace meshwave {
namespace {

// An oriented triangle with its least corner first (the same triangle under rotation).
std::array<uint32_t, 3> Rotated(const Triangle& t) {
  const int m = t[0] <= t[1] && t[0] <= t[2] ? 0 : t[1] <= t[2] ? 1 : 2;
  return {t[size_t(m)], t[size_t(m + 1) % 3], t[size_t(m + 2) % 3]};
}

Status WritePolygonChunk(const Animation& input, const std::vector<Triangle>& out, ByteWriter* prefix, uint64_t* bytes,
                         uint32_t* not_kept) {
  *bytes = 0;
  *not_kept = 0;
  if (input.polygon_corners.empty()) return Status::Ok();
  std::vector<uint32_t> flat;
  if (!FacesFromFans(input.triangles, input.polygon_corners, &flat))
    return Status(StatusCode::kInvalidData, "encode: the input's polygons do not match its triangles");
  std::vector<std::pair<std::array<uint32_t, 3>, uint32_t>> index(out.size());
  for (uint32_t t = 0; t < out.size(); ++t) index[t] = {Rotated(out[t]), t};
  std::sort(index.begin(), index.end());
  std::vector<uint8_t> used(out.size(), 0);
  std::vector<PolygonFan> fans;
  std::vector<std::vector<uint32_t>> input_faces;  // the polygons' corners
  size_t at = 0;
  for (const uint32_t count : input.polygon_corners) {
    const std::vector<uint32_t> corners(flat.begin() + ptrdiff_t(at), flat.begin() + ptrdiff_t(at + count));
    at += count;
    if (count == 3) continue;
    input_faces.push_back(corners);
    // Its fan triangles among the output's, each once.
    PolygonFan f;
    f.apex = corners[0];
    for (uint32_t j = 1; j + 1 < count; ++j) {
      const std::array<uint32_t, 3> key = Rotated({corners[0], corners[j], corners[j + 1]});
      auto it = std::lower_bound(index.begin(), index.end(), std::make_pair(key, uint32_t(0)));
      while (it != index.end() && it->first == key && (used[it->second] || std::count(f.triangles.begin(), f.triangles.end(), it->second)))
        ++it;
      if (it == index.end() || it->first != key) break;
      f.triangles.push_back(it->second);
    }
    if (f.triangles.size() + 2 != count) {
      ++*not_kept;
      continue;
    }
    for (uint32_t t : f.triangles) used[t] = 1;
    fans.push_back(std::move(f));
  }
  if (fans.empty()) return Status::Ok();
  uint32_t kept = 0, left_out = 0;
  const std::vector<uint8_t> payload = EncodePolygons(out, fans, &kept, &left_out);
  *not_kept += left_out;
  if (kept == 0) return Status::Ok();
  // What a decoder reads back: every coded polygon, with its own first corner.
  std::sort(input_faces.begin(), input_faces.end());
  std::vector<Triangle> decoded = out;
  std::vector<uint32_t> decoded_corners, decoded_flat;
  const Status read = DecodePolygons(payload.data(), payload.size(), 0, &decoded, &decoded_corners);
  if (!read.ok() || decoded.size() != out.size() || !FacesFromFans(decoded, decoded_corners, &decoded_flat))
    return Status(StatusCode::kInvalidData, "encode: the POLY chunk does not decode to its polygons");
  uint32_t polygons = 0;
  for (size_t i = 0, k = 0; i < decoded_corners.size(); k += decoded_corners[i++]) {
    if (decoded_corners[i] == 3) continue;
    ++polygons;
    const std::vector<uint32_t> face(decoded_flat.begin() + ptrdiff_t(k), decoded_flat.begin() + ptrdiff_t(k + decoded_corners[i]));
    if (!std::binary_search(input_faces.begin(), input_faces.end(), face))
      return Status(StatusCode::kInvalidData, "encode: the POLY chunk decodes to a polygon the input does not have");
  }
  if (polygons != kept) return Status(StatusCode::kInvalidData, "encode: the POLY chunk does not decode to its polygons");
  const size_t before = prefix->size();
  WriteChunk(kChunkPoly, payload, prefix);
  *bytes = prefix->size() - before;
  return Status::Ok();
}

}  // namespace

Status AppendPolygonChunk(const Animation& input, const std::vector<Triangle>& out, ByteWriter* prefix, uint64_t* bytes,
                          std::vector<std::string>* warnings) {
  uint32_t not_kept = 0;
  MESHWAVE_RETURN_IF_ERROR(WritePolygonChunk(input, out, prefix, bytes, &not_kept));
  if (not_kept)
    warnings->push_back(std::to_string(not_kept) + " of " + std::to_string(input.polygon_count()) +
                        " polygon(s) come back as triangles (the output does not hold their triangles once each, or "
                        "another triangle holds the edge they would be found by)");
  return Status::Ok();
}

}  // namespace meshwave
