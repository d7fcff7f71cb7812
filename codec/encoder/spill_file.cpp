// SpillFile (spill_file.h).
#include "spill_file.h"

namespace meshwave {

SpillFile::SpillFile(bool enabled) : f_(enabled ? std::tmpfile() : nullptr) {}

SpillFile::~SpillFile() {
  if (f_) std::fclose(f_);
}

bool SpillFile::Spill(GopCode* g) {
  if (!f_ || !g->has_bytes) return false;
  std::vector<uint8_t> bytes;
  g->spilled_passes.clear();
  for (const CodedBlock& b : g->blocks) {
    g->spilled_passes.push_back(uint32_t(b.passes.size()));
    for (const auto& p : b.passes) bytes.insert(bytes.end(), p.begin(), p.end());
  }
  std::lock_guard<std::mutex> guard(lock_);
  if (std::fseek(f_, long(end_), SEEK_SET) != 0 || std::fwrite(bytes.data(), 1, bytes.size(), f_) != bytes.size()) return false;
  g->spill_offset = end_;
  g->spill_size = bytes.size();
  end_ += bytes.size();
  for (CodedBlock& b : g->blocks) std::vector<std::vector<uint8_t>>().swap(b.passes);
  g->has_bytes = false;
  g->spilled = true;
  return true;
}

bool SpillFile::Load(const GopCode& g, GopCode* out) {
  if (!f_ || !g.spilled) return false;
  std::vector<uint8_t> bytes(g.spill_size);
  {
    std::lock_guard<std::mutex> guard(lock_);
    if (std::fflush(f_) != 0 || std::fseek(f_, long(g.spill_offset), SEEK_SET) != 0 ||
        std::fread(bytes.data(), 1, bytes.size(), f_) != bytes.size())
      return false;
  }
  *out = g;
  size_t at = 0;
  for (size_t b = 0; b < out->blocks.size(); ++b) {
    out->blocks[b].passes.resize(g.spilled_passes[b]);
    for (uint32_t p = 0; p < g.spilled_passes[b]; ++p) {
      const uint32_t n = g.sizes[b][p];
      if (at + n > bytes.size()) return false;
      out->blocks[b].passes[p].assign(bytes.begin() + ptrdiff_t(at), bytes.begin() + ptrdiff_t(at + n));
      at += n;
    }
  }
  out->has_bytes = true;
  out->spilled = false;
  return at == bytes.size();
}

}  // namespace meshwave
