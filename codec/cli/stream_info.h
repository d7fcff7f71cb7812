// meshwave info IN.mwv: what a stream holds, from its header chunks and its
// chunk directory (no GOP is decoded).
#pragma once

#include <string>

namespace meshwave::cli {

// Whether the file at `path` starts with the .mwv magic.
bool IsStreamFile(const std::string& path);

// Prints the stream's description (text or one JSON object); returns the exit code.
int RunStreamInfo(const std::string& path, bool json);

}  // namespace meshwave::cli
