#!/usr/bin/env bash
# The README's test command: set up, build, and run every suite — C++ (GoogleTest), C (ABI tests,
# exported-symbol check), CLI contract tests, Python, shaders, C# — then the ASan/UBSan build of the
# native tests and the fuzz targets' regression run. Exits non-zero if anything fails.
set -euo pipefail
cd "$(dirname "$0")/.."
bash .ci/setup.sh
bash .ci/build.sh

echo "== native tests (C++, C, CLI)"
ctest --test-dir build --output-on-failure -j"$(nproc)"

echo "== bindings (Python, shaders, C#)"
bash bindings/run_tests.sh build

if [ "${AERIAL_SKIP_SANITIZERS:-0}" != "1" ]; then
  echo "== ASan + UBSan build of the native tests"
  AERIAL_BUILD_DIR=build-asan bash .ci/build.sh -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DAERIAL_SANITIZE="address;undefined" -DAERIAL_BUILD_BENCH=OFF
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir build-asan --output-on-failure -j"$(nproc)" -LE "python|install"
fi
echo "== all suites passed"
