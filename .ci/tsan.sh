#!/usr/bin/env bash
# ThreadSanitizer job: builds ${AERIAL_BUILD_DIR:-build-tsan} with
# -DAERIAL_SANITIZE=thread and runs the native tests that exercise concurrency — the render tests
# (concurrent calls on one context, the shared render cache, thread-count independence) and the
# estimate and tracker C ABI tests, and the thread-safety test of every thread-safe C function and of
# AERIAL_ERROR_BUSY — with TSAN_OPTIONS=halt_on_error=1. Exits non-zero on any report.
# Where this machine's TSan runtime cannot run (some kernels map memory where TSan's shadow must go;
# `setarch -R` — no address randomisation — often fixes that, and is used when it is needed), the
# script says why and records the skip (.ci/skips.py record tsan tsan.sh ...): with CI=true it then
# exits 1 unless .ci/skip-allowlist.txt has an entry `tsan:tsan.sh | reason`; elsewhere it exits 0.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${AERIAL_BUILD_DIR:-build-tsan}
CXX_BIN=${CXX:-c++}
targets=(render_image_test render_tables_test render_test estimate_capi_test tracker_test
         tracker_frame_size_test thread_safety_test)

# The job cannot run here: say why, and let the allow-list judge (exit 1 in CI when not listed).
skip_job() {  # skip_job REASON (the details are printed by the caller)
  echo "tsan: SKIPPED — $1"
  "${AERIAL_PYTHON:-python3}" .ci/skips.py record tsan tsan.sh "$1"
  exit $?
}

# 1. Does a trivial TSan program run here, and does it report a deliberate race?
probe=$(mktemp -d)
trap 'rm -rf "$probe"' EXIT
cat >"$probe/race.cpp" <<'EOF'
#include <thread>
int shared = 0;
int main(int argc, char**) {  // an argument: two threads write `shared` unsynchronised
  const bool race = argc > 1;
  std::thread a([race] { if (race) ++shared; }), b([race] { if (race) ++shared; });
  a.join(); b.join();
  return 0;
}
EOF
if ! "$CXX_BIN" -fsanitize=thread -g -O1 "$probe/race.cpp" -o "$probe/race" -pthread \
    >"$probe/cc.log" 2>&1; then
  sed 's/^/  /' "$probe/cc.log" | head -5
  skip_job "$CXX_BIN cannot build a -fsanitize=thread program (no TSan runtime?)"
fi
# TSan needs its shadow memory where the kernel may have put the program's mappings: a trivial
# program can run while a big one (dozens of shared libraries) dies at start with SIGSEGV, as on
# this project's CI kernel. With address randomisation off (setarch -R, inherited by children:
# the build's gtest discovery runs the test programs too) the layout is the one TSan expects, so
# that is the first choice; plain runs are the fallback where setarch is missing or refused.
runner=()
if command -v setarch >/dev/null && setarch "$(uname -m)" -R true 2>/dev/null &&
   TSAN_OPTIONS=halt_on_error=1 setarch "$(uname -m)" -R "$probe/race" >"$probe/run.log" 2>&1; then
  runner=(setarch "$(uname -m)" -R)
  echo "tsan: running with address randomisation off (${runner[*]})"
elif ! TSAN_OPTIONS=halt_on_error=1 "$probe/race" >"$probe/run.log" 2>&1; then
  sed 's/^/  /' "$probe/run.log" | head -5
  skip_job "TSan cannot run here: a trivial TSan program does not run on this machine (kernel $(uname -r)), neither under setarch -R nor directly"
fi
# ... and a race must be reported, or a green run would mean nothing.
if TSAN_OPTIONS=halt_on_error=1 "${runner[@]}" "$probe/race" x >"$probe/race.log" 2>&1 ||
   ! grep -q "data race" "$probe/race.log"; then
  echo "tsan: FAILED — the TSan runtime runs but does not report a deliberate data race"
  exit 1
fi

# 2. Build only the concurrency tests, instrumented.
echo "tsan: building ${targets[*]} in $BUILD_DIR"
AERIAL_BUILD_DIR=$BUILD_DIR "${runner[@]}" bash .ci/build.sh -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DAERIAL_SANITIZE=thread -DAERIAL_BUILD_BENCH=OFF -DBUILD_TESTING=ON \
  $(printf -- '--target %s ' "${targets[@]}")

# 3. Run them; any TSan report halts the test binary with a non-zero status.
export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 ${TSAN_OPTIONS:-}"
# The library's own parallelism is cv::parallel_for_, which Debian's OpenCV runs on TBB; libtbb is
# not instrumented, so TSan cannot see its joins and reports every stripe's result as a race (a
# false positive). OpenCV then runs each parallel_for_ in the calling thread: what is checked is
# the concurrency the API promises — many threads calling into one context, its render cache and
# trackers at once (the tests' own std::threads).
# (render_image.cpp runs its stripes on std::threads in TSan builds for the same reason.)
export OPENCV_FOR_THREADS_NUM=1
failed=()
for t in "${targets[@]}"; do
  exe=$(find "$BUILD_DIR/tests" -maxdepth 2 -type f -name "$t" -perm -u+x | head -1)
  [ -n "$exe" ] || { echo "tsan: $t was not built"; exit 1; }
  echo "== tsan: $t"
  if ! "${runner[@]}" "$exe" --gtest_brief=1; then failed+=("$t"); fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "tsan: FAILED: ${failed[*]}"
  exit 1
fi
echo "tsan: ${#targets[@]} test programs, no report"
