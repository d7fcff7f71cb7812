#!/usr/bin/env bash
# Remeshing error and time on the shared sequences, both tracking modes, as a
# Markdown table (stdout). Usage: bench/remesh.sh [BUILD_DIR] [extra remesh args]
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"
shift || true
data="${MESHWAVE_DATA_DIR:-../shared/data}"
mw="$build/codec/meshwave"
echo "| sequence | tracking | base V | finest V | RMS % diag | max % diag | KG % (resampled) | remesh s (1 thread) |"
echo "|---|---|---|---|---|---|---|---|"
for seq in horse-gallop samba pcow chickenCrossing; do
  for tracking in surface affine; do
    timing=$("$mw" remesh "$data/$seq.pc2" --tracking "$tracking" --threads 1 --no-error --json "$@")
    errors=$("$mw" remesh "$data/$seq.pc2" --tracking "$tracking" --frame-step 4 --json "$@")
    /usr/bin/python3 - "$seq" "$tracking" "$timing" "$errors" <<'PY'
import json, sys
seq, tracking, timing, errors = sys.argv[1], sys.argv[2], json.loads(sys.argv[3]), json.loads(sys.argv[4])
s = timing["seconds"]
remesh = s["motion"] + s["maps"] + s["subdivision"] + s["frames"]
print(f"| {seq} | {tracking} | {errors['base_vertices']} | {errors['level_vertices'][-1]} | "
      f"{errors['rms_percent_diag']:.4f} | {errors['hausdorff_percent_diag']:.3f} | {errors['kg_percent']:.3f} | {remesh:.2f} |")
PY
  done
done
