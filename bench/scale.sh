#!/usr/bin/env bash
# Encoder at scale: peak memory and time of encode and decode on the shared
# sequences (against Draco per frame), on the shared glTF files' longest clips,
# on generated 100k-vertex animations of 250-2000 frames and a 34k-vertex one of
# 1000 frames; threads 1 against 2; segment-parallel against one process.
# Writes Markdown to OUT (default bench/RESULTS-scale.md). Not in CI: about 40 minutes.
# Usage: bench/scale.sh [OUT]
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-bench/RESULTS-scale.md}"
bash scripts/install-deps.sh
data="${MESHWAVE_DATA_DIR:-$(pwd)/../shared/data}"
bash scripts/build.sh build-bench -DMESHWAVE_BUILD_BENCH=ON -DMESHWAVE_BUILD_TESTS=OFF -DMESHWAVE_DATA_DIR="$data" > /dev/null
mw="$(pwd)/build-bench/codec/meshwave"
rd="$(pwd)/build-bench/bench/meshwave_rd"
work="${MESHWAVE_SCALE_WORK:-$(mktemp -d)}"
mkdir -p "$work"
trap 'rm -rf "$work"' EXIT
py() { /usr/bin/python3 -c "$@"; }
# Runs a command under GNU time: sets S (seconds) and P (peak MiB); its stdout in stdout.txt.
measure() {
  /usr/bin/time -f "%e %M" -o "$work/time.txt" "$@" > "$work/stdout.txt" 2> "$work/stderr.txt" || return 1
  local kb
  read -r S kb < "$work/time.txt"
  P=$((kb / 1024))
}
json() { py 'import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])' "$work/stdout.txt" "$1"; }

