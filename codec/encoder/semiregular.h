// The semiregular hierarchy over a MAPS base domain: 1-to-4 subdivision, the
// location of every semiregular vertex on the input mesh, and the inverse map.
#pragma once

#include "maps.h"
#include "meshwave/remesh.h"

namespace meshwave::semiregular {

// Builds the hierarchy with `levels` subdivisions. `positions` (xyz per input
// vertex) lays out the base triangles for point location; `located_outside`
// counts semiregular vertices that fell outside every candidate triangle and
// were clamped to the nearest.
SemiregularMesh Build(const maps::BaseDomain& domain, uint32_t levels, uint32_t input_vertex_count,
                      const std::vector<Triangle>& input_triangles, uint32_t* located_outside);

}  // namespace meshwave::semiregular
