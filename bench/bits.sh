#!/usr/bin/env bash
# Where the bits of mode (iv) streams go, on the four shared sequences at 2 and
# 4 bpvf: bench/RESULTS-bits.md. Usage: bench/bits.sh [BUILD_DIR] (default build-bench)
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build-bench}"
data="${MESHWAVE_DATA_DIR:-$(pwd)/../shared/data}"
bash scripts/build.sh "$build" -DMESHWAVE_BUILD_BENCH=ON -DMESHWAVE_BUILD_TESTS=OFF -DMESHWAVE_DATA_DIR="$data"
{
  echo "# Where the bits go: mode (iv)"
  echo
  echo "Produced by \`bash bench/bits.sh\` on Debian 12 ($(uname -srm)), $(nproc) cores, GCC 12 Release, $(date -u +%Y-%m-%d)."
  echo "Each stream is the default encoder's (\`--mode iv\`); the per-level table is a second stream"
  echo "with one zerotree block per level (\`--vertex-blocks 32\`), so that each level's bytes can be"
  echo "counted. Components: levels 1-2 are in x, y, z; the finer ones in (normal, tangent,"
  echo "bitangent) of their fan, so the band rows mix both."
  for rate in 2 4; do "$build/bench/meshwave_bits" "$data" "$rate"; done
} > bench/RESULTS-bits.md
echo "wrote bench/RESULTS-bits.md" >&2
