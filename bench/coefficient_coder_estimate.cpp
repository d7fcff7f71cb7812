// Estimate, not a codec: what a non-embedded multi-symbol coder would cost
// and save against the zerotree on the coefficients a mode (iv) stream holds.
// Each block is decoded by the zerotree (timed), its coefficients taken as the
// integers of its last decoded plane, then coded again as one symbol per
// coefficient: min(|q|, 15) under a context (the coefficient's context level
// and whether its tree parent is nonzero), 15 followed by Exp-Golomb bits,
// a raw sign bit; static frequencies per block and context (10-bit), sent with
// the block, decoded by rANS with a lookup table (timed, tables built inside).
// What it leaves out: the embedded bitplanes (a prefix of such a block gives
// nothing), so it bounds what giving them up could buy.
// Usage: meshwave_coefficient_coder_estimate IN.mwv [...]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "../codec/common/byte_io.h"
#include "../codec/common/format.h"
#include "../codec/common/zerotree.h"
#include "../codec/decoder/prepared_stream.h"
#include "../codec/decoder/stages.h"

namespace mw = meshwave;

namespace {

double Now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

constexpr int kSymbols = 16, kEscape = 15, kProb = 10;
constexpr uint32_t kTotal = 1u << kProb, kLow = 1u << 23;

struct Context {
  uint16_t freq[kSymbols] = {}, cum[kSymbols + 1] = {};
};

// Counts to frequencies summing to kTotal, every seen symbol at least 1.
void Normalize(const uint32_t count[kSymbols], Context* c) {
  uint64_t n = 0;
  for (int s = 0; s < kSymbols; ++s) n += count[s];
  if (n == 0) return;
  uint32_t sum = 0;
  int largest = 0;
  for (int s = 0; s < kSymbols; ++s) {
    c->freq[s] = count[s] ? uint16_t(std::max<uint64_t>(1, count[s] * kTotal / n)) : 0;
    sum += c->freq[s];
    if (c->freq[s] > c->freq[largest]) largest = s;
  }
  c->freq[largest] = uint16_t(int(c->freq[largest]) + int(kTotal) - int(sum));  // the rest to the likeliest
  for (int s = 0; s < kSymbols; ++s) c->cum[s + 1] = uint16_t(c->cum[s] + c->freq[s]);
}

// A block's coded form: the rANS bytes (read forwards), raw bits, and its
// tables with what sending them costs (a decoder would parse them back).
struct Coded {
  std::vector<uint8_t> rans;
  std::vector<uint8_t> raw;
  std::vector<Context> table;
  size_t table_bytes = 0;
  size_t raw_bits = 0;
};

struct BitWriter {
  std::vector<uint8_t>* out;
  size_t bits = 0;
  void Put(uint32_t v, int n) {
    for (int i = n - 1; i >= 0; --i) {
      if (bits % 8 == 0) out->push_back(0);
      out->back() |= uint8_t(((v >> i) & 1) << (7 - bits % 8));
      ++bits;
    }
  }
};
struct BitReader {
  const uint8_t* p;
  size_t bit = 0;
  uint32_t Get(int n) {
    uint32_t v = 0;
    for (int i = 0; i < n; ++i, ++bit) v = (v << 1) | ((p[bit / 8] >> (7 - bit % 8)) & 1);
    return v;
  }
};

int ContextOf(const mw::Hierarchy& h, const std::vector<uint8_t>& levels, const std::vector<int32_t>& q, uint32_t v) {
  const uint32_t p = h.tree_parent[v];
  const bool parent = p != UINT32_MAX && q[p] != 0;
  return mw::ContextLevel(h, levels[v]) * 2 + int(parent);
}

Coded Encode(const mw::Hierarchy& h, const std::vector<uint8_t>& levels, const std::vector<int32_t>& q) {
  const uint32_t n = uint32_t(q.size());
  const int contexts = mw::kContextLevels * 2;
  std::vector<uint32_t> count(size_t(contexts) * kSymbols, 0);
  std::vector<uint8_t> ctx(n);
  for (uint32_t v = 0; v < n; ++v) {
    ctx[v] = uint8_t(ContextOf(h, levels, q, v));
    ++count[size_t(ctx[v]) * kSymbols + size_t(std::min<int64_t>(std::abs(int64_t(q[v])), kEscape))];
  }
  Coded c;
  std::vector<Context>& table = c.table;
  table.resize(size_t(contexts));
  for (int k = 0; k < contexts; ++k) {
    Normalize(&count[size_t(k) * kSymbols], &table[size_t(k)]);
    // Table cost: a used context sends its 16 frequencies, 2 bytes each when nonzero, a byte when zero.
    bool used = false;
    for (int s = 0; s < kSymbols; ++s) used |= table[size_t(k)].freq[s] > 0;
    if (used)
      for (int s = 0; s < kSymbols; ++s) c.table_bytes += table[size_t(k)].freq[s] ? 2 : 1;
  }
  BitWriter bw{&c.raw};
  for (uint32_t v = 0; v < n; ++v) {
    const uint32_t m = uint32_t(std::abs(int64_t(q[v])));
    if (m >= kEscape) {  // Exp-Golomb of m - 15
      const uint32_t x = m - kEscape + 1;
      int len = 0;
      while ((x >> len) > 1) ++len;
      bw.Put(0, len);
      bw.Put(x, len + 1);
    }
    if (m) bw.Put(q[v] < 0, 1);
  }
  c.raw_bits = bw.bits;
  // rANS, symbols pushed in reverse so that the decoder reads them in order.
  std::vector<uint8_t> rev;
  uint32_t x = kLow;
  for (uint32_t v = n; v-- > 0;) {
    const Context& t = table[ctx[v]];
    const int s = int(std::min<uint32_t>(uint32_t(std::abs(int64_t(q[v]))), kEscape));
    const uint32_t f = t.freq[s];
    const uint32_t x_max = ((kLow >> kProb) << 8) * f;
    while (x >= x_max) rev.push_back(uint8_t(x)), x >>= 8;
    x = ((x / f) << kProb) + (x % f) + t.cum[s];
  }
  for (int i = 0; i < 4; ++i) rev.push_back(uint8_t(x >> (8 * i)));  // read first, so written last
  c.rans.assign(rev.rbegin(), rev.rend());
  return c;
}

// Decodes a block coded by Encode (its tables given, as a decoder would have
// parsed them) into out.
void Decode(const mw::Hierarchy& h, const std::vector<uint8_t>& levels, const std::vector<Context>& table,
            const Coded& c, std::vector<int32_t>* out) {
  const uint32_t n = uint32_t(out->size());
  const int contexts = int(table.size());
  thread_local std::vector<uint8_t> lookup;
  lookup.resize(size_t(contexts) * kTotal);
  for (int k = 0; k < contexts; ++k)
    for (int s = 0; s < kSymbols; ++s)
      std::memset(lookup.data() + size_t(k) * kTotal + table[size_t(k)].cum[s], s, table[size_t(k)].freq[s]);
  const uint8_t* p = c.rans.data();
  uint32_t x = uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | p[3];
  p += 4;
  BitReader br{c.raw.data()};
  int32_t* q = out->data();
  for (uint32_t v = 0; v < n; ++v) {
    const uint32_t pp = h.tree_parent[v];
    const int k = mw::ContextLevel(h, levels[v]) * 2 + int(pp != UINT32_MAX && q[pp] != 0);
    const uint32_t slot = x & (kTotal - 1);
    const int s = lookup[size_t(k) * kTotal + slot];
    const Context& t = table[size_t(k)];
    x = t.freq[s] * (x >> kProb) + slot - t.cum[s];
    while (x < kLow) x = (x << 8) | *p++;
    uint32_t m = uint32_t(s);
    if (s == kEscape) {
      int len = 0;
      while (br.Get(1) == 0) ++len;
      m = kEscape - 1 + ((1u << len) | br.Get(len));
    }
    q[v] = m && br.Get(1) ? -int32_t(m) : int32_t(m);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s IN.mwv [...]\n", argv[0]);
    return 2;
  }
  std::printf("| stream | coefficients | zerotree bytes | zerotree decode ms | multi-symbol bytes (tables) | ratio | multi-symbol decode ms |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (int a = 1; a < argc; ++a) {
    std::ifstream in(argv[a], std::ios::binary);
    const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::vector<mw::ChunkRef> chunks;
    bool ended = false;
    mw::PreparedStream prep;
    std::vector<const mw::ChunkRef*> gops;
    if (!mw::ReadContainer(bytes.data(), bytes.size(), &chunks, &ended).ok() ||
        !mw::PrepareStream(bytes.data(), chunks, mw::DecodeOptions(), &prep, &gops).ok() || !prep.vertex_mode) {
      std::fprintf(stderr, "%s: not a mode (iv) stream\n", argv[a]);
      return 1;
    }
    const mw::Hierarchy& h = prep.base.h;
    const mw::SequenceHeader& head = prep.head;
    const uint32_t n = h.vertex_count(), groups = head.level_groups();
    uint64_t coefficients = 0, zt_bytes = 0, ms_bytes = 0, table_bytes = 0;
    double zt_s = 0, ms_s = 0;
    mw::ZerotreeWorkspace ws;
    std::vector<uint32_t> sig;
    std::vector<float> val;
    std::vector<int32_t> q(n), back(n);
    for (const mw::ChunkRef* c : gops) {
      mw::ByteReader r(bytes.data() + c->offset, c->size, c->offset);
      mw::GopHeader g;
      if (!mw::ReadGopHeader(&r, head.gop_size, groups, &g).ok()) return 1;
      std::vector<std::vector<mw::PassSpan>> spans(g.top_plane.size());
      size_t pos = r.position();
      for (const mw::GopPass& p : g.passes) {
        spans[p.block].push_back({bytes.data() + c->offset + pos, p.size});
        zt_bytes += p.size;
        pos += p.size;
      }
      for (size_t b = 0; b < spans.size(); ++b) {
        const mw::LevelBand band = head.GroupBand(uint32_t(b % groups));
        double t = Now();
        if (!mw::DecodeZerotreeBlock(h, prep.levels, band, g.top_plane[b], spans[b], 0.f, &ws, &sig, &val).ok()) return 1;
        zt_s += Now() - t;
        // The integers of the last decoded plane (offset 0: value = magnitude).
        const int last = g.top_plane[b] - int(spans[b].size()) + 1;
        std::fill(q.begin(), q.end(), 0);
        for (size_t i = 0; i < sig.size(); ++i) {
          const int32_t m = int32_t(std::ldexp(std::fabs(val[i]), -last));
          q[sig[i]] = val[i] < 0 ? -m : m;
        }
        coefficients += n;
        if (spans[b].empty()) continue;  // nothing coded: both coders send nothing
        const Coded coded = Encode(h, prep.levels, q);
        t = Now();
        Decode(h, prep.levels, coded.table, coded, &back);
        ms_s += Now() - t;
        if (back != q) {
          std::fprintf(stderr, "%s: block %zu does not decode back\n", argv[a], b);
          return 1;
        }
        ms_bytes += coded.rans.size() + (coded.raw_bits + 7) / 8 + coded.table_bytes;
        table_bytes += coded.table_bytes;
      }
    }
    std::string name = argv[a];
    name = name.substr(name.find_last_of('/') + 1);
    std::printf("| %s | %llu | %llu | %.1f | %llu (%llu) | %.2fx | %.1f |\n", name.c_str(),
                static_cast<unsigned long long>(coefficients), static_cast<unsigned long long>(zt_bytes), zt_s * 1e3,
                static_cast<unsigned long long>(ms_bytes), static_cast<unsigned long long>(table_bytes),
                double(ms_bytes) / double(zt_bytes), ms_s * 1e3);
  }
  return 0;
}
