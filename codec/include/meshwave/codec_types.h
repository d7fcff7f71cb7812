// Enumerations shared by the encoder settings and the bitstream (their values
// are the ones written in HEAD; see format-spec/README.md).
#pragma once

#include <cstdint>

namespace meshwave {

enum class EncodeMode : uint8_t {
  kTemporal = 1,           // (i) temporal wavelet on the input connectivity
  kRemeshedTemporal = 2,   // (ii) temporal wavelet after remeshing
  kSpatioTemporal = 3,     // (iii) spatio-temporal wavelet after remeshing
  kVertexHierarchy = 4,    // (iv) spatial lifting over a vertex hierarchy of the input mesh, then temporal
};
// "i" .. "iv" for a mode number 1 .. 4 (HEAD's, EncodeReport::mode), "?" for any other.
inline const char* ModeName(int mode) {
  static const char* const kNames[] = {"?", "i", "ii", "iii", "iv"};
  return kNames[mode >= 1 && mode <= 4 ? mode : 0];
}
inline const char* ModeName(EncodeMode mode) { return ModeName(int(mode)); }
enum class TemporalWavelet : uint8_t { kHaar = 0, kLeGall53 = 1, kCdf97 = 2 };
enum class SpatialWavelet : uint8_t { kLinear = 0, kButterfly = 1, kLoop = 2 };

}  // namespace meshwave
