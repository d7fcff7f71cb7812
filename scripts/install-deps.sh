#!/usr/bin/env bash
# Installs meshwave's build and test dependencies from Debian 12's archive.
# Does nothing when they are all present already.
set -euo pipefail
packages=(
  cmake ninja-build g++ pkg-config
  libeigen3-dev libtinygltf-dev libcli11-dev nlohmann-json3-dev
  libdraco-dev libopenmesh-dev libzstd-dev libmeshoptimizer-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  parallel slurm-wlm
  pybind11-dev python3-dev python3-numpy python3-pytest python3-venv python3-pip python3-setuptools python3-wheel
  emscripten node-acorn chromium
)
# node and npm: Debian's, unless a node with npm is there already.
command -v node >/dev/null && command -v npm >/dev/null || packages+=(nodejs npm)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
# The WebAssembly decoder is built from Debian's Draco source package
# (bindings/web/build.sh): apt needs a deb-src entry for it.
if ! apt-get source --print-uris -qq draco >/dev/null 2>&1; then
  echo "adding a deb-src entry for Debian 12 (Draco's source package)" >&2
  printf 'Types: deb-src\nURIs: http://deb.debian.org/debian\nSuites: bookworm\nComponents: main\nSigned-By: /usr/share/keyrings/debian-archive-keyring.gpg\n' |
    $SUDO tee /etc/apt/sources.list.d/meshwave-deb-src.sources >/dev/null
  $SUDO apt-get update -qq
fi
[ ${#missing[@]} -eq 0 ] && exit 0
echo "installing: ${missing[*]}" >&2
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
