#!/usr/bin/env bash
# Segment-parallel encode on one machine with GNU parallel: every segment is
# its own `meshwave encode --frames A:B` process, then `meshwave concat`.
# With --quality the result is byte for byte the stream of one encode.
# Usage: parallel-encode.sh MESHWAVE IN OUT.mwv JOBS GOPS_PER_SEGMENT [encode options...]
#   e.g. parallel-encode.sh build/codec/meshwave walk.pc2 walk.mwv 4 2 --quality 70 --threads 1
set -euo pipefail
mw="$1" in="$2" out="$3" jobs="$4" per="$5"
shift 5
gop=128
args=("$@")
for ((i = 0; i < ${#args[@]}; ++i)); do [ "${args[i]}" = "--gop" ] && gop="${args[i + 1]}"; done
frames=$("$mw" info --counts "$in" | cut -d" " -f1)
work="$(mktemp -d "$(dirname "$out")/.segments.XXXXXX")"
trap 'rm -rf "$work"' EXIT
ranges=$(bash "$(dirname "$0")/segment-ranges.sh" "$frames" "$gop" "$per")
# {#}: the job number (concat puts the segments in frame order itself).
echo "$ranges" | parallel --halt now,fail=1 -j "$jobs" \
  "$mw" encode "$in" -o "$work/part-{#}.mwv" --frames {} "$@" '>' /dev/null
"$mw" concat "$work"/part-*.mwv -o "$out"
