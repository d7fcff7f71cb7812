// Rate-distortion and speed harness: Draco per frame against meshwave's modes,
// on the shared sequences, in one run. Writes results.csv, results.md and
// gnuplot data to an output folder (bench/rd.sh draws the plots).
//
//   meshwave_rd --data DIR --out DIR [--sequences a,b] [--rates r1,r2] [--draco-bits 8,10]
#include <fcntl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <draco/compression/decode.h>
#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>

#include "meshwave/decoder.h"
#include "meshwave/encoder.h"
#include "meshwave/io.h"
#include "meshwave/metrics.h"
#include "meshwave/topology.h"
#include "peers.h"

namespace mw = meshwave;

namespace {

double Now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

std::vector<std::string> Split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

struct Point {
  std::string sequence, method;
  double setting = 0;  // target bpvf, or Draco quantization bits
  double bpvf = 0, kg = 0, rms = 0, hausdorff = 0, sted = 0;
  double encode_s = 0, remesh_s = 0, decode_s = 0;  // decode on one thread
  double decode_vfps = 0;                            // output vertex-frames per second, one thread
};

struct Errors {
  double kg = 0, rms = 0, hausdorff = 0, sted = 0;
};

Errors Measure(const mw::Animation& ref, mw::Animation test, size_t frame_step) {
  // STED needs the reference's triangle list; the decoders return the same
  // triangles in their own order.
  if (test.vertex_count == ref.vertex_count && mw::SameTriangleSet(ref.triangles, test.triangles)) test.triangles = ref.triangles;
  mw::AnimationErrorOptions eo;
  eo.frame_step = frame_step;
  Errors e;
  mw::Result<mw::AnimationError> r = mw::CompareAnimations(ref, test, eo);
  if (!r.ok()) {
    std::fprintf(stderr, "measure: %s\n", r.status().ToString().c_str());
    return {NAN, NAN, NAN, NAN};
  }
  e.kg = r->kg_percent.value_or(NAN);
  e.rms = r->rms_percent_diag.value_or(NAN);
  e.hausdorff = r->hausdorff_percent_diag.value_or(NAN);
  e.sted = r->sted.value_or(NAN);
  return e;
}

std::unique_ptr<draco::Mesh> DracoFrame(const mw::Animation& a, size_t f, bool index_positions) {
  auto m = std::make_unique<draco::Mesh>();
  m->set_num_points(a.vertex_count);
  draco::GeometryAttribute ga;
  ga.Init(draco::GeometryAttribute::POSITION, nullptr, 3, draco::DT_FLOAT32, false, 12, 0);
  const int id = m->AddAttribute(ga, true, a.vertex_count);
  for (uint32_t v = 0; v < a.vertex_count; ++v) {
    const float idx[3] = {float(v), 0, 0};
    m->attribute(id)->SetAttributeValue(draco::AttributeValueIndex(v), index_positions ? idx : a.vertex(f, v));
  }
  for (const mw::Triangle& t : a.triangles) {
    draco::Mesh::Face face;
    for (int k = 0; k < 3; ++k) face[k] = draco::PointIndex(t[size_t(k)]);
    m->AddFace(face);
  }
  return m;
}

// Draco per frame at `bits`: every frame a full edgebreaker mesh (Draco has no
// way to send the connectivity once). Positions are mapped back to the input's
// order through the decoded order of an index-carrying encode (Draco's order
// depends only on the connectivity; checked on every frame).
// Seconds to decode every frame of `frames` with Draco, one after another.
double DracoDecodeSeconds(const std::vector<draco::EncoderBuffer>& frames) {
  double seconds = 0;
  for (const draco::EncoderBuffer& f : frames) {
    const double t = Now();
    draco::DecoderBuffer db;
    db.Init(f.data(), f.size());
    auto m = draco::Decoder().DecodeMeshFromBuffer(&db);
    seconds += Now() - t;
    if (!m.ok()) return NAN;
  }
  return seconds;
}

bool RunDraco(const mw::Animation& a, int bits, Point* p, mw::Animation* decoded,
              std::vector<draco::EncoderBuffer>* kept = nullptr) {
  draco::Encoder enc;
  enc.SetEncodingMethod(draco::MESH_EDGEBREAKER_ENCODING);
  enc.SetSpeedOptions(5, 5);
  std::vector<uint32_t> input_of;
  std::vector<draco::Mesh::Face> ref_faces;
  {
    draco::Encoder ie;
    ie.SetEncodingMethod(draco::MESH_EDGEBREAKER_ENCODING);
    ie.SetSpeedOptions(5, 5);
    int index_bits = 1;  // indices come back exactly when the step is below 1/2
    while (index_bits < 30 && double((1u << index_bits) - 1) < 2.0 * double(a.vertex_count)) ++index_bits;
    ie.SetAttributeQuantization(draco::GeometryAttribute::POSITION, index_bits);
    draco::EncoderBuffer b;
    if (!ie.EncodeMeshToBuffer(*DracoFrame(a, 0, true), &b).ok()) return false;
    draco::DecoderBuffer db;
    db.Init(b.data(), b.size());
    auto m = draco::Decoder().DecodeMeshFromBuffer(&db);
    if (!m.ok() || m.value()->num_points() != a.vertex_count) return false;
    const draco::PointAttribute* att = m.value()->GetNamedAttribute(draco::GeometryAttribute::POSITION);
    for (uint32_t v = 0; v < a.vertex_count; ++v) {
      float x[3];
      att->GetMappedValue(draco::PointIndex(v), x);
      input_of.push_back(uint32_t(std::lround(x[0])));
    }
    for (uint32_t f = 0; f < m.value()->num_faces(); ++f) ref_faces.push_back(m.value()->face(draco::FaceIndex(f)));
  }
  enc.SetAttributeQuantization(draco::GeometryAttribute::POSITION, bits);
  std::vector<draco::EncoderBuffer> frames(a.frame_count());
  double t = Now();
  size_t bytes = 0;
  for (size_t f = 0; f < a.frame_count(); ++f) {
    if (!enc.EncodeMeshToBuffer(*DracoFrame(a, f, false), &frames[f]).ok()) return false;
    bytes += frames[f].size();
  }
  p->encode_s = Now() - t;
  *decoded = a;
  // Frame by frame, as a player would: decode (timed), then check and copy out (not timed).
  p->decode_s = 0;
  for (size_t f = 0; f < a.frame_count(); ++f) {
    t = Now();
    draco::DecoderBuffer db;
    db.Init(frames[f].data(), frames[f].size());
    auto decoded_mesh = draco::Decoder().DecodeMeshFromBuffer(&db);
    p->decode_s += Now() - t;
    if (!decoded_mesh.ok()) return false;
    const draco::Mesh& m = *decoded_mesh.value();
    if (m.num_points() != a.vertex_count || m.num_faces() != ref_faces.size()) return false;
    for (uint32_t i = 0; i < m.num_faces(); ++i)
      if (!(m.face(draco::FaceIndex(i)) == ref_faces[i])) return false;
    const draco::PointAttribute* att = m.GetNamedAttribute(draco::GeometryAttribute::POSITION);
    for (uint32_t v = 0; v < a.vertex_count; ++v) att->GetMappedValue(draco::PointIndex(v), decoded->frame(f) + size_t(input_of[v]) * 3);
  }
  p->bpvf = double(bytes) * 8 / (double(a.vertex_count) * double(a.frame_count()));
  p->decode_vfps = double(a.vertex_count) * double(a.frame_count()) / p->decode_s;
  if (kept) *kept = std::move(frames);
  return true;
}

struct Method {
  std::string name;
  mw::EncoderSettings settings;
};

// Rate at which a curve reaches quality level kg (log-log interpolation), or NAN.
double RateAt(std::vector<std::pair<double, double>> curve, double kg) {  // (bpvf, kg)
  std::sort(curve.begin(), curve.end());
  for (size_t i = 1; i < curve.size(); ++i) {
    const auto [r0, k0] = curve[i - 1];
    const auto [r1, k1] = curve[i];
    if ((k0 - kg) * (k1 - kg) <= 0 && k0 != k1 && k0 > 0 && k1 > 0) {
      const double t = (std::log(kg) - std::log(k0)) / (std::log(k1) - std::log(k0));
      return std::exp(std::log(r0) + t * (std::log(r1) - std::log(r0)));
    }
  }
  return NAN;
}

// Bjontegaard delta rate (%) of `test` against `ref`, on log rate against
// -log KG, with piecewise-linear interpolation over the overlapping range.
double BdRate(std::vector<std::pair<double, double>> ref, std::vector<std::pair<double, double>> test) {
  auto prep = [](std::vector<std::pair<double, double>> c) {
    std::vector<std::pair<double, double>> q;  // (quality, log rate), quality increasing
    for (auto [r, k] : c)
      if (r > 0 && k > 0 && std::isfinite(k)) q.push_back({-std::log(k), std::log(r)});
    std::sort(q.begin(), q.end());
    return q;
  };
  const auto a = prep(ref), b = prep(test);
  if (a.size() < 2 || b.size() < 2) return NAN;
  const double lo = std::max(a.front().first, b.front().first), hi = std::min(a.back().first, b.back().first);
  if (!(hi > lo)) return NAN;
  auto at = [](const std::vector<std::pair<double, double>>& c, double x) {
    for (size_t i = 1; i < c.size(); ++i)
      if (x <= c[i].first) {
        const double t = (x - c[i - 1].first) / std::max(c[i].first - c[i - 1].first, 1e-12);
        return c[i - 1].second + t * (c[i].second - c[i - 1].second);
      }
    return c.back().second;
  };
  double sum = 0;
  const int n = 200;
  for (int i = 0; i < n; ++i) {
    const double x = lo + (hi - lo) * (i + 0.5) / n;
    sum += at(b, x) - at(a, x);
  }
  return (std::exp(sum / n) - 1) * 100;
}

}  // namespace