{
echo "# Encoder at scale (bench/scale.sh)"
echo
echo "Produced by \`bash bench/scale.sh\` on $(nproc) cores ($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)," \
  "$(($(grep MemTotal /proc/meminfo | awk '{print $2}') / 1024 / 1024)) GiB, Debian 12), $(date -u +%Y-%m-%d)."
echo "Peak memory is the process's maximum resident set (GNU time). meshwave encodes with its defaults"
echo "(\`--mode auto\`, every core) unless a row says otherwise."
echo
echo "## Shared sequences, --rate 2"
echo
echo "| sequence | frames x vertices | encode s | encode peak MiB | Draco encode s (every frame, 12 bits) | encode / Draco | decode s (original connectivity, 1 thread) | decode peak MiB | mode kept |"
echo "|---|---|---|---|---|---|---|---|---|"
for seq in horse-gallop samba pcow chickenCrossing; do
  f="$data/$seq.pc2"
  measure "$mw" encode "$f" -o "$work/$seq.mwv" --rate 2 --json; es=$S ep=$P
  mode=$(json mode_used) frames=$(json frames) verts=$(json input_vertices)
  measure "$mw" decode "$work/$seq.mwv" --original-connectivity --threads 1; ds=$S dp=$P
  measure "$rd" --draco-only "$f" 12 > /dev/null
  draco=$(awk '{print $2}' "$work/stdout.txt")
  echo "| $seq | $frames x $verts | $es | $ep | $draco | $(py "print(f'{$es / $draco:.1f}x')") | $ds | $dp | $mode |"
done
echo
echo "## Shared glTF files, every clip together (--clip all), --rate 2"
echo
echo "| file | frames x vertices | encode s | encode peak MiB | decode s | decode peak MiB | mode kept |"
echo "|---|---|---|---|---|---|---|"
for f in "$data"/gltf/*.gl*; do
  name=$(basename "$f")
  if ! measure "$mw" encode "$f" --clip all -o "$work/g.mwv" --rate 2 --json; then
    echo "| $name | - | refused: $(tail -n 1 "$work/stderr.txt") | | | | |"; continue
  fi
  es=$S ep=$P
  mode=$(json mode_used) frames=$(json frames) verts=$(json input_vertices)
  measure "$mw" decode "$work/g.mwv" --original-connectivity --threads 1; ds=$S dp=$P
  echo "| $name | $frames x $verts | $es | $ep | $ds | $dp | $mode |"
done
echo
echo "## Generated animations: 100,000 vertices (meshwave generate --major 500 --minor 200)"
echo
echo "Mode (iv), then the default (auto). Memory at 2000 frames against 250 is the target (within 15 %)."
echo "The generator's wave repeats every 60 frames, so these encodes find HEAD.period 60 (--period auto)."
echo
echo "| frames | settings | encode s | s per frame | encode peak MiB | vs 250 frames | GOPs spilled | decode to .pc2 s (1 thread) | decode peak MiB |"
echo "|---|---|---|---|---|---|---|---|---|"
for settings in "--mode iv --rate 2" "--mode iv --quality 80" "--rate 2"; do
  base=""
  for n in 250 500 1000 2000; do
    [ -f "$work/g$n.pc2" ] || "$mw" generate --major 500 --minor 200 --frames "$n" "$work/g$n.pc2" > /dev/null
    # shellcheck disable=SC2086
    if ! measure "$mw" encode "$work/g$n.pc2" -o "$work/g.mwv" $settings --json; then
      echo "| $n | \`$settings\` | failed: $(tail -n 1 "$work/stderr.txt") | | | | | | |"; continue
    fi
    es=$S ep=$P
    twice=$(json gops_spilled)
    [ -z "$base" ] && base="$ep"
    # To a .pc2: above 2 GiB of output (2000 frames) it is written frame by frame.
    measure "$mw" decode "$work/g.mwv" --original-connectivity --threads 1 -o "$work/d.pc2"; ds=$S dp=$P
    rm -f "$work/d.pc2" "$work/d.obj"
    echo "| $n | \`$settings\` | $es | $(py "print(f'{$es / $n:.3f}')") | $ep | $(py "print(f'{$ep / $base:.2f}x')") | $twice | $ds | $dp |"
  done
done
echo
echo "With --rate the passes the allocation may still keep (about 1.5 times the output) wait in a"
echo "temporary file beyond 1/32 of a GOP's working set; --no-spill codes those GOPs again instead,"
echo "and --max-memory lowers the GOPs in flight:"
echo
echo "| frames | settings | encode s | encode peak MiB | GOPs spilled (MiB) | GOPs coded twice | bytes identical to the default |"
echo "|---|---|---|---|---|---|---|"
for n in 250 2000; do
  "$mw" encode "$work/g$n.pc2" -o "$work/free.mwv" --mode iv --rate 2 > /dev/null
  for extra in "--no-spill" "--max-memory 400M" "--max-memory 400M --no-spill"; do
    # shellcheck disable=SC2086
    measure "$mw" encode "$work/g$n.pc2" -o "$work/cap.mwv" --mode iv --rate 2 $extra --json
    echo "| $n | \`--mode iv --rate 2 $extra\` | $S | $P | $(json gops_spilled) ($(( $(json bytes_spilled) / 1048576 ))) | $(json gops_coded_twice) | $(cmp -s "$work/free.mwv" "$work/cap.mwv" && echo yes || echo NO) |"
  done
done
echo
echo "## --max-error on samba (default settings: mode iv)"
echo
echo "| --max-error | encode s | bpvf | measured RMS % diag |"
echo "|---|---|---|---|"
for e in 0.02 0.05 0.1; do
  measure "$mw" encode "$data/samba.pc2" -o "$work/e.mwv" --max-error "$e" --json
  echo "| $e | $S | $(py "print(f'{$(json bpvf):.3f}')") | $(py "print(f'{$(json measured_rms_percent_diag):.4f}')") |"
done
echo
echo "## A 34,300-vertex animation of 1000 frames (--major 245 --minor 140), --rate 2, defaults"
echo
"$mw" generate --major 245 --minor 140 --frames 1000 "$work/c.pc2" > /dev/null
measure "$mw" encode "$work/c.pc2" -o "$work/c.mwv" --rate 2 --json; es=$S ep=$P
echo "Encode: $es s, peak $ep MiB, mode $(json mode_used), $(json bpvf) bpvf (targets: under 600 s and 2048 MiB)."
echo
echo "## Threads and segments (100k vertices, 1000 frames, --mode iv --quality 80)"
echo
echo "| run | s | peak MiB (largest process) | bytes identical to one process |"
echo "|---|---|---|---|"
cat "$work/g1000.pc2" > /dev/null  # the same page cache for every run
measure "$mw" encode "$work/g1000.pc2" -o "$work/t2.mwv" --mode iv --quality 80 --threads 2  # warm-up
measure "$mw" encode "$work/g1000.pc2" -o "$work/t1.mwv" --mode iv --quality 80 --threads 1; s1=$S p1=$P
measure "$mw" encode "$work/g1000.pc2" -o "$work/t2.mwv" --mode iv --quality 80 --threads 2; s2=$S p2=$P
echo "| one process, --threads 1 | $s1 | $p1 | reference |"
echo "| one process, --threads 2 | $s2 | $p2 | $(cmp -s "$work/t1.mwv" "$work/t2.mwv" && echo yes || echo NO) (speed-up $(py "print(f'{$s1 / $s2:.2f}x')")) |"
measure bash scripts/cluster/parallel-encode.sh "$mw" "$work/g1000.pc2" "$work/t3.mwv" 2 2 --mode iv --quality 80 --threads 1; s3=$S p3=$P
echo "| GNU parallel, 2 processes of --threads 1, segments of 2 GOPs, then concat | $s3 | $p3 (GNU time of the script: its largest child) | $(cmp -s "$work/t1.mwv" "$work/t3.mwv" && echo yes || echo NO) |"
} > "$out"
echo "wrote $out"
