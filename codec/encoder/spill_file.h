// An anonymous temporary file for pass bytes that do not fit the memory kept
// for them: written once when a GOP is coded, read once when it is written.
#pragma once

#include <cstdint>
#include <cstdio>
#include <mutex>
#include <vector>

#include "gop_coding.h"

namespace meshwave {

class SpillFile {
 public:
  explicit SpillFile(bool enabled);  // disabled: Spill() always fails
  ~SpillFile();
  SpillFile(const SpillFile&) = delete;
  SpillFile& operator=(const SpillFile&) = delete;
  // Moves g's pass bytes to the file (g.spilled); false if the file cannot be
  // written (then g is left as it was).
  bool Spill(GopCode* g);
  // The pass bytes of a spilled GOP, back into a copy of it.
  bool Load(const GopCode& g, GopCode* out);
  uint64_t bytes_written() const { return end_; }

 private:
  std::FILE* f_ = nullptr;
  uint64_t end_ = 0;
  std::mutex lock_;
};

}  // namespace meshwave
