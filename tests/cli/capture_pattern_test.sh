#!/usr/bin/env bash
# `aerial capture -o 'cap_%s.png'` must not hand the -o value to snprintf as the format (a crash
# with a camera). PATTERN allows one %d (%03d, %5d) for the frame number and %% only, and
# is checked before any camera is opened, so this test needs no camera: a bad pattern is a usage
# error (exit 2) naming PATTERN; a good one gets past the check (it then fails for want of a camera
# or of libcamera, exit 1, or captures, exit 0). The compile side: samples/ build with
# -Werror=format-nonliteral -Werror=format-security, so no printf-family call takes a non-literal
# format (checked here too, by grep, for capture's). $1 = path of the aerial binary.
set -u
AERIAL="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
src="$(cd "$(dirname "$0")/../.." && pwd)/samples"
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
fails=0
check() {  # check NAME CONDITION...
  local name="$1"; shift
  if "$@"; then echo "ok   $name"; else echo "FAIL $name"; fails=$((fails + 1)); fi
}
cd "$TMP" || exit 1
for bad in 'cap_%s.png' 'cap_%n.png' 'cap_%d_%d.png' 'cap_%x.png' 'cap_%5$s.png' 'cap_%.png' \
           'cap_%' 'cap_%100d.png' 'cap_%ld.png'; do
  "$AERIAL" capture -o "$bad" --timeout-ms 1 >"$TMP/out" 2>"$TMP/err"
  rc=$?
  check "capture -o '$bad' is a usage error (exit 2, got $rc)" test "$rc" -eq 2
  check "capture -o '$bad' names PATTERN" grep -q "PATTERN" "$TMP/err"
  check "capture -o '$bad' prints one line" test "$(wc -l <"$TMP/err")" -eq 1
done
for good in 'frame_%03d.png' 'frame_%d.png' 'frame.png' '100%%_%d.png'; do
  "$AERIAL" capture -o "$good" --timeout-ms 1 >"$TMP/out" 2>"$TMP/err"
  rc=$?
  check "capture -o '$good' passes the pattern check (exit $rc)" test "$rc" -ne 2
  check "capture -o '$good' does not complain about PATTERN" bash -c "! grep -q PATTERN '$TMP/err'"
done
if [ -d "$src" ]; then
  # the call that was the bug: a printf-family call whose format is the user's pattern
  check "no printf-family call in samples/ formats with the -o pattern" \
    bash -c "! grep -rnE '(s?n?printf|fprintf)\\([^\"]*pattern' '$src'"
fi
[ "$fails" -eq 0 ] && echo "all capture-pattern checks passed" || echo "$fails capture-pattern check(s) failed"
exit $((fails > 0))
