#!/usr/bin/env bash
# Mode iv's decode onto the input connectivity on 1 and 2 threads, one-shot
# and streamed (bench/decode_speed.cpp: frames handed to a callback that keeps
# nothing, best of the runs), and the first decode of a fresh process, on
# streams of `meshwave encode --mode iv --rate 2` of the four shared sequences.
# Writes Markdown to OUT (default bench/RESULTS-threads.md). Not in CI: about
# two minutes, build included.
# Usage: bench/decode_threads.sh [OUT]
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-bench/RESULTS-threads.md}"
bash scripts/install-deps.sh
data="${MESHWAVE_DATA_DIR:-$(pwd)/../shared/data}"
bash scripts/build.sh build-bench -DMESHWAVE_BUILD_BENCH=ON -DMESHWAVE_BUILD_TESTS=OFF -DMESHWAVE_DATA_DIR="$data" > /dev/null
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
vfps() { sed 's/.*"vertex_frames_per_second": \([0-9.]*\).*/\1/'; }  # of meshwave_decode_speed's JSON
run() {  # FILE THREADS [--stream] -> vertex-frames/s, best of 4 runs
  build-bench/bench/meshwave_decode_speed "$1" --original-connectivity --repeat 4 --threads "$2" ${3:-} | vfps
}
max() { awk -v a="$1" -v b="$2" 'BEGIN { print (b > a ? b : a) }'; }
mvfs() { awk -v v="$1" 'BEGIN { printf "%.2f", v / 1e6 }'; }
first() {  # FILE -> M vertex-frames/s of a fresh process's only decode, one thread, best of 5 processes
  local best=0
  for _ in 1 2 3 4 5; do
    best=$(max "$best" "$(build-bench/bench/meshwave_decode_speed "$1" --original-connectivity --repeat 1 --threads 1 | vfps)")
  done
  mvfs "$best"
}
{
  echo "# Decode speed: threads, first decode, stages (bench/decode_threads.sh)"
  echo
  echo "Produced by \`bash bench/decode_threads.sh\` on $(nproc) cores ($(lscpu | sed -n 's/^Model name: *//p' | head -1)), $(date -u +%Y-%m-%d)."
  echo "Mode iv at 2 bpvf, decoded onto the input connectivity; M vertex-frames/s, best of 20 runs (the settings in turn)."
  echo "One-shot: \`Decoder::DecodeFrames\`; streamed: \`StreamDecoder\`, the file pushed at once;"
  echo "first decode: the only decode of a fresh process (its buffers' pages touched for the first time), best of 5 processes;"
  echo "a first touch of a 4 KiB page costs $(build-bench/bench/meshwave_page_fault_cost | sed 's/.*: \([0-9.]*\).*/\1/') us on this machine (\`meshwave_page_fault_cost\`)."
  echo
  echo "| sequence | GOPs | one-shot, 1 thread | 2 threads | speed-up | streamed, 1 thread | 2 threads | speed-up | first decode, 1 thread |"
  echo "|---|---|---|---|---|---|---|---|---|"
  for s in horse-gallop samba pcow chickenCrossing; do
    f="$work/$s.mwv"
    build-bench/codec/meshwave encode "$data/$s.pc2" --mesh "$data/$s.obj" --mode iv --rate 2 -o "$f" > /dev/null 2>&1
    gops=$(build-bench/codec/meshwave decode "$f" --original-connectivity -o "$work/out.pc2" --json 2>/dev/null | sed -n 's/.*"gops": *\([0-9]*\).*/\1/p')
    # The four settings in turn, 5 rounds (the machine's speed drifts), best of each.
    a1=0 a2=0 s1=0 s2=0
    for _ in 1 2 3 4 5; do
      a1=$(max "$a1" "$(run "$f" 1)"); a2=$(max "$a2" "$(run "$f" 2)")
      s1=$(max "$s1" "$(run "$f" 1 --stream)"); s2=$(max "$s2" "$(run "$f" 2 --stream)")
    done
    a1=$(mvfs "$a1") a2=$(mvfs "$a2") s1=$(mvfs "$s1") s2=$(mvfs "$s2") c1=$(first "$f")
    echo "| $s | ${gops:-?} | $a1 | $a2 | $(awk -v a="$a1" -v b="$a2" 'BEGIN { printf "%.2fx", b / a }') | $s1 | $s2 | $(awk -v a="$s1" -v b="$s2" 'BEGIN { printf "%.2fx", b / a }') | $c1 |"
  done
  echo
  echo "Where one thread's time goes (\`DecodeInfo::stages\` of the fastest of 10 one-shot decodes, ms): the header"
  echo "chunks (BASE's connectivity and vertex hierarchy), the zerotree blocks, the inverse temporal lifting,"
  echo "the spatial synthesis (fan frames, update, prediction) and the output frames."
  echo
  echo "| sequence | total | headers | zerotree | temporal | spatial | output | all but the zerotree |"
  echo "|---|---|---|---|---|---|---|---|"
  for s in horse-gallop samba pcow chickenCrossing; do
    j=$(build-bench/bench/meshwave_decode_speed "$work/$s.mwv" --original-connectivity --repeat 10 --threads 1)
    field() { echo "$j" | sed "s/.*\"$1\": \([0-9.]*\).*/\1/"; }
    awk -v t="$(field seconds)" -v h="$(field headers)" -v c="$(field coefficients)" -v tl="$(field temporal)" \
        -v sp="$(field spatial)" -v o="$(field output)" -v name="$s" \
        'BEGIN { printf "| %s | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f |\n", name, t * 1e3, h * 1e3, c * 1e3, tl * 1e3, sp * 1e3, o * 1e3, (h + tl + sp + o) * 1e3 }'
  done
} > "$out.tmp"
mv "$out.tmp" "$out"
echo "wrote $out" >&2
