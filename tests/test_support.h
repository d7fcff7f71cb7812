// Helpers shared by the tests: temp directories, shared data paths, comparisons.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "meshwave/animation.h"

namespace meshwave::test {

// A fresh, empty directory under the system temp dir, removed at destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  std::string path(const std::string& name = "") const;

 private:
  std::filesystem::path dir_;
};

// ../shared/data/<relative>; the test is skipped with a message when the shared data is absent.
std::string DataPath(const std::string& relative);
bool HaveData();

// Exact equality of connectivity and float32 positions (bit for bit).
::testing::AssertionResult SameAnimation(const Animation& a, const Animation& b);

// A test-name-safe version of a data path ("objseq/dolphin-md2" -> "objseq_dolphin_md2").
std::string ParamName(const std::string& path);

// Writes bytes to a file; reads a file's bytes (empty if it cannot be read).
void WriteText(const std::string& path, const std::string& bytes);
std::vector<uint8_t> ReadBytes(const std::string& path);

// The attribute of `name` in `list`, or null.
const VertexAttribute* FindAttribute(const std::vector<VertexAttribute>& list, const std::string& name);

// The first chunk of `type` ("ATTR", ...) in a .mwv stream: whether there is one,
// and where (its header's offset) and its payload length.
bool FindChunk(const std::vector<uint8_t>& stream, const char* type, size_t* offset = nullptr, uint32_t* length = nullptr);

// The meshwave command run with `args`: its exit code, stdout, and stderr
// (through a file in `dir`).
struct CliRun {
  int exit_code;
  std::string out, err;
};
CliRun RunMeshwave(const std::string& args, const TempDir& dir);

}  // namespace meshwave::test

#define MESHWAVE_REQUIRE_DATA()                                                   \
  do {                                                                            \
    if (!::meshwave::test::HaveData()) GTEST_SKIP() << "no shared data at " MESHWAVE_DATA_DIR; \
  } while (0)
