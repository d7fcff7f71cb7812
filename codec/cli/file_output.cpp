// file_output.h.
#include "file_output.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "../common/format.h"
#include "../encoder/memory_budget.h"
#include "meshwave/decoder.h"

namespace meshwave::cli {
namespace {

// The temporary file being written, for the signal handler.
char g_temporary[4096];
std::atomic<bool> g_active{false};

extern "C" void RemoveTemporaryAndExit(int sig) {
  if (g_active) ::unlink(g_temporary);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

}  // namespace

Status CheckAnimationOutput(const std::string& path) {
  if (path != "-") return Status::Ok();
  return Status(StatusCode::kInvalidArgument,
                "-: animations are written to files (.pc2/.mdd, .glb/.gltf, or a directory of .obj/.ply/.off); only .mwv "
                "streams go to stdout (encode -o -)");
}

Result<std::vector<uint8_t>> ReadStream(const std::string& path, uint64_t limit) {
  if (limit == 0) limit = std::min<uint64_t>(DecodeLimits{}.max_memory_bytes, DefaultMemoryBudget());
  const bool piped = path == "-";
  if (piped && ::isatty(STDIN_FILENO) == 1)
    return Status(StatusCode::kInvalidArgument,
                  "-: stdin is a terminal; pipe or redirect a .mwv stream into it (< IN.mwv)");
  const int fd = piped ? STDIN_FILENO : ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return Status(StatusCode::kIoError, path + ": cannot open (" + std::strerror(errno) + ")");
  std::vector<uint8_t> bytes;
  struct stat st;
  if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && uint64_t(st.st_size) <= limit) bytes.reserve(size_t(st.st_size));
  uint8_t buf[1 << 16];
  Status failed = Status::Ok();
  // The chunk framing as it arrives: the stream ends with END_, and one byte
  // past it is enough for the decoder's error (bytes after END_ are refused).
  size_t chunk_at = 12;
  for (;;) {
    while (chunk_at + 8 <= bytes.size()) {
      uint32_t type, length;
      std::memcpy(&type, bytes.data() + chunk_at, 4);
      std::memcpy(&length, bytes.data() + chunk_at + 4, 4);
      if (type == kChunkEnd) break;
      chunk_at += 12 + size_t(length);
    }
    if (chunk_at + 8 <= bytes.size() && bytes.size() > chunk_at + 12) break;  // END_ and a byte after it
    const ssize_t n = ::read(fd, buf, sizeof(buf));
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      failed = Status(StatusCode::kIoError, path + ": cannot read (" + std::strerror(errno) + ")");
      break;
    }
    if (bytes.size() + size_t(n) > limit) {
      failed = Status(StatusCode::kLimitExceeded,
                      path + ": more than " + FormatBytes(limit) + ", the memory a decode may use here (the decoder's " +
                          FormatBytes(DecodeLimits{}.max_memory_bytes) +
                          " or three quarters of the machine's memory): is it a .mwv stream? A player decodes "
                          "long streams as they arrive (StreamDecoder, the C API)");
      break;
    }
    bytes.insert(bytes.end(), buf, buf + n);
    // Not a stream (/dev/zero, a mesh file): what is read is enough for the decoder's error.
    if (bytes.size() >= kMagic.size() && !std::equal(kMagic.begin(), kMagic.end(), bytes.begin())) break;
  }
  if (!piped) ::close(fd);
  if (!failed.ok()) return failed;
  return bytes;
}

Status CheckBinaryStdout() {
  if (::isatty(STDOUT_FILENO) == 1)
    return Status(StatusCode::kInvalidArgument,
                  "-o -: stdout is a terminal; redirect it (> OUT.mwv) or pipe it into a command");
  return Status::Ok();
}

