// Where the bits of a mode (iv) stream go: header chunks, the base (the input's
// connectivity), the GOP pass tables, and the kept segments by temporal band
// and component; with one block per level (--vertex-blocks = all levels), by
// level too. Writes a markdown table to stdout.
// Usage: meshwave_bits DATA_DIR RATE [SEQUENCE ...]
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "../codec/common/byte_io.h"
#include "../codec/common/format.h"
#include "../codec/common/gop_temporal.h"
#include "../codec/common/wavelet.h"
#include "meshwave/encoder.h"
#include "meshwave/io.h"

namespace mw = meshwave;

namespace {

struct Breakdown {
  uint64_t total = 0, head = 0, base = 0, table = 0, other = 0;
  std::map<std::string, uint64_t> by_band;
  std::map<uint32_t, std::pair<std::string, uint64_t>> by_level;  // by first level: name, bytes
  uint32_t levels = 0;
};

bool Analyze(const std::vector<uint8_t>& b, Breakdown* out) {
  out->total = b.size();
  out->other = 12;  // file header
  size_t pos = 12;
  mw::SequenceHeader head;
  while (pos + 12 <= b.size()) {
    uint32_t type, length;
    std::memcpy(&type, b.data() + pos, 4);
    std::memcpy(&length, b.data() + pos + 4, 4);
    const uint8_t* payload = b.data() + pos + 8;
    if (type == mw::kChunkHead) {
      out->head += length + 12;
      mw::ByteReader r(payload, length);
      if (!mw::ReadSequenceHeader(&r, &head).ok()) return false;
      out->levels = head.spatial_levels;
    } else if (type == mw::kChunkBase) {
      out->base += length + 12;
    } else if (type == mw::kChunkGop) {
      mw::ByteReader r(payload, length);
      mw::GopHeader g;
      if (!mw::ReadGopHeader(&r, head.gop_size, head.level_groups(), &g).ok()) return false;
      out->table += r.position() + 12;
      const mw::TemporalBands bands = mw::MakeGopBands(g.frame_count, head.temporal_levels, head.period);
      const uint32_t groups = head.level_groups();
      for (const mw::GopPass& p : g.passes) {
        const uint32_t row = p.block / (3 * groups), comp = (p.block / groups) % 3, group = p.block % groups;
        const uint32_t band = bands.band_of_row[row];
        const std::string name = band == 0                ? "L" + std::to_string(bands.depth[0])
                                 : bands.depth[band] == 0 ? std::string("R (repeats)")
                                                          : "H" + std::to_string(bands.depth[band]);
        static const char* const kComp[] = {"normal", "tangent", "bitangent"};
        out->by_band[name + " " + kComp[comp]] += p.size;
        const mw::LevelBand lb = head.GroupBand(group);
        auto& lv = out->by_level[lb.lo];
        lv.first = lb.lo == lb.hi ? "level " + std::to_string(lb.lo) : "levels " + std::to_string(lb.lo) + "-" + std::to_string(lb.hi);
        lv.second += p.size;
      }
    } else {
      out->other += length + 12;
    }
    pos += 12 + length;
  }
  return true;
}

std::string Pct(uint64_t x, uint64_t total) {
  char s[32];
  std::snprintf(s, sizeof(s), "%.1f %%", 100.0 * double(x) / double(total));
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: meshwave_bits DATA_DIR RATE [SEQUENCE ...]\n");
    return 2;
  }
  const std::string data = argv[1];
  const double rate = std::stod(argv[2]);
  std::vector<std::string> seqs;
  for (int i = 3; i < argc; ++i) seqs.push_back(argv[i]);
  if (seqs.empty()) seqs = {"horse-gallop", "samba", "pcow", "chickenCrossing"};
  for (const std::string& seq : seqs) {
    mw::Result<mw::Animation> a = mw::ReadAnimation(data + "/" + seq + ".pc2");
    if (!a.ok()) {
      std::fprintf(stderr, "%s\n", a.status().ToString().c_str());
      return 1;
    }
    for (bool per_level : {false, true}) {
      mw::EncoderSettings s;
      s.mode = mw::EncodeMode::kVertexHierarchy;
      s.auto_mode = false;
      s.rate_bpvf = rate;
      if (per_level) s.vertex_level_blocks = 32;  // every level its own block (a different stream)
      mw::Result<std::vector<uint8_t>> bytes = mw::Encoder(s).Encode(*a);
      Breakdown br;
      if (!bytes.ok() || !Analyze(*bytes, &br)) {
        std::fprintf(stderr, "%s: encode or parse failed\n", seq.c_str());
        return 1;
      }
      std::printf("\n### %s at %g bpvf, mode (iv)%s: %llu bytes, %u levels\n\n| part | bytes | share |\n|---|---|---|\n",
                  seq.c_str(), rate, per_level ? " with one block per level" : " (default stream)",
                  (unsigned long long)br.total, br.levels);
      auto row = [&](const std::string& n, uint64_t x) {
        std::printf("| %s | %llu | %s |\n", n.c_str(), (unsigned long long)x, Pct(x, br.total).c_str());
      };
      row("HEAD (weights included)", br.head);
      row("BASE (the input's connectivity: Draco, and the vertex order)", br.base);
      row("GOP headers and pass tables", br.table);
      row("file header, TOC_, END_", br.other);
      if (per_level)
        for (const auto& [lo, named] : br.by_level) row(named.first, named.second);
      else
        for (const auto& [k, v] : br.by_band) row(k, v);
    }
  }
  return 0;
}
