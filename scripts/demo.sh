#!/usr/bin/env bash
# The main job on the bundled sample: installs the dependencies, builds, writes
# the project's procedural sample animation, reads and validates it, prints its
# statistics and a self-comparison with timings.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh build -DMESHWAVE_BUILD_TESTS=OFF -DMESHWAVE_BUILD_BENCH=OFF
mw=build/codec/meshwave
mkdir -p build/sample
$mw generate build/sample/torus.pc2 --frames 90
echo "== meshwave info build/sample/torus.pc2"
$mw info build/sample/torus.pc2
echo "== meshwave eval (self-comparison)"
$mw eval build/sample/torus.pc2 build/sample/torus.pc2
