// meshwave eval REF TEST: distortion of TEST against REF.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "meshwave/metrics.h"
#include "meshwave/topology.h"
#include "progress_bar.h"

namespace meshwave::cli {
namespace {

struct EvalArgs {
  std::string ref, test;
  ReadOptions ref_read, test_read;
  AnimationErrorOptions metrics;
  bool json = false, per_frame = false;
  int ref_frame = -1, test_frame = -1;  // compare one frame of each instead of the whole sequences
};

nlohmann::ordered_json Optional(const std::optional<double>& v) {
  return v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(nullptr);
}

int RunEval(EvalArgs& args) {
  Result<Animation> ref = ReadAnimation(args.ref, args.ref_read);
  if (!ref.ok()) return ReportError(ref.status());
  Result<Animation> test = ReadAnimation(args.test, args.test_read);
  if (!test.ok()) return ReportError(test.status());
  if ((args.ref_frame >= 0) != (args.test_frame >= 0))
    return ReportError(Status(StatusCode::kInvalidArgument, "--ref-frame and --test-frame go together"));
  if (args.ref_frame >= 0) {
    if (size_t(args.ref_frame) >= ref->frame_count() || size_t(args.test_frame) >= test->frame_count())
      return ReportError(Status(StatusCode::kInvalidArgument, "frame out of range: the reference has " +
                                                                  std::to_string(ref->frame_count()) + " frames, the test " +
                                                                  std::to_string(test->frame_count())));
    *ref = ExtractFrames(*ref, size_t(args.ref_frame), 1);
    *test = ExtractFrames(*test, size_t(args.test_frame), 1);
  }
  if (ref->frame_count() != test->frame_count())
    return ReportError(Status(StatusCode::kInvalidData, args.test + " has " + std::to_string(test->frame_count()) +
                                                            " frames, the reference " + args.ref + " has " +
                                                            std::to_string(ref->frame_count())));
  // Codecs (Draco, meshwave's decoder) return the same triangles in their own
  // order and rotation: STED then uses the reference's list.
  if (test->vertex_count == ref->vertex_count && SameTriangleSet(test->triangles, ref->triangles))
    test->triangles = ref->triangles;
  const auto start = std::chrono::steady_clock::now();
  ProgressBar bar("evaluating");
  args.metrics.progress = bar.callback();
  Result<AnimationError> err = CompareAnimations(*ref, *test, args.metrics);
  if (!err.ok()) return ReportError(err.status());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  nlohmann::ordered_json j;
  j["frames"] = err->frames;
  j["rms_percent_diag"] = Optional(err->rms_percent_diag);
  j["hausdorff_percent_diag"] = Optional(err->hausdorff_percent_diag);
  j["kg_percent"] = Optional(err->kg_percent);
  j["sted"] = Optional(err->sted);
  j["sted_spatial"] = Optional(err->sted_spatial);
  j["sted_temporal"] = Optional(err->sted_temporal);
  j["diagonal"] = err->diagonal;
  j["seconds"] = seconds;
  if (args.per_frame) {
    j["per_frame"] = nlohmann::ordered_json::array();
    for (const FrameError& f : err->per_frame)
      j["per_frame"].push_back({{"rms_percent_diag", f.rms_percent_diag}, {"hausdorff_percent_diag", f.hausdorff_percent_diag}});
  }
  if (args.json) {
    std::printf("%s\n", j.dump(2).c_str());
    return kExitOk;
  }
  auto show = [](const nlohmann::ordered_json& v) { return v.is_null() ? std::string("n/a") : std::to_string(v.get<double>()); };
  std::printf("frames                 %zu\n", err->frames);
  std::printf("surface RMS            %s %% of diagonal (RMS over frames)\n", show(j["rms_percent_diag"]).c_str());
  std::printf("surface Hausdorff      %s %% of diagonal (max over frames)\n", show(j["hausdorff_percent_diag"]).c_str());
  std::printf("KG error               %s %%\n", show(j["kg_percent"]).c_str());
  std::printf("STED                   %s (spatial %s, temporal %s)\n", show(j["sted"]).c_str(),
              show(j["sted_spatial"]).c_str(), show(j["sted_temporal"]).c_str());
  std::printf("time                   %.3f s\n", seconds);
  return kExitOk;
}

}  // namespace

void RegisterEval(CLI::App& app, int* exit_code) {
  auto* cmd = app.add_subcommand("eval", "Distortion of TEST against REF: surface distance, KG error, STED");
  auto args = std::make_shared<EvalArgs>();
  cmd->add_option("reference", args->ref, "Reference animation")->required();
  cmd->add_option("test", args->test, "Test animation (same frame count)")->required();
  AddReadOptions(cmd, &args->ref_read);
  AddReadOptions(cmd, &args->test_read, "test-");
  cmd->add_option("--samples-per-triangle", args->metrics.sampling.samples_per_triangle,
                  "Area-uniform surface samples per triangle, on average, besides the vertices")
      ->capture_default_str();
  cmd->add_option("--frame-step", args->metrics.frame_step, "Surface distance on every k-th frame only")->capture_default_str();
  cmd->add_option("--threads", args->metrics.threads, "Worker threads (0 = all cores)")->capture_default_str();
  cmd->add_option("--sted-rings", args->metrics.sted.neighbourhood_rings, "STED spatial neighbourhood in rings")->capture_default_str();
  cmd->add_option("--ref-frame", args->ref_frame, "Compare only this frame of the reference (with --test-frame)");
  cmd->add_option("--test-frame", args->test_frame, "Compare only this frame of the test (with --ref-frame)");
  cmd->add_flag("--json", args->json, "Print one JSON object");
  cmd->add_flag("--per-frame", args->per_frame, "Include per-frame surface distances in the JSON");
  cmd->callback([args, exit_code]() { *exit_code = RunEval(*args); });
}

}  // namespace meshwave::cli
