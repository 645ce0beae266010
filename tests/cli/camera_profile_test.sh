#!/usr/bin/env bash
# --camera FILE (a camera profile, docs/camera_profile.md) on estimate, track and apply: the profile's
# response replaces the fitted exponent, its geometry replaces the projection flags (which are then
# refused), its errors name the file and the key (exit 2, one line); a profile written by
# calibrate-response is read. A real frame (the Kider rig's,
# read from ../shared/data/cam when present) estimated through tests/data/cam's profile for that
# lens gives what the same geometry and response given as flags give.
set -u
AERIAL=${1:?usage: camera_profile_test.sh path/to/aerial}
here="$(cd "$(dirname "$0")" && pwd)"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fails=0; pass=0
ok() { pass=$((pass + 1)); }
bad() { echo "FAIL: $*"; fails=$((fails + 1)); }
SUN="--sun-zenith-deg 40 --sun-azimuth-deg 135"
for i in 0 1; do
  "$AERIAL" sky --turbidity 4 $SUN --size 192 --fov-deg 170 -o "$TMP/f_$i.png" >/dev/null || bad "sky"
done
cat >"$TMP/cam.json" <<'JSON'
{"aerial_camera_profile": 1, "name": "rendered sky camera", "response": {"kind": "srgb"},
 "geometry": {"kind": "fisheye-equidistant", "width": 192, "height": 192, "fov_rad": 2.9670597283903604}}
JSON
"$AERIAL" estimate "$TMP/f_0.png" $SUN --camera "$TMP/cam.json" --samples 300 --json >"$TMP/with" 2>"$TMP/e1" || bad "estimate --camera: $(cat "$TMP/e1")"
"$AERIAL" estimate "$TMP/f_0.png" $SUN --fov-deg 170 --samples 300 --json >"$TMP/without" 2>"$TMP/e2" || bad "estimate: $(cat "$TMP/e2")"
python3 - "$TMP/with" "$TMP/without" <<'PY' && ok || bad "estimate through the profile: $(cat "$TMP/with")"
import json, sys
w = json.load(open(sys.argv[1]))["runs"][0]
wo = json.load(open(sys.argv[2]))["runs"][0]
# the profile's sRGB response: p held at 1 (no fit), T of the 8-bit model sky within Table 1's 0.02·T
assert w["response_exponent"] == 1 and w["response_exponent_sigma"] == 0, w
assert wo["response_exponent_sigma"] > 0, wo  # without a profile an 8-bit frame's p is fitted
assert abs(w["turbidity"] - 4) < 0.08, w
PY
# the geometry comes from the profile: a projection flag beside it is refused, naming the flag
"$AERIAL" estimate "$TMP/f_0.png" $SUN --camera "$TMP/cam.json" --north-deg 10 >/dev/null 2>"$TMP/e3"
[ $? = 2 ] && [ "$(wc -l <"$TMP/e3")" = 1 ] && grep -q -- "--north-deg" "$TMP/e3" && ok || bad "flag beside a geometry: $(cat "$TMP/e3")"
# a frame of another size than the profile's geometry
"$AERIAL" sky --turbidity 4 $SUN --size 96 -o "$TMP/small.png" >/dev/null
"$AERIAL" estimate "$TMP/small.png" $SUN --camera "$TMP/cam.json" >/dev/null 2>"$TMP/e4"
[ $? = 2 ] && grep -q "192x192" "$TMP/e4" && grep -q "96x96" "$TMP/e4" && ok || bad "size mismatch: $(cat "$TMP/e4")"
# errors name the file and the key
printf '{"aerial_camera_profile": 1, "respons": {"kind": "srgb"}}' >"$TMP/typo.json"
for cmd in estimate track apply; do
  case $cmd in
    estimate) args=("$TMP/f_0.png" $SUN) ;;
    track) args=("$TMP/f_*.png" $SUN --fps 1) ;;
    apply) args=("$TMP/f_0.png" --depth "$TMP/none.exr" --turbidity 3 --airlight 0.5,0.5,0.5 -o "$TMP/o.png") ;;
  esac
  "$AERIAL" $cmd "${args[@]}" --camera "$TMP/typo.json" >/dev/null 2>"$TMP/e5"
  [ $? = 2 ] && [ "$(wc -l <"$TMP/e5")" = 1 ] && grep -q "typo.json: respons: unknown key" "$TMP/e5" && ok || bad "$cmd: typo: $(cat "$TMP/e5")"
