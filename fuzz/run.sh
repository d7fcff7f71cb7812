#!/usr/bin/env bash
# Builds the libFuzzer harnesses with clang and runs each for SECONDS (default 60).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DMESHWAVE_BUILD_FUZZ=ON -DMESHWAVE_BUILD_TESTS=OFF -DMESHWAVE_BUILD_BENCH=OFF -DMESHWAVE_BUILD_CLI=OFF \
  -DMESHWAVE_SANITIZE=ON >/dev/null
cmake --build build-fuzz --target fuzz_obj fuzz_off fuzz_ply
for name in obj off ply; do
  corpus="build-fuzz/corpus-$name"
  mkdir -p "$corpus"
  cp fuzz/seeds/*."$name" "$corpus"/ 2>/dev/null || true
  echo "== fuzz_$name for ${seconds}s"
  build-fuzz/fuzz/fuzz_"$name" -max_total_time="$seconds" -max_len=65536 "$corpus" 2>&1 | tail -n 3
done
