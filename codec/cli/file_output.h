// Output files written whole or not at all, and argument parsing shared by commands.
#pragma once

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "meshwave/status.h"

namespace meshwave::cli {

// A file written under a temporary name beside `path` and renamed over `path`
// by Commit(): a failed, refused or interrupted write (SIGINT, SIGTERM)
// leaves nothing under the output's name. One at a time per process.
class AtomicFile {
 public:
  AtomicFile() = default;
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();  // removes the temporary file unless committed
  Status Open(const std::string& path);
  std::ostream& stream() { return out_; }
  Status Commit();

 private:
  std::string path_, tmp_;
  std::ofstream out_;
  bool open_ = false;
  void (*old_int_)(int) = nullptr;
  void (*old_term_)(int) = nullptr;
  void Release();
};

Status WriteFileAtomically(const std::string& path, const std::vector<uint8_t>& bytes);

// "-" names stdin or stdout, for .mwv streams only (encode -o -, decode -,
// info -): refused where an animation would be written, which is a file or a
// directory (a directory named "-" is never what was meant).
Status CheckAnimationOutput(const std::string& path);
// A .mwv stream read whole, from a file or ("-") stdin, which is refused from
// a terminal (a stream is binary). At most `limit` bytes (0: the decoder's
// memory limit or three quarters of the machine's memory, the lower): a
// longer input (a runaway pipe) is refused with what to do, before it fills
// the memory. Bytes that do not start with the stream's signature are read no
// further (/dev/zero): the decoder names them.
Result<std::vector<uint8_t>> ReadStream(const std::string& path, uint64_t limit = 0);
// Refused when stdout is a terminal.
Status CheckBinaryStdout();

// "A:B" (B excluded; "A:" means to the end, end = 0).
Status ParseFrameRange(const std::string& text, uint32_t* first, uint32_t* end);
// "2G", "500M", "64k", or plain bytes (powers of 1024).
Result<uint64_t> ParseByteSize(const std::string& text);

}  // namespace meshwave::cli
