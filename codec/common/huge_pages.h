// Large decode buffers backed by transparent huge pages where the system
// offers them (Linux with THP in "madvise" or "always" mode).
//
// A fresh buffer costs one page fault per 4 KiB page on its first touch; on a
// virtual machine a fault can cost 10 us, so a player's first decode of samba
// (36 MB of rows and frames) spent a third of its time faulting. A 2 MiB page
// takes one fault for 512 small ones. Everything here is a hint: where huge
// pages are unavailable (other systems, WebAssembly, THP off) the buffers are
// ordinary memory and nothing else changes.
#pragma once

#include <cstddef>
#include <memory>

namespace meshwave {

// Asks for huge pages over the whole 2 MiB pages inside [p, p + bytes). Call it
// before the range is first written; later calls only help khugepaged.
void AdviseHugePages(void* p, size_t bytes);

struct HugeBufferFree {
  void operator()(float* p) const;
};
using HugeFloatBuffer = std::unique_ptr<float[], HugeBufferFree>;

// An uninitialized buffer of `count` floats, 2 MiB-aligned when it is at least
// that large, with huge pages advised. Throws std::bad_alloc like new[].
HugeFloatBuffer AllocateHugeFloats(size_t count);

}  // namespace meshwave
