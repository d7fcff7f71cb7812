// meshwave generate OUT: writes the project's own procedural sample animation.
#include "commands.h"
#include "file_output.h"
#include "meshwave/procedural.h"

namespace meshwave::cli {

void RegisterGenerate(CLI::App& app, int* exit_code) {
  auto* cmd = app.add_subcommand("generate", "Write the procedural sample animation (a waving torus)");
  struct Args {
    std::string output;
    uint32_t frames = 60, major = 64, minor = 24, parts = 1;
    bool attributes = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("output", args->output, "NAME.pc2 / NAME.mdd (mesh beside it), NAME.glb / NAME.gltf, or a directory")->required();
  cmd->add_flag("--attributes", args->attributes,
                "A textured torus: UV seams, TEXCOORD_0 and COLOR_0 (written by the glTF writer)");
  cmd->add_option("--parts", args->parts,
                 "N tori side by side, each an input part with its material (glTF outputs keep them), as a glTF asset's primitives")
      ->check(CLI::Range(1u, 1024u));
  cmd->add_option("--frames", args->frames, "Frames at 30 fps")->check(CLI::Range(2u, 100000u))->capture_default_str();
  cmd->add_option("--major", args->major, "Grid steps around the ring")->check(CLI::Range(3u, 4096u))->capture_default_str();
  cmd->add_option("--minor", args->minor, "Grid steps around the tube")->check(CLI::Range(3u, 4096u))->capture_default_str();
  cmd->callback([args, exit_code]() {
    if (args->parts > 1 && args->attributes) {
      *exit_code = ReportError(Status(StatusCode::kInvalidArgument, "--parts and --attributes: one or the other"));
      return;
    }
    const Animation torus = args->parts > 1   ? MakeTorusParts(args->parts, args->major, args->minor, args->frames)
                            : args->attributes ? MakeTexturedTorus(args->major, args->minor, args->frames)
                                               : MakeWavingTorus(args->major, args->minor, args->frames);
    Status s = CheckAnimationOutput(args->output);
    if (s.ok()) s = WriteAnimation(torus, args->output);
    *exit_code = s.ok() ? kExitOk : ReportError(s);
  });
}

}  // namespace meshwave::cli
