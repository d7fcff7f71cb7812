#!/usr/bin/env bash
# Segment-parallel encode with GNU parallel (scripts/cluster/parallel-encode.sh)
# gives the bytes of one encode, with --quality; with --rate the joined stream decodes.
# Usage: gnu_parallel_test.sh MESHWAVE
set -euo pipefail
mw="$1"
root="$(cd "$(dirname "$0")/.." && pwd)"
command -v parallel > /dev/null || { echo "GNU parallel is not installed (scripts/install-deps.sh installs it)"; exit 1; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$mw" generate "$work/t.pc2" --frames 150 --major 32 --minor 12 > /dev/null
for mode in iv auto; do
  "$mw" encode "$work/t.pc2" -o "$work/whole.mwv" --gop 16 --quality 72 --mode "$mode" --levels 1 > /dev/null
  bash "$root/scripts/cluster/parallel-encode.sh" "$mw" "$work/t.pc2" "$work/joined.mwv" 3 2 --gop 16 --quality 72 \
    --mode "$mode" --levels 1 --threads 1 > /dev/null
  cmp "$work/whole.mwv" "$work/joined.mwv"
  echo "mode $mode: $(stat -c %s "$work/joined.mwv") bytes, identical to one encode"
done
bash "$root/scripts/cluster/parallel-encode.sh" "$mw" "$work/t.pc2" "$work/rate.mwv" 2 3 --gop 16 --rate 3 --mode iv > /dev/null
"$mw" decode "$work/rate.mwv" --original-connectivity | grep -q "^150 frames of 384 vertices"
ls "$work" | grep -q segments && { echo "segment directory left behind"; exit 1; }
echo "ok"
