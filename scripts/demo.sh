#!/usr/bin/env bash
# The main job on the bundled sample: installs the dependencies, builds, writes
# the project's procedural sample animation, encodes it at 2 bits per vertex per
# frame, decodes it onto its own connectivity and prints rate, distortion and time.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh build -DMESHWAVE_BUILD_TESTS=OFF -DMESHWAVE_BUILD_BENCH=OFF
mw=build/codec/meshwave
mkdir -p build/sample
$mw generate build/sample/torus.pc2 --frames 90
echo "== meshwave info build/sample/torus.pc2"
$mw info build/sample/torus.pc2
echo "== meshwave encode (2 bpvf)"
$mw encode build/sample/torus.pc2 -o build/sample/torus.mwv --rate 2
echo "== meshwave decode --original-connectivity"
$mw decode build/sample/torus.mwv -o build/sample/decoded.pc2 --original-connectivity
echo "== meshwave eval (input against decoded)"
$mw eval build/sample/torus.pc2 build/sample/decoded.pc2
