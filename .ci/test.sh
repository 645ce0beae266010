#!/usr/bin/env bash
# The README's test command: set up, build, and run every suite — C++ (GoogleTest), C (ABI tests,
# exported-symbol check), the formatting check, CLI contract tests, Python, shaders, C#, the Python wheel (.ci/wheel.sh:
# built, installed into its own venv, called and tested outside the checkout) — then the ASan/UBSan
# build of the native tests and the fuzz targets' regression run. Exits non-zero if anything fails.
# Python runs in the venv that .ci/venv.sh makes (${AERIAL_VENV:-build/venv}); set
# AERIAL_SKIP_SANITIZERS=1 to leave out the ASan/UBSan build.
#
# Tests that did not run say so. Every skip (ctest, pytest, NUnit, the shader checks, the TSan job)
# is listed with its reason by .ci/skips.py; with CI=true a skip that .ci/skip-allowlist.txt does
# not list fails the run. AERIAL_REQUIRE_ISAS names the render instruction sets that must be tested
# (a kernel test that cannot run one fails); by default, every one this machine's CPU reports.
# Each stage prints its wall time; a table of them, and every skip, close the run.
set -euo pipefail
cd "$(dirname "$0")/.."
export AERIAL_SKIP_LEDGER="$PWD/build/skips.tsv"
mkdir -p build
: >"$AERIAL_SKIP_LEDGER"

stage_rows=()
summary() {
  local rc=$?
  echo "== stages (wall time)"
  printf '  %-44s %6s  %s\n' stage seconds result
  local row
  for row in "${stage_rows[@]}"; do printf '  %s\n' "$row"; done
  if [ -n "${python:-}" ] && [ -s "$AERIAL_SKIP_LEDGER" ]; then "$python" .ci/skips.py summary || true
  else echo "skips: none recorded"; fi
  exit $rc
}
trap summary EXIT
# stage NAME COMMAND...: runs COMMAND (with set -e in effect inside), prints and records its time.
stage() {
  local name="$1"; shift
  echo "== $name"
  local t0=$SECONDS rc=0
  set +e
  (set -e; "$@")
  rc=$?
  set -e
  local dt=$((SECONDS - t0)) result=ok
  [ $rc -eq 0 ] || result="FAILED (exit $rc)"
  stage_rows+=("$(printf '%-44s %6d  %s' "$name" "$dt" "$result")")
  echo "== $name: ${dt} s, $result"
  return $rc
}

stage "set-up (system packages, Python test venv)" bash .ci/setup.sh
# The CLI tests' Python (sun_pvlib_test needs numpy/pandas/pvlib) is the venv's, through CMake.
python="$(bash .ci/venv.sh)"
export AERIAL_PYTHON="$python"

# The render instruction sets the kernel tests must test: by default every one the CPU reports
# (never silently none); a kernel test that cannot run a named one fails instead of skipping.
if [ -z "${AERIAL_REQUIRE_ISAS:-}" ]; then
  flags=" $(grep -m1 '^flags' /proc/cpuinfo 2>/dev/null | cut -d: -f2) "
  AERIAL_REQUIRE_ISAS=baseline
  case "$flags" in *" avx2 "*) AERIAL_REQUIRE_ISAS="avx2,$AERIAL_REQUIRE_ISAS" ;; esac
  avx512=1
  for f in avx512f avx512bw avx512dq avx512vl avx512vbmi; do
    case "$flags" in *" $f "*) ;; *) avx512=0 ;; esac
  done
  [ $avx512 -eq 0 ] || AERIAL_REQUIRE_ISAS="avx512,$AERIAL_REQUIRE_ISAS"
  echo "render instruction sets tested (AERIAL_REQUIRE_ISAS, from the CPU's flags): $AERIAL_REQUIRE_ISAS"
else
  echo "render instruction sets tested (AERIAL_REQUIRE_ISAS, as given): $AERIAL_REQUIRE_ISAS"
fi
export AERIAL_REQUIRE_ISAS

# ctest_stage BUILD_DIR CTEST_ARGS...: runs the tests, then lists and judges their skips.
ctest_stage() {
  local dir="$1"; shift
  local junit="$PWD/$dir/ctest-junit.xml" rc=0
  rm -f "$junit"
  ctest --test-dir "$dir" --output-on-failure -j"$(nproc)" --output-junit "$junit" "$@" || rc=$?
  "$python" .ci/skips.py junit ctest "$junit" || { [ $rc -ne 0 ] || rc=1; }
  return $rc
}

stage "formatting (clang-format on core, capi, tests, bench, samples)" bash .ci/format.sh
stage "build (tests and benchmarks on)" \
  bash .ci/build.sh -DBUILD_TESTING=ON -DAERIAL_BUILD_BENCH=ON -DAERIAL_PYTHON="$python"
stage "native tests (C++, C, CLI)" ctest_stage build
stage "bindings (Python, shaders, C#)" bash bindings/run_tests.sh build
stage "Python wheel (installed, tested outside the checkout)" bash .ci/wheel.sh

if [ "${AERIAL_SKIP_SANITIZERS:-0}" != "1" ]; then
  stage "ASan + UBSan build of the native tests" \
    env AERIAL_BUILD_DIR=build-asan bash .ci/build.sh -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DAERIAL_SANITIZE="address;undefined" -DAERIAL_BUILD_BENCH=OFF -DBUILD_TESTING=ON \
    -DAERIAL_PYTHON="$python"
  # One test runs without leak detection: at the exit of its process (106 functions called from 4
  # threads), run by ctest, LeakSanitizer's own tracer thread crashes (SIGSEGV while it stops the
  # other threads) after the test passed; run directly, the same binary exits cleanly. Leaks of
  # those functions are checked by their single-thread tests in this stage.
  local_lsan_exception='^ThreadSafety\.ThreadSafeFunctionsGiveTheSameResultsFromSeveralThreadsAtOnce$'
  asan_tests() {
    export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1
    ctest_stage build-asan -LE "python|install" -E "$local_lsan_exception" || return
    ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 ctest_stage build-asan -R "$local_lsan_exception"
  }
  stage "ASan + UBSan native tests" asan_tests
  stage "ThreadSanitizer build and run of the concurrency tests" bash .ci/tsan.sh
fi
echo "== all suites passed"
