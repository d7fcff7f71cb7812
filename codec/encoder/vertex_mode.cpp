#include "vertex_mode.h"

#include <algorithm>

namespace meshwave {

Status BuildVertexMode(const EncodedConnectivity& base, uint32_t max_base, uint32_t finest_blocks, VertexModeSetup* out) {
  const uint32_t n = uint32_t(base.input_vertex.size());
  MESHWAVE_RETURN_IF_ERROR(BuildVertexHierarchy(n, base.decoded.triangles, kChooseVertexLevels, max_base, &out->vh));
  Hierarchy& h = out->vh.h;
  out->old_of_new.resize(n);
  for (uint32_t k = 0; k < n; ++k) out->old_of_new[k] = base.input_vertex[out->vh.vertex_of[k]];
  out->level_split = h.levels > finest_blocks ? h.levels - finest_blocks : 0;
  return Status::Ok();
}

}  // namespace meshwave
