#!/usr/bin/env bash
# `aerial sky-mask` and `estimate --mask auto|none|FILE`: the mask of a model sky is its image
# circle less the margin, a series of frames is taken, the estimate through the frame's own mask
# equals the one without on a clear model sky, and bad usage gets one line naming the argument.
# $1 = path of the aerial binary.
set -u
A="$1"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
num() { python3 -c "import json,sys; d=json.load(open('$1')); print(eval(sys.argv[1], {}, {'d': d}))" "$2"; }
expect_rc() {  # expected-code description command...
  local want="$1" what="$2"; shift 2
  "$@" > "$T/out" 2> "$T/err"; local rc=$?
  [ "$rc" = "$want" ] || fail "$what: exit $rc, expected $want ($(cat "$T/err"))"
  if [ "$want" != 0 ]; then [ "$(wc -l < "$T/err")" = 1 ] || fail "$what: expected one line on stderr: $(cat "$T/err")"; fi
}
SUN="--sun-zenith-deg 40 --sun-azimuth-deg 135"
for t in 3 5; do
  "$A" sky --turbidity $t $SUN --size 512 -o "$T/s$t.png" > /dev/null || fail "sky T $t"
done
"$A" sky --turbidity 3 $SUN --size 256x128 -o "$T/small.png" > /dev/null || fail "sky 256x128"

# A model sky is sky everywhere in view: the mask is the 180° image circle (radius 256 px) less the
# 2-pixel margin, π·254² of 512² pixels; the margin's discrete disc and the circle's pixel edge
# move it by well under 0.5 % of the frame.
"$A" sky-mask "$T/s3.png" -o "$T/m.png" --json > "$T/m.json" || fail "sky-mask: $(cat "$T/m.json")"
[ -s "$T/m.png" ] || fail "sky-mask wrote no mask"
[ "$(num "$T/m.json" "abs(d['sky_fraction'] - 3.141592653589793 * 254**2 / 512**2) < 0.005 and d['frames'] == 1 and d['width'] == 512")" = True ] \
  || fail "sky-mask of a model sky: $(cat "$T/m.json")"
# --margin-px 0: the whole circle
"$A" sky-mask "$T/s3.png" -o "$T/m0.png" --margin-px 0 --json > "$T/m0.json" || fail "sky-mask --margin-px 0"
[ "$(num "$T/m0.json" "abs(d['sky_fraction'] - 3.141592653589793 * 256**2 / 512**2) < 0.005")" = True ] \
  || fail "sky-mask --margin-px 0: $(cat "$T/m0.json")"
# --min-elevation-deg 30: the circle of zenith ≤ 60°, radius 256·60/90 px
"$A" sky-mask "$T/s3.png" -o "$T/m30.png" --margin-px 0 --min-elevation-deg 30 --json > "$T/m30.json" \
  || fail "sky-mask --min-elevation-deg"
[ "$(num "$T/m30.json" "abs(d['sky_fraction'] - 3.141592653589793 * (256 * 60 / 90)**2 / 512**2) < 0.005")" = True ] \
  || fail "sky-mask --min-elevation-deg 30: $(cat "$T/m30.json")"
# a series of two frames
"$A" sky-mask "$T/s3.png" "$T/s5.png" -o "$T/m2.png" --json > "$T/m2.json" || fail "sky-mask of a series"
[ "$(num "$T/m2.json" "d['frames'] == 2 and abs(d['sky_fraction'] - 3.141592653589793 * 254**2 / 512**2) < 0.005")" = True ] \
  || fail "sky-mask of a series: $(cat "$T/m2.json")"

# estimate: through the frame's own mask, the mask file, or none: one T on a clear model sky (the
# margin's pixels lie below the sampler's 5° elevation cut)
for m in auto none "$T/m.png"; do
  "$A" estimate "$T/s3.png" $SUN --mask "$m" --json > "$T/e.json" 2> "$T/e.err" || fail "estimate --mask $m: $(cat "$T/e.err")"
  python3 -c "import json; print(json.load(open('$T/e.json'))['runs'][0]['turbidity'])" >> "$T/ts"
done
[ "$(sort -u "$T/ts" | wc -l)" = 1 ] || fail "estimate with --mask auto, none and the file differ: $(cat "$T/ts")"

# usage and input errors: one line, the argument named
expect_rc 2 "no frame" "$A" sky-mask -o "$T/x.png"
grep -q "at least one FRAME" "$T/err" || fail "no-frame message: $(cat "$T/err")"
expect_rc 2 "no -o" "$A" sky-mask "$T/s3.png"
grep -q -- "-o MASK.png is required" "$T/err" || fail "no -o message: $(cat "$T/err")"
expect_rc 2 "frames of two sizes" "$A" sky-mask "$T/s3.png" "$T/small.png" -o "$T/x.png"
grep -q "share a size" "$T/err" || fail "size message: $(cat "$T/err")"
expect_rc 2 "bad dark ratio" "$A" sky-mask "$T/s3.png" -o "$T/x.png" --dark-ratio 2
grep -q "dark_ratio" "$T/err" || fail "dark-ratio message: $(cat "$T/err")"
expect_rc 2 "bad margin" "$A" sky-mask "$T/s3.png" -o "$T/x.png" --margin-px 100
grep -q "margin_px" "$T/err" || fail "margin message: $(cat "$T/err")"
expect_rc 2 "estimate --mask without a value" "$A" estimate "$T/s3.png" $SUN --mask
[ -e "$T/x.png" ] && fail "a failed sky-mask wrote its output"
echo "sky_mask_test: all passed"
