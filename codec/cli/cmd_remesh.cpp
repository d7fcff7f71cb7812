// meshwave remesh IN OUT: the semiregular animation and its remeshing error.
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "file_output.h"
#include "meshwave/metrics.h"
#include "meshwave/prepare.h"
#include "meshwave/remesh.h"
#include "progress_bar.h"

namespace meshwave::cli {
namespace {

struct RemeshArgs {
  std::string input, output, tracking = "surface", maps_frame = "average";
  ReadOptions read;
  RemeshOptions remesh;
  double samples_per_triangle = 1.0;
  size_t frame_step = 1;
  bool json = false, no_error = false;
};

int RunRemesh(RemeshArgs& args) {
  Status out_ok = CheckAnimationOutput(args.output);
  if (!out_ok.ok()) return ReportError(out_ok);
  const auto start = std::chrono::steady_clock::now();
  Result<Animation> input = ReadAnimation(args.input, args.read);
  if (!input.ok()) return ReportError(input.status());
  PrepareReport prep;
  Result<Animation> prepared = PrepareAnimation(*input, {}, &prep);
  if (!prepared.ok()) return ReportError(Status(prepared.status().code(), args.input + ": " + prepared.status().message()));
  args.remesh.tracking = args.tracking == "affine" ? Tracking::kAffine : Tracking::kSurface;
  args.remesh.maps_on_average_frame = args.maps_frame == "average";
  RemeshReport rep;
  Result<Remeshed> r = RemeshAnimation(*prepared, args.remesh, &rep);
  if (!r.ok()) return ReportError(r.status());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!args.output.empty()) {
    Status s = WriteAnimation(r->animation, args.output);
    if (!s.ok()) return ReportError(s);
  }
  nlohmann::ordered_json j;
  j["input"] = args.input;
  j["frames"] = r->animation.frame_count();
  j["input_vertices"] = input->vertex_count;
  j["base_vertices"] = rep.base_vertices;
  j["base_triangles"] = rep.base_triangles;
  j["base_components"] = r->mesh.base_components;
  j["level_vertices"] = rep.level_vertices;
  j["semiregular_triangles"] = r->mesh.finest().size();
  j["located_outside"] = rep.located_outside;
  j["clamped_in_maps"] = rep.clamped_in_maps;
  j["collapses"] = rep.collapses;
  j["tracking"] = args.tracking;
  j["maps_frame"] = args.maps_frame;
  j["smoothing"] = args.remesh.smoothing_iterations;
  j["snapped_vertices"] = rep.snapped_vertices;
  j["seconds"] = {{"motion", rep.seconds_motion}, {"maps", rep.seconds_maps},
                  {"subdivision", rep.seconds_subdivision}, {"frames", rep.seconds_frames}, {"total", seconds}};
  if (!args.no_error) {
    // Surface distance between the semiregular frames and the input; KG and STED
    // after resampling the semiregular animation on the input's own vertices.
    AnimationErrorOptions eo;
    eo.sampling.samples_per_triangle = args.samples_per_triangle;
    eo.frame_step = args.frame_step;
    ProgressBar bar("measuring");
    eo.progress = bar.callback();
    Result<AnimationError> surface = CompareAnimations(*input, r->animation, eo);
    if (!surface.ok()) return ReportError(surface.status());
    Animation resampled = Unweld(ResampleOnInput(r->mesh, r->animation, *prepared));
    AnimationErrorOptions vo;
    vo.surface_distance = false;
    Result<AnimationError> vertex = CompareAnimations(*input, resampled, vo);
    if (!vertex.ok()) return ReportError(vertex.status());
    j["rms_percent_diag"] = *surface->rms_percent_diag;
    j["hausdorff_percent_diag"] = *surface->hausdorff_percent_diag;
    j["kg_percent"] = vertex->kg_percent ? nlohmann::ordered_json(*vertex->kg_percent) : nlohmann::ordered_json(nullptr);
    j["sted"] = vertex->sted ? nlohmann::ordered_json(*vertex->sted) : nlohmann::ordered_json(nullptr);
  }
  if (args.json) {
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    std::printf("base mesh   %u vertices, %u triangles, %u component(s)\n", rep.base_vertices, rep.base_triangles,
                r->mesh.base_components);
    std::printf("levels      ");
    for (uint32_t n : rep.level_vertices) std::printf("%u ", n);
    std::printf("vertices\n");
    if (!args.no_error)
      std::printf("error       RMS %.5f %%, max %.5f %% of the diagonal; KG %.5f %% after resampling\n",
                  j["rms_percent_diag"].get<double>(), j["hausdorff_percent_diag"].get<double>(),
                  j["kg_percent"].is_null() ? -1.0 : j["kg_percent"].get<double>());
    std::printf("time        motion %.2f s, MAPS %.2f s, subdivision %.2f s, frames %.2f s, total %.2f s\n",
                rep.seconds_motion, rep.seconds_maps, rep.seconds_subdivision, rep.seconds_frames, seconds);
  }
  return kExitOk;
}

}  // namespace

void RegisterRemesh(CLI::App& app, int* exit_code) {
  auto* cmd = app.add_subcommand("remesh", "Remesh an animation into a semiregular animation and report its error");
  auto args = std::make_shared<RemeshArgs>();
  cmd->add_option("input", args->input, "Input animation")->required();
  cmd->add_option("output", args->output, "Semiregular animation to write (.pc2/.mdd or a directory); optional");
  cmd->add_option("--levels", args->remesh.levels, "Subdivision levels")->check(CLI::Range(0u, 8u))->capture_default_str();
  cmd->add_option("--base-vertices", args->remesh.base_vertices, "Target base-mesh vertices (default: max(input vertices / 8, 128))");
  cmd->add_option("--max-simplification-error", args->remesh.max_simplification_error,
                  "Stop simplifying where a collapse's quadric error (squared distances to the merged faces' planes, "
                  "area-weighted over the mean face area) passes this share of the diagonal, squared (0: no bound)")
      ->capture_default_str();
  cmd->add_option("--tracking", args->tracking, "How frames follow the input")
      ->check(CLI::IsMember({"surface", "affine"}))
      ->capture_default_str();
  cmd->add_option("--motion-rings", args->remesh.motion.rings, "Affine motion: neighbourhood rings")->capture_default_str();
  cmd->add_option("--motion-regularization", args->remesh.motion.regularization,
                  "Affine motion: pull of the linear part towards the identity")
      ->capture_default_str();
  cmd->add_option("--maps-frame", args->maps_frame, "Geometry that MAPS simplifies")
      ->check(CLI::IsMember({"average", "first"}))
      ->capture_default_str();
  cmd->add_option("--smoothing", args->remesh.smoothing_iterations,
                  "Rounds of tangential relaxation of the semiregular vertices")
      ->capture_default_str();
  cmd->add_flag("!--no-snap", args->remesh.snap_input_vertices,
                "Do not move finest-level vertices onto the input vertices next to them");
  cmd->add_option("--threads", args->remesh.threads, "Worker threads (0 = all cores)")->capture_default_str();
  cmd->add_option("--samples-per-triangle", args->samples_per_triangle, "Surface-distance sampling density")->capture_default_str();
  cmd->add_option("--frame-step", args->frame_step, "Surface distance on every k-th frame only")->capture_default_str();
  cmd->add_flag("--no-error", args->no_error, "Skip measuring the remeshing error");
  cmd->add_flag("--json", args->json, "Print one JSON object");
  AddReadOptions(cmd, &args->read);
  cmd->callback([args, exit_code]() { *exit_code = RunRemesh(*args); });
}

}  // namespace meshwave::cli
