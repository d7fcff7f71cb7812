// ATTR (spec 4.7): the input's static vertex attributes (glTF TEXCOORD_n,
// COLOR_0) and, on request, its base color texture. Limits shared by the
// writer and the parser.
#pragma once

#include <cstdint>
#include <string>

namespace meshwave {

constexpr uint32_t kMaxAttributes = 8;
constexpr uint32_t kMaxAttributeNameLength = 31;
constexpr uint32_t kMaxAttributeBits = 24;
constexpr uint32_t kDefaultAttributeBits = 16;

// Names are glTF semantics: upper-case letters, digits and underscores.
inline bool ValidAttributeName(const std::string& name) {
  if (name.empty() || name.size() > kMaxAttributeNameLength) return false;
  for (char c : name)
    if (!((c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_')) return false;
  return true;
}

inline bool ValidTextureMime(const std::string& mime) { return mime == "image/png" || mime == "image/jpeg"; }

}  // namespace meshwave
