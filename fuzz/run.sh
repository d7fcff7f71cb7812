#!/usr/bin/env bash
# Builds the libFuzzer harnesses with clang and runs each for SECONDS (default 60).
# Decoder seeds are made by encoding the procedural sample (never shared data).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DMESHWAVE_BUILD_FUZZ=ON -DMESHWAVE_BUILD_TESTS=OFF -DMESHWAVE_BUILD_BENCH=OFF -DMESHWAVE_BUILD_CLI=ON \
  -DMESHWAVE_SANITIZE=ON >/dev/null
cmake --build build-fuzz --target fuzz_obj fuzz_off fuzz_ply fuzz_decoder fuzz_decoder_nocrc fuzz_stream fuzz_headers \
  fuzz_pc2 fuzz_mdd fuzz_glb fuzz_mtl meshwave
for name in obj off ply; do
  corpus="build-fuzz/corpus-$name"
  mkdir -p "$corpus"
  cp fuzz/seeds/*."$name" "$corpus"/ 2>/dev/null || true
  echo "== fuzz_$name for ${seconds}s"
  build-fuzz/fuzz/fuzz_"$name" -max_total_time="$seconds" -max_len=65536 "$corpus" 2>&1 | tail -n 3
done
# Seeds: small real encodes (every mode), prefixed with the option byte.
seeds="build-fuzz/seeds-decoder"
mkdir -p "$seeds"
mw=build-fuzz/codec/meshwave
"$mw" generate "$seeds/torus.pc2" --frames 12 --major 24 --minor 8 > /dev/null
for mode in i ii iii iv; do
  "$mw" encode "$seeds/torus.pc2" -o "$seeds/$mode.mwv" --mode "$mode" --rate 6 --levels 1 --gop 4 > /dev/null
  for opt in 00 01 03 41; do
    { printf "\\x$opt"; cat "$seeds/$mode.mwv"; } > "$seeds/$mode-$opt.seed"
  done
done
for mode in i iv; do  # HEAD.period: a repeat band in both GOPs
  "$mw" encode "$seeds/torus.pc2" -o "$seeds/period-$mode.mwv" --mode "$mode" --rate 6 --gop 8 --period 3 > /dev/null
  for opt in 00 01 03 41; do { printf "\\x$opt"; cat "$seeds/period-$mode.mwv"; } > "$seeds/period-$mode-$opt.seed"; done
done
"$mw" generate "$seeds/torus.glb" --frames 12 --major 24 --minor 8 --attributes > /dev/null
"$mw" encode "$seeds/torus.glb" -o "$seeds/attr.mwv" --mode iv --rate 24 --gop 4 --vertex-base 24 --attribute-bits 12 > /dev/null
for opt in 00 01 03 41; do { printf "\\x$opt"; cat "$seeds/attr.mwv"; } > "$seeds/attr-$opt.seed"; done
"$mw" generate "$seeds/parts.glb" --frames 8 --major 12 --minor 6 --parts 3 > /dev/null  # PART (spec 4.8)
"$mw" encode "$seeds/parts.glb" -o "$seeds/parts.mwv" --mode iv --rate 12 --gop 4 --vertex-base 24 > /dev/null
for opt in 00 01 03 41; do { printf "\\x$opt"; cat "$seeds/parts.mwv"; } > "$seeds/parts-$opt.seed"; done
# Isolated vertices (spec 3), polygons (POLY, 4.9), a lone triangle (an empty vertex order, 3), the
# triangle order alone (4.1) and scaled normals (6): conformance vectors of the torus.
for v in mode4-isolated mode3-isolated mode4-polygons mode1-polygons mode4-lone-triangle mode4-keep-order mode4-scale-up \
    mode4-scale-down; do
  for opt in 00 01 03 41; do { printf "\\x$opt"; cat format-spec/conformance/valid/$v.mwv; } > "$seeds"/$v-$opt.seed; done
done
for f in "$seeds"/*.seed; do { printf '\x03\x10\x40\xff\x00\x07\x80\x20'; tail -c +2 "$f"; } > "${f%.seed}.stream"; done
/usr/bin/python3 fuzz/make_cache_seeds.py "$seeds"
data="${MESHWAVE_DATA_DIR:-$(pwd)/../shared/data}"
declare -A seedglob=([decoder]="$seeds/*.seed" [decoder_nocrc]="$seeds/*.seed" [stream]="$seeds/*.stream"
  [headers]="$seeds/*.seed" [pc2]="$seeds/seed.pc2" [mdd]="$seeds/seed.mdd" [glb]="$data/gltf/Fox.glb $seeds/parts.glb" [mtl]="fuzz/seeds/*.mtl")
for name in decoder decoder_nocrc stream headers pc2 mdd glb mtl; do
  corpus="build-fuzz/corpus-$name"
  mkdir -p "$corpus"
  cp ${seedglob[$name]} "$corpus"/ 2>/dev/null || true
  echo "== fuzz_$name for ${seconds}s"
  build-fuzz/fuzz/fuzz_"$name" -max_total_time="$seconds" -max_len=262144 -rss_limit_mb=2048 "$corpus" 2>&1 | tail -n 3
done
