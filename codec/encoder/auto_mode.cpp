// Auto mode: mode (iv) and mode (i) (and a remeshing mode on request) encoded
// at each target, the stream with the lowest error on the input's connectivity kept.
// On long inputs the modes are tried on the first kAutoTrialFrames frames and
// the whole input is then encoded once, in the mode that won.
#include <chrono>
#include <cmath>

#include "meshwave/decoder.h"
#include "meshwave/encoder.h"
#include "meshwave/frame_source.h"
#include "meshwave/metrics.h"
#include "period_detect.h"
#include "stream_setup.h"

namespace meshwave {
namespace {

// Two default GOPs: enough for the temporal transform to show what it does.
constexpr size_t kAutoTrialFrames = 256;

// Squared error summed over the input's vertices and frames.
double SquaredError(const Animation& a, const Animation& b) {
  if (a.positions.size() != b.positions.size()) return INFINITY;
  double e = 0;
  for (size_t i = 0; i < a.positions.size(); ++i) e += double(a.positions[i] - b.positions[i]) * double(a.positions[i] - b.positions[i]);
  return e;
}

}  // namespace

Result<std::vector<std::vector<uint8_t>>> Encoder::EncodeAuto(FrameSource& input, const std::vector<double>& targets,
                                                              std::vector<EncodeReport>* reports, std::ostream* sink) const {
  const auto start = std::chrono::steady_clock::now();
  // --max-error searches on decoded streams of one mode: the one auto keeps
  // (bench/RESULTS.md), without a remesh.
  if (settings_.max_error > 0 && settings_.original_connectivity && settings_.auto_vertex_mode && !settings_.auto_remeshed_mode &&
      settings_.mode != EncodeMode::kTemporal) {
    EncoderSettings one = settings_;
    one.auto_mode = false;
    one.mode = EncodeMode::kVertexHierarchy;
    return Encoder(one).EncodeImpl(input, targets, reports, sink);
  }
  if (!settings_.original_connectivity || settings_.max_error > 0 || settings_.mode == EncodeMode::kTemporal ||
      settings_.mode == EncodeMode::kVertexHierarchy)
    return EncodeImpl(input, targets, reports, sink);
  // One period for every candidate and for the full encode, found once on the
  // whole input (the trial excerpt alone could find one its later GOPs break).
  EncoderSettings shared = settings_;
  shared.period = int(ChoosePeriod(settings_, input));
  const size_t frames = input.frame_count();
  const bool whole = frames <= kAutoTrialFrames && !settings_.segment_first && !settings_.segment_end;
  std::unique_ptr<FrameSource> trial = ExcerptSource(input, 0, std::min(frames, kAutoTrialFrames));
  Result<Animation> reference = ReadSourceFrames(*trial, 0, trial->frame_count());
  if (!reference.ok()) return reference.status();
  std::vector<EncodeMode> modes;
  if (settings_.auto_vertex_mode) modes.push_back(EncodeMode::kVertexHierarchy);
  modes.push_back(EncodeMode::kTemporal);
  if (settings_.auto_remeshed_mode || !settings_.auto_vertex_mode) modes.push_back(settings_.mode);
  struct Candidate {
    Result<std::vector<std::vector<uint8_t>>> streams = Status(StatusCode::kInvalidArgument, "not run");
    std::vector<EncodeReport> reports;
  };
  std::vector<Candidate> c(modes.size());
  for (size_t m = 0; m < modes.size(); ++m) {
    EncoderSettings one = shared;
    one.auto_mode = false;
    one.mode = modes[m];
    one.segment_first = one.segment_end = 0;
    one.progress = nullptr;
    c[m].streams = Encoder(one).EncodeImpl(*trial, targets, &c[m].reports);
  }
  size_t ok = 0;
  for (const Candidate& x : c) ok += x.streams.ok();
  if (ok == 0) return c[0].streams.status();
  DecodeOptions o;
  o.original_connectivity = true;
  o.threads = settings_.threads;
  o.huge_pages = false;  // reuse the memory the encoder freed (DecodeOptions::huge_pages)
  // --rate: the mode with the lowest KG error (the streams have the same size).
  // --quality: the mode with the lowest D + lambda R (squared error on the
  // input's vertices in finest steps, bytes), lambda the quality's slope.
  const BoundingBox box = FrameBoundingBox(*reference, 0);
  const double step = (box.diagonal() > 0 ? box.diagonal() : 1.0) * std::ldexp(1.0, -int(settings_.precision_bits));
  // With no target at all (every plane down to the finest step kept), the
  // modes' streams differ in size more than in error (horse-gallop: mode i
  // 12.7 bpvf at KG 0.00215 %, mode iv 8.2 at 0.00222 %): the same score, at
  // the slope of a uniform quantizer of the finest step (RMS error step / sqrt(12)).
  const double finest_lambda = 16.0 * std::log(2.0) / 12.0;
  const double lambda = settings_.quality >= 0 ? QualitySlope(settings_.quality, settings_.precision_bits) : finest_lambda;
  std::vector<std::vector<uint8_t>> out;
  if (reports) reports->clear();
  for (size_t i = 0; i < targets.size(); ++i) {
    size_t pick = SIZE_MAX;
    double best = INFINITY, best_kg = -1;
    for (size_t m = 0; m < c.size(); ++m) {
      // A candidate that failed (a rate only some modes reach) or fell below its minimum is skipped.
      if (!c[m].streams.ok() || c[m].reports[i].below_minimum) continue;
      Result<Animation> dec = Decoder(o).Decode((*c[m].streams)[i]);
      if (!dec.ok()) return dec.status();
      Result<double> e = KarniGotsmanError(*reference, *dec);
      const double kg = e.ok() ? *e : INFINITY;
      const bool by_slope = settings_.quality >= 0 || !(targets[i] > 0);
      const double score =
          by_slope ? SquaredError(*reference, *dec) / (step * step) + lambda * double((*c[m].streams)[i].size()) : kg;
      if (pick == SIZE_MAX || score < best) pick = m, best = score, best_kg = kg;
    }
    if (pick == SIZE_MAX)  // every stream is below its minimum: the first, flagged so
      for (size_t m = c.size(); m-- > 0;)
        if (c[m].streams.ok()) pick = m;
    EncodeReport r;
    if (whole) {
      out.push_back((*c[pick].streams)[i]);
      r = c[pick].reports[i];
      if (sink && targets.size() == 1) {
        sink->write(reinterpret_cast<const char*>(out.back().data()), std::streamsize(out.back().size()));
        if (!*sink) return Status(StatusCode::kIoError, "encode: could not write the stream");
        out.back().clear();
      }
    } else {
      EncoderSettings one = shared;
      one.auto_mode = false;
      one.mode = modes[pick];
      std::vector<EncodeReport> full_reports;
      Result<std::vector<std::vector<uint8_t>>> full =
          Encoder(one).EncodeImpl(input, {targets[i]}, &full_reports, targets.size() == 1 ? sink : nullptr);
      if (!full.ok()) return full.status();
      out.push_back(std::move(full->front()));
      r = full_reports.front();
    }
    if (reports) {
      // A mode that could not encode the input is no silent part of the choice.
      for (size_t m = 0; m < c.size(); ++m)
        if (!c[m].streams.ok())
          r.warnings.push_back("--mode auto: mode " + std::string(ModeName(modes[m])) + " could not encode it (" +
                               c[m].streams.status().message() + "); kept mode " + ModeName(modes[pick]));
      r.kg_percent = whole ? best_kg : -1;  // measured on the trial frames only otherwise
      r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      reports->push_back(r);
    }
  }
  return out;
}

}  // namespace meshwave