int main(int argc, char** argv) {
  // Child mode for memory measurement: Draco per frame on one file.
  if (argc == 4 && std::string(argv[1]) == "--draco-only") {
    mw::Result<mw::Animation> a = mw::ReadAnimation(argv[2]);
    Point p;
    mw::Animation dec;
    if (!a.ok() || !RunDraco(*a, std::atoi(argv[3]), &p, &dec)) return 1;
    std::printf("draco_encode_s %.4f draco_decode_s %.4f\n", p.encode_s, p.decode_s);
    return 0;
  }
  std::string data = MESHWAVE_DATA_DIR, out_dir = "bench/results";
  std::vector<std::string> sequences = {"horse-gallop", "samba", "pcow", "chickenCrossing"};
  std::vector<double> rates = {0.5, 1, 2, 4, 8, 16};
  std::vector<int> draco_bits = {8, 9, 10, 11, 12, 13, 14};
  std::vector<int> peer_bits = {8, 9, 10, 11, 12, 13, 14, 16};
  const std::vector<peers::DeltaCoder> peer_coders = {peers::DeltaCoder::kZstd, peers::DeltaCoder::kMeshopt,
                                                      peers::DeltaCoder::kMeshoptZstd};
  size_t frame_step = 8;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--data") data = v;
    else if (k == "--out") out_dir = v;
    else if (k == "--sequences") sequences = Split(v);
    else if (k == "--rates") { rates.clear(); for (auto& r : Split(v)) rates.push_back(std::stod(r)); }
    else if (k == "--draco-bits") { draco_bits.clear(); for (auto& b : Split(v)) draco_bits.push_back(std::stoi(b)); }
    else if (k == "--frame-step") frame_step = std::stoul(v);
    else { std::fprintf(stderr, "unknown option %s\n", k.c_str()); return 2; }
  }
  std::filesystem::create_directories(out_dir);
  std::vector<Method> methods;
  {
    mw::EncoderSettings s;
    s.auto_mode = false;
    Method m1{"mode-i", s}, m2{"mode-ii", s}, m3{"mode-iii", s}, m4{"meshwave-3d", s}, m5{"meshwave", s};
    m5.settings.auto_mode = true;  // the default of meshwave encode
    m1.settings.mode = mw::EncodeMode::kTemporal;
    m2.settings.mode = mw::EncodeMode::kRemeshedTemporal;
    m3.settings.mode = mw::EncodeMode::kSpatioTemporal;
    m3.settings.spatial_high_bands = false;  // the paper's (iii): spatial transform of the low band only
    // meshwave-3d on a remesh with semiregular vertices snapped onto the input's (exact resampling).
    Method m6{"meshwave-3d-snap", s};
    m6.settings.remesh.snap_input_vertices = true;
    Method m7{"mode-iv", s};
    m7.settings.mode = mw::EncodeMode::kVertexHierarchy;
    methods = {m1, m2, m3, m4, m5, m6, m7};
  }
  const double run_start = Now();
  std::vector<Point> points;
  std::ofstream csv(out_dir + "/results.csv");
  csv << "sequence,method,setting,bpvf,kg_percent,rms_percent_diag,hausdorff_percent_diag,sted,encode_s,remesh_s,decode_s_1thread,decode_vertex_frames_per_s\n";
  auto emit = [&](const Point& p) {
    points.push_back(p);
    char line[512];
    std::snprintf(line, sizeof(line), "%s,%s,%g,%.5f,%.5f,%.6f,%.5f,%.6f,%.3f,%.3f,%.4f,%.0f\n", p.sequence.c_str(), p.method.c_str(),
                  p.setting, p.bpvf, p.kg, p.rms, p.hausdorff, p.sted, p.encode_s, p.remesh_s, p.decode_s, p.decode_vfps);
    csv << line;
    csv.flush();
    std::fprintf(stderr, "[%.1f s] %s", Now() - run_start, line);
  };
  struct SpeedRow {
    std::string sequence;
    double encode_s = 0, remesh_s = 0, draco_encode_s = 0, draco_decode_vfps = 0;
    std::vector<double> lod_vfps;  // meshwave default at 2 bpvf, semiregular output, one thread
    double orig_vfps = 0;          // on the original connectivity
    double iv_encode_s = 0, iv_vfps = 0;  // mode (iv) at 2 bpvf, on the input's connectivity
    double iv_draco_vfps = 0;             // Draco at 12 bits, timed in turn with it
  };
  // Decode speed drifts on this machine from minute to minute (a core runs
  // slower for a while), so mode (iv)'s row times its decode and Draco's in
  // turn, kSpeedRounds times each, and keeps each one's best.
  constexpr int kSpeedRounds = 5;
  std::vector<SpeedRow> speed;
  for (const std::string& seq : sequences) {
    mw::Result<mw::Animation> input = mw::ReadAnimation(data + "/" + seq + ".pc2");
    if (!input.ok()) {
      std::fprintf(stderr, "%s\n", input.status().ToString().c_str());
      return 1;
    }
    SpeedRow sr;
    sr.sequence = seq;
    std::vector<draco::EncoderBuffer> draco12;  // the 12-bit frames, for the speed rounds
    for (int bits : draco_bits) {
      Point p{seq, "draco", double(bits)};
      mw::Animation dec;
      if (!RunDraco(*input, bits, &p, &dec, bits == 12 ? &draco12 : nullptr)) {
        std::fprintf(stderr, "%s: Draco failed at %d bits\n", seq.c_str(), bits);
        return 1;
      }
      const Errors e = Measure(*input, dec, frame_step);
      p.kg = e.kg, p.rms = e.rms, p.hausdorff = e.hausdorff, p.sted = e.sted;
      if (bits == 12) sr.draco_encode_s = p.encode_s, sr.draco_decode_vfps = p.decode_vfps;
      emit(p);
    }
    // The peers on the same frames: quantize + previous-frame delta, then zstd or meshoptimizer.
    for (peers::DeltaCoder coder : peer_coders)
      for (int bits : peer_bits) {
        Point p{seq, peers::Name(coder), double(bits)};
        peers::PeerResult r;
        mw::Animation dec;
        if (!peers::RunDeltaPeer(*input, bits, coder, &r, &dec)) {
          std::fprintf(stderr, "%s: %s failed at %d bits\n", seq.c_str(), peers::Name(coder).c_str(), bits);
          return 1;
        }
        p.bpvf = double(r.bytes) * 8 / (double(input->vertex_count) * double(input->frame_count()));
        p.encode_s = r.encode_s;
        p.decode_s = r.decode_s;
        p.decode_vfps = double(input->vertex_count) * double(input->frame_count()) / r.decode_s;
        const Errors e = Measure(*input, dec, frame_step);
        p.kg = e.kg, p.rms = e.rms, p.hausdorff = e.hausdorff, p.sted = e.sted;
        emit(p);
      }
    for (const Method& m : methods) {
      std::vector<mw::EncodeReport> reports;
      const double t = Now();
      mw::Result<std::vector<std::vector<uint8_t>>> streams = mw::Encoder(m.settings).EncodeRates(*input, rates, &reports);
      const double encode_s = Now() - t;
      if (!streams.ok()) {
        std::fprintf(stderr, "%s %s: %s\n", seq.c_str(), m.name.c_str(), streams.status().ToString().c_str());
        continue;
      }
      for (size_t i = 0; i < rates.size(); ++i) {
        if (reports[i].below_minimum) {
          std::fprintf(stderr, "%s %s: %g bpvf is below the smallest stream (%.3f bpvf), skipped\n", seq.c_str(),
                       m.name.c_str(), rates[i], reports[i].bpvf);
          continue;
        }
        Point p{seq, m.name, rates[i]};
        p.bpvf = reports[i].bpvf;
        p.encode_s = reports[i].seconds;
        p.remesh_s = reports[i].seconds_remesh;
        mw::DecodeOptions o;
        o.original_connectivity = true;
        o.threads = 1;
        mw::DecodeInfo info;
        mw::Result<mw::Animation> dec = mw::Decoder(o).Decode((*streams)[i], &info);
        if (!dec.ok()) {
          std::fprintf(stderr, "%s %s: %s\n", seq.c_str(), m.name.c_str(), dec.status().ToString().c_str());
          return 1;
        }
        // Speed: frames handed to a callback (no whole-sequence buffer), one thread.
        uint64_t vertex_frames = 0;
        mw::DecodeInfo speed_info;
        const double ts = Now();
        (void)mw::Decoder(o).DecodeFrames((*streams)[i].data(), (*streams)[i].size(), [&](uint32_t, const float*) {
          vertex_frames += dec->vertex_count;
          return true;
        }, &speed_info);
        p.decode_s = Now() - ts;
        p.decode_vfps = double(vertex_frames) / p.decode_s;
        const Errors e = Measure(*input, *dec, frame_step);
        p.kg = e.kg, p.rms = e.rms, p.hausdorff = e.hausdorff, p.sted = e.sted;
        emit(p);
        if (m.name == "mode-iv" && rates[i] == 2) {
          sr.iv_encode_s = encode_s;
          double best_iv = INFINITY, best_draco = INFINITY;
          for (int round = 0; round < kSpeedRounds; ++round) {
            best_draco = std::min(best_draco, DracoDecodeSeconds(draco12));
            const double tr = Now();
            (void)mw::Decoder(o).DecodeFrames((*streams)[i].data(), (*streams)[i].size(),
                                              [&](uint32_t, const float*) { return true; });
            best_iv = std::min(best_iv, Now() - tr);
          }
          const double vf = double(vertex_frames);
          sr.iv_vfps = vf / best_iv;
          sr.iv_draco_vfps = double(input->vertex_count) * double(input->frame_count()) / best_draco;
        }
        if (m.name == "meshwave-3d" && rates[i] == 2) {
          sr.encode_s = encode_s;
          sr.remesh_s = reports[i].seconds_remesh;
          sr.orig_vfps = p.decode_vfps;
          for (uint32_t lod = 0; lod <= m.settings.remesh.levels; ++lod) {
            mw::DecodeOptions lo;
            lo.threads = 1;
            lo.lod = int(lod);
            const double tl = Now();
            mw::Result<mw::Animation> a = mw::Decoder(lo).DecodeFrames((*streams)[i].data(), (*streams)[i].size(),
                                                                     [&](uint32_t, const float*) { return true; });
            const double seconds = Now() - tl;
            sr.lod_vfps.push_back(a.ok() ? double(uint64_t(a->vertex_count) * input->frame_count()) / seconds : NAN);
          }
        }
      }
    }
    speed.push_back(sr);
  }

  // Markdown: per sequence, rate at KG 0.15 % and 0.05 %, BD-rate against Draco.
  std::ofstream md(out_dir + "/results.md");
  md << "## Rate at equal KG error (bpvf, interpolated log-log; n/a: outside the measured range)\n\n";
  md << "| sequence | method | bpvf at KG 0.15 % | bpvf at KG 0.05 % | BD-rate vs Draco (KG) | vs best peer at 0.15 / 0.05 % |\n"
        "|---|---|---|---|---|---|\n";
  std::vector<std::string> names = {"draco"};
  for (peers::DeltaCoder c : peer_coders) names.push_back(peers::Name(c));
  const size_t peer_names = names.size();
  for (const Method& m : methods) names.push_back(m.name);
  for (const std::string& seq : sequences) {
    std::map<std::string, std::vector<std::pair<double, double>>> curves;
    for (const Point& p : points)
      if (p.sequence == seq) curves[p.method].push_back({p.bpvf, p.kg});
    // The best peer at each error: the least rate among Draco and the delta coders.
    double best15 = INFINITY, best05 = INFINITY;
    for (size_t k = 0; k < peer_names; ++k) {
      const double a = RateAt(curves[names[k]], 0.15), b = RateAt(curves[names[k]], 0.05);
      if (std::isfinite(a)) best15 = std::min(best15, a);
      if (std::isfinite(b)) best05 = std::min(best05, b);
    }
    for (const std::string& n : names) {
      char row[320];
      const double r15 = RateAt(curves[n], 0.15), r05 = RateAt(curves[n], 0.05);
      const double bd = n == "draco" ? 0.0 : BdRate(curves["draco"], curves[n]);
      auto fmt = [](double x, const char* f) {
        if (!std::isfinite(x)) return std::string("n/a");
        char b[32];
        std::snprintf(b, sizeof(b), f, x);
        return std::string(b);
      };
      std::snprintf(row, sizeof(row), "| %s | %s | %s | %s | %s | %s / %s |\n", seq.c_str(), n.c_str(), fmt(r15, "%.2f").c_str(),
                    fmt(r05, "%.2f").c_str(), n == "draco" ? "0 %" : (fmt(bd, "%+.1f") + " %").c_str(),
                    fmt(r15 / best15, "%.2fx").c_str(), fmt(r05 / best05, "%.2fx").c_str());
      md << row;
    }
  }
  md << "\n## All points\n\n| sequence | method | setting | bpvf | KG % | RMS % diag | max % diag | STED |\n|---|---|---|---|---|---|---|---|\n";
  for (const Point& p : points) {
    char row[256];
    std::snprintf(row, sizeof(row), "| %s | %s | %g | %.3f | %.4f | %.5f | %.4f | %.5f |\n", p.sequence.c_str(), p.method.c_str(),
                  p.setting, p.bpvf, p.kg, p.rms, p.hausdorff, p.sted);
    md << row;
  }
  md << "\n## Decode speed (meshwave-3d at 2 bpvf; Draco at 12 bits; one thread; Mvf/s = million output vertex-frames per second)\n\n";
  md << "| sequence | encode s (remeshing s) | Draco encode s | decode Mvf/s, original connectivity | decode Mvf/s per LOD 0..L | Draco decode Mvf/s | ratio orig / Draco | ratio finest LOD / Draco |\n";
  md << "|---|---|---|---|---|---|---|---|\n";
  for (const SpeedRow& s : speed) {
    std::string lods;
    for (double v : s.lod_vfps) {
      char b[32];
      std::snprintf(b, sizeof(b), "%s%.1f", lods.empty() ? "" : " / ", v / 1e6);
      lods += b;
    }
    char row[512];
    std::snprintf(row, sizeof(row), "| %s | %.1f (%.1f) | %.2f | %.2f | %s | %.2f | %.2f | %.2f |\n", s.sequence.c_str(), s.encode_s,
                  s.remesh_s, s.draco_encode_s, s.orig_vfps / 1e6, lods.c_str(), s.draco_decode_vfps / 1e6,
                  s.orig_vfps / s.draco_decode_vfps, s.lod_vfps.empty() ? NAN : s.lod_vfps.back() / s.draco_decode_vfps);
    md << row;
  }
  md << "\n## Mode (iv) on the input's connectivity (2 bpvf, one thread)\n\n"
        "Decode: mode (iv) and Draco (12 bits, every frame) timed in turn, "
     << kSpeedRounds << " times each, best of each.\n\n"
        "| sequence | encode s | Draco encode s | ratio | decode Mvf/s | Draco decode Mvf/s | ratio |\n|---|---|---|---|---|---|---|\n";
  for (const SpeedRow& s : speed) {
    char row[256];
    std::snprintf(row, sizeof(row), "| %s | %.2f | %.2f | %.1fx | %.2f | %.2f | %.2fx |\n", s.sequence.c_str(), s.iv_encode_s,
                  s.draco_encode_s, s.iv_encode_s / s.draco_encode_s, s.iv_vfps / 1e6, s.iv_draco_vfps / 1e6,
                  s.iv_vfps / s.iv_draco_vfps);
    md << row;
  }
  // gnuplot data: one block per method.
  for (const std::string& seq : sequences) {
    std::ofstream dat(out_dir + "/" + seq + ".dat");
    for (const std::string& n : names) {
      dat << "# " << n << "\n";
      std::vector<std::pair<double, double>> c;
      for (const Point& p : points)
        if (p.sequence == seq && p.method == n) c.push_back({p.bpvf, p.kg});
      std::sort(c.begin(), c.end());
      for (auto [r, k] : c) dat << r << " " << k << "\n";
      dat << "\n\n";
    }
  }
  std::fprintf(stderr, "wrote %s/results.csv, results.md\n", out_dir.c_str());
  return 0;
}
