// What a first touch of fresh memory costs on this machine: the time of one
// write per 4 KiB page of an 8 MiB anonymous mapping with huge pages off, per
// page, best of 5 mappings. A process's first decode pays it for every page
// its buffers touch below the huge-page ones (bench/RESULTS.md), and virtual
// machines differ by ten times in it, so bench/decode_threads.sh prints it
// beside its first-decode column. Prints one JSON object.
// Usage: meshwave_page_fault_cost
#include <sys/mman.h>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdio>

int main() {
  constexpr size_t kBytes = size_t(8) << 20, kPage = 4096;
  double best = 1e30;
  for (int r = 0; r < 5; ++r) {
    void* m = mmap(nullptr, kBytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (m == MAP_FAILED) {
      std::perror("mmap");
      return 1;
    }
    volatile char* p = static_cast<char*>(m);
    madvise(m, kBytes, MADV_NOHUGEPAGE);
    const auto t = std::chrono::steady_clock::now();
    for (size_t i = 0; i < kBytes; i += kPage) p[i] = 1;
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t).count();
    best = std::min(best, us / double(kBytes / kPage));
    munmap(m, kBytes);
  }
  std::printf("{\"microseconds_per_page_fault\": %.2f}\n", best);
  return 0;
}
