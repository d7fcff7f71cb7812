// Parsing of the ORIG chunk (the map onto the remeshed surface, its
// corrections and the unweld table) and the level counts of BASE, for the
// decoder. Every count is checked against the chunk and the limits.
#pragma once

#include <cstdint>
#include <vector>

#include "../common/byte_io.h"
#include "meshwave/animation.h"
#include "meshwave/status.h"

namespace meshwave {

struct ChunkRef {
  uint32_t type;
  size_t offset;  // of the payload in the file
  size_t size;    // payload bytes present (less than declared when cut by a prefix)
  bool complete;
  uint32_t length = 0;  // payload bytes its header declares
};

struct OrigData {
  uint32_t vertex_count = 0;
  std::vector<Triangle> triangles;        // in the input's vertex numbering
  std::vector<uint32_t> input_index;      // Draco vertex k is input vertex input_index[k]
  uint32_t location_bits = 0;
  struct Loc {
    bool located;
    uint32_t face, u, v;
  };
  std::vector<Loc> locations;             // by Draco vertex
  std::vector<float> raw;                 // trajectories of unlocated vertices, in Draco order
  bool has_map = false;
  std::vector<float> corrections;             // per prepared vertex, (normal, tangent, bitangent) components
  std::vector<uint32_t> correction_neighbor;
  // Unweld table: the input's vertices (each a prepared vertex) and triangles.
  bool has_unweld = false;
  std::vector<uint32_t> input_to_vertex;
  std::vector<Triangle> input_triangles;
};

// Vertex counts of levels 0..levels of a subdivision of a base with v
// vertices, e edges and f faces; false when one passes `limit`.
bool LevelCounts(uint64_t v, uint64_t e, uint64_t f, uint32_t levels, uint64_t limit, std::vector<uint64_t>* out);

// input_mesh: in modes 1 and 4, the prepared mesh's triangles (BASE, in input
// numbering), which the unweld table is coded against (modes 2 and 3 use the map's).
Status ParseOrig(const ChunkRef& c, const uint8_t* file, uint32_t frames, uint32_t levels, uint32_t base_count,
                 uint32_t base_faces, bool mode_one, uint64_t max_vertices, const std::vector<Triangle>& input_mesh,
                 OrigData* o);

}  // namespace meshwave
