// The semiregular hierarchy over a MAPS base domain: 1-to-4 subdivision, the
// location of every semiregular vertex on the input mesh, and the inverse map.
#pragma once

#include "maps.h"
#include "meshwave/remesh.h"

namespace meshwave::semiregular {

// Builds the hierarchy with `levels` subdivisions. `located_outside` counts
// semiregular vertices that fell outside every candidate triangle.
// `positions` (xyz per input vertex, the average frame) place vertices that the
// parameterization cannot: they go to the surface point nearest their parents' midpoint.
// `smoothing_iterations` rounds of tangential relaxation move each non-base,
// interior vertex halfway to its neighbours' centroid, back onto the input surface.
// `snap_input_vertices` moves finest-level vertices onto the input vertices next
// to them, so that resampling back onto the input is exact at those vertices.
SemiregularMesh Build(const maps::BaseDomain& domain, uint32_t levels, const Animation& input,
                      const std::vector<float>& positions, uint32_t smoothing_iterations, bool snap_input_vertices,
                      uint32_t* located_outside);

}  // namespace meshwave::semiregular
