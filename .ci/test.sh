#!/usr/bin/env bash
# The README's test command: set up, build, and run every suite — C++ (GoogleTest), C (ABI tests,
# exported-symbol check), the formatting check, CLI contract tests, Python, shaders, C#, the Python wheel (.ci/wheel.sh:
# built, installed into its own venv, called and tested outside the checkout) — then the ASan/UBSan
# build of the native tests and the fuzz targets' regression run. Exits non-zero if anything fails.
# Python runs in the venv that .ci/venv.sh makes (${AERIAL_VENV:-build/venv}); set
# AERIAL_SKIP_SANITIZERS=1 to leave out the ASan/UBSan build.
set -euo pipefail
cd "$(dirname "$0")/.."
echo "== set-up (system packages, Python test venv)"
bash .ci/setup.sh
# The CLI tests' Python (sun_pvlib_test needs numpy/pandas/pvlib) is the venv's, through CMake.
python="$(bash .ci/venv.sh)"
echo "== formatting (clang-format --dry-run -Werror on core, capi, tests, bench, samples)"
bash .ci/format.sh
echo "== build (tests and benchmarks on; Python for the CLI tests: $python)"
bash .ci/build.sh -DBUILD_TESTING=ON -DAERIAL_BUILD_BENCH=ON -DAERIAL_PYTHON="$python"

echo "== native tests (C++, C, CLI)"
ctest --test-dir build --output-on-failure -j"$(nproc)"

echo "== bindings (Python, shaders, C#)"
bash bindings/run_tests.sh build

echo "== Python wheel (libaerial inside the package; installed, called and tested outside the checkout)"
bash .ci/wheel.sh

if [ "${AERIAL_SKIP_SANITIZERS:-0}" != "1" ]; then
  echo "== ASan + UBSan build of the native tests"
  AERIAL_BUILD_DIR=build-asan bash .ci/build.sh -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DAERIAL_SANITIZE="address;undefined" -DAERIAL_BUILD_BENCH=OFF -DBUILD_TESTING=ON \
    -DAERIAL_PYTHON="$python"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir build-asan --output-on-failure -j"$(nproc)" -LE "python|install"
  echo "== ThreadSanitizer build of the concurrency tests"
  bash .ci/tsan.sh
fi
echo "== all suites passed"
