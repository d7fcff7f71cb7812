// A minimal parallel loop over [0, n) on `threads` workers (0 = all cores).
// Each index runs exactly once; fn must be safe to call concurrently.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <thread>
#include <vector>

namespace meshwave {

template <typename Fn>
void ParallelFor(size_t n, int threads, Fn fn) {
  unsigned count = threads > 0 ? unsigned(threads) : std::max(1u, std::thread::hardware_concurrency());
  count = unsigned(std::min<size_t>(count, std::max<size_t>(n, 1)));
  std::atomic<size_t> next{0};
  auto worker = [&]() {
    for (size_t i; (i = next++) < n;) fn(i);
  };
  std::vector<std::thread> pool;
  for (unsigned i = 1; i < count; ++i) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
}

}  // namespace meshwave
