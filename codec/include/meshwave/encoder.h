// Encoding animations into .mwv streams (DESIGN.md 1.6-1.8, 2): remeshing,
// temporal and spatial lifting wavelets, embedded zerotree coding, and rate
// allocation over every block's truncation points.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "meshwave/animation.h"
#include "meshwave/codec_types.h"
#include "meshwave/progress.h"
#include "meshwave/remesh.h"
#include "meshwave/status.h"

namespace meshwave {

struct EncoderSettings {
  EncodeMode mode = EncodeMode::kSpatioTemporal;
  // Encode with mode (iv) and mode (i) (and `mode` with auto_remeshed_mode),
  // keep the stream with the lowest KG error on the input's connectivity at
  // each target (needs original_connectivity; without it, `mode` alone).
  bool auto_mode = true;
  bool auto_vertex_mode = true;  // auto mode tries mode (iv)
  // Auto mode also tries `mode` (a remeshing mode). Off: in bench/RESULTS.md
  // auto kept mode (iv) at every rate from 0.5 to 16 bpvf on the four shared
  // sequences but one (mode i), never mode (iii), which costs most of the
  // encode's time and memory (the remesh is about 8 times the input).
  bool auto_remeshed_mode = false;
  // At most one target, or none (every plane down to the finest step is kept).
  double rate_bpvf = 0;  // bits per input vertex per frame, everything counted
  double max_error = 0;  // RMS surface distance to the input, % of frame 0's bounding-box diagonal
  // 0-100, higher is better: one rate-distortion slope in every GOP, so each
  // GOP is truncated as soon as it is coded (no pass over the whole sequence).
  // The slope is that of a uniform quantizer with RMS error
  // diagonal * 2^(-quality / 8) on the input's vertices; -1: not used.
  double quality = -1;
  // Memory the encode may use, in bytes; 0: three quarters of the machine's
  // (or the cgroup's) memory. GOPs in flight are cut to fit, and an encode
  // that cannot fit is refused before it starts, saying what to change.
  uint64_t max_memory = 0;
  // Pass bytes beyond what memory keeps for them wait in an anonymous
  // temporary file ($TMPDIR); off: their GOPs are coded a second time instead.
  bool spill = true;
  // A segment of a segment-parallel encode: the GOPs of frames
  // [segment_first, segment_end) (GOP boundaries; end 0 = the last frame).
  // The header chunks still come from the whole input; `meshwave concat`
  // joins the segments into the stream a single encode gives.
  uint32_t segment_first = 0, segment_end = 0;
  // Measured on samba at 3 bpvf (KG %): GOP 32 0.146, 64 0.135; 9/7 over 5/3 0.123.
  // At 2 bpvf, GOP 64 against 128: mode (iii) 0.154 / 0.142, mode (iv) 0.125 /
  // 0.115 (256: 0.111; chickenCrossing in mode (iv): 0.264 / 0.223 / 0.196).
  // 128 frames (4.3 s at 30 fps) is what a streaming segment holds; --gop 256
  // for smaller files.
  uint32_t gop = 128;
  uint32_t temporal_levels = 0;  // 0: log2(gop)
  // Frames that repeat with a period P (a loop baked twice, a cycle exported
  // more than once) are coded as residuals against the first P frames of their
  // GOP (HEAD.period): -1 finds P in the first GOP and checks it in every
  // later one (encoder/period_detect.h),
  // 0 never, P > 0 (below gop) always. horse-gallop, one 24-frame cycle twice,
  // mode (iv) at 2.5 bpvf on its own connectivity: KG 0.194 % without, 0.078 % with.
  int period = -1;
  TemporalWavelet temporal_filter = TemporalWavelet::kCdf97;
  // Linear beats butterfly on MAPS remeshes (horse-gallop at 4 bpvf: KG 0.258 % vs 0.310 %):
  // the semiregular vertices sit at parameter midpoints, which is what it predicts.
  SpatialWavelet spatial_filter = SpatialWavelet::kLinear;
  bool spatial_high_bands = true;  // spatial transform of the temporal high bands too (global frame)
  bool local_frames = true;  // low-band details in (normal, tangent, bitangent)
  // Levels 0..level_split share one zerotree block per band and component;
  // each finer level gets its own, so a decoder of a coarser level of detail
  // reads fewer bytes. -1: one block spans every level.
  int level_split = 0;
  bool original_connectivity = true;  // store the ORIG chunk (input triangles and the map onto the surface)
  uint32_t precision_bits = 16;  // finest quantizer step = diagonal * 2^-precision_bits
  uint32_t location_bits = 5;    // map precision inside a finest face (ORIG chunk)
  // The input's static vertex attributes (glTF TEXCOORD_n, COLOR_0), with the
  // original connectivity (ATTR chunk): bits per component over each
  // attribute's box (0: float32 as is); texture: also the base color texture.
  uint32_t attribute_bits = 16;
  bool texture = false;
  bool attributes = true;  // false: no ATTR chunk (neither attributes nor texture)
  // Keep the input's triangle order (and each triangle's first corner) in
  // ORIG's unweld table (the per-triangle table), on any input: one without
  // seams gets a table of the order alone. Off: the table codes only which
  // copy each corner uses, and the triangles come in the order of the mesh the
  // decoder holds (BASE's in modes i and iv, the map's Draco mesh in modes ii
  // and iii).
  bool keep_triangle_order = false;
  // ORIG: each input vertex's mean offset from the resampled surface, in its
  // local frame (3 values per vertex, once): lowers the remeshing's KG floor.
  bool map_corrections = true;
  float reconstruction_offset = 0.5f;
  // Modes (ii) and (iii); remesh.levels is the spatial level count. Snapping
  // is off: it makes resampling exact but costs more bits than it saves up to
  // 8 bpvf (horse at 4 bpvf: KG 0.240 % with it, 0.164 % without; samba at 2:
  // 0.257 vs 0.154); where it wins (16 bpvf), mode (i) wins more.
  // The simplification bound is off too (not measured on the codec yet).
  RemeshOptions remesh = [] {
    RemeshOptions r;
    r.snap_input_vertices = false;
    r.max_simplification_error = 0;
    return r;
  }();
  // Mode (iv): simplification of the input's connectivity stops at this many
  // vertices; the finest vertex_level_blocks levels get zerotree blocks of
  // their own (--lod can skip them), the coarser ones share one.
  // Measured on horse at 4 bpvf (KG %): one block 0.163, 1 finest level apart
  // 0.169, 4 apart 0.215, 8 apart 0.281 (every block pays its pass table and
  // learns its contexts anew), so one block is the default.
  // Base size, measured with local frames (KG % at horse 4, samba 2, pcow 6,
  // chickenCrossing 4 bpvf): 64 vertices 0.132 / 0.138 / 0.181 / 0.057,
  // 300: 0.107 / 0.132 / 0.159 / 0.037, 600: 0.108 / 0.131 / 0.164 / 0.047.
  uint32_t vertex_base_vertices = 300;
  uint32_t vertex_level_blocks = 0;
  // Details in the local frame of their coarser fan (normal of the fan
  // polygon, tangent towards its first vertex): horse at 4 bpvf KG 0.132 %
  // against 0.163 % in x, y, z. (Frames from the parent edge's vertex normals
  // measured worse than x, y, z: 0.234 %.)
  bool vertex_local_frames = true;
  int threads = 0;
  ProgressCallback progress;
};

struct EncodeReport {
  uint64_t bytes = 0;
  double bpvf = 0;
  double seconds = 0, seconds_remesh = 0, seconds_transform_coding = 0, seconds_allocation = 0;
  uint64_t bytes_header = 0, bytes_base = 0, bytes_original = 0, bytes_gops = 0;
  uint64_t bytes_attributes = 0;  // ATTR: the input's vertex attributes and texture
  uint64_t bytes_texture = 0;     // of which the texture image (outside --rate's target)
  uint32_t input_vertices = 0, frames = 0, semiregular_vertices = 0, base_vertices = 0;
  uint32_t period = 0;  // HEAD.period (0: none)
  // Coding error against the (remeshed) signal, estimated from the kept passes:
  // RMS vertex error in % of the diagonal.
  double estimated_coding_rms = 0;
  // --max-error: measured RMS surface distance of the chosen stream (sampled frames).
  double measured_rms = -1;
  // EncodeRates: the target was below the smallest stream; this is that stream.
  bool below_minimum = false;
  int mode = 0;            // mode of the stream kept
  double kg_percent = -1;  // auto mode: measured KG error of the stream kept
  uint64_t peak_memory_bytes = 0;     // the process's peak resident set at the end
  uint64_t memory_budget_bytes = 0;   // --max-memory as applied
  uint32_t gops_in_flight = 0;        // GOPs coded at once
  uint32_t gops_coded_twice = 0;      // GOPs whose bytes did not fit and were coded again when written
  uint32_t gops_spilled = 0;          // GOPs whose pass bytes waited in a temporary file
  uint64_t bytes_spilled = 0;
  uint32_t remesh_sample_frames = 0;  // modes (ii), (iii): frames the remesh was built from
  RemeshReport remesh;
  // What validation found in the input and preparation repaired or changed
  // (degenerate triangles, non-manifold elements split), and the polygons
  // that could not be kept (they come back as triangles).
  std::vector<std::string> warnings;
};

class FrameSource;

class Encoder {
 public:
  // Reads frames from `input` a GOP at a time: memory depends on the GOP size
  // and the mesh, not on the number of frames.
  Result<std::vector<uint8_t>> Encode(FrameSource& input, EncodeReport* report = nullptr) const;
  // The same, written to `out` a few GOPs at a time (with --rate or --quality
  // the stream is never whole in memory).
  Status Encode(FrameSource& input, std::ostream& out, EncodeReport* report = nullptr) const;
  explicit Encoder(EncoderSettings settings = {}) : settings_(std::move(settings)) {}
  // `input`: any animation (it is validated and prepared: welded, repaired).
  Result<std::vector<uint8_t>> Encode(const Animation& input, EncodeReport* report = nullptr) const;
  Status Encode(const Animation& input, std::ostream& out, EncodeReport* report = nullptr) const;
  // One analysis (remeshing, transforms, coding), one stream per target rate.
  Result<std::vector<std::vector<uint8_t>>> EncodeRates(const Animation& input, const std::vector<double>& rates,
                                                        std::vector<EncodeReport>* reports = nullptr) const;

 private:
  // With a sink (one target), the stream goes there and the result holds an empty stream.
  Result<std::vector<std::vector<uint8_t>>> EncodeImpl(FrameSource& input, const std::vector<double>& targets,
                                                       std::vector<EncodeReport>* reports, std::ostream* sink = nullptr) const;
  Result<std::vector<std::vector<uint8_t>>> EncodeAuto(FrameSource& input, const std::vector<double>& targets,
                                                       std::vector<EncodeReport>* reports, std::ostream* sink = nullptr) const;
  EncoderSettings settings_;
};

}  // namespace meshwave
