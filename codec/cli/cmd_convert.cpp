// meshwave convert IN OUT: between the supported formats.
#include <cstdio>

#include "commands.h"
#include "file_output.h"
#include "meshwave/prepare.h"
#include "progress_bar.h"

namespace meshwave::cli {
namespace {

struct ConvertArgs {
  std::string input, output, format = "obj";
  ReadOptions read;
  bool prepared = false;
};

int RunConvert(const ConvertArgs& args) {
  Status out_ok = CheckAnimationOutput(args.output);
  if (!out_ok.ok()) return ReportError(out_ok);
  ReadOptions read = args.read;
  ProgressBar read_bar("reading");
  read.progress = read_bar.callback();
  Result<Animation> anim = ReadAnimation(args.input, read);
  if (!anim.ok()) return ReportError(anim.status());
  Animation out = std::move(*anim);
  if (args.prepared) {
    PrepareReport report;
    Result<Animation> prepared = PrepareAnimation(out, {}, &report);
    if (!prepared.ok()) return ReportError(Status(prepared.status().code(), args.input + ": " + prepared.status().message()));
    for (const std::string& w : report.validation.warnings) std::fprintf(stderr, "meshwave: warning: %s\n", w.c_str());
    out = std::move(*prepared);
  }
  WriteOptions write;
  write.sequence_format = args.format == "ply" ? SequenceFormat::kPly : args.format == "off" ? SequenceFormat::kOff : SequenceFormat::kObj;
  ProgressBar write_bar("writing");
  write.progress = write_bar.callback();
  Status s = WriteAnimation(out, args.output, write);
  if (!s.ok()) return ReportError(s);
  return kExitOk;
}

}  // namespace

void RegisterConvert(CLI::App& app, int* exit_code) {
  auto* cmd = app.add_subcommand("convert", "Convert an animation between formats (exact: positions are float32 bit for bit)");
  auto args = std::make_shared<ConvertArgs>();
  cmd->add_option("input", args->input, "Input animation")->required();
  cmd->add_option("output", args->output,
                  "Output: NAME.pc2 or NAME.mdd (with NAME.obj beside it), or a directory for one mesh per frame")
      ->required();
  cmd->add_option("--format", args->format, "Per-frame format when the output is a directory")
      ->check(CLI::IsMember({"obj", "ply", "off"}))
      ->capture_default_str();
  cmd->add_flag("--prepared", args->prepared, "Write the welded, manifold mesh used for processing instead of the input as read");
  AddReadOptions(cmd, &args->read);
  cmd->callback([args, exit_code]() { *exit_code = RunConvert(*args); });
}

}  // namespace meshwave::cli
