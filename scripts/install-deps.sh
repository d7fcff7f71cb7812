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
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "installing: ${missing[*]}" >&2
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
