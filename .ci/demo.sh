#!/usr/bin/env bash
# The README's main command: set up, build, and run `aerial demo` on built-in data.
# Usage: .ci/demo.sh [OUTPUT_DIR]    (default: aerial-demo)
# Installs and builds only what the demo needs: the build tools and libaerial's libraries (no
# Python, Mono, GL or test frameworks), then the library and the `aerial` CLI, nothing else.
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-aerial-demo}"
BUILD_DIR=${AERIAL_BUILD_DIR:-build}

echo "demo: [1/3] system packages"
bash .ci/setup.sh --demo

echo "demo: [2/3] building libaerial and the aerial CLI"
configure=()
# A fresh build folder is configured without the tests and benchmarks (their libraries are not
# installed for the demo); one that .ci/test.sh configured keeps its settings.
[ -f "$BUILD_DIR/CMakeCache.txt" ] || configure=(-DBUILD_TESTING=OFF -DAERIAL_BUILD_BENCH=OFF)
bash .ci/build.sh --target aerial_cli "${configure[@]}"

echo "demo: [3/3] aerial demo -o $out"
"$BUILD_DIR/bin/aerial" demo -o "$out"
