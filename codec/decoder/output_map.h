// The decoder's last stage: a synthesized row (hierarchy order, centred)
// becomes an output frame. Semiregular output at the level of detail; on the
// input's connectivity, through the vertex index (modes 1, 4) or the map onto
// the remeshed surface with its corrections (modes 2, 3), then the unweld table.
#pragma once

#include <cstdint>
#include <vector>

#include "../common/format.h"
#include "../common/hierarchy.h"
#include "orig_chunk_parse.h"

namespace meshwave {

class OutputMap {
 public:
  // out_index: modes 1 and 4 on the input's connectivity, hierarchy vertex ->
  // output vertex (empty otherwise). prepared_count: vertices before unwelding.
  OutputMap(const SequenceHeader& head, const Hierarchy& h, uint32_t lod, bool original, const OrigData& orig,
            std::vector<uint32_t> out_index, bool unweld, uint32_t prepared_count);
  // Thread-safe (per-thread scratch). frame_in_stream: for ORIG's raw trajectories.
  void Write(const float* src, uint32_t frame_in_stream, float* frame_out) const;

 private:
  struct Placed {
    uint32_t face;
    float b[3];
  };
  const SequenceHeader& head_;
  const Hierarchy& h_;
  const OrigData& orig_;
  uint32_t lod_;
  bool original_, unweld_;
  uint32_t prepared_count_;
  std::vector<uint32_t> out_index_;
  std::vector<Placed> placed_;  // where each input vertex lies on the decoded level (once, not per frame)
};

}  // namespace meshwave
