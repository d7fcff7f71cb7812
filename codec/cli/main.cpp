// The meshwave command: info, convert, eval, generate.
#include <cstdio>

#include "commands.h"

namespace meshwave::cli {

void AddReadOptions(CLI::App* command, ReadOptions* options, const std::string& prefix) {
  command->add_option("--" + prefix + "mesh", options->mesh_path, "Point caches: the mesh to use (default: NAME.obj/.ply/.off beside the cache)");
  command->add_option("--" + prefix + "fps", options->gltf_fps, "glTF: baking rate in frames per second (default: the rate the clip records, as meshwave's glTF output does, else 30)");
  command->add_option("--" + prefix + "clip", options->gltf_clip, "glTF: animation index or name, or 'all' to play every clip together (default: the first)");
  command->add_option("--" + prefix + "node", options->gltf_node, "glTF: bake only this node's mesh (default: every mesh node of the scene)");
}

int ReportError(const Status& status) {
  std::fprintf(stderr, "meshwave: %s\n", status.ToString().c_str());
  switch (status.code()) {
    case StatusCode::kInvalidArgument: return kExitBadUsage;
    default: return kExitBadInput;
  }
}

}  // namespace meshwave::cli

int main(int argc, char** argv) {
  using namespace meshwave::cli;
  CLI::App app{"meshwave: compression of mesh animations"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "meshwave 0.1.0");
  int exit_code = kExitOk;
  RegisterInfo(app, &exit_code);
  RegisterConvert(app, &exit_code);
  RegisterEval(app, &exit_code);
  RegisterGenerate(app, &exit_code);
  RegisterRemesh(app, &exit_code);
  RegisterCodec(app, &exit_code);
  RegisterConcat(app, &exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitBadUsage;
  }
  return exit_code;
}
