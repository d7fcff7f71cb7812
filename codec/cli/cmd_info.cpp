// meshwave info IN: counts, topology, bounding box and motion of an animation.
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "meshwave/frame_source.h"
#include "meshwave/prepare.h"
#include "meshwave/topology.h"
#include "progress_bar.h"
#include "stream_info.h"

namespace meshwave::cli {
namespace {

using nlohmann::ordered_json;

ordered_json TopologyJson(const TopologyStats& t) {
  return ordered_json{{"vertices", t.vertices},
                      {"isolated_vertices", t.isolated_vertices},
                      {"edges", t.edges},
                      {"triangles", t.triangles},
                      {"components", t.components},
                      {"boundary_edges", t.boundary_edges},
                      {"boundary_loops", t.boundary_loops},
                      // Genus is defined for manifolds only.
                      {"genus", t.non_manifold_edges || t.non_manifold_vertices ? ordered_json(nullptr) : ordered_json(t.genus)},
                      {"euler_characteristic", t.euler_characteristic},
                      {"non_manifold_edges", t.non_manifold_edges},
                      {"non_manifold_vertices", t.non_manifold_vertices}};
}

// Displacement from frame 0 and frame-to-frame speed, in % of the frame-0 diagonal.
ordered_json MotionJson(const Animation& a, double diagonal) {
  double max_disp = 0, sum_disp = 0, sum_step = 0;
  const size_t frames = a.frame_count();
  for (size_t f = 1; f < frames; ++f)
    for (uint32_t v = 0; v < a.vertex_count; ++v) {
      double d0 = 0, d1 = 0;
      for (int k = 0; k < 3; ++k) {
        double e0 = double(a.vertex(f, v)[k]) - a.vertex(0, v)[k];
        double e1 = double(a.vertex(f, v)[k]) - a.vertex(f - 1, v)[k];
        d0 += e0 * e0;
        d1 += e1 * e1;
      }
      max_disp = std::max(max_disp, std::sqrt(d0));
      sum_disp += std::sqrt(d0);
      sum_step += std::sqrt(d1);
    }
  const double pairs = frames > 1 ? double(frames - 1) * a.vertex_count : 1.0;
  return ordered_json{{"max_displacement_percent_diag", 100 * max_disp / diagonal},
                      {"mean_displacement_percent_diag", 100 * sum_disp / pairs / diagonal},
                      {"mean_step_percent_diag", 100 * sum_step / pairs / diagonal}};
}

void PrintText(const ordered_json& j) {
  std::printf("input        %s\n", j["input"].get<std::string>().c_str());
  std::printf("frames       %zu at %.6g fps%s, %.6g s\n", j["frames"].get<size_t>(), j["frame_rate"].get<double>(),
              j["frame_rate_known"].get<bool>() ? "" : " (assumed: the format stores none)", j["duration_s"].get<double>());
  for (const char* which : {"input_mesh", "prepared_mesh"}) {
    if (!j.contains(which)) continue;
    const ordered_json& t = j[which];
    // "vertices" counts those in a triangle; the isolated ones are said apart.
    const unsigned isolated = t["isolated_vertices"].get<unsigned>();
    const std::string isolated_text = isolated ? " (and " + std::to_string(isolated) + " isolated, in no triangle)" : "";
    std::printf("%-12s %u vertices%s, %u triangles, %u edges, %u component(s), %u boundary loop(s), genus %s, "
                "%u non-manifold edge(s), %u non-manifold vertex(es)\n",
                which == std::string("input_mesh") ? "mesh" : "prepared", t["vertices"].get<unsigned>(), isolated_text.c_str(),
                t["triangles"].get<unsigned>(), t["edges"].get<unsigned>(), t["components"].get<unsigned>(),
                t["boundary_loops"].get<unsigned>(), t["genus"].is_null() ? std::string("n/a (non-manifold)").c_str() : std::to_string(t["genus"].get<long long>()).c_str(), t["non_manifold_edges"].get<unsigned>(),
                t["non_manifold_vertices"].get<unsigned>());
  }
  if (j["polygons"].get<unsigned>() > 0)
    std::printf("polygons     %u faces of more than 3 corners, fanned into the triangles above (kept whole by the OBJ, "
                "PLY and OFF writers and by decode --original-connectivity)\n",
                j["polygons"].get<unsigned>());
  if (j.contains("preparation")) {
    const ordered_json& p = j["preparation"];
    std::printf("preparation  %u vertices welded, %u split (non-manifold repair), %u triangles dropped\n",
                p["welded_vertices"].get<unsigned>(), p["split_vertices"].get<unsigned>(),
                p["dropped_triangles"].get<unsigned>());
  }
  const ordered_json& b = j["bounding_box_frame0"];
  std::printf("bbox frame0  [%g %g %g] - [%g %g %g], diagonal %g\n", b["min"][0].get<double>(), b["min"][1].get<double>(),
              b["min"][2].get<double>(), b["max"][0].get<double>(), b["max"][1].get<double>(), b["max"][2].get<double>(),
              b["diagonal"].get<double>());
  const ordered_json& m = j["motion"];
  std::printf("motion       max %.4g %%, mean %.4g %% of the diagonal from frame 0; mean step %.4g %% per frame\n",
              m["max_displacement_percent_diag"].get<double>(), m["mean_displacement_percent_diag"].get<double>(),
              m["mean_step_percent_diag"].get<double>());
  for (const auto& p : j["parts"]) std::printf("part         %s\n", p.get<std::string>().c_str());
  for (const auto& at : j["attributes"])
    std::printf("attribute    %s, %d components per vertex\n", at["name"].get<std::string>().c_str(), at["components"].get<int>());
  if (!j["texture"].is_null())
    std::printf("texture      %s, %zu bytes (carried with encode --texture)\n", j["texture"]["mime_type"].get<std::string>().c_str(),
                j["texture"]["bytes"].get<size_t>());
  for (const auto& w : j["warnings"]) std::printf("warning      %s\n", w.get<std::string>().c_str());
  for (const auto& e : j["errors"]) std::printf("error        %s\n", e.get<std::string>().c_str());
}

// --counts: what the file's header says, no frame read (for scripts that split work).
int RunCounts(const std::string& path, const ReadOptions& read, bool json) {
  Result<std::unique_ptr<FrameSource>> src = OpenFrameSource(path, read);
  if (!src.ok()) return ReportError(src.status());
  const Animation& shape = (*src)->shape();
  if (json) {
    ordered_json j;
    j["input"] = path;
    j["frames"] = (*src)->frame_count();
    j["vertices"] = shape.vertex_count;
    j["triangles"] = shape.triangles.size();
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    std::printf("%zu %u %zu\n", (*src)->frame_count(), shape.vertex_count, shape.triangles.size());
  }
  return kExitOk;
}

int RunInfo(const std::string& path, ReadOptions read, bool json) {
  ProgressBar bar("reading");
  read.progress = bar.callback();
  Result<Animation> anim = ReadAnimation(path, read);
  if (!anim.ok()) return ReportError(anim.status());
  const Animation& a = *anim;
  ordered_json j;
  j["input"] = path;
  j["frames"] = a.frame_count();
  j["frame_rate"] = a.frame_rate;
  j["frame_rate_known"] = a.frame_rate_known;
  j["duration_s"] = a.frame_count() > 1 ? double(a.frame_count() - 1) / a.frame_rate : 0.0;
  j["input_mesh"] = TopologyJson(ComputeTopology(a.vertex_count, a.triangles));
  j["polygons"] = a.polygon_count();  // faces of more than 3 corners (fanned into the triangles above)
  ValidateOptions vopt;
  vopt.min_frames = 1;  // info describes single meshes too
  ValidationReport report = ValidateAnimation(a, vopt);
  j["warnings"] = report.warnings;
  j["errors"] = report.errors;
  if (report.ok()) {
    PrepareOptions popt;
    popt.validate = vopt;
    PrepareReport prep;
    Result<Animation> prepared = PrepareAnimation(a, popt, &prep);
    if (prepared.ok()) {
      j["prepared_mesh"] = TopologyJson(ComputeTopology(prepared->vertex_count, prepared->triangles));
      j["preparation"] = {{"welded_vertices", prep.welded_vertices},
                          {"split_vertices", prep.split_vertices},
                          {"dropped_triangles", prep.dropped_triangles}};
    } else {
      j["errors"].push_back(prepared.status().message());
    }
  }
  BoundingBox box = FrameBoundingBox(a, 0);
  j["bounding_box_frame0"] = {{"min", box.min}, {"max", box.max}, {"diagonal", box.diagonal()}};
  j["motion"] = MotionJson(a, box.diagonal() > 0 ? box.diagonal() : 1.0);
  j["parts"] = ordered_json::array();
  for (const InputPart& p : a.parts)
    j["parts"].push_back(p.name + ": " + std::to_string(p.vertex_count) + " vertices, " + std::to_string(p.triangle_count) +
                         " triangles" +
                         (p.material >= 0 && size_t(p.material) < a.materials.size()
                              ? ", material '" + a.materials[size_t(p.material)].name + "'"
                              : std::string()));
  // What the ATTR chunk would carry (format-spec 4.7).
  j["attributes"] = ordered_json::array();
  for (const VertexAttribute& at : a.attributes) j["attributes"].push_back({{"name", at.name}, {"components", at.components}});
  j["texture"] = a.texture.empty() ? ordered_json() : ordered_json{{"mime_type", a.texture.mime_type}, {"bytes", a.texture.bytes.size()}};
  if (json) std::printf("%s\n", j.dump(2).c_str());
  else PrintText(j);
  return j["errors"].empty() ? kExitOk : kExitBadInput;
}

}  // namespace

void RegisterInfo(CLI::App& app, int* exit_code) {
  auto* cmd = app.add_subcommand("info", "Describe an animation (counts, topology, bounding box, motion) or a .mwv stream");
  struct Args {
    std::string input;
    ReadOptions read;
    bool json = false, counts = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("input", args->input,
                  "Animation (directory or glob of OBJ/PLY/OFF, .pc2/.mdd, .gltf/.glb) or .mwv stream (-: a stream from stdin)")
      ->required();
  AddReadOptions(cmd, &args->read);
  cmd->add_flag("--json", args->json, "Print one JSON object");
  cmd->add_flag("--counts", args->counts,
                "Only frames, vertices and triangles, from the file's header (point caches and sequences: no frame read)");
  cmd->callback([args, exit_code]() {
    if (args->input == "-" || IsStreamFile(args->input)) {  // "-": a .mwv stream from stdin
      *exit_code = RunStreamInfo(args->input, args->json);
      return;
    }
    *exit_code = args->counts ? RunCounts(args->input, args->read, args->json) : RunInfo(args->input, args->read, args->json);
  });
}

}  // namespace meshwave::cli