Status AtomicFile::Open(const std::string& path) {
  path_ = path;
  tmp_ = path + ".partial-" + std::to_string(::getpid());
  if (tmp_.size() >= sizeof(g_temporary)) return Status(StatusCode::kInvalidArgument, path + ": path too long");
  std::memcpy(g_temporary, tmp_.c_str(), tmp_.size() + 1);
  g_active = true;
  old_int_ = std::signal(SIGINT, RemoveTemporaryAndExit);
  old_term_ = std::signal(SIGTERM, RemoveTemporaryAndExit);
  open_ = true;
  out_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!out_) {
    Release();
    return Status(StatusCode::kIoError, path + ": cannot write (" + std::strerror(errno) + ")");
  }
  return Status::Ok();
}

void AtomicFile::Release() {
  if (!open_) return;
  if (out_.is_open()) out_.close();
  ::unlink(tmp_.c_str());
  g_active = false;
  std::signal(SIGINT, old_int_);
  std::signal(SIGTERM, old_term_);
  open_ = false;
}

AtomicFile::~AtomicFile() { Release(); }

Status AtomicFile::Commit() {
  if (!open_) return Status(StatusCode::kInvalidData, path_ + ": not open");
  out_.flush();
  const bool written = bool(out_);
  out_.close();
  bool ok = written && !out_.fail();
  if (ok) {
    const int fd = ::open(tmp_.c_str(), O_RDONLY);
    ok = fd >= 0 && ::fsync(fd) == 0;
    if (fd >= 0) ::close(fd);
  }
  if (!ok || std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    Release();
    return Status(StatusCode::kIoError, path_ + ": cannot write (" + why + "); nothing was written");
  }
  g_active = false;
  std::signal(SIGINT, old_int_);
  std::signal(SIGTERM, old_term_);
  open_ = false;
  return Status::Ok();
}

Status WriteFileAtomically(const std::string& path, const std::vector<uint8_t>& bytes) {
  AtomicFile f;
  MESHWAVE_RETURN_IF_ERROR(f.Open(path));
  f.stream().write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  return f.Commit();
}

Status ParseFrameRange(const std::string& text, uint32_t* first, uint32_t* end) {
  const size_t colon = text.find(':');
  try {
    size_t used = 0;
    const unsigned long a = std::stoul(text.substr(0, colon), &used);
    if (used != (colon == std::string::npos ? text.size() : colon)) throw std::invalid_argument("junk");
    unsigned long b = 0;
    if (colon != std::string::npos && colon + 1 < text.size()) {
      b = std::stoul(text.substr(colon + 1), &used);
      if (used != text.size() - colon - 1) throw std::invalid_argument("junk");
      if (b <= a) return Status(StatusCode::kInvalidArgument, "--frames A:B needs B > A");
    }
    if (a > UINT32_MAX || b > UINT32_MAX) throw std::out_of_range("big");
    *first = uint32_t(a);
    *end = uint32_t(b);
  } catch (const std::exception&) {
    return Status(StatusCode::kInvalidArgument, "--frames: expected A:B, got '" + text + "'");
  }
  return Status::Ok();
}

Result<uint64_t> ParseByteSize(const std::string& text) {
  try {
    size_t used = 0;
    const double v = std::stod(text, &used);
    std::string unit = text.substr(used);
    if (!unit.empty() && (unit.back() == 'B' || unit.back() == 'b')) unit.pop_back();
    if (!unit.empty() && unit.back() == 'i') unit.pop_back();
    double scale = 1;
    if (unit == "k" || unit == "K") scale = 1024.0;
    else if (unit == "m" || unit == "M") scale = 1024.0 * 1024;
    else if (unit == "g" || unit == "G") scale = 1024.0 * 1024 * 1024;
    else if (unit == "t" || unit == "T") scale = 1024.0 * 1024 * 1024 * 1024;
    else if (!unit.empty()) throw std::invalid_argument("unit");
    if (!(v > 0) || v * scale > 1e18) throw std::out_of_range("range");
    return uint64_t(v * scale);
  } catch (const std::exception&) {
    return Status(StatusCode::kInvalidArgument, "expected a size such as 2G, 500M or 1048576, got '" + text + "'");
  }
}

}  // namespace meshwave::cli
