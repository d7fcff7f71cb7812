// Mode 4's spatial synthesis (InverseSpatial over a vertex hierarchy, with fan
// frames and an update step) of several rows of a GOP at once. The rows are
// SIMD lanes: kSynthesisLanes rows are copied side by side per vertex, and
// every step (fan frame, turn of the detail, update, prediction) runs over the
// lanes with the operations of the one-row code in the same order, so each
// row gets bit for bit what InverseSpatial gives it. A lane whose frame takes
// a special case (a degenerate fan) gets that frame from the one-row code.
#pragma once

#include <cstddef>
#include <cstdint>

#include "wavelet.h"

namespace meshwave {

constexpr uint32_t kSynthesisLanes = 8;

// Synthesizes rows[row_ids[0 .. count)] in place (`width` floats per row,
// hierarchy order), levels 1 .. max_level as InverseSpatial(t, row, max_level).
// Transforms without an update step go through InverseSpatial row by row.
// threads: workers over batches of rows (the same values on any number).
void InverseSpatialRows(const SpatialTransform& t, float* rows, size_t width, const uint32_t* row_ids, size_t count,
                        uint32_t max_level, int threads = 1);

}  // namespace meshwave
