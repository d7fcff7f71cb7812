// The meshwave command as a user runs it: exit codes, JSON output, conversions.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "meshwave/io.h"
#include "test_support.h"

namespace meshwave {
namespace {

using test::CliRun;

CliRun Meshwave(const std::string& args) {
  static const test::TempDir errors;  // stderr's file, for the whole run
  return test::RunMeshwave(args, errors);
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_EQ(Meshwave("generate " + dir_.path("torus.pc2") + " --frames 8").exit_code, 0); }
  test::TempDir dir_;
};

TEST_F(Cli, EncodeAndDecodeReportAsDocumented) {
  const std::string in = dir_.path("torus.pc2"), mwv = dir_.path("torus.mwv"), out = dir_.path("decoded.pc2");
  CliRun e = Meshwave("encode " + in + " -o " + mwv + " --rate 6 --gop 4 --levels 2 --json");
  ASSERT_EQ(e.exit_code, 0) << e.out;
  nlohmann::json j = nlohmann::json::parse(e.out);
  EXPECT_GT(j["bytes"].get<double>(), 0);
  EXPECT_LE(j["bpvf"].get<double>(), 6.0);
  EXPECT_GE(j["bpvf"].get<double>(), 6.0 * 0.97);
  EXPECT_GT(j["seconds"].get<double>(), 0);
  CliRun d = Meshwave("decode " + mwv + " -o " + out + " --original-connectivity --json");
  ASSERT_EQ(d.exit_code, 0) << d.out;
  nlohmann::json k = nlohmann::json::parse(d.out);
  EXPECT_EQ(k["frames"], 8);
  EXPECT_EQ(k["vertices"], 64 * 24);
  EXPECT_EQ(k["complete"], true);
  // The decoded file reads back and has STED against the input (same triangles, another order).
  CliRun v = Meshwave("eval --json " + in + " " + out);
  ASSERT_EQ(v.exit_code, 0);
  nlohmann::json ev = nlohmann::json::parse(v.out);
  EXPECT_FALSE(ev["sted"].is_null());
  EXPECT_LT(ev["kg_percent"].get<double>(), 5.0);
  // Bad usage and bad input.
  EXPECT_EQ(Meshwave("encode " + in + " -o " + mwv + " --rate 2 --max-error 0.1").exit_code, 2);
  EXPECT_EQ(Meshwave("decode " + in).exit_code, 1);  // not a .mwv
  EXPECT_EQ(Meshwave("decode " + mwv + " --frames 5:2").exit_code, 2);
}

// A decode with no output streams its frames (one GOP in memory) and a .pc2
// output is written as they come; a .glb output holds the whole animation.
// The three report the same frames, hashes and triangles.
TEST_F(Cli, DecodeWithoutOutputReportsWhatAWrittenDecodeDoes) {
  const std::string in = dir_.path("torus.pc2"), mwv = dir_.path("torus.mwv");
  ASSERT_EQ(Meshwave("encode " + in + " -o " + mwv + " --rate 6 --gop 4 --levels 2").exit_code, 0);
  for (const std::string options : {" --original-connectivity", " --lod 1", " --frames 2:7 --temporal-level 1"}) {
    CliRun none = Meshwave("decode " + mwv + options + " --json");
    CliRun pc2 = Meshwave("decode " + mwv + options + " -o " + dir_.path("d.pc2") + " --json");
    CliRun glb = Meshwave("decode " + mwv + options + " -o " + dir_.path("d.glb") + " --json");
    ASSERT_EQ(none.exit_code, 0) << options;
    ASSERT_EQ(pc2.exit_code, 0) << options;
    ASSERT_EQ(glb.exit_code, 0) << options;
    const nlohmann::json a = nlohmann::json::parse(none.out), b = nlohmann::json::parse(pc2.out),
                         c = nlohmann::json::parse(glb.out);
    EXPECT_GT(a["frames"].get<int>(), 0) << options;
    for (const char* key : {"frames", "vertices", "triangles", "positions_fnv1a64", "triangles_fnv1a64", "complete"}) {
      EXPECT_EQ(a[key], b[key]) << key << options;
      EXPECT_EQ(a[key], c[key]) << key << options;
    }
    EXPECT_EQ(a["written_frame_by_frame"], false);
    EXPECT_EQ(b["written_frame_by_frame"], true);
  }
}

TEST_F(Cli, ExitCodes) {
  EXPECT_EQ(Meshwave("--help").exit_code, 0);
  for (const char* sub : {"info", "convert", "eval", "generate"}) EXPECT_EQ(Meshwave(std::string(sub) + " --help").exit_code, 0);
  EXPECT_EQ(Meshwave("").exit_code, 2);
  EXPECT_EQ(Meshwave("info").exit_code, 2);
  EXPECT_EQ(Meshwave("frobnicate").exit_code, 2);
  EXPECT_EQ(Meshwave("info " + dir_.path("missing.pc2")).exit_code, 1);
  EXPECT_EQ(Meshwave("info " + dir_.path("torus.pc2")).exit_code, 0);
}

TEST_F(Cli, InfoJsonDescribesTheTorus) {
  CliRun r = Meshwave("info --json " + dir_.path("torus.pc2"));
  ASSERT_EQ(r.exit_code, 0);
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["frames"], 8);
  EXPECT_EQ(j["input_mesh"]["vertices"], 64 * 24);
  EXPECT_EQ(j["input_mesh"]["genus"], 1);
  EXPECT_EQ(j["input_mesh"]["boundary_loops"], 0);
  EXPECT_GT(j["motion"]["max_displacement_percent_diag"].get<double>(), 1.0);
}

