#!/usr/bin/env bash
# The decoder on a second platform: meshwave built for 64-bit Arm Linux with
# Debian's cross compiler, run under qemu-user, against the conformance vectors
# (format-spec/conformance) and against the native decoder on the shared
# animations (encoded by the native build, decoded by both, hashes compared).
#
# Usage: scripts/conformance-aarch64.sh [NATIVE_MESHWAVE] [BUILD_DIR]
#   NATIVE_MESHWAVE  the x86-64 CLI (default build-test/codec/meshwave)
#   BUILD_DIR        where the Arm build goes (default build-aarch64)
# Installs what it needs from Debian's archive: the cross compiler, qemu-user
# and the arm64 builds of the libraries, beside the native ones (multiarch).
# Debian's libopenmesh-dev cannot be installed for two architectures at once,
# so its arm64 headers and CMake files are unpacked into BUILD_DIR instead.
# The shared animations are read from ../shared/data (MESHWAVE_DATA_DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
native="$(realpath "${1:-build-test/codec/meshwave}")"
dir="$(realpath -m "${2:-build-aarch64}")"
data="${MESHWAVE_DATA_DIR:-$(pwd)/../shared/data}"
[ -x "$native" ] || { echo "conformance-aarch64.sh: no native meshwave at $native (build it first)" >&2; exit 2; }
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"

arm64=(libdraco-dev:arm64 libzstd-dev:arm64 libmeshoptimizer-dev:arm64 libtinygltf-dev:arm64 libopenmesh1:arm64)
missing=()
for p in g++-aarch64-linux-gnu qemu-user "${arm64[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}" >&2
  dpkg --print-foreign-architectures | grep -qx arm64 || $SUDO dpkg --add-architecture arm64
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
om="$dir/openmesh-arm64"
if [ ! -f "$om/usr/lib/aarch64-linux-gnu/cmake/OpenMesh/OpenMeshConfig.cmake" ]; then
  mkdir -p "$om"
  (cd "$om" && apt-get download -qq libopenmesh-dev:arm64 2>/dev/null && dpkg -x libopenmesh-dev_*_arm64.deb .)
  # The package's links point at the runtime library, which libopenmesh1:arm64 installed.
  for l in Core Tools; do
    ln -sf "/usr/lib/aarch64-linux-gnu/libOpenMesh$l.so.9.0" "$om/usr/lib/aarch64-linux-gnu/libOpenMesh$l.so.9.0"
  done
fi
cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_TOOLCHAIN_FILE="$(pwd)/cmake/aarch64-linux-gnu.cmake" \
  -DMESHWAVE_BUILD_TESTS=OFF -DMESHWAVE_BUILD_BENCH=OFF -DOpenMesh_DIR="$om/usr/lib/aarch64-linux-gnu/cmake/OpenMesh" >/dev/null
cmake --build "$dir" -j"$(nproc)" --target meshwave
# qemu-user 7.2 (Debian 12) hangs on this machine as soon as a program starts a
# second thread (a ten-line std::thread program does too), so every decode runs
# on one thread.
arm="$dir/meshwave-qemu"
printf '#!/bin/sh\nexec qemu-aarch64 -L /usr/aarch64-linux-gnu "%s" "$@" --threads 1\n' "$dir/codec/meshwave" > "$arm"
chmod +x "$arm"
aarch64-linux-gnu-readelf -h "$dir/codec/meshwave" | grep -q "Machine: *AArch64" || { echo "conformance-aarch64.sh: $dir/codec/meshwave is not an Arm build" >&2; exit 1; }

fail=0
bash format-spec/conformance/check.sh "$arm" || fail=1

# The shared animations: each encoded by the native build in modes i, iii and
# iv, then decoded on the input connectivity by both builds. The Arm build
# encodes them too; a format leaves encoders free, so a different stream is
# reported, not failed.
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
hashes() { /usr/bin/python3 -c 'import json,sys; j=json.load(sys.stdin); print(j["frames"], j["vertices"], j["triangles"], j["positions_fnv1a64"], j["triangles_fnv1a64"])'; }
for seq in horse-gallop samba pcow chickenCrossing; do
  [ -f "$data/$seq.pc2" ] || { echo "FAIL $seq: no $data/$seq.pc2"; fail=1; continue; }
  for mode in i iii iv; do
    "$native" encode "$data/$seq.pc2" --mesh "$data/$seq.obj" -o "$tmp/$seq.mwv" --mode "$mode" --rate 2 --threads 1 >/dev/null
    want=$("$native" decode "$tmp/$seq.mwv" --original-connectivity --json --threads 1 | hashes)
    got=$("$arm" decode "$tmp/$seq.mwv" --original-connectivity --json | hashes)
    if [ "$got" != "$want" ]; then echo "FAIL $seq mode $mode: aarch64 $got, x86-64 $want"; fail=1; else echo "ok   $seq mode $mode: $got"; fi
    "$arm" encode "$data/$seq.pc2" --mesh "$data/$seq.obj" -o "$tmp/$seq-arm.mwv" --mode "$mode" --rate 2 >/dev/null 2>&1
    if cmp -s "$tmp/$seq.mwv" "$tmp/$seq-arm.mwv"; then echo "     the aarch64 encoder gives the same $(stat -c %s "$tmp/$seq.mwv") bytes"
    else echo "     the aarch64 encoder gives a different stream ($(stat -c %s "$tmp/$seq-arm.mwv") against $(stat -c %s "$tmp/$seq.mwv") bytes)"; fi
  done
done
exit $fail
