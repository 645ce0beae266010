#!/usr/bin/env bash
# Installs what aerial needs on a fresh Debian bookworm machine. Safe to run repeatedly: packages
# already installed are found with dpkg-query and nothing is downloaded.
#   setup.sh --demo   what the build of the library and the `aerial` CLI needs (the demo command):
#                     compiler, CMake, Ninja and the libraries libaerial links. No Python, no Mono.
#   setup.sh          everything the test command needs: the above, GoogleTest, Google Benchmark,
#                     libcamera, glslang, EGL/GLES/Mesa, Mono/NUnit, clang-14 (the header's AST for
#                     the bindings' checks), python3 and python3-venv, then
#                     the Python test venv (.ci/venv.sh: ${AERIAL_VENV:-build/venv}, pip packages
#                     installed there only, never into a system interpreter).
# System packages come from apt-get (update first, sudo only when not root).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
source "$here/apt.sh"

BUILD_PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libopencv-dev libceres-dev libglm-dev libopenexr-dev libpng-dev libjpeg62-turbo-dev
)
TEST_PACKAGES=(
  libcamera-dev libgtest-dev libbenchmark-dev
  mono-devel nunit-console libnunit-cil-dev
  glslang-tools libegl-dev libgles-dev libegl-mesa0 libgl1-mesa-dri libgbm1
  python3 python3-venv
  clang-14   # tests/abi/header_model.py: the header's AST for the bindings' checks
  clang-format-14   # .ci/format.sh: the formatting check
)

case "${1:-}" in
  --demo)
    echo "setup: system packages for the build"
    apt_ensure setup "${BUILD_PACKAGES[@]}"
    ;;
  "")
    echo "setup: system packages for the build and the tests"
    apt_ensure setup "${BUILD_PACKAGES[@]}" "${TEST_PACKAGES[@]}"
    echo "setup: Python test venv"
    bash "$here/venv.sh" >/dev/null
    ;;
  *) echo "usage: .ci/setup.sh [--demo]" >&2; exit 2 ;;
esac
echo "setup: all dependencies present"
