#!/usr/bin/env bash
# WebAssembly decode speed against draco3d (npm) on the same frames and against
# the native decoder (bindings/web/bench.mjs). Writes Markdown to OUT (default
# bench/RESULTS-web.md). Not in CI: a few minutes, builds included.
# Usage: bench/web.sh [OUT]
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-bench/RESULTS-web.md}"
bash scripts/install-deps.sh
data="${MESHWAVE_DATA_DIR:-$(pwd)/../shared/data}"
bash scripts/build.sh build-bench -DMESHWAVE_BUILD_BENCH=ON -DMESHWAVE_BUILD_TESTS=OFF -DMESHWAVE_DATA_DIR="$data" > /dev/null
bash bindings/web/build.sh build-web > /dev/null
node bindings/web/bench.mjs --cli build-bench/codec/meshwave --speed build-bench/bench/meshwave_decode_speed \
  --web build-web/web --data "$data" > "$out.tmp"
mv "$out.tmp" "$out"
echo "wrote $out" >&2
