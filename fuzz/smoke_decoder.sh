#!/usr/bin/env bash
# CI smoke of the decoder harnesses: seeds are small encodes of the procedural
# sample in every mode (prefixed with the harness's option byte), then mutations.
# Then the streaming, header and path-based reader harnesses.
# Usage: smoke_decoder.sh MESHWAVE DECODER DECODER_NOCRC STREAM HEADERS PC2 MDD GLB DATA_DIR
set -euo pipefail
mw="$1"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$mw" generate "$work/torus.pc2" --frames 12 --major 24 --minor 8 > /dev/null
for mode in i ii iii iv auto; do
  "$mw" encode "$work/torus.pc2" -o "$work/$mode.mwv" --mode "$mode" --rate 6 --levels 1 --gop 4 > /dev/null
  for opt in 00 01 03 41; do
    { printf "\\x$opt"; cat "$work/$mode.mwv"; } > "$work/$mode-$opt.seed"
  done
done
# HEAD.period (a repeat band in both GOPs), modes iv and i.
for mode in i iv; do
  "$mw" encode "$work/torus.pc2" -o "$work/period-$mode.mwv" --mode "$mode" --rate 6 --gop 8 --period 3 > /dev/null
  for opt in 00 01 03 41; do { printf "\\x$opt"; cat "$work/period-$mode.mwv"; } > "$work/period-$mode-$opt.seed"; done
done
# ATTR (4.7): the torus as glTF with TEXCOORD_0 and COLOR_0.
"$mw" generate "$work/torus.glb" --frames 12 --major 24 --minor 8 --attributes > /dev/null
"$mw" encode "$work/torus.glb" -o "$work/attr.mwv" --mode iv --rate 24 --gop 4 --vertex-base 24 --attribute-bits 12 > /dev/null
for opt in 00 01 03 41; do { printf "\\x$opt"; cat "$work/attr.mwv"; } > "$work/attr-$opt.seed"; done
# PART (4.8): three tori, each an input part with its material.
"$mw" generate "$work/parts.glb" --frames 8 --major 12 --minor 6 --parts 3 > /dev/null
"$mw" encode "$work/parts.glb" -o "$work/parts.mwv" --mode iv --rate 12 --gop 4 --vertex-base 24 > /dev/null
for opt in 00 01 03 41; do { printf "\\x$opt"; cat "$work/parts.mwv"; } > "$work/parts-$opt.seed"; done
# Isolated vertices (spec 3) and polygons (POLY, 4.9): conformance vectors of the torus.
for v in mode4-isolated mode3-isolated mode4-polygons mode1-polygons; do
  for opt in 00 01 03 41; do { printf "\\x$opt"; cat "$(dirname "$0")/../format-spec/conformance/valid"/$v.mwv; } > "$work"/$v-$opt.seed; done
done
"$2" 20000 "$work"/*.seed
"$3" 20000 "$work"/*.seed
for f in "$work"/*.seed; do { printf '\x03\x10\x40\xff\x00\x07\x80\x20'; tail -c +2 "$f"; } > "${f%.seed}.stream"; done
"$4" 5000 "$work"/*.stream
"$5" 20000 "$work"/*.seed
/usr/bin/python3 "$(dirname "$0")/make_cache_seeds.py" "$work"
"$6" 3000 "$work/seed.pc2"
"$7" 3000 "$work/seed.mdd"
if [ -f "$9/gltf/Fox.glb" ]; then "$8" 300 "$9/gltf/Fox.glb"; fi
