#include "test_support.h"

#include <sys/wait.h>

#include <atomic>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <random>

namespace meshwave::test {

TempDir::TempDir() {
  static std::atomic<int> counter{0};
  std::random_device rd;
  dir_ = std::filesystem::temp_directory_path() /
         ("meshwave-test-" + std::to_string(rd()) + "-" + std::to_string(counter++));
  std::filesystem::create_directories(dir_);
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(dir_, ec);
}

std::string TempDir::path(const std::string& name) const { return (dir_ / name).string(); }

std::string DataPath(const std::string& relative) { return std::string(MESHWAVE_DATA_DIR) + "/" + relative; }

bool HaveData() { return std::filesystem::exists(DataPath("README.md")); }

::testing::AssertionResult SameAnimation(const Animation& a, const Animation& b) {
  if (a.vertex_count != b.vertex_count)
    return ::testing::AssertionFailure() << "vertex count " << a.vertex_count << " vs " << b.vertex_count;
  if (a.triangles != b.triangles) return ::testing::AssertionFailure() << "triangles differ";
  if (a.positions.size() != b.positions.size())
    return ::testing::AssertionFailure() << "frame count " << a.frame_count() << " vs " << b.frame_count();
  if (!a.positions.empty() && std::memcmp(a.positions.data(), b.positions.data(), a.positions.size() * 4) != 0) {
    for (size_t i = 0; i < a.positions.size(); ++i)
      if (std::memcmp(&a.positions[i], &b.positions[i], 4) != 0)
        return ::testing::AssertionFailure() << "position value " << i << " differs: " << a.positions[i] << " vs "
                                             << b.positions[i];
  }
  return ::testing::AssertionSuccess();
}

std::string ParamName(const std::string& path) {
  std::string n = path;
  for (char& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return n;
}

void WriteText(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

std::vector<uint8_t> ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

const VertexAttribute* FindAttribute(const std::vector<VertexAttribute>& list, const std::string& name) {
  for (const VertexAttribute& a : list)
    if (a.name == name) return &a;
  return nullptr;
}

bool FindChunk(const std::vector<uint8_t>& b, const char* type, size_t* offset, uint32_t* length) {
  for (size_t pos = 12; pos + 12 <= b.size();) {
    uint32_t n;
    std::memcpy(&n, b.data() + pos + 4, 4);
    if (std::memcmp(b.data() + pos, type, 4) == 0) {
      if (offset) *offset = pos;
      if (length) *length = n;
      return true;
    }
    pos += 12 + size_t(n);
  }
  return false;
}

CliRun RunMeshwave(const std::string& args, const TempDir& dir) {
  const std::string err_path = dir.path("stderr.txt");
  const std::string cmd = std::string(MESHWAVE_CLI_PATH) + " " + args + " 2>" + err_path;
  FILE* pipe = popen(cmd.c_str(), "r");
  CliRun r{-1, "", ""};
  if (!pipe) return r;
  char buf[4096];
  for (size_t n; (n = fread(buf, 1, sizeof(buf), pipe)) > 0;) r.out.append(buf, n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream e(err_path);
  r.err.assign(std::istreambuf_iterator<char>(e), std::istreambuf_iterator<char>());
  return r;
}

}  // namespace meshwave::test
