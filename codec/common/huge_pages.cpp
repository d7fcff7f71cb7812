#include "huge_pages.h"

#include <cstdint>
#include <cstdlib>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace meshwave {

namespace {
constexpr size_t kHugePage = size_t(2) << 20;
}  // namespace

void AdviseHugePages(void* p, size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  const uintptr_t begin = (reinterpret_cast<uintptr_t>(p) + kHugePage - 1) & ~(kHugePage - 1);
  const uintptr_t end = (reinterpret_cast<uintptr_t>(p) + bytes) & ~(kHugePage - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);  // a hint: errors ignored
#else
  (void)p;
  (void)bytes;
#endif
}

void PrefaultPages(void* p, size_t bytes) {
#if defined(__linux__) && defined(MADV_POPULATE_WRITE)
  const uintptr_t begin = (reinterpret_cast<uintptr_t>(p) + 4095) & ~uintptr_t(4095);
  const uintptr_t end = (reinterpret_cast<uintptr_t>(p) + bytes) & ~uintptr_t(4095);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_POPULATE_WRITE);
#else
  (void)p;
  (void)bytes;
#endif
}

void HugeBufferFree::operator()(float* p) const {
#if defined(__linux__)
  if (mapped) {
    munmap(p, mapped);
    return;
  }
#endif
  std::free(p);
}

HugeFloatBuffer AllocateHugeFloats(size_t count, bool huge) {
  if (count > (SIZE_MAX - 2 * kHugePage) / sizeof(float)) throw std::bad_alloc();
  const size_t bytes = count * sizeof(float);
#if defined(__linux__)
  if (huge && bytes >= kHugePage) {
    // Map a huge page more than needed, then unmap the ends around the aligned part.
    const size_t size = (bytes + kHugePage - 1) & ~(kHugePage - 1);
    void* m = mmap(nullptr, size + kHugePage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (m == MAP_FAILED) throw std::bad_alloc();
    const uintptr_t start = reinterpret_cast<uintptr_t>(m);
    const uintptr_t aligned = (start + kHugePage - 1) & ~(kHugePage - 1);
    if (aligned > start) munmap(m, aligned - start);
    if (const size_t tail = start + size + kHugePage - (aligned + size)) munmap(reinterpret_cast<void*>(aligned + size), tail);
    AdviseHugePages(reinterpret_cast<void*>(aligned), size);
    return HugeFloatBuffer(reinterpret_cast<float*>(aligned), HugeBufferFree{size});
  }
#endif
  (void)huge;
  void* p = std::malloc(bytes ? bytes : 1);
  if (!p) throw std::bad_alloc();
  return HugeFloatBuffer(static_cast<float*>(p));
}

}  // namespace meshwave
