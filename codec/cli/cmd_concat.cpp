// meshwave concat PART... -o OUT.mwv: joins the segments of a segment-parallel
// encode (encode --frames A:B) into the stream one encode of the whole input gives.
#include <cstdio>
#include <fstream>
#include <iterator>
#include <memory>

#include "../common/byte_io.h"
#include "../common/format.h"
#include "commands.h"
#include "file_output.h"

namespace meshwave::cli {
namespace {

struct Segment {
  std::string path;
  std::vector<uint8_t> bytes;
  size_t header_end = 0;  // bytes before SEGM (magic, HEAD, BASE, ORIG)
  uint64_t first_gop = 0, gop_count = 0, total_gops = 0;
  std::vector<std::pair<size_t, size_t>> gops;  // GOP_ chunks: offset, size with framing
};

Status ParseSegment(Segment* s) {
  const std::vector<uint8_t>& b = s->bytes;
  auto bad = [&](const std::string& what, size_t at) {
    return Status(StatusCode::kParseError, s->path + ": " + what + " at byte " + std::to_string(at));
  };
  if (b.size() < 12 || !std::equal(kMagic.begin(), kMagic.end(), b.begin())) return bad("not a .mwv stream", 0);
  size_t at = 12;
  bool segm = false, toc = false, end = false;
  while (at < b.size()) {
    if (end) return bad("bytes after END_", at);
    if (b.size() - at < 12) return bad("truncated chunk", at);
    uint32_t type = 0, length = 0, crc = 0;
    for (int i = 0; i < 4; ++i) type |= uint32_t(b[at + i]) << (8 * i), length |= uint32_t(b[at + 4 + i]) << (8 * i);
    if (b.size() - at - 12 < length) return bad("chunk " + FourCCName(type) + " runs past the end of the file", at);
    for (int i = 0; i < 4; ++i) crc |= uint32_t(b[at + 8 + length + i]) << (8 * i);
    if (Crc32c(b.data() + at + 8, length, Crc32c(b.data() + at, 4)) != crc) return bad("CRC mismatch in chunk " + FourCCName(type), at);
    if (type == kChunkSegment) {
      if (segm || toc) return bad("SEGM out of place", at);
      ByteReader r(b.data() + at + 8, length, at + 8);
      if (!r.Varint(&s->first_gop) || !r.Varint(&s->gop_count) || !r.Varint(&s->total_gops) || s->gop_count == 0 ||
          s->first_gop + s->gop_count > s->total_gops)
        return bad("bad SEGM chunk", at);
      s->header_end = at;
      segm = true;
    } else if (type == kChunkToc) {
      toc = true;
      if (!segm) s->header_end = at;
    } else if (type == kChunkGop) {
      if (!toc) return bad("GOP_ before TOC_", at);
      s->gops.push_back({at, size_t(length) + 12});
    } else if (type == kChunkEnd) {
      end = true;
    }
    at += size_t(length) + 12;
  }
  if (!end) return bad("no END_ chunk (the file is cut)", b.size());
  if (!toc) return bad("no TOC_ chunk", b.size());
  if (!segm) s->first_gop = 0, s->gop_count = s->total_gops = s->gops.size();
  if (s->gops.size() != s->gop_count)
    return bad("SEGM announces " + std::to_string(s->gop_count) + " GOPs, the file holds " + std::to_string(s->gops.size()), at);
  return Status::Ok();
}

struct ConcatArgs {
  std::vector<std::string> parts;
  std::string output;
};

int RunConcat(const ConcatArgs& a) {
  const bool to_stdout = a.output == "-";  // as encode -o -: the stream to stdout, the report to stderr
  if (to_stdout) {
    Status st = CheckBinaryStdout();
    if (!st.ok()) return ReportError(st);
  }
  std::vector<Segment> segs(a.parts.size());
  for (size_t i = 0; i < a.parts.size(); ++i) {
    segs[i].path = a.parts[i];
    Result<std::vector<uint8_t>> read = ReadStream(a.parts[i]);
    if (!read.ok()) return ReportError(read.status());
    segs[i].bytes = std::move(*read);
    Status st = ParseSegment(&segs[i]);
    if (!st.ok()) return ReportError(st);
  }
  std::sort(segs.begin(), segs.end(), [](const Segment& x, const Segment& y) { return x.first_gop < y.first_gop; });
  uint64_t next = 0;
  const Segment& first = segs[0];
  for (const Segment& s : segs) {
    if (s.header_end != first.header_end || !std::equal(s.bytes.begin(), s.bytes.begin() + ptrdiff_t(s.header_end), first.bytes.begin()))
      return ReportError(Status(StatusCode::kInvalidData, s.path + ": its header chunks (HEAD, BASE, ORIG) differ from " + first.path +
                                                              "'s: the segments come from different inputs or settings"));
    if (s.total_gops != first.total_gops)
      return ReportError(Status(StatusCode::kInvalidData, s.path + ": a segment of " + std::to_string(s.total_gops) + " GOPs, " +
                                                              first.path + " of " + std::to_string(first.total_gops)));
    if (s.first_gop != next)
      return ReportError(Status(StatusCode::kInvalidData,
                                s.first_gop > next ? "GOPs " + std::to_string(next) + ".." + std::to_string(s.first_gop - 1) +
                                                         " are in no segment (before " + s.path + ")"
                                                   : s.path + ": its GOPs overlap the previous segment's"));
    next += s.gop_count;
  }
  if (next != first.total_gops)
    return ReportError(Status(StatusCode::kInvalidData, "GOPs " + std::to_string(next) + ".." + std::to_string(first.total_gops - 1) +
                                                            " are in no segment (after " + segs.back().path + ")"));
  std::vector<uint64_t> sizes;
  for (const Segment& s : segs)
    for (const auto& g : s.gops) sizes.push_back(g.second);
  ByteWriter toc, out;
  WriteToc(sizes, &toc);
  out.Bytes(first.bytes.data(), first.header_end);
  WriteChunk(kChunkToc, toc.bytes(), &out);
  for (const Segment& s : segs)
    for (const auto& g : s.gops) out.Bytes(s.bytes.data() + g.first, g.second);
  WriteChunk(kChunkEnd, {}, &out);
  if (to_stdout) {
    if (std::fwrite(out.bytes().data(), 1, out.size(), stdout) != out.size() || std::fflush(stdout) != 0)
      return ReportError(Status(StatusCode::kIoError, "-o -: cannot write the stream to stdout"));
  } else {
    Status st = WriteFileAtomically(a.output, out.bytes());
    if (!st.ok()) return ReportError(st);
  }
  std::fprintf(to_stdout ? stderr : stdout, "%s: %zu bytes, %zu GOPs from %zu segments\n",
               to_stdout ? "stdout" : a.output.c_str(), out.size(), sizes.size(), segs.size());
  return kExitOk;
}

}  // namespace

void RegisterConcat(CLI::App& app, int* exit_code) {
  auto* cmd = app.add_subcommand("concat", "Join the segments of a segment-parallel encode (encode --frames A:B) into one stream");
  auto a = std::make_shared<ConcatArgs>();
  cmd->add_option("parts", a->parts, "Segment files, in any order")->required();
  cmd->add_option("-o,--output", a->output, "Output .mwv file (-: stdout; the report goes to stderr)")->required();
  cmd->callback([a, exit_code]() { *exit_code = RunConcat(*a); });
}

}  // namespace meshwave::cli
