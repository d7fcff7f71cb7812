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
names = "draco mode-i mode-ii mode-iii meshwave-3d meshwave"
plot for [i=0:5] "$dat" index i using 1:2 with linespoints title word(names, i + 1)
GP
done
echo "rd.sh: $(( $(date +%s) - start )) s; results in $out" >&2