TEST_F(Cli, InfoDescribesAStreamAndItsPrefixes) {
  const std::string mwv = dir_.path("torus.mwv");
  ASSERT_EQ(Meshwave("encode " + dir_.path("torus.pc2") + " -o " + mwv + " --mode iv --rate 6 --gop 4").exit_code, 0);
  CliRun r = Meshwave("info --json " + mwv);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["mode"], "iv");
  EXPECT_EQ(j["frames"], 8);
  EXPECT_EQ(j["input_vertices"], 64 * 24);
  EXPECT_EQ(j["complete"], true);
  EXPECT_EQ(j["original_connectivity"], true);
  EXPECT_EQ(j["level_vertices"].back(), 64 * 24);
  const std::vector<uint8_t> bytes = test::ReadBytes(mwv);
  EXPECT_EQ(j["bytes"], bytes.size());
  EXPECT_NEAR(j["bpvf"].get<double>(), double(bytes.size()) * 8 / (8.0 * 64 * 24), 1e-9);
  // The chunks' bytes, framing included, add up to the file after its header.
  size_t chunk_bytes = 0, gops = 0;
  for (const auto& c : j["chunks"]) {
    chunk_bytes += c["bytes"].get<size_t>();
    if (c["type"] == "GOP_") gops = c["count"].get<size_t>();
  }
  EXPECT_EQ(chunk_bytes + 12, bytes.size());
  EXPECT_EQ(gops, 2u);
  // A prefix that holds the header chunks is described as one; one that does not is an error naming the file.
  const std::string cut = dir_.path("cut.mwv");
  test::WriteText(cut, std::string(bytes.begin(), bytes.end() - 40));
  r = Meshwave("info --json " + cut);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(nlohmann::json::parse(r.out)["complete"], false);
  test::WriteText(cut, std::string(bytes.begin(), bytes.begin() + 30));
  r = Meshwave("info " + cut);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("cut.mwv"), std::string::npos) << r.err;
  EXPECT_EQ(Meshwave("info " + mwv).exit_code, 0);
}

