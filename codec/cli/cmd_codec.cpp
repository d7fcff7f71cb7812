// meshwave encode IN -o OUT.mwv, meshwave decode IN.mwv -o OUT.
#include <chrono>
#include <cstdio>
#include <map>
#include <fstream>
#include <iostream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "meshwave/decoder.h"
#include "meshwave/encoder.h"
#include "meshwave/frame_source.h"
#include "file_output.h"
#include "progress_bar.h"

namespace meshwave::cli {
namespace {

struct EncodeArgs {
  std::string input, output, mode = "auto", temporal = "97", spatial = "linear", tracking = "surface", frames, max_memory,
      size;
  ReadOptions read;
  EncoderSettings settings;
  bool json = false, no_original = false;
  std::vector<std::string> given;  // the mode-specific options on the command line (kModeOptions)
};

// Options that only some modes read, and the modes (bit m for mode m): after
// an encode, one given for none of the mode used gets a note.
struct ModeOption {
  const char* name;  // as CLI11 knows it
  unsigned modes;
  const char* what;
  const char* shown = nullptr;  // in the note, when not the name
};
constexpr unsigned kRemeshed = (1u << 2) | (1u << 3);
const ModeOption kModeOptions[] = {
    {"--levels", kRemeshed, "modes ii and iii (the remesh)"},
    {"--base-vertices", kRemeshed, "modes ii and iii (the remesh)"},
    {"--tracking", kRemeshed, "modes ii and iii (the remesh)"},
    {"--snap", kRemeshed, "modes ii and iii (the remesh)"},
    {"--location-bits", kRemeshed, "modes ii and iii (the map onto the remesh)"},
    {"--level-split", kRemeshed, "modes ii and iii (mode iv: --vertex-blocks)"},
    {"--spatial-filter", 1u << 3, "mode iii (mode iv predicts over its own hierarchy)"},
    {"--no-spatial-high-bands", 1u << 3, "mode iii"},
    {"--no-local-frames", 1u << 3, "mode iii (mode iv: --no-vertex-local-frames)"},
    {"--vertex-base", 1u << 4, "mode iv"},
    {"--vertex-blocks", 1u << 4, "mode iv"},
    {"--vertex-local-frames", 1u << 4, "mode iv", "--[no-]vertex-local-frames"},  // one option, both forms
};

int RunEncode(EncodeArgs& a) {
  EncoderSettings& s = a.settings;
  if (!a.frames.empty()) {
    Status st = ParseFrameRange(a.frames, &s.segment_first, &s.segment_end);
    if (!st.ok()) return ReportError(st);
  }
  if (!a.max_memory.empty()) {
    Result<uint64_t> m = ParseByteSize(a.max_memory);
    if (!m.ok()) return ReportError(Status(m.status().code(), "--max-memory: " + m.status().message()));
    s.max_memory = *m;
  }
  if (a.input == "-")
    return ReportError(Status(StatusCode::kInvalidArgument,
                              "-: encode reads its input from files (frames are read as each GOP needs them, some more than "
                              "once); save the animation to a file first"));
  // -o -: the stream goes to stdout as it is coded, and the report to stderr.
  const bool to_stdout = a.output == "-";
  if (to_stdout) {
    Status st = CheckBinaryStdout();
    if (!st.ok()) return ReportError(st);
  }
  Result<std::unique_ptr<FrameSource>> input = OpenFrameSource(a.input, a.read);
  if (!input.ok()) return ReportError(input.status());
  s.mode = a.mode == "i"    ? EncodeMode::kTemporal
           : a.mode == "ii" ? EncodeMode::kRemeshedTemporal
           : a.mode == "iv" ? EncodeMode::kVertexHierarchy
                            : EncodeMode::kSpatioTemporal;
  s.auto_mode = a.mode == "auto";
  s.temporal_filter = a.temporal == "haar" ? TemporalWavelet::kHaar : a.temporal == "97" ? TemporalWavelet::kCdf97 : TemporalWavelet::kLeGall53;
  s.spatial_filter = a.spatial == "loop" ? SpatialWavelet::kLoop : a.spatial == "linear" ? SpatialWavelet::kLinear : SpatialWavelet::kButterfly;
  s.remesh.tracking = a.tracking == "affine" ? Tracking::kAffine : Tracking::kSurface;
  s.original_connectivity = !a.no_original;
  ProgressBar bar("encoding");
  const uint32_t segment_frames =
      uint32_t((s.segment_end ? std::min<size_t>(s.segment_end, (*input)->frame_count()) : (*input)->frame_count()) - s.segment_first);
  bar.SetTotal(segment_frames, "frames");
  s.progress = bar.callback();
  // --size: the rate that gives that many bytes (bpvf counts every byte of the stream).
  std::string size_note;
  if (!a.size.empty()) {
    if (s.rate_bpvf > 0 || s.quality >= 0 || s.max_error > 0)
      return ReportError(Status(StatusCode::kInvalidArgument, "encode: give one of --size, --rate, --quality and --max-error"));
    Result<uint64_t> bytes = ParseByteSize(a.size);
    if (!bytes.ok()) return ReportError(Status(bytes.status().code(), "--size: " + bytes.status().message()));
    const double vertex_frames = double((*input)->shape().vertex_count) * double(segment_frames);
    if (*bytes == 0 || !(vertex_frames > 0))
      return ReportError(Status(StatusCode::kInvalidArgument, "--size " + a.size + ": must be above 0 bytes, for a nonempty input"));
    s.rate_bpvf = double(*bytes) * 8.0 / vertex_frames;
    char buf[160];
    std::snprintf(buf, sizeof buf, "--size %s is --rate %.4g for %u vertices x %u frames: ", a.size.c_str(), s.rate_bpvf,
                  (*input)->shape().vertex_count, segment_frames);
    size_note = buf;
  }
  EncodeReport rep;
  AtomicFile out;
  if (!to_stdout) {
    Status opened = out.Open(a.output);
    if (!opened.ok()) return ReportError(opened);
  }
  Status encoded = Encoder(s).Encode(**input, to_stdout ? std::cout : out.stream(), &rep);
  if (!encoded.ok()) return ReportError(Status(encoded.code(), a.input + ": " + size_note + encoded.message()));
  if (to_stdout) {
    std::cout.flush();
    if (!std::cout) return ReportError(Status(StatusCode::kIoError, "-o -: cannot write the stream to stdout"));
  } else {
    Status written = out.Commit();
    if (!written.ok()) return ReportError(written);
  }
  FILE* report = to_stdout ? stderr : stdout;
  nlohmann::ordered_json j;
  j["input"] = a.input;
  j["output"] = a.output;
  j["mode"] = a.mode;
  j["mode_used"] = ModeName(rep.mode);
  if (rep.kg_percent >= 0) j["kg_percent"] = rep.kg_percent;
  j["bytes"] = rep.bytes;
  j["bpvf"] = rep.bpvf;
  j["seconds"] = rep.seconds;
  j["seconds_remesh"] = rep.seconds_remesh;
  j["seconds_transform_coding"] = rep.seconds_transform_coding;
  j["seconds_allocation"] = rep.seconds_allocation;
  j["frames"] = rep.frames;
  j["input_vertices"] = rep.input_vertices;
  j["base_vertices"] = rep.base_vertices;
  j["period"] = rep.period;
  j["semiregular_vertices"] = rep.semiregular_vertices;
  j["bytes_header"] = rep.bytes_header;
  j["bytes_base"] = rep.bytes_base;
  j["bytes_original_connectivity"] = rep.bytes_original;
  j["bytes_attributes"] = rep.bytes_attributes;
  j["bytes_texture"] = rep.bytes_texture;
  j["bytes_gops"] = rep.bytes_gops;
  j["estimated_coding_rms_percent_diag"] = rep.estimated_coding_rms;
  if (rep.measured_rms >= 0) j["measured_rms_percent_diag"] = rep.measured_rms;
  j["peak_memory_bytes"] = rep.peak_memory_bytes;
  j["memory_budget_bytes"] = rep.memory_budget_bytes;
  j["gops_in_flight"] = rep.gops_in_flight;
  j["gops_coded_twice"] = rep.gops_coded_twice;
  j["gops_spilled"] = rep.gops_spilled;
  j["bytes_spilled"] = rep.bytes_spilled;
  if (rep.remesh_sample_frames) j["remesh_sample_frames"] = rep.remesh_sample_frames;
  if (s.segment_first || s.segment_end) j["segment"] = {s.segment_first, s.segment_first + rep.frames};
  j["warnings"] = rep.warnings;
  for (const std::string& w : rep.warnings) std::fprintf(stderr, "meshwave: warning: %s: %s\n", a.input.c_str(), w.c_str());
  for (const std::string& name : a.given)
    for (const ModeOption& m : kModeOptions)
      if (name == m.name && !(m.modes & (1u << rep.mode)))
        std::fprintf(stderr, "meshwave: note: %s is for %s; mode %s did not use it\n", m.shown ? m.shown : m.name, m.what,
                     ModeName(rep.mode));
  if (a.json) {
    std::fprintf(report, "%s\n", j.dump(2).c_str());
  } else {
    std::fprintf(report, "%s: %llu bytes, %.4f bpvf, mode %s, %.2f s (remeshing %.2f s)\n",
                 to_stdout ? "stdout" : a.output.c_str(),
                static_cast<unsigned long long>(rep.bytes), rep.bpvf, j["mode_used"].get<std::string>().c_str(), rep.seconds,
                rep.seconds_remesh);
  }
  return kExitOk;
}

struct DecodeArgs {
  std::string input, output, frames;
  DecodeOptions options;
  bool json = false, frame_by_frame = false;
};

int RunDecode(DecodeArgs& a) {
  Status out_ok = CheckAnimationOutput(a.output);
  if (!out_ok.ok()) return ReportError(out_ok);
  // "-": the stream from stdin, read whole (a player decodes as the bytes
  // come with the StreamDecoder or the C API).
  Result<std::vector<uint8_t>> read = ReadStream(a.input);
  if (!read.ok()) return ReportError(read.status());
  std::vector<uint8_t> bytes = std::move(*read);
  if (!a.frames.empty()) {
    uint32_t end = 0;
    Status st = ParseFrameRange(a.frames, &a.options.first_frame, &end);
    if (!st.ok()) return ReportError(st);
    if (end) a.options.frame_count = end - a.options.first_frame;
  }
  // FNV-1a 64 of the output's float32 positions and uint32 triangle indices
  // (little-endian bytes): what the conformance vectors record.
  auto fnv = [](uint64_t h, const void* p, size_t n) {
    const uint8_t* b = static_cast<const uint8_t*>(p);
    for (size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 0x100000001b3ull;
    return h;
  };
  auto hex = [](uint64_t h) {
    char buf[17];
    std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(h));
    return std::string(buf);
  };
  constexpr uint64_t kFnvOffset = 0xcbf29ce484222325ull;
  // A .pc2 output is written a frame at a time (one GOP in memory) as the
  // frames come: measured against a whole decode first, samba took 0.14-0.15 s
  // and 33 MB against 0.17-0.26 s and 54 MB, for the same bytes. It goes to a
  // ".partial" file beside, renamed only when every frame is in, so that a
  // failed decode leaves no half file and an existing output as it was.
  const std::string& out_path = a.output;
  const bool pc2 = out_path.size() > 4 && out_path.compare(out_path.size() - 4, 4, ".pc2") == 0;
  if (a.frame_by_frame && !pc2)
    return ReportError(Status(StatusCode::kInvalidArgument, "--frame-by-frame writes a .pc2 output only"));
  DecodeInfo info;
  Animation shape;
  size_t frames = 0;
  uint64_t pos_hash = kFnvOffset;
  double hash_seconds = 0;  // of the frames hashed as they come: the report's time, not the decode's
  if (out_path.empty()) {
    // Nothing to write: the frames are hashed as they come and dropped, one
    // GOP in memory (the 500,000 x 30 torus: 407 MB against 581 MB whole).
    const FrameCallback hash = [&](uint32_t, const float* p) {
      if (a.json) {
        const auto t0 = std::chrono::steady_clock::now();
        pos_hash = fnv(pos_hash, p, size_t(info.output_vertices) * 3 * sizeof(float));
        hash_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      }
      ++frames;
      return true;
    };
    Result<Animation> r = Decoder(a.options).DecodeFrames(bytes.data(), bytes.size(), hash, &info);
    if (!r.ok()) return ReportError(Status(r.status().code(), a.input + ": " + r.status().message()));
    shape = std::move(*r);
    shape.vertex_count = info.output_vertices;
    info.seconds = std::max(0.0, info.seconds - hash_seconds);
  } else if (pc2) {
    Pc2Writer writer;
    Status werr = Status::Ok();
    std::vector<float> frame0;
    const std::string partial = out_path + ".partial";
    const FrameCallback write = [&](uint32_t, const float* p) {
      const size_t n = size_t(info.output_vertices) * 3;
      if (frames == 0) {
        werr = writer.Open(partial, info.output_vertices);
        frame0.assign(p, p + n);
      }
      if (werr.ok()) werr = writer.Append(p);
      pos_hash = fnv(pos_hash, p, n * sizeof(float));
      ++frames;
      return werr.ok();
    };
    Result<Animation> r = Decoder(a.options).DecodeFrames(bytes.data(), bytes.size(), write, &info);
    Status fin = werr;
    if (fin.ok() && !r.ok()) fin = Status(r.status().code(), a.input + ": " + r.status().message());
    if (fin.ok()) fin = writer.Finish(r->frame_rate, r->start_time);
    if (fin.ok() && std::rename(partial.c_str(), out_path.c_str()) != 0)
      fin = Status(StatusCode::kIoError, out_path + ": cannot replace it with " + partial);
    if (!fin.ok()) {
      if (writer.frames() > 0) std::remove(partial.c_str());  // only the file this decode began
      return ReportError(fin);
    }
    shape = std::move(*r);
    Animation mesh = shape;  // the mesh of frame 0 beside the cache, as WriteAnimation writes it
    mesh.vertex_count = info.output_vertices;
    mesh.positions = std::move(frame0);
    std::string obj = out_path.substr(0, out_path.size() - 4) + ".obj";
    Status ws = WriteMeshFrame(mesh, 0, obj);
    if (!ws.ok()) return ReportError(ws);
    shape.vertex_count = info.output_vertices;
  } else {
    Result<Animation> anim = Decoder(a.options).Decode(bytes, &info);
    if (!anim.ok()) return ReportError(Status(anim.status().code(), a.input + ": " + anim.status().message()));
    if (!a.output.empty()) {
      Status s = WriteAnimation(*anim, a.output);
      if (!s.ok()) return ReportError(s);
    }
    frames = anim->frame_count();
    pos_hash = fnv(kFnvOffset, anim->positions.data(), anim->positions.size() * sizeof(float));
    std::vector<float>().swap(anim->positions);
    shape = std::move(*anim);
  }
  // A level past the finest is decoded as the finest (DecodeOptions::lod): say so.
  if (a.options.lod > int(info.levels))
    std::fprintf(stderr, "meshwave: note: %s has levels 0-%u; --lod %d decoded level %u\n", a.input.c_str(), info.levels,
                 a.options.lod, info.levels);
  // A stream cut short (a download or a pipe that stopped) decodes as the
  // prefix it is, coarser: say so, unless --bytes asked for a prefix.
  if (!info.complete && a.options.max_bytes == 0)
    std::fprintf(stderr,
                 "meshwave: note: %s ends after %zu bytes, before its END_ chunk: decoded the prefix it holds, coarser "
                 "than the whole stream\n",
                 a.input.c_str(), bytes.size());
  // A frame range past the end is decoded to the end (DecodeOptions::frame_count): say so.
  const uint64_t asked_end = uint64_t(a.options.first_frame) + a.options.frame_count;
  if (a.options.frame_count && asked_end > info.frames_in_stream)
    std::fprintf(stderr, "meshwave: note: %s has frames 0-%u; --frames %u:%llu decoded frames %u:%u\n", a.input.c_str(),
                 info.frames_in_stream - 1, a.options.first_frame, static_cast<unsigned long long>(asked_end),
                 a.options.first_frame, info.frames_in_stream);
  nlohmann::ordered_json j;
  j["input"] = a.input;
  j["frames"] = frames;
  j["vertices"] = shape.vertex_count;
  j["triangles"] = shape.triangles.size();
  j["bytes"] = bytes.size();
  j["bytes_read"] = info.bytes_read;
  j["gops"] = info.gops_decoded;
  j["levels"] = info.levels;
  j["level_vertices"] = info.level_vertices;
  j["seconds"] = info.seconds;
  j["stage_seconds"] = {{"headers", info.stages.headers},      {"coefficients", info.stages.coefficients},
                        {"temporal", info.stages.temporal},    {"spatial", info.stages.spatial},
                        {"output", info.stages.output}};
  j["complete"] = info.complete;
  j["positions_fnv1a64"] = hex(pos_hash);
  j["triangles_fnv1a64"] = hex(fnv(kFnvOffset, shape.triangles.data(), shape.triangles.size() * sizeof(Triangle)));
  j["vertex_frames_per_second"] = info.seconds > 0 ? double(shape.vertex_count) * double(frames) / info.seconds : 0.0;
  j["written_frame_by_frame"] = pc2;
  j["attributes"] = nlohmann::ordered_json::array();
  for (const VertexAttribute& at : shape.attributes)
    j["attributes"].push_back({{"name", at.name}, {"components", at.components},
                               {"values_fnv1a64", hex(fnv(kFnvOffset, at.values.data(), at.values.size() * sizeof(float)))}});
  // Every attribute's name and float32 values, in order: what the conformance vectors record.
  uint64_t attr_hash = kFnvOffset;
  for (const VertexAttribute& at : shape.attributes) {
    attr_hash = fnv(attr_hash, at.name.data(), at.name.size());
    attr_hash = fnv(attr_hash, at.values.data(), at.values.size() * sizeof(float));
  }
  j["attributes_fnv1a64"] = hex(attr_hash);
  // The faces (POLY, format-spec 4.9): each face's corner count, in order, as
  // uint32 (empty when every face is a triangle); with the triangles' hash it
  // pins the faces, face i being the next (corners - 2) triangles.
  j["faces"] = shape.polygon_corners.empty() ? shape.triangles.size() : shape.polygon_corners.size();
  j["faces_fnv1a64"] = hex(fnv(kFnvOffset, shape.polygon_corners.data(), shape.polygon_corners.size() * sizeof(uint32_t)));
  j["texture_bytes"] = shape.texture.bytes.size();
  // The input's parts and their materials (format-spec 4.8).
  j["parts"] = nlohmann::ordered_json::array();
  for (const InputPart& p : shape.parts)
    j["parts"].push_back({{"name", p.name}, {"first_vertex", p.first_vertex}, {"vertex_count", p.vertex_count},
                          {"first_triangle", p.first_triangle}, {"triangle_count", p.triangle_count}, {"material", p.material}});
  j["materials"] = nlohmann::ordered_json::array();
  static const char* const kAlpha[] = {"OPAQUE", "MASK", "BLEND"};
  for (const Material& m : shape.materials)
    j["materials"].push_back({{"name", m.name}, {"base_color", m.base_color}, {"metallic", m.metallic}, {"roughness", m.roughness},
                              {"emissive", m.emissive}, {"alpha_mode", kAlpha[uint8_t(m.alpha_mode) <= 2 ? uint8_t(m.alpha_mode) : 0]},
                              {"alpha_cutoff", m.alpha_cutoff}, {"double_sided", m.double_sided},
                              {"base_color_texture", m.base_color_texture}});
  if (a.json)
    std::printf("%s\n", j.dump(2).c_str());
  else
    std::printf("%zu frames of %u vertices in %.3f s (%llu of %zu bytes read)\n", frames, shape.vertex_count, info.seconds,
                static_cast<unsigned long long>(info.bytes_read), bytes.size());
  return kExitOk;
}

}  // namespace

void RegisterCodec(CLI::App& app, int* exit_code) {
  auto* enc = app.add_subcommand("encode", "Compress an animation into a .mwv stream");
  auto ea = std::make_shared<EncodeArgs>();
  enc->add_option("input", ea->input, "Input animation")->required();
  enc->add_option("-o,--output", ea->output, "Output .mwv file (-: stdout, as the stream is coded; the report goes to stderr)")
      ->required();
  enc->add_option("--rate", ea->settings.rate_bpvf, "Target rate in bits per input vertex per frame");
  enc->add_option("--size", ea->size, "Target stream size in bytes (64k, 2M: powers of 1024), as the --rate that gives it");
  enc->add_option("--max-error", ea->settings.max_error, "Target RMS surface distance, % of the bounding-box diagonal");
  enc->add_option("--quality", ea->settings.quality,
                  "0-100, higher is better: one rate-distortion slope in every GOP (no pass over the whole sequence)")
      ->check(CLI::Range(0.0, 100.0));
  enc->add_option("--frames", ea->frames,
                  "Encode only the GOPs of frames A:B (GOP boundaries) as a segment; join segments with meshwave concat");
  enc->add_flag("!--no-spill", ea->settings.spill,
                "Code GOPs a second time rather than keep pass bytes that do not fit in memory in a temporary file");
  enc->add_option("--max-memory", ea->max_memory,
                  "Memory the encode may use (e.g. 2G, 500M); default: three quarters of the machine's");
  enc->add_option("--mode", ea->mode,
                  "i: temporal wavelet, ii: temporal after remeshing, iii: spatio-temporal after remeshing, "
                  "iv: spatio-temporal over a vertex hierarchy of the input mesh, "
                  "auto: iv and i (and iii with --auto-remesh), keeping the lower KG error")
      ->check(CLI::IsMember({"i", "ii", "iii", "iv", "auto"}))
      ->capture_default_str();
  enc->add_flag("--auto-remesh", ea->settings.auto_remeshed_mode, "--mode auto also tries mode iii");
  enc->add_option("--gop", ea->settings.gop, "Frames per independently decodable group")->check(CLI::Range(1u, 1024u))->capture_default_str();
  enc->add_option("--period", ea->settings.period,
                  "Frames repeat every N frames: code the repeats against the first cycle of each GOP (auto: find N, 0: never)")
      ->transform(CLI::Transformer(std::map<std::string, int>{{"auto", -1}}))
      ->check(CLI::Range(-1, 65535))
      ->default_str("auto");
  enc->add_option("--temporal-levels", ea->settings.temporal_levels, "Temporal levels (0: log2 of the GOP)")->capture_default_str();
  enc->add_option("--levels", ea->settings.remesh.levels, "Subdivision levels")->check(CLI::Range(0u, 8u))->capture_default_str();
  enc->add_option("--base-vertices", ea->settings.remesh.base_vertices, "Target base-mesh vertices");
  enc->add_option("--temporal-filter", ea->temporal, "Temporal wavelet")->check(CLI::IsMember({"haar", "53", "97"}))->capture_default_str();
  enc->add_option("--spatial-filter", ea->spatial, "Spatial wavelet")->check(CLI::IsMember({"butterfly", "loop", "linear"}))->capture_default_str();
  enc->add_flag("!--no-spatial-high-bands", ea->settings.spatial_high_bands,
                "Mode iii: spatial transform of the low band only, as in the paper (default: every band)");
  enc->add_option("--vertex-base", ea->settings.vertex_base_vertices,
                  "Mode iv: simplify the input mesh down to this many vertices")->capture_default_str();
  enc->add_option("--vertex-blocks", ea->settings.vertex_level_blocks,
                  "Mode iv: finest levels with zerotree blocks of their own (--lod reads less)")->capture_default_str();
  enc->add_flag("--vertex-local-frames,!--no-vertex-local-frames", ea->settings.vertex_local_frames,
               "Mode iv: details in the local frame of their coarser fan (default) or in x, y, z");
  enc->add_option("--level-split", ea->settings.level_split,
                  "Levels 0..K share one block, finer levels get their own (--lod reads less); -1: one block for all")
      ->check(CLI::Range(-1, 8))->capture_default_str();
  enc->add_flag("!--no-local-frames", ea->settings.local_frames, "Low-band details in x, y, z rather than the local frame");
  enc->add_option("--reconstruction-offset", ea->settings.reconstruction_offset, "Where in its interval a coefficient is rebuilt")
      ->check(CLI::Range(0.0, 0.99))->capture_default_str();
  enc->add_flag("--snap", ea->settings.remesh.snap_input_vertices,
                "Move semiregular vertices onto the input vertices next to them (measured: pays at 16 bpvf, at 8 only on chickenCrossing)");
  enc->add_option("--tracking", ea->tracking, "How remeshed frames follow the input")->check(CLI::IsMember({"surface", "affine"}))->capture_default_str();
  enc->add_option("--precision", ea->settings.precision_bits, "Finest quantizer step: diagonal / 2^N")->check(CLI::Range(4u, 24u))->capture_default_str();
  enc->add_option("--location-bits", ea->settings.location_bits, "Map precision inside a finest face")->check(CLI::Range(0u, 16u))->capture_default_str();
  enc->add_flag("--no-original-connectivity", ea->no_original, "Do not store the input's connectivity and map");
  enc->add_option("--attribute-bits", ea->settings.attribute_bits,
                  "Bits per component of the input's vertex attributes (glTF TEXCOORD_n, COLOR_0); 0: float32 as is")
      ->check(CLI::Range(0u, 24u))->capture_default_str();
  enc->add_flag("--keep-triangle-order", ea->settings.keep_triangle_order,
                "Keep the input's triangle order and first corners (about 10 bits a triangle; "
                "by default they come in Draco's order)");
  enc->add_flag("--texture", ea->settings.texture, "Also carry the input's base color texture (glTF), for players and glTF output");
  enc->add_flag("--no-attributes", [ea](int64_t) { ea->settings.attributes = false; },
                "Do not carry the input's vertex attributes (UVs, colours) nor its texture");
  enc->add_option("--threads", ea->settings.threads, "Worker threads (0 = all cores)")->capture_default_str();
  enc->add_flag("--json", ea->json, "Print one JSON object");
  AddReadOptions(enc, &ea->read);
  enc->callback([ea, exit_code, enc]() {
    for (const ModeOption& m : kModeOptions)
      if (enc->count(m.name)) ea->given.push_back(m.name);
    *exit_code = RunEncode(*ea);
  });

  auto* dec = app.add_subcommand("decode", "Decode a .mwv stream");
  auto da = std::make_shared<DecodeArgs>();
  dec->add_option("input", da->input, "Input .mwv file (-: stdin)")->required();
  dec->add_option("-o,--output", da->output, "Animation to write (.pc2/.mdd, .glb/.gltf, or a directory of .obj/.ply/.off); optional");
  dec->add_flag("--original-connectivity", da->options.original_connectivity, "Output on the input's connectivity");
  dec->add_option("--frames", da->frames, "Frame range A:B (B excluded)");
  dec->add_option("--temporal-level", da->options.temporal_level, "Every 2^k-th frame")->capture_default_str();
  dec->add_option("--lod", da->options.lod, "Semiregular level (0 = base mesh; default finest)");
  dec->add_option("--bytes", da->options.max_bytes, "Decode only this prefix of the stream");
  dec->add_option("--threads", da->options.threads, "Worker threads (0 = all cores)")->capture_default_str();
  dec->add_flag("--json", da->json, "Print one JSON object");
  dec->add_flag("--frame-by-frame", da->frame_by_frame,
                "Write the .pc2 output a frame at a time, one GOP in memory (what a .pc2 output always does; "
                "an error with any other output)");
  dec->callback([da, exit_code]() { *exit_code = RunDecode(*da); });
}

}  // namespace meshwave::cli
