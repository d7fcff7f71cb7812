#include "orig_chunk.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "../common/location_model.h"
#include "../common/range_coder.h"
#include "draco_connectivity_encoder.h"
#include "location_coder.h"

namespace meshwave {
namespace {

// Base face and barycentric coordinates (of corners 1, 2) of a point of finest
// face `face` at barycentric `bary`, through the hierarchical face numbering.
void ToBaseBary(uint32_t levels, uint32_t face, const std::array<float, 3>& bary, uint32_t* base_face, double out[3]) {
  using B = std::array<double, 3>;
  std::array<B, 3> c = {B{1, 0, 0}, B{0, 1, 0}, B{0, 0, 1}};
  auto mid = [](const B& a, const B& b) { return B{(a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2}; };
  for (uint32_t j = levels; j >= 1; --j) {
    const uint32_t child = (face >> (2 * (j - 1))) & 3;
    const B ab = mid(c[0], c[1]), bc = mid(c[1], c[2]), ca = mid(c[2], c[0]);
    if (child == 0) c = {c[0], ab, ca};
    else if (child == 1) c = {ab, c[1], bc};
    else if (child == 2) c = {ca, bc, c[2]};
    else c = {ab, bc, ca};
  }
  *base_face = face >> (2 * levels);
  for (int d = 0; d < 3; ++d) out[d] = bary[0] * c[0][d] + bary[1] * c[1][d] + bary[2] * c[2][d];
}

}  // namespace

Status BuildOrigChunk(const Animation& prepared, const EncodedConnectivity& map_mesh, const SemiregularMesh& old_mesh, const Hierarchy& old_h,
                      const std::vector<uint32_t>& new_of_old, const Hierarchy& new_h, uint32_t location_bits,
                      const std::vector<float>& centred_input, const std::vector<float>& positions, float correction_step,
                      FrameSource* all_frames, const std::array<float, 3>& center, ByteWriter* out) {
  const uint32_t levels = new_h.levels;
  const uint32_t bits = levels + location_bits;
  const double scale = double(1u << bits);
  // New base faces by corner set.
  std::map<std::array<uint32_t, 3>, uint32_t> face_of;
  for (uint32_t f = 0; f < new_h.level_triangles[0].size(); ++f) {
    std::array<uint32_t, 3> k = new_h.level_triangles[0][f];
    std::sort(k.begin(), k.end());
    face_of[k] = f;
  }
  std::vector<SurfaceLocation> locations(prepared.vertex_count);
  std::vector<uint32_t> unlocated;
  for (uint32_t k = 0; k < prepared.vertex_count; ++k) {
    const uint32_t i = map_mesh.input_vertex[k];
    const uint32_t face = old_mesh.original_face[i];
    if (face == UINT32_MAX) {
      unlocated.push_back(i);
      continue;
    }
    uint32_t old_base;
    double b[3];
    ToBaseBary(old_h.levels, face, old_mesh.original_bary[i], &old_base, b);
    const Triangle& ot = old_h.level_triangles[0][old_base];
    std::array<uint32_t, 3> nt = {new_of_old[ot[0]], new_of_old[ot[1]], new_of_old[ot[2]]};
    std::array<uint32_t, 3> key = nt;
    std::sort(key.begin(), key.end());
    auto it = face_of.find(key);
    if (it == face_of.end()) return Status(StatusCode::kInvalidData, "ORIG: base face lost in reordering");
    const Triangle& t = new_h.level_triangles[0][it->second];
    double nb[3] = {0, 0, 0};
    for (int c = 0; c < 3; ++c)
      for (int d = 0; d < 3; ++d)
        if (t[size_t(d)] == nt[size_t(c)]) nb[d] = b[c];
    SurfaceLocation& l = locations[k];
    l.located = true;
    l.base_face = it->second;
    const double u = std::clamp(nb[1], 0.0, 1.0), v = std::clamp(nb[2], 0.0, 1.0);
    l.u = uint32_t(std::lround(u * scale));
    l.v = uint32_t(std::lround(v * scale));
    if (l.u + l.v > (1u << bits)) l.v = (1u << bits) - l.u;
  }
  ByteWriter& w = *out;
  w.U32(prepared.vertex_count);
  w.U32(uint32_t(prepared.triangles.size()));
  w.U32(uint32_t(map_mesh.bytes.size()));
  w.Bytes(map_mesh.bytes);
  w.U8(uint8_t(location_bits));
  const std::vector<uint8_t> loc = EncodeLocations(map_mesh.input_vertex, locations,
                                                   LocationReferences(prepared.vertex_count, map_mesh.decoded.triangles));
  w.U32(uint32_t(loc.size()));
  w.Bytes(loc);
  // Vertices the map does not reach: their trajectories, raw (as centred float32).
  if (!unlocated.empty()) {
    const size_t all = all_frames->frame_count();
    std::vector<float> traj(unlocated.size() * all * 3), frame(size_t(prepared.vertex_count) * 3);
    for (size_t f = 0; f < all; ++f) {
      MESHWAVE_RETURN_IF_ERROR(all_frames->Read(f, 1, frame.data()));
      for (size_t u = 0; u < unlocated.size(); ++u)
        for (int c = 0; c < 3; ++c) traj[(u * all + f) * 3 + size_t(c)] = frame[size_t(unlocated[u]) * 3 + size_t(c)] - center[size_t(c)];
    }
    for (float x : traj) w.F32(x);
  }
  const size_t frames = prepared.frame_count();
  // Static corrections: the mean offset of every input vertex from the
  // resampled surface, in the frame the decoder computes from its own output
  // (here from the unquantized resampling), quantized to correction_step.
  w.F32(correction_step);
  if (correction_step > 0) {
    const uint32_t n = prepared.vertex_count;
    std::vector<Triangle> tris = map_mesh.decoded.triangles;  // the decoder's list, in prepared numbering
    for (Triangle& t : tris)
      for (uint32_t& x : t) x = map_mesh.input_vertex[x];
    const std::vector<uint32_t> nb = CorrectionNeighbors(n, tris);
    const uint32_t nsr = old_mesh.vertex_count();
    const std::vector<Triangle>& finest = old_mesh.finest();
    std::vector<double> sum(size_t(n) * 3, 0.0);
    std::vector<float> res(size_t(n) * 3), fr;
    for (size_t f = 0; f < frames; ++f) {
      for (uint32_t i = 0; i < n; ++i) {
        const uint32_t face = old_mesh.original_face[i];
        for (int d = 0; d < 3; ++d) {
          double x = centred_input[(f * n + i) * 3 + size_t(d)];
          if (face != UINT32_MAX) {
            x = 0;
            for (int c = 0; c < 3; ++c)
              x += double(old_mesh.original_bary[i][size_t(c)]) *
                   positions[(f * nsr + new_of_old[finest[face][size_t(c)]]) * 3 + size_t(d)];
          }
          res[size_t(i) * 3 + size_t(d)] = float(x);
        }
      }
      CorrectionFrames(n, tris, nb, res.data(), &fr);
      for (uint32_t i = 0; i < n; ++i) {
        if (old_mesh.original_face[i] == UINT32_MAX) continue;
        float e[3];
        for (int d = 0; d < 3; ++d) e[d] = centred_input[(f * n + i) * 3 + size_t(d)] - res[size_t(i) * 3 + size_t(d)];
        for (int j = 0; j < 3; ++j)
          sum[size_t(i) * 3 + size_t(j)] += e[0] * fr[size_t(i) * 9 + size_t(j) * 3] + e[1] * fr[size_t(i) * 9 + size_t(j) * 3 + 1] +
                                            e[2] * fr[size_t(i) * 9 + size_t(j) * 3 + 2];
      }
    }
    CorrectionModels m;
    RangeEncoder rc;
    for (uint32_t k = 0; k < n; ++k) {  // in Draco order, like the locations
      const uint32_t i = map_mesh.input_vertex[k];
      for (int j = 0; j < 3; ++j) {
        const double c = sum[size_t(i) * 3 + size_t(j)] / double(frames) / correction_step;
        const int64_t q = std::isfinite(c) ? std::llround(std::clamp(c, -1e9, 1e9)) : 0;
        EncodeExpGolomb(rc, m.unary[j], ZigZag(q));
      }
    }
    const std::vector<uint8_t> bytes = rc.Finish();
    w.U32(uint32_t(bytes.size()));
    w.Bytes(bytes);
  }
  return Status::Ok();
}

}  // namespace meshwave
