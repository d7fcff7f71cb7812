// Output files written whole or not at all, and argument parsing shared by commands.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "meshwave/status.h"

namespace meshwave::cli {

// Writes to a temporary file beside `path`, then renames it over `path`: a
// failed, refused or interrupted write (SIGINT, SIGTERM) leaves nothing under
// the output's name.
Status WriteFileAtomically(const std::string& path, const std::vector<uint8_t>& bytes);

// "A:B" (B excluded; "A:" means to the end, end = 0).
Status ParseFrameRange(const std::string& text, uint32_t* first, uint32_t* end);
// "2G", "500M", "64k", or plain bytes (powers of 1024).
Result<uint64_t> ParseByteSize(const std::string& text);

}  // namespace meshwave::cli