// What preparation changes in the input is said, on stderr and in --json:
// here a degenerate triangle. A quad is no warning: it comes back whole.
TEST_F(Cli, EncodeWarnsOfWhatThePreparationChanged) {
  std::filesystem::create_directories(dir_.path("quads"));
  for (int f = 0; f < 3; ++f)
    test::WriteText(dir_.path("quads/f" + std::to_string(f) + ".obj"),
                    "v 0 0 " + std::to_string(0.1 * f) + "\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\n"
                    "f 1 2 3 4\nf 2 5 6\nf 2 6 3\nf 5 6 6\n");
  CliRun e = Meshwave("encode " + dir_.path("quads") + " -o " + dir_.path("quads.mwv") + " --quality 80 --json");
  ASSERT_EQ(e.exit_code, 0) << e.err;
  const nlohmann::json w = nlohmann::json::parse(e.out)["warnings"];
  ASSERT_EQ(w.size(), 1u) << w.dump();
  EXPECT_NE(w[0].get<std::string>().find("1 degenerate triangle(s)"), std::string::npos) << w.dump();
  EXPECT_NE(e.err.find("meshwave: warning: " + dir_.path("quads") + ": 1 degenerate"), std::string::npos) << e.err;
  CliRun d = Meshwave("decode " + dir_.path("quads.mwv") + " -o " + dir_.path("quads-out") + " --original-connectivity");
  ASSERT_EQ(d.exit_code, 0) << d.err;
  const std::vector<uint8_t> obj = test::ReadBytes(dir_.path("quads-out/frame_00000.obj"));
  const std::string text(obj.begin(), obj.end());
  EXPECT_NE(text.find("\nf 1 2 3 4\n"), std::string::npos) << text;
  // An input that needs no change has none.
  e = Meshwave("encode " + dir_.path("torus.pc2") + " -o " + dir_.path("torus.mwv") + " --quality 60 --json");
  ASSERT_EQ(e.exit_code, 0) << e.err;
  EXPECT_TRUE(nlohmann::json::parse(e.out)["warnings"].empty());
  EXPECT_EQ(e.err.find("warning"), std::string::npos) << e.err;
}

TEST_F(Cli, DecodeSaysWhatItClampsOrRefuses) {
  const std::string mwv = dir_.path("torus.mwv");
  ASSERT_EQ(Meshwave("encode " + dir_.path("torus.pc2") + " -o " + mwv + " --mode iv --rate 6 --gop 4").exit_code, 0);
  CliRun r = Meshwave("decode " + mwv + " -o " + dir_.path("lod.pc2") + " --lod 99 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const unsigned levels = nlohmann::json::parse(r.out)["levels"].get<unsigned>();
  EXPECT_NE(r.err.find("--lod 99 decoded level " + std::to_string(levels)), std::string::npos) << r.err;
  r = Meshwave("decode " + mwv + " -o " + dir_.path("lod.pc2") + " --lod 0");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.err.find("note"), std::string::npos) << r.err;
  r = Meshwave("decode " + mwv + " -o " + dir_.path("tail.pc2") + " --frames 5:12 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["frames"], 3);
  EXPECT_NE(r.err.find("has frames 0-7; --frames 5:12 decoded frames 5:8"), std::string::npos) << r.err;
  r = Meshwave("decode " + mwv + " -o " + dir_.path("tail.pc2") + " --frames 5:8");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.err.find("note"), std::string::npos) << r.err;
  r = Meshwave("decode " + mwv + " -o " + dir_.path("late.pc2") + " --frames 9:12");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("first frame 9 is past the stream's 8 frames"), std::string::npos) << r.err;
  r = Meshwave("decode " + mwv + " -o " + dir_.path("one.obj") + " --original-connectivity");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(".glb/.gltf"), std::string::npos) << r.err;
}

