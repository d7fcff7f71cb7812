// file_output.h.
#include "file_output.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <stdexcept>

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

Status WriteFileAtomically(const std::string& path, const std::vector<uint8_t>& bytes) {
  const std::string tmp = path + ".partial-" + std::to_string(::getpid());
  if (tmp.size() >= sizeof(g_temporary)) return Status(StatusCode::kInvalidArgument, path + ": path too long");
  std::memcpy(g_temporary, tmp.c_str(), tmp.size() + 1);
  g_active = true;
  auto old_int = std::signal(SIGINT, RemoveTemporaryAndExit);
  auto old_term = std::signal(SIGTERM, RemoveTemporaryAndExit);
  auto restore = [&] {
    g_active = false;
    std::signal(SIGINT, old_int);
    std::signal(SIGTERM, old_term);
  };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) {
    restore();
    return Status(StatusCode::kIoError, path + ": cannot write (" + std::strerror(errno) + ")");
  }
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    done += size_t(n);
  }
  const bool ok = done == bytes.size() && ::fsync(fd) == 0;
  const int saved = errno;
  ::close(fd);
  if (!ok || std::rename(tmp.c_str(), path.c_str()) != 0) {
    ::unlink(tmp.c_str());
    restore();
    return Status(StatusCode::kIoError, path + ": cannot write (" + std::strerror(ok ? errno : saved) + "); nothing was written");
  }
  restore();
  return Status::Ok();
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
