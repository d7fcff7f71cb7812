#!/usr/bin/env bash
# The whole test suite: installs the dependencies, builds, runs every test.
# The shared animations are read from ../shared/data (override: MESHWAVE_DATA_DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
data="${MESHWAVE_DATA_DIR:-$(pwd)/../shared/data}"
bash scripts/build.sh build-test -DMESHWAVE_BUILD_TESTS=ON -DMESHWAVE_BUILD_BENCH=ON -DMESHWAVE_DATA_DIR="$data"
cd build-test
ctest --output-on-failure -j"$(nproc)"