// .mwv streams through pipes: encode -o - writes the bytes of a file encode
// to stdout (its report to stderr); decode - and info - read stdin.
TEST_F(Cli, StreamsGoThroughPipes) {
  const std::string in = dir_.path("torus.pc2"), mwv = dir_.path("torus.mwv"), piped = dir_.path("piped.mwv");
  const std::string cli = MESHWAVE_CLI_PATH;
  ASSERT_EQ(Meshwave("encode " + in + " -o " + mwv + " --mode iv --rate 6 --gop 4").exit_code, 0);
  CliRun r = Meshwave("encode " + in + " -o - --mode iv --rate 6 --gop 4 > " + piped);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("stdout: "), std::string::npos) << r.err;  // the report, on stderr
  EXPECT_EQ(test::ReadBytes(piped), test::ReadBytes(mwv));
  const std::string file_json = Meshwave("decode " + mwv + " --original-connectivity --json").out;
  r = Meshwave("encode " + in + " -o - --mode iv --rate 6 --gop 4 2>/dev/null | " + cli +
               " decode - --original-connectivity --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["positions_fnv1a64"], nlohmann::json::parse(file_json)["positions_fnv1a64"]);
  // concat -o - joins segments onto stdout: the bytes of one encode (--quality: the same slope in every GOP).
  const std::string seg_a = dir_.path("a.mwv"), seg_b = dir_.path("b.mwv"), whole = dir_.path("whole.mwv");
  const std::vector<std::string> encodes = {" --frames 0:4 -o " + seg_a, " --frames 4: -o " + seg_b, " -o " + whole};
  for (const std::string& cmd : encodes)
    ASSERT_EQ(Meshwave("encode " + in + cmd + " --mode iv --quality 80 --gop 4").exit_code, 0) << cmd;
  r = Meshwave("concat " + seg_b + " " + seg_a + " -o - > " + piped);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("stdout: "), std::string::npos) << r.err;
  EXPECT_EQ(test::ReadBytes(piped), test::ReadBytes(whole));
  r = Meshwave("info - --json < " + mwv);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["bytes"], test::ReadBytes(mwv).size());
  // A stream cut short decodes as its prefix, with a note; --bytes asks for one and gets none.
  r = Meshwave("decode - --original-connectivity < " + mwv + " --bytes 1500");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("note"), std::string::npos) << r.err;
  test::WriteText(piped + ".cut", std::string(reinterpret_cast<const char*>(test::ReadBytes(mwv).data()), 1500));
  r = Meshwave("decode - --original-connectivity --json < " + piped + ".cut");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(nlohmann::json::parse(r.out)["complete"].get<bool>());
  EXPECT_NE(r.err.find("ends after 1500 bytes, before its END_ chunk"), std::string::npos) << r.err;
  // A stream is read up to its END_ and one byte more, and the bytes that are no stream not past their first
  // chunk: endless input is refused at once (it used to be read until the memory ran out).
  r = Meshwave("decode /dev/zero");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("bad magic"), std::string::npos) << r.err;
  r = Meshwave("decode - --original-connectivity < /dev/zero");
  EXPECT_EQ(r.exit_code, 1);
  r = Meshwave("info - --json < /dev/zero");
  EXPECT_EQ(r.exit_code, 1);
  r = Meshwave("--version > /dev/null; cat " + mwv + " /dev/zero | " + cli + " decode - --original-connectivity");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("bytes after END_"), std::string::npos) << r.err;
  // Animations are files: "-" is refused before anything is read or written, as is encoding stdin.
  const std::vector<std::string> refused = {"decode " + mwv + " -o -", "convert " + in + " -", "generate -",
                                            "encode - -o " + piped};
  for (const std::string& cmd : refused)
    EXPECT_EQ(Meshwave(cmd).exit_code, 2) << cmd;
  EXPECT_NE(Meshwave("decode " + mwv + " -o -").err.find("only .mwv streams go to stdout"), std::string::npos);
  EXPECT_NE(Meshwave("encode - -o " + piped).err.find("save the animation to a file first"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists("-"));  // generate and convert ran in the working directory
}

