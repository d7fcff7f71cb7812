#!/usr/bin/env bash
# Rate-distortion and speed of Draco per frame and meshwave's modes on the
# shared sequences: results.csv, results.md and PNG plots in OUT.
# Usage: bench/rd.sh [OUT] [meshwave_rd options]   (default OUT: bench/results)
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-bench/results}"
shift || true
bash scripts/install-deps.sh
if ! command -v gnuplot > /dev/null; then
  if [ "$(id -u)" = 0 ]; then apt-get install -y -qq gnuplot-nox > /dev/null; else sudo apt-get install -y -qq gnuplot-nox > /dev/null; fi
fi
data="${MESHWAVE_DATA_DIR:-$(pwd)/../shared/data}"
bash scripts/build.sh build-bench -DMESHWAVE_BUILD_BENCH=ON -DMESHWAVE_BUILD_TESTS=OFF -DMESHWAVE_DATA_DIR="$data"
mkdir -p "$out"
start=$(date +%s)
build-bench/bench/meshwave_rd --data "$data" --out "$out" "$@"
# Peak memory (GNU time, separate processes): meshwave encode and decode at 2 bpvf,
# Draco encoding and decoding every frame at 12 bits.
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
peak() { /usr/bin/time -f %M "$@" 2>&1 >/dev/null | tail -n 1; }
{
  echo
  echo "## Peak memory (MB, one thread; meshwave at 2 bpvf, Draco every frame at 12 bits)"
  echo
  echo "| sequence | meshwave encode | meshwave decode (original connectivity) | meshwave decode (finest level) | Draco encode + decode |"
  echo "|---|---|---|---|---|"
  for seq in horse-gallop samba pcow chickenCrossing; do
    f="$data/$seq.pc2"
    e=$(peak build-bench/codec/meshwave encode "$f" -o "$tmp/$seq.mwv" --rate 2 --threads 1)
    d=$(peak build-bench/codec/meshwave decode "$tmp/$seq.mwv" --original-connectivity --threads 1)
    s=$(peak build-bench/codec/meshwave decode "$tmp/$seq.mwv" --threads 1)
    r=$(peak build-bench/bench/meshwave_rd --draco-only "$f" 12)
    echo "| $seq | $((e / 1024)) | $((d / 1024)) | $((s / 1024)) | $((r / 1024)) |"
  done
} >> "$out/results.md"
for dat in "$out"/*.dat; do
  seq=$(basename "$dat" .dat)
  gnuplot <<GP
set terminal pngcairo size 900,600
set output "$out/$seq.png"
set title "$seq: rate against KG error (original connectivity)"
set xlabel "bits per input vertex per frame"
set ylabel "KG error (%)"
set logscale xy
set grid
set key top right
names = "draco quantize-delta-zstd meshopt meshopt-zstd mode-i mode-ii mode-iii meshwave-3d meshwave meshwave-3d-snap mode-iv"
plot for [i=0:10] "$dat" index i using 1:2 with linespoints title word(names, i + 1)
GP
done
echo "rd.sh: $(( $(date +%s) - start )) s; results in $out" >&2
