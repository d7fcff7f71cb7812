#!/usr/bin/env bash
# Builds the WebAssembly decoder and the player into BUILD/web (default
# build-web/web): Debian's Draco source package built with Debian's Emscripten
# (decoder and encoder objects in one static library; the link keeps what the
# decoder uses), then meshwave's decoder (MESHWAVE_DECODER_ONLY), then the
# player's npm packages (three) into bindings/web/node_modules.
# Usage: bash bindings/web/build.sh [BUILD]
set -euo pipefail
cd "$(dirname "$0")/../.."
root="$(pwd)"
out="$(realpath -m "${1:-build-web}")"
mkdir -p "$out"
# Debian's Emscripten runs its JavaScript tools with whatever node is on PATH;
# they need Debian's acorn, which a non-Debian node does not look for.
export NODE_PATH="/usr/share/nodejs${NODE_PATH:+:$NODE_PATH}"
export EMSCRIPTEN=/usr/share/emscripten
for tool in emcmake em++ node npm ninja; do
  command -v "$tool" >/dev/null || { echo "build.sh: $tool not found (bash scripts/install-deps.sh installs it)" >&2; exit 1; }
done

# Draco: the source of the Debian package the native build links (libdraco-dev).
src="$out/draco-src"
if [ ! -f "$src/.complete" ]; then
  rm -rf "$src" "$out/draco-package"
  mkdir -p "$out/draco-package"
  # apt's sandbox user may not write here; its warning about that is noise, its errors are not.
  (cd "$out/draco-package" && apt-get source --download-only -qq draco 2> apt.log) || {
    cat "$out/draco-package/apt.log" >&2
    echo "build.sh: apt-get source draco failed: the apt sources need a deb-src entry (bash scripts/install-deps.sh adds one)" >&2
    exit 1
  }
  mkdir -p "$src"
  tar -xf "$out"/draco-package/draco_*.orig.tar.* -C "$src" --strip-components=1
  touch "$src/.complete"
fi
if [ ! -f "$out/draco-wasm/libdraco.a" ]; then
  emcmake cmake -S "$src" -B "$out/draco-wasm" -G Ninja -DCMAKE_BUILD_TYPE=Release -DDRACO_JS_GLUE=OFF \
    -DDRACO_TESTS=OFF -DPYTHON_EXECUTABLE=/usr/bin/python3 >"$out/draco-wasm.log" 2>&1 ||
    { tail -n 30 "$out/draco-wasm.log" >&2; exit 1; }
  ninja -C "$out/draco-wasm" draco_static >>"$out/draco-wasm.log" 2>&1 || { tail -n 30 "$out/draco-wasm.log" >&2; exit 1; }
fi

emcmake cmake -S "$root" -B "$out/meshwave" -G Ninja -DCMAKE_BUILD_TYPE=Release -DMESHWAVE_DECODER_ONLY=ON \
  -DMESHWAVE_DRACO_SOURCE_DIR="$src" -DMESHWAVE_DRACO_BUILD_DIR="$out/draco-wasm" \
  -DMESHWAVE_WEB_OUTPUT_DIR="$out/web" >"$out/meshwave-configure.log" 2>&1 ||
  { tail -n 30 "$out/meshwave-configure.log" >&2; exit 1; }
ninja -C "$out/meshwave" meshwave_wasm

# three.js (and, for the browser test, puppeteer-core) from npm, at the versions of package-lock.json.
if [ ! -f bindings/web/node_modules/.package-lock.json ] || [ bindings/web/package-lock.json -nt bindings/web/node_modules/.package-lock.json ]; then
  (cd bindings/web && npm ci --no-audit --no-fund --loglevel=error)
fi
echo "WebAssembly decoder and player: $out/web"
