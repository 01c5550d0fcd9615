#!/usr/bin/env bash
# Installs the Debian 12 packages glanz needs (only those missing), then
# configures and builds glanz in build/. Safe to run again: a second run
# installs nothing and rebuilds only what changed.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  cmake ninja-build g++ ccache pkg-config
  libembree-dev libopenimageio-dev openimageio-tools libopenexr-dev libdeflate-dev libglm-dev
  libtbb-dev nlohmann-json3-dev libassimp-dev libtinygltf-dev libdraco-dev libgtest-dev
  assimp-testmodels colord-data python3-matplotlib libosmesa6-dev
  pybind11-dev python3-pybind11 python3-numpy python3-pytest slurm-wlm munge
)
# More packages for particular uses (CI's fuzzers need clang), space-separated.
read -r -a extra <<< "${GLANZ_EXTRA_PACKAGES:-}"
packages+=("${extra[@]}")
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "glanz setup: installing ${missing[*]}"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo=sudo
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release --log-level=WARNING
cmake --build build -j "$(nproc)"