// An option for other modes than the one used gets a note, and changes
// nothing: mode iv with --spatial-filter loop wrote a HEAD no decoder reads.
TEST_F(Cli, OptionsForOtherModesGetANote) {
  const std::string in = dir_.path("torus.pc2"), mwv = dir_.path("torus.mwv"), plain = dir_.path("plain.mwv");
  ASSERT_EQ(Meshwave("encode " + in + " -o " + plain + " --mode iv --rate 6 --gop 4 --vertex-base 24").exit_code, 0);
  CliRun r = Meshwave("encode " + in + " -o " + mwv +
                      " --mode iv --rate 6 --gop 4 --vertex-base 24 --spatial-filter loop --levels 3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("note: --spatial-filter is for mode iii"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("note: --levels is for modes ii and iii"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("--vertex-base"), std::string::npos) << r.err;
  EXPECT_EQ(test::ReadBytes(mwv), test::ReadBytes(plain));
  EXPECT_EQ(Meshwave("decode " + mwv + " --original-connectivity").exit_code, 0);
  r = Meshwave("encode " + in + " -o " + mwv + " --mode i --rate 6 --gop 4 --no-vertex-local-frames");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("note: --[no-]vertex-local-frames is for mode iv; mode i did not use it"), std::string::npos)
      << r.err;
  // Auto says which mode it could not use: mode iii's map needs 4.7 bpvf here.
  r = Meshwave("encode " + in + " -o " + mwv + " --rate 3 --gop 4 --auto-remesh");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("--mode auto: mode iii could not encode it (encode: --rate 3 is below"), std::string::npos) << r.err;
}

// --size N: the rate that gives a stream of at most N bytes.
TEST_F(Cli, SizeTargetsTheStreamsBytes) {
  const std::string in = dir_.path("torus.pc2"), mwv = dir_.path("torus.mwv");
  CliRun r = Meshwave("encode " + in + " -o " + mwv + " --mode iv --gop 4 --size 6k --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const size_t bytes = test::ReadBytes(mwv).size();
  EXPECT_LE(bytes, 6144u);
  EXPECT_GT(bytes, 0.97 * 6144);
  EXPECT_EQ(nlohmann::json::parse(r.out)["bytes"], bytes);
  r = Meshwave("encode " + in + " -o " + mwv + " --mode iv --gop 4 --size 1k");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--size 1k is --rate "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("is below what the headers"), std::string::npos) << r.err;
  r = Meshwave("encode " + in + " -o " + mwv + " --size 6k --rate 2");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("give one of --size, --rate"), std::string::npos) << r.err;
}

TEST_F(Cli, AttributesCanBeLeftOutAndTheRateErrorSaysSo) {
  // A textured torus as an OBJ sequence: its vt come along as TEXCOORD_0.
  ASSERT_EQ(Meshwave("generate " + dir_.path("tex.glb") + " --frames 4 --attributes").exit_code, 0);
  ASSERT_EQ(Meshwave("convert " + dir_.path("tex.glb") + " " + dir_.path("tex/") + " --format obj").exit_code, 0);
  CliRun low = Meshwave("encode " + dir_.path("tex") + " -o " + dir_.path("t.mwv") + " --rate 2.5");
  EXPECT_EQ(low.exit_code, 2);
  EXPECT_NE(low.err.find("the vertex attributes and parts take"), std::string::npos) << low.err;
  EXPECT_NE(low.err.find("--no-attributes"), std::string::npos) << low.err;
  CliRun without = Meshwave("encode " + dir_.path("tex") + " -o " + dir_.path("t.mwv") + " --rate 2.5 --no-attributes --json");
  ASSERT_EQ(without.exit_code, 0) << without.err;
  EXPECT_EQ(nlohmann::json::parse(without.out)["bytes_attributes"], 0);
  CliRun with = Meshwave("encode " + dir_.path("tex") + " -o " + dir_.path("u.mwv") + " --rate 12 --json");
  ASSERT_EQ(with.exit_code, 0) << with.err;
  EXPECT_GT(nlohmann::json::parse(with.out)["bytes_attributes"].get<int>(), 0);
}

