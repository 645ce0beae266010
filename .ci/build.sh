#!/usr/bin/env bash
# Configure and build aerial (Release) into ${AERIAL_BUILD_DIR:-build}.
# Usage: .ci/build.sh [--target TARGET]... [CMAKE_CONFIGURE_ARGS...]
#   (no --target: everything). The configure output goes to BUILD_DIR/configure.log, shown on failure.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${AERIAL_BUILD_DIR:-build}
configure_args=()
build_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --target) build_args+=(--target "${2:?--target needs a name}"); shift 2 ;;
    *) configure_args+=("$1"); shift ;;
  esac
done
mkdir -p "$BUILD_DIR"
echo "build: configuring $BUILD_DIR (log: $BUILD_DIR/configure.log)"
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release "${configure_args[@]}" \
  >"$BUILD_DIR/configure.log" 2>&1 || { cat "$BUILD_DIR/configure.log"; exit 1; }
echo "build: compiling ${build_args[*]:-all targets}"
cmake --build "$BUILD_DIR" -j"$(nproc)" "${build_args[@]}"
