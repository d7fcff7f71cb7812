// Writes and reads back a procedural animation and measures it against itself.
#include <cstdio>

#include "meshwave/io.h"
#include "meshwave/metrics.h"
#include "meshwave/procedural.h"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  meshwave::Animation a = meshwave::MakeWavingTorus(16, 8, 4);
  const std::string path = std::string(argv[1]) + "/consumer.pc2";
  if (!meshwave::WriteAnimation(a, path).ok()) return 1;
  meshwave::Result<meshwave::Animation> b = meshwave::ReadAnimation(path);
  if (!b.ok()) return 1;
  meshwave::Result<double> kg = meshwave::KarniGotsmanError(a, *b);
  std::printf("kg %g\n", kg.ok() ? *kg : -1.0);
  return kg.ok() && *kg == 0.0 ? 0 : 1;
}
