#!/usr/bin/env bash
# Installs the build tree BUILD_DIR into a temporary prefix, then configures,
# builds and runs the consumers: the full package, and the decoder alone
# through the C API on a stream made by the installed meshwave command.
set -euo pipefail
build_dir="$1"
here="$(cd "$(dirname "$0")" && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --prefix "$work/prefix" >/dev/null
cmake -S "$here" -B "$work/build" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/build" >/dev/null
"$work/build/consumer" "$work"
cmake -S "$here/../find-package-decoder" -B "$work/build-decoder" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_DISABLE_FIND_PACKAGE_draco=TRUE >/dev/null
cmake --build "$work/build-decoder" >/dev/null
# The decoder library depends on the C and C++ runtimes only, and exports no Draco symbol.
lib=$(ls "$work"/prefix/lib*/libmeshwave_decoder.so | head -n 1)
if ldd "$lib" | grep -qi draco; then echo "libmeshwave_decoder.so links Draco dynamically"; exit 1; fi
if ldd "$work/build-decoder/decoder_consumer" | grep -qi draco; then echo "the consumer links Draco"; exit 1; fi
if nm -D --defined-only "$lib" | grep -q "draco"; then echo "libmeshwave_decoder.so exports Draco symbols"; exit 1; fi
"$work/prefix/bin/meshwave" generate "$work/torus.pc2" --frames 20 --major 24 --minor 8 >/dev/null
"$work/prefix/bin/meshwave" encode "$work/torus.pc2" -o "$work/torus.mwv" --rate 8 --levels 1 --gop 8 >/dev/null
"$work/build-decoder/decoder_consumer" "$work/torus.mwv" 20