TEST_F(Cli, EvalJsonHasTheDocumentedKeys) {
  CliRun self = Meshwave("eval --json " + dir_.path("torus.pc2") + " " + dir_.path("torus.pc2"));
  ASSERT_EQ(self.exit_code, 0);
  nlohmann::json j = nlohmann::json::parse(self.out);
  for (const char* key : {"frames", "rms_percent_diag", "hausdorff_percent_diag", "kg_percent", "sted"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["frames"], 8);
  EXPECT_EQ(j["kg_percent"], 0.0);
  // A different connectivity: surface metrics only, KG and STED are null.
  ASSERT_EQ(Meshwave("generate " + dir_.path("coarse.pc2") + " --frames 8 --major 40 --minor 16").exit_code, 0);
  CliRun other = Meshwave("eval --json " + dir_.path("torus.pc2") + " " + dir_.path("coarse.pc2"));
  ASSERT_EQ(other.exit_code, 0);
  nlohmann::json k = nlohmann::json::parse(other.out);
  EXPECT_TRUE(k["kg_percent"].is_null());
  EXPECT_TRUE(k["sted"].is_null());
  EXPECT_GT(k["rms_percent_diag"].get<double>(), 0.0);
  // Frame counts that differ are bad input.
  ASSERT_EQ(Meshwave("generate " + dir_.path("short.pc2") + " --frames 4").exit_code, 0);
  EXPECT_EQ(Meshwave("eval " + dir_.path("torus.pc2") + " " + dir_.path("short.pc2")).exit_code, 1);
}

TEST_F(Cli, EvalComparesChosenFrames) {
  const std::string t = dir_.path("torus.pc2");
  CliRun same = Meshwave("eval --json --ref-frame 3 --test-frame 3 " + t + " " + t);
  ASSERT_EQ(same.exit_code, 0);
  nlohmann::json j = nlohmann::json::parse(same.out);
  EXPECT_EQ(j["frames"], 1);
  EXPECT_EQ(j["kg_percent"], 0.0);
  CliRun moved = Meshwave("eval --json --ref-frame 0 --test-frame 4 " + t + " " + t);
  ASSERT_EQ(moved.exit_code, 0);
  EXPECT_GT(nlohmann::json::parse(moved.out)["kg_percent"].get<double>(), 1.0);
  EXPECT_EQ(Meshwave("eval --ref-frame 0 " + t + " " + t).exit_code, 2);
  EXPECT_EQ(Meshwave("eval --ref-frame 0 --test-frame 99 " + t + " " + t).exit_code, 2);
}

TEST_F(Cli, RemeshWritesTheSemiregularAnimationAndReportsIt) {
  CliRun r = Meshwave("remesh --json --levels 2 " + dir_.path("torus.pc2") + " " + dir_.path("sr.pc2"));
  ASSERT_EQ(r.exit_code, 0);
  nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* key : {"base_vertices", "base_triangles", "level_vertices", "seconds", "rms_percent_diag",
                          "hausdorff_percent_diag", "kg_percent"})
    EXPECT_TRUE(j.contains(key)) << key;
  ASSERT_EQ(j["level_vertices"].size(), 3u);
  EXPECT_LT(j["rms_percent_diag"].get<double>(), 0.5);
  Result<Animation> sr = ReadAnimation(dir_.path("sr.pc2"));
  ASSERT_TRUE(sr.ok()) << sr.status().ToString();
  EXPECT_EQ(sr->vertex_count, j["level_vertices"][2].get<uint32_t>());
  EXPECT_EQ(sr->frame_count(), 8u);
  EXPECT_EQ(Meshwave("remesh " + dir_.path("torus.pc2") + " --tracking sideways").exit_code, 2);
}

TEST_F(Cli, ConvertRoundTripsExactly) {
  ASSERT_EQ(Meshwave("convert " + dir_.path("torus.pc2") + " " + dir_.path("ply/") + " --format ply").exit_code, 0);
  ASSERT_EQ(Meshwave("convert " + dir_.path("ply") + " " + dir_.path("back.mdd")).exit_code, 0);
  Result<Animation> a = ReadAnimation(dir_.path("torus.pc2"));
  Result<Animation> b = ReadAnimation(dir_.path("back.mdd"));
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_TRUE(test::SameAnimation(*a, *b));
  EXPECT_EQ(Meshwave("convert " + dir_.path("torus.pc2") + " " + dir_.path("x.unknown")).exit_code, 1);
}

}  // namespace
}  // namespace meshwave