done
"$AERIAL" estimate "$TMP/f_0.png" $SUN --camera "$TMP/absent.json" >/dev/null 2>"$TMP/e6"
[ $? = 2 ] && grep -q "absent.json" "$TMP/e6" && ok || bad "absent profile: $(cat "$TMP/e6")"
# a built-in name is still a sensitivity name (checked)
"$AERIAL" estimate "$TMP/f_0.png" $SUN --fov-deg 170 --camera no-such-camera >/dev/null 2>"$TMP/e7"
[ $? = 2 ] && grep -q "no-such-camera" "$TMP/e7" && ok || bad "unknown name: $(cat "$TMP/e7")"
# track: the geometry and response from the profile
"$AERIAL" track "$TMP/f_*.png" $SUN --fps 1 --camera "$TMP/cam.json" --json >"$TMP/track" 2>"$TMP/e8" || bad "track --camera: $(cat "$TMP/e8")"
python3 - "$TMP/track" <<'PY' && ok || bad "track through the profile: $(cat "$TMP/track")"
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
assert len(rows) == 2 and abs(rows[-1]["turbidity"] - 4) < 0.08, rows
PY

# a profile written by calibrate-response (its response section) is read as it is written: a
# rendered T = 3 sky at four exposures, the recovered response, one frame estimated through it.
# 8-bit rounding and the recovered curve move T by a few hundredths; 0.05 as response_cli_test.sh.
SUN2="--sun-zenith-deg 50 --sun-azimuth-deg 160"
for e in 0.001 0.003 0.01 0.03; do
  "$AERIAL" sky --turbidity 3 $SUN2 --size 256 --exposure $e -o "$TMP/b_$e.png" >/dev/null || bad "sky $e"
done
"$AERIAL" calibrate-response "$TMP"/b_0.001.png "$TMP"/b_0.003.png "$TMP"/b_0.01.png "$TMP"/b_0.03.png \
  -o "$TMP/resp.json" --exposure-times 0.001,0.003,0.01,0.03 >/dev/null 2>"$TMP/e9" || bad "calibrate-response: $(cat "$TMP/e9")"
"$AERIAL" estimate "$TMP/b_0.01.png" $SUN2 --camera "$TMP/resp.json" --samples 1000 --json >"$TMP/r9" 2>"$TMP/e10" || bad "estimate through a calibrated response: $(cat "$TMP/e10")"
python3 - "$TMP/r9" <<'PY' && ok || bad "estimate through a calibrated response: $(cat "$TMP/r9")"
import json, sys
r = json.load(open(sys.argv[1]))["runs"][0]
assert r["response_exponent"] == 1 and abs(r["turbidity"] - 3) <= 0.05, r
PY

# --- a real frame: the Kider rig's photo through its lens profile ---------------------------------
CAM="${AERIAL_CAM_DIR:-$here/../../../shared/data/cam}"
K="$CAM/kider2014_cornell/20130527_1015_crop722.jpg"
PROFILE="$here/../data/cam/kider2014_sigma8mm_crop722.json"
if [ -f "$K" ]; then
  WHERE="--utc 2013-05-27T15:15:28Z --lat 42.443441 --lon -76.481638"
  "$AERIAL" estimate "$K" $WHERE --camera "$PROFILE" --json >"$TMP/k1" 2>"$TMP/ek1" || bad "Kider --camera: $(cat "$TMP/ek1")"
  "$AERIAL" estimate "$K" $WHERE --projection fisheye-polynomial --radius-px 361 \
    --radial-poly 0.7230,0.0252,-0.0499,-0.0004325 --north-deg 180 --response held --json >"$TMP/k2" 2>"$TMP/ek2" || bad "Kider flags: $(cat "$TMP/ek2")"
  python3 - "$TMP/k1" "$TMP/k2" <<'PY' && ok || bad "Kider through its profile: $(cat "$TMP/k1")"
import json, sys
a = json.load(open(sys.argv[1]))["runs"][0]
b = json.load(open(sys.argv[2]))["runs"][0]
print("Kider 2013-05-27 10:15 EST through its profile: T %.3f sigma %.3f, residual %.3f" % (
    a["turbidity"], a["turbidity_sigma"], a["residual_rms"]))
# the same pixels, the same directions: the profile's sRGB table and the sRGB decode agree to
# float rounding (1e-6 relative in T)
assert abs(a["turbidity"] - b["turbidity"]) <= 1e-6 * b["turbidity"], (a, b)
assert a["response_exponent"] == 1 and a["samples_used"] == b["samples_used"], a
PY
else
  echo "SKIP: the Kider frame is not at $K (../shared/data/cam beside the checkout; set AERIAL_CAM_DIR)"
fi
echo "$pass passed, $fails failed"
[ "$fails" = 0 ]
