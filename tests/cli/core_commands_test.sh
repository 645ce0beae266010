#!/usr/bin/env bash
# CLI contract (docs/cli.md) for attenuation, lut, visibility, cameras, demo, --version, help:
# JSON keys, exit codes (0 ok, 2 bad usage/input), one-line errors naming the argument.
set -u
AERIAL=${1:?usage: core_commands_test.sh path/to/aerial}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fails=0
pass=0
ok() { pass=$((pass + 1)); }
bad() { echo "FAIL: $*"; fails=$((fails + 1)); }

# expect_rc RC CMD...: exit code
expect_rc() {
  local want=$1; shift
  "$@" >"$TMP/out" 2>"$TMP/err"; local rc=$?
  if [ "$rc" = "$want" ]; then ok; else bad "rc $rc != $want: $* ($(head -c 300 "$TMP/err"))"; fi
}
# expect_err WORD CMD...: exit 2, one stderr line mentioning WORD
expect_err() {
  local word=$1; shift
  "$@" >"$TMP/out" 2>"$TMP/err"; local rc=$?
  if [ "$rc" != 2 ]; then bad "rc $rc != 2: $*"; return; fi
  if [ "$(wc -l <"$TMP/err")" != 1 ]; then bad "stderr not one line: $*: $(cat "$TMP/err")"; return; fi
  if ! grep -q -- "$word" "$TMP/err"; then bad "stderr lacks '$word': $*: $(cat "$TMP/err")"; return; fi
  if [ -s "$TMP/out" ]; then bad "stdout not empty on error: $*"; return; fi
  ok
}
# json_check PYEXPR CMD...: stdout is one JSON object j satisfying PYEXPR
json_check() {
  local expr=$1; shift
  "$@" >"$TMP/out" 2>"$TMP/err" || { bad "failed: $* ($(cat "$TMP/err"))"; return; }
  if python3 -c "import json,sys; j=json.load(open('$TMP/out')); sys.exit(0 if ($expr) else 1)"; then ok
  else bad "JSON check '$expr' failed for: $*: $(head -c 400 "$TMP/out")"; fi
}

expect_rc 0 "$AERIAL" --version
grep -q "^aerial [0-9]" "$TMP/out" && ok || bad "--version output"
expect_rc 0 "$AERIAL" help
expect_rc 0 "$AERIAL" attenuation --help
expect_rc 2 "$AERIAL" no-such-command

json_check "set(['model','turbidity','height_m','camera','distance_m','gamma_rgb','beta_rayleigh_550nm_per_m','beta_mie_550nm_per_m','visibility_km']) <= set(j) and j['gamma_rgb'][0]==[1,1,1] and all(0<=g<=1 for r in j['gamma_rgb'] for g in r) and j['gamma_rgb'][2][1] < j['gamma_rgb'][1][1]" \
  "$AERIAL" attenuation --turbidity 3 --height-m 100 --model zhao --camera nikon-d5100 --distance-m 0,1000,20000 --json
json_check "abs(j['beta_rayleigh_550nm_per_m']*1000-0.0141)<1e-6 and abs(j['beta_mie_550nm_per_m']*1000-0.0639)<3.5e-4" \
  "$AERIAL" attenuation --turbidity 1.6 --distance-m 10 --json
printf 'wavelength_nm,r,g,b\n400,0.1,0.2,0.9\n550,0.3,1.0,0.2\n700,0.9,0.1,0.0\n' >"$TMP/cam.csv"
json_check "j['camera'].endswith('cam.csv')" "$AERIAL" attenuation --turbidity 2 --camera-csv "$TMP/cam.csv" --distance-m 5 --json
expect_err "turbidity" "$AERIAL" attenuation --turbidity 0.5 --distance-m 10
expect_err "turbidity" "$AERIAL" attenuation --turbidity nan --distance-m 10
expect_err "distance_m" "$AERIAL" attenuation --turbidity 2 --distance-m 10,-1
expect_err "distance-m" "$AERIAL" attenuation --turbidity 2
expect_err "no-such-cam" "$AERIAL" attenuation --turbidity 2 --distance-m 1 --camera no-such-cam
expect_err "model" "$AERIAL" attenuation --turbidity 2 --distance-m 1 --model bogus
expect_err "nope.csv" "$AERIAL" attenuation --turbidity 2 --distance-m 1 --camera-csv "$TMP/nope.csv"
printf 'wavelength_nm,r,g\n400,1,1\n' >"$TMP/bad.csv"
expect_err "bad.csv" "$AERIAL" attenuation --turbidity 2 --distance-m 1 --camera-csv "$TMP/bad.csv"
expect_err "--frobnicate" "$AERIAL" attenuation --turbidity 2 --distance-m 1 --frobnicate

