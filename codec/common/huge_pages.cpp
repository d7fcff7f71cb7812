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

void HugeBufferFree::operator()(float* p) const { std::free(p); }

HugeFloatBuffer AllocateHugeFloats(size_t count) {
  if (count > SIZE_MAX / sizeof(float) - kHugePage) throw std::bad_alloc();
  const size_t bytes = count * sizeof(float);
  void* p = nullptr;
  if (bytes >= kHugePage) {
    p = std::aligned_alloc(kHugePage, (bytes + kHugePage - 1) & ~(kHugePage - 1));
    if (p) AdviseHugePages(p, bytes);
  } else {
    p = std::malloc(bytes ? bytes : 1);
  }
  if (!p) throw std::bad_alloc();
  return HugeFloatBuffer(static_cast<float*>(p));
}

}  // namespace meshwave
