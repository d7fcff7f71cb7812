// PART (spec 4.8): the limits both sides of the chunk share.
#pragma once

#include <cstdint>

namespace meshwave {

constexpr uint32_t kMaxPartMaterials = 256;
constexpr uint32_t kMaxParts = 65536;
constexpr uint32_t kMaxPartNameBytes = 255;  // a name's length is a u8
// flags of a material
constexpr uint8_t kMaterialDoubleSided = 1;
constexpr uint8_t kMaterialBaseColorTexture = 2;

}  // namespace meshwave
