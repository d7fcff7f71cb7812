// Procedural animations made by meshwave itself: the bundled sample and test
// shapes with known topology.
#pragma once

#include <cstdint>

#include "meshwave/animation.h"

namespace meshwave {

// A torus (genus 1, closed) swept by a travelling wave and a slow twist.
// major x minor grid, `frames` frames at 30 fps.
Animation MakeWavingTorus(uint32_t major = 64, uint32_t minor = 24, uint32_t frames = 60);
// The same torus as a textured asset has it: UV seams along i = 0 and j = 0
// (the (major + 1) x (minor + 1) grid, its last row and column at the same
// positions as the first), TEXCOORD_0 = (i / major, j / minor) and a COLOR_0
// (RGB) from the ring angle. Welding gives MakeWavingTorus's mesh back.
Animation MakeTexturedTorus(uint32_t major = 64, uint32_t minor = 24, uint32_t frames = 60);

// `parts` waving tori side by side (x shifted by 3 per torus), each an input
// part as a glTF primitive is: part k has material k % 2 of two ("red",
// "blue"), except that a third and later parts have none when k % 3 == 2.
Animation MakeTorusParts(uint32_t parts, uint32_t major = 16, uint32_t minor = 8, uint32_t frames = 12);

// A flat grid of (nx + 1) x (ny + 1) vertices over [0, sx] x [0, sy] at height z:
// one boundary loop, genus 0. `frames` identical frames.
Animation MakeGrid(uint32_t nx, uint32_t ny, double sx, double sy, double z, uint32_t frames = 2);

// A UV sphere (closed, genus 0) of the given radius around `center`.
Animation MakeSphere(uint32_t stacks, uint32_t slices, double radius, uint32_t frames = 2);

}  // namespace meshwave
