#!/usr/bin/env bash
# Installs everything aerial needs on a fresh Debian bookworm machine: system packages (apt-get,
# only those missing; sudo when not root) and the Python packages of the binding tests (pip).
# Safe to run repeatedly.
set -euo pipefail

APT_PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libopencv-dev libceres-dev libglm-dev libopenexr-dev libcamera-dev
  libgtest-dev libbenchmark-dev
  mono-devel nunit-console libnunit-cil-dev
  glslang-tools libegl-dev libgles-dev libegl-mesa0 libgl1-mesa-dri libgbm1
)
PIP_PACKAGES=(numpy scipy pytest pvlib)

SUDO=""
if [ "$(id -u)" != "0" ]; then SUDO="sudo"; fi

missing=()
for p in "${APT_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

py_missing=()
for p in "${PIP_PACKAGES[@]}"; do
  python3 -c "import $p" 2>/dev/null || py_missing+=("$p")
done
if [ ${#py_missing[@]} -gt 0 ]; then
  echo "setup: pip installing ${py_missing[*]}"
  python3 -m pip install -q "${py_missing[@]}"
fi
echo "setup: all dependencies present"
