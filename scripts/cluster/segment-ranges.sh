#!/usr/bin/env bash
# Frame ranges of a segment-parallel encode, one "A:B" per line: segments of
# GOPS_PER_SEGMENT GOPs of GOP frames over FRAMES frames (the last one shorter).
# Usage: segment-ranges.sh FRAMES [GOP=128] [GOPS_PER_SEGMENT=4]
set -euo pipefail
frames="$1" gop="${2:-128}" per="${3:-4}"
step=$((gop * per))
for ((a = 0; a < frames; a += step)); do
  b=$((a + step < frames ? a + step : frames))
  echo "$a:$b"
done
