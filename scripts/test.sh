#!/usr/bin/env bash
# The whole test suite: installs the dependencies, builds, runs every test,
# checks the conformance vectors in a build for x86-64-v3, then installs the
# Python module into a venv (offline) and runs its tests, then builds the
# WebAssembly decoder and tests it under node and in headless Chromium against
# the native decoder.
# The shared animations are read from ../shared/data (override: MESHWAVE_DATA_DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
data="${MESHWAVE_DATA_DIR:-$(pwd)/../shared/data}"
bash scripts/build.sh build-test -DMESHWAVE_BUILD_TESTS=ON -DMESHWAVE_BUILD_BENCH=ON -DMESHWAVE_DATA_DIR="$data"
(cd build-test && ctest --output-on-failure -j"$(nproc)")
# The conformance vectors again from a build for x86-64-v3, whose FMA the
# compiler could fuse multiply-adds with: the decoded bits must not move
# (CMakeLists.txt turns contraction off). Only the command-line tool is built.
if grep -qw fma /proc/cpuinfo && grep -qw avx2 /proc/cpuinfo; then
  cmake -S . -B build-test-v3 -G Ninja -DCMAKE_BUILD_TYPE=Release -DMESHWAVE_BUILD_TESTS=OFF -DMESHWAVE_BUILD_BENCH=OFF \
    -DCMAKE_CXX_FLAGS=-march=x86-64-v3 >/dev/null
  cmake --build build-test-v3 -j"$(nproc)" --target meshwave
  v3=$(bash format-spec/conformance/check.sh build-test-v3/codec/meshwave) || { echo "$v3" | grep -v '^ok'; exit 1; }
  echo "conformance vectors: every one decodes to its hashes in the x86-64-v3 build too"
else
  echo "conformance vectors, x86-64-v3 build: skipped, this CPU has no AVX2 and FMA"
fi
# Debian's Python (not whatever python3 comes first on PATH), with Debian's numpy and pytest.
venv="$(pwd)/build-test/python-venv"
rm -rf "$venv"
/usr/bin/python3 -m venv --system-site-packages "$venv"
"$venv/bin/pip" install --no-build-isolation --no-index -q ./bindings/python
MESHWAVE_DATA_DIR="$data" MESHWAVE_CLI="$(pwd)/build-test/codec/meshwave" "$venv/bin/python" -m pytest -q bindings/python/tests
# WebAssembly: Draco and the decoder built with Emscripten, then node and headless Chromium.
bash bindings/web/build.sh build-test/web-build
node bindings/web/tests/run.mjs --cli "$(pwd)/build-test/codec/meshwave" --data "$data" --web "$(pwd)/build-test/web-build/web"
