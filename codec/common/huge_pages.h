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

// Faults in the whole 4 KiB pages inside [p, p + bytes) writable, in one call
// (Linux's MADV_POPULATE_WRITE, 5.14 on; contents unchanged), for a range that
// is about to be written (pages left unwritten still count in the resident
// size): on this VM a fault taken one page at a time costs 8 us. A hint like
// the above: errors are ignored.
void PrefaultPages(void* p, size_t bytes);

struct HugeBufferFree {
  size_t mapped = 0;  // bytes of its own mapping; 0: from malloc
  void operator()(float* p) const;
};
using HugeFloatBuffer = std::unique_ptr<float[], HugeBufferFree>;

// An uninitialized buffer of `count` floats. From 2 MiB up (on Linux) it is a
// mapping of its own, 2 MiB-aligned, with huge pages advised, which goes back
// to the system when freed. Plain malloc starts such a block anywhere in a
// page, so whole huge pages cover only part of it (horse-gallop's first decode
// 0.044 s against 0.036 s this way); an aligned malloc block is as fast and
// costs what this costs: a process that holds free heap memory does not reuse
// it for the buffer (the encoder's decodes of its candidates took samba's
// auto-mode encode from 88 to 104 MB at peak, so they ask for huge = false:
// plain malloc memory, no advice). Throws std::bad_alloc like new[].
HugeFloatBuffer AllocateHugeFloats(size_t count, bool huge = true);

}  // namespace meshwave
