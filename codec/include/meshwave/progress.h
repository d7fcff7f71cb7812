// Progress reporting for long operations. The library prints nothing; it calls
// the callback with the fraction done in [0, 1]. Returning false cancels the
// operation, which then returns StatusCode::kCancelled.
#pragma once

#include <functional>

namespace meshwave {

using ProgressCallback = std::function<bool(double fraction_done)>;

}  // namespace meshwave
