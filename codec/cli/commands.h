// Subcommands of the meshwave tool. Each registers itself on the app and sets
// *exit_code when it runs: 0 success, 1 bad input (or a failed operation), 2 bad usage.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "meshwave/io.h"
#include "meshwave/status.h"

namespace meshwave::cli {

constexpr int kExitOk = 0;
constexpr int kExitBadInput = 1;
constexpr int kExitBadUsage = 2;

void RegisterInfo(CLI::App& app, int* exit_code);
void RegisterConvert(CLI::App& app, int* exit_code);
void RegisterEval(CLI::App& app, int* exit_code);
void RegisterGenerate(CLI::App& app, int* exit_code);
void RegisterRemesh(CLI::App& app, int* exit_code);
void RegisterCodec(CLI::App& app, int* exit_code);
void RegisterConcat(CLI::App& app, int* exit_code);

// --mesh, --fps, --clip, --node: how inputs are read.
void AddReadOptions(CLI::App* command, ReadOptions* options, const std::string& prefix = "");

// Prints "meshwave: <status>" on stderr and returns the exit code for it.
int ReportError(const Status& status);

}  // namespace meshwave::cli
