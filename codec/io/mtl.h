// Wavefront material libraries (.mtl), beside OBJ files: read into the
// metallic-roughness Material that glTF inputs give (animation.h), and written
// back from it.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "meshwave/animation.h"
#include "meshwave/status.h"

namespace meshwave::io {

struct MtlEntry {
  Material material;    // name from newmtl
  std::string texture;  // map_Kd's file, as written (relative to the library); empty: none
};

// Every newmtl of the library, in file order. What a statement sets:
//   Kd r g b       base_color rgb (taken as linear, as Blender writes it)
//   d a / Tr t     base_color alpha a / 1 - t; below 1 the alpha mode is blend
//   Ke r g b       emissive
//   Pm m / Pr r    metallic / roughness (the PBR extension); without Pm the
//                  material is not metallic (0), without Pr the roughness comes
//                  from Ns (1 - sqrt(Ns / 1000)), else 1
//   map_Kd [options] file   the base color texture
// Other statements (Ka, Ks, illum, bump, ...) are skipped. Values are clamped to
// the ranges glTF gives them; a bad number is an error naming the line.
Result<std::vector<MtlEntry>> ParseMtl(std::string_view text, const std::string& name);

// A library of `materials` (names made unique: a repeated or empty one gets
// "_<index>"), each with map_Kd `texture` when it uses the base color texture
// and `texture` is not empty. names[k] gets material k's name in it.
std::string MtlText(const std::vector<Material>& materials, const std::string& texture, std::vector<std::string>* names);

}  // namespace meshwave::io
