#!/usr/bin/env bash
# KG on the input's own connectivity at eight points, each shared sequence near KG 0.15 % and
# 0.05 %, for mode (iv) with the given encoder options: the check behind the rows of
# bench/RESULTS.md's mode iv table that say "over 8 points".
# Usage: bench/kg_points.sh OUT.tsv [meshwave encode options]
#        bench/kg_points.sh --compare BASE.tsv TEST.tsv   (per-point KG ratios, geometric mean)
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = "--compare" ]; then
  paste "$2" "$3" | awk -F'\t' '{ r = $8 / $4; s += log(r); n++; printf "%s %s: %.4f -> %.4f (%.3f)\n", $1, $2, $4, $8, r }
    END { printf "geometric mean of the ratios: %.4f\n", exp(s / n) }'
  exit 0
fi
out="$1"
shift
data="${MESHWAVE_DATA_DIR:-$(pwd)/../shared/data}"
mw=build-bench/codec/meshwave
[ -x "$mw" ] || bash scripts/build.sh build-bench -DMESHWAVE_BUILD_BENCH=ON -DMESHWAVE_BUILD_TESTS=OFF -DMESHWAVE_DATA_DIR="$data" > /dev/null
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
: > "$out"
for point in "horse-gallop 2.5" "horse-gallop 5" "samba 1.5" "samba 3.5" "pcow 5.5" "pcow 9.5" \
             "chickenCrossing 2.2" "chickenCrossing 3.2"; do
  read -r seq rate <<< "$point"
  "$mw" encode "$data/$seq.pc2" -o "$tmp/s.mwv" --mode iv --rate "$rate" --threads 1 "$@" > /dev/null
  "$mw" decode "$tmp/s.mwv" --original-connectivity -o "$tmp/d.pc2" > /dev/null
  kg=$("$mw" eval "$data/$seq.pc2" "$tmp/d.pc2" --frame-step 100000 --json |
       /usr/bin/python3 -c 'import json, sys; print(json.load(sys.stdin)["kg_percent"])')
  printf "%s\t%s\t%s\t%s\n" "$seq" "$rate" "$(stat -c %s "$tmp/s.mwv")" "$kg" | tee -a "$out"
done
