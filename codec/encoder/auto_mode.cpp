// Auto mode: the paper's mode (iii), mode (i) and mode (iv) encoded at each
// target, the stream with the lowest KG error on the input's connectivity kept.
#include <chrono>
#include <cmath>

#include "meshwave/decoder.h"
#include "meshwave/encoder.h"
#include "meshwave/metrics.h"

namespace meshwave {

Result<std::vector<std::vector<uint8_t>>> Encoder::EncodeAuto(const Animation& input, const std::vector<double>& targets,
                                                              std::vector<EncodeReport>* reports) const {
  const auto start = std::chrono::steady_clock::now();
  if (!settings_.original_connectivity || settings_.max_error > 0 || settings_.mode == EncodeMode::kTemporal ||
      settings_.mode == EncodeMode::kVertexHierarchy)
    return EncodeImpl(input, targets, reports);
  std::vector<EncodeMode> modes = {settings_.mode, EncodeMode::kTemporal};
  if (settings_.auto_vertex_mode) modes.push_back(EncodeMode::kVertexHierarchy);
  struct Candidate {
    Result<std::vector<std::vector<uint8_t>>> streams = Status(StatusCode::kInvalidArgument, "not run");
    std::vector<EncodeReport> reports;
  };
  std::vector<Candidate> c(modes.size());
  for (size_t m = 0; m < modes.size(); ++m) {
    EncoderSettings one = settings_;
    one.auto_mode = false;
    one.mode = modes[m];
    c[m].streams = Encoder(one).EncodeImpl(input, targets, &c[m].reports);
  }
  size_t ok = 0;
  for (const Candidate& x : c) ok += x.streams.ok();
  if (ok == 0) return c[0].streams.status();
  DecodeOptions o;
  o.original_connectivity = true;
  o.threads = settings_.threads;
  std::vector<std::vector<uint8_t>> out;
  if (reports) reports->clear();
  for (size_t i = 0; i < targets.size(); ++i) {
    size_t pick = SIZE_MAX;
    double best = INFINITY;
    for (size_t m = 0; m < c.size(); ++m) {
      // A candidate that failed (a rate only some modes reach) or fell below its minimum is skipped.
      if (!c[m].streams.ok() || c[m].reports[i].below_minimum) continue;
      Result<Animation> dec = Decoder(o).Decode((*c[m].streams)[i]);
      if (!dec.ok()) return dec.status();
      Result<double> e = KarniGotsmanError(input, *dec);
      const double kg = e.ok() ? *e : INFINITY;
      if (pick == SIZE_MAX || kg < best) pick = m, best = kg;
    }
    if (pick == SIZE_MAX)  // every stream is below its minimum: the first, flagged so
      for (size_t m = c.size(); m-- > 0;)
        if (c[m].streams.ok()) pick = m;
    out.push_back((*c[pick].streams)[i]);
    if (reports) {
      EncodeReport r = c[pick].reports[i];
      r.kg_percent = best;
      r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      reports->push_back(r);
    }
  }
  return out;
}

}  // namespace meshwave
