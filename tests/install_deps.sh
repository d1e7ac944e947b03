#!/usr/bin/env bash
# Installs the Debian packages rockdem needs, when any is missing (run as root, or with sudo).
set -euo pipefail
pkgs=(build-essential cmake git libeigen3-dev libgsl-dev catch2 librapidcheck-dev libtoml11-dev
      libcli11-dev libxxhash-dev pkg-config nlohmann-json3-dev python3-numpy python3-matplotlib python3-vtk9 python3-markdown python3-dev pybind11-dev doxygen qemu-user clang libclang-rt-14-dev
      libopenmpi-dev openmpi-bin)
missing=()
for p in "${pkgs[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "installing: ${missing[*]}" >&2
SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
