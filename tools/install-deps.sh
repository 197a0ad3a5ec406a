#!/usr/bin/env bash
# Installs the Debian 12 packages statebench builds against. Installs only what is missing, so it
# is cheap to run before every build. Works as root, or through sudo for a normal user.
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config
  libeigen3-dev libtbb-dev
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libspdlog-dev libfmt-dev libcsv-dev liblzf-dev
  libopencv-dev
  libembree-dev libbullet-dev libtinyobjloader-dev libssl-dev
  libpcl-dev libtorch-dev libdnnl-dev libnanoflann-dev
  # oneDNN's CMake package looks for OpenCL (its GPU runtime), which it only recommends
  ocl-icd-opencl-dev
  libmujoco-dev libqhull-dev libceres-dev libboost-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  clang libclang-rt-14-dev
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}" >&2
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install-deps: need root or sudo to install packages" >&2; exit 2; }
  SUDO=sudo
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
