#include "mtl.h"

#include "file_bytes.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <set>

namespace meshwave::io {
namespace {

// The whitespace-separated words of one line, a '#' ending it.
std::vector<std::string_view> Words(std::string_view line) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    if (i >= line.size() || line[i] == '#') break;
    const size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    out.push_back(line.substr(start, i - start));
  }
  return out;
}

float Clamp01(float x) { return std::min(1.f, std::max(0.f, x)); }

}  // namespace

Result<std::vector<MtlEntry>> ParseMtl(std::string_view text, const std::string& name) {
  std::vector<MtlEntry> out;
  // Per entry: whether Pm, Pr and Ns were given.
  struct Seen {
    bool pm = false, pr = false;
    float ns = -1;
  };
  std::vector<Seen> seen;
  size_t line_no = 0;
  for (size_t pos = 0; pos < text.size();) {
    const size_t nl = std::min(text.find('\n', pos), text.size());
    const std::string_view line = text.substr(pos, nl - pos);
    pos = nl + 1;
    ++line_no;
    const std::vector<std::string_view> w = Words(line);
    if (w.empty()) continue;
    const std::string where = name + " line " + std::to_string(line_no);
    auto numbers = [&](size_t count, float* v) -> Status {
      if (w.size() < 1 + count) return Status(StatusCode::kParseError, where + ": '" + std::string(w[0]) + "' needs " + std::to_string(count) + " numbers");
      for (size_t k = 0; k < count; ++k) {
        auto [ptr, ec] = std::from_chars(w[1 + k].data(), w[1 + k].data() + w[1 + k].size(), v[k]);
        if (ec != std::errc() || ptr != w[1 + k].data() + w[1 + k].size() || !std::isfinite(v[k]))
          return Status(StatusCode::kParseError, where + ": bad number '" + std::string(w[1 + k]) + "'");
      }
      return Status::Ok();
    };
    if (w[0] == "newmtl") {
      MtlEntry e;
      e.material.metallic = 0;
      for (size_t k = 1; k < w.size(); ++k) e.material.name += (k > 1 ? " " : "") + std::string(w[k]);
      out.push_back(std::move(e));
      seen.emplace_back();
      continue;
    }
    if (out.empty()) continue;  // statements before the first newmtl belong to none
    Material& m = out.back().material;
    float v[3];
    if (w[0] == "Kd" && w.size() >= 2 && (w[1] == "spectral" || w[1] == "xyz")) {
      continue;  // colours as spectra or CIE XYZ: not read, the default stays
    } else if (w[0] == "Kd") {
      MESHWAVE_RETURN_IF_ERROR(numbers(w.size() == 2 ? 1 : 3, v));
      if (w.size() == 2) v[1] = v[2] = v[0];  // "Kd g": a grey
      for (int k = 0; k < 3; ++k) m.base_color[size_t(k)] = Clamp01(v[k]);
    } else if (w[0] == "d" || w[0] == "Tr") {
      MESHWAVE_RETURN_IF_ERROR(numbers(1, v));
      m.base_color[3] = Clamp01(w[0] == "d" ? v[0] : 1 - v[0]);
      m.alpha_mode = m.base_color[3] < 1 ? Material::Alpha::kBlend : Material::Alpha::kOpaque;
    } else if (w[0] == "Ke") {
      MESHWAVE_RETURN_IF_ERROR(numbers(3, v));
      for (int k = 0; k < 3; ++k) m.emissive[size_t(k)] = std::max(0.f, v[k]);
    } else if (w[0] == "Pm") {
      MESHWAVE_RETURN_IF_ERROR(numbers(1, v));
      m.metallic = Clamp01(v[0]), seen.back().pm = true;
    } else if (w[0] == "Pr") {
      MESHWAVE_RETURN_IF_ERROR(numbers(1, v));
      m.roughness = Clamp01(v[0]), seen.back().pr = true;
    } else if (w[0] == "Ns") {
      MESHWAVE_RETURN_IF_ERROR(numbers(1, v));
      seen.back().ns = std::min(1000.f, std::max(0.f, v[0]));
    } else if (w[0] == "map_Kd") {
      // Without options the rest of the line is the file (names may hold
      // spaces); after options ("-bm 1", "-o u v w", ...) the last word is.
      if (w.size() < 2) return Status(StatusCode::kParseError, where + ": map_Kd names no file");
      if (w[1].empty() || w[1][0] != '-') {
        std::string file;
        for (size_t k = 1; k < w.size(); ++k) file += (k > 1 ? " " : "") + std::string(w[k]);
        out.back().texture = file;
      } else {
        out.back().texture = std::string(w.back());
      }
    }
  }
  for (size_t k = 0; k < out.size(); ++k)
    if (!seen[k].pr && seen[k].ns >= 0) out[k].material.roughness = 1 - std::sqrt(seen[k].ns / 1000.f);
  return out;
}

std::string MtlText(const std::vector<Material>& materials, const std::string& texture, std::vector<std::string>* names) {
  std::string out = "# meshwave\n";
  std::set<std::string> taken;
  names->clear();
  for (size_t k = 0; k < materials.size(); ++k) {
    const Material& m = materials[k];
    // One line names the material: no line breaks, and a unique, non-empty name.
    std::string n = m.name;
    std::replace(n.begin(), n.end(), '\n', ' ');
    std::replace(n.begin(), n.end(), '\r', ' ');
    while (n.empty() || taken.count(n)) n += "_" + std::to_string(k);
    taken.insert(n);
    names->push_back(n);
    out += "newmtl " + n + "\nKd";
    for (int c = 0; c < 3; ++c) out += ' ', AppendFloat(m.base_color[size_t(c)], &out);
    out += "\nd ";
    AppendFloat(m.base_color[3], &out);
    out += "\nKe";
    for (int c = 0; c < 3; ++c) out += ' ', AppendFloat(m.emissive[size_t(c)], &out);
    out += "\nPm ";
    AppendFloat(m.metallic, &out);
    out += "\nPr ";
    AppendFloat(m.roughness, &out);
    out += '\n';
    if (m.base_color_texture && !texture.empty()) out += "map_Kd " + texture + "\n";
    out += '\n';
  }
  return out;
}

}  // namespace meshwave::io