json_check "j['layout']=='distance-turbidity' and j['width']==128 and j['height']==16 and j['mapping']['shader_function']=='aerial_lut_uv' and j['file'].endswith('l.exr')" \
  "$AERIAL" lut --layout distance-turbidity --width 128 --height 16 --max-distance-m 50000 --turbidity-min 1 --turbidity-max 10 -o "$TMP/l.exr" --json
[ -s "$TMP/l.exr" ] && ok || bad "lut did not write the EXR"
json_check "j['layout']=='distance' and j['height']==1" "$AERIAL" lut --layout distance --turbidity 2 --width 64 --max-distance-m 1000 --half -o "$TMP/h.exr" --json
expect_err "-o" "$AERIAL" lut --layout distance --turbidity 2 --width 64 --max-distance-m 1000
expect_err "layout" "$AERIAL" lut --layout spiral --turbidity 2 --width 64 --max-distance-m 1000 -o "$TMP/x.exr"
expect_err "width" "$AERIAL" lut --layout distance --turbidity 2 --width 1 --max-distance-m 1000 -o "$TMP/x.exr"
expect_err "/nonexistent-dir/x.exr" "$AERIAL" lut --layout distance --turbidity 2 --width 64 --max-distance-m 1000 -o /nonexistent-dir/x.exr

json_check "j['weather']=='exceptionally clear' and abs(j['turbidity']-1.6)<1e-12 and j['visibility_km']>40" "$AERIAL" visibility --turbidity 1.6 --json
json_check "abs(j['visibility_km']-20)<1e-6 and j['weather'] in ('very clear','clear')" "$AERIAL" visibility --visibility-km 20 --json
expect_err "visibility" "$AERIAL" visibility --visibility-km 5000
expect_err "exactly one" "$AERIAL" visibility

json_check "len(j['cameras'])>=3 and all(set(['name','wavelength_range_nm','source'])<=set(c) for c in j['cameras'])" "$AERIAL" cameras --json

expect_rc 0 "$AERIAL" demo -o "$TMP/demo"
# the demo estimates the turbidity of the sky it synthesised (truth 4.36): Table 1's 8-bit bound
python3 - "$TMP/out" <<'PY' && ok || bad "demo estimate not within 0.02 of the truth: $(grep estimated "$TMP/out")"
import re, sys
m = re.search(r"estimated turbidity ([0-9.]+) .*truth ([0-9.]+)", open(sys.argv[1]).read())
sys.exit(0 if m and abs(float(m.group(1)) - float(m.group(2))) <= 0.02 else 1)
PY
for f in sky.png attenuation_curves.png lut_distance.exr lut_distance_turbidity.exr scene_before.png scene_after.png scene_hazy.png depth.exr; do
  [ -s "$TMP/demo/$f" ] && ok || bad "demo did not write $f"
done

# capture: with no camera (CI) or without libcamera, exit 1 and say which
if [ -e /dev/media0 ]; then ok; else
  "$AERIAL" capture -o "$TMP/f.png" >"$TMP/out" 2>"$TMP/err"; rc=$?
  if [ "$rc" = 1 ] && grep -q -E "no camera|without libcamera" "$TMP/err"; then ok; else bad "capture without camera: rc $rc, $(cat "$TMP/err")"; fi
fi
expect_err "-o" "$AERIAL" capture

echo "$pass passed, $fails failed"
[ "$fails" = 0 ]
