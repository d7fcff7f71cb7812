#!/usr/bin/env bash
# CI smoke of the decoder harnesses: seeds are small encodes of the procedural
# sample in every mode (prefixed with the harness's option byte), then mutations.
# Usage: smoke_decoder.sh MESHWAVE SMOKE_DECODER SMOKE_DECODER_NOCRC
set -euo pipefail
mw="$1"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$mw" generate "$work/torus.pc2" --frames 12 --major 24 --minor 8 > /dev/null
for mode in i ii iii auto; do
  "$mw" encode "$work/torus.pc2" -o "$work/$mode.mwv" --mode "$mode" --rate 6 --levels 1 --gop 4 > /dev/null
  for opt in 00 01 03 41; do
    { printf "\\x$opt"; cat "$work/$mode.mwv"; } > "$work/$mode-$opt.seed"
  done
done
"$2" 20000 "$work"/*.seed
"$3" 20000 "$work"/*.seed
