#!/usr/bin/env bash
# Sky models through the CLI: --sky-model / --ground-albedo on sky, estimate, estimate-samples and track; the
# attenuation turbidity, residual and poor-fit keys; 'warning:' lines for a wrong sun; usage errors;
# every flag of the four commands' --help documented in docs/cli.md.
# $1 = path of the aerial binary.
set -u
A="$1"
DOCS="$(cd "$(dirname "$0")/../.." && pwd)/docs/cli.md"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
# num FILE EXPR: EXPR evaluated with d = the JSON object of FILE
num() { python3 -c "import json,sys; d=json.load(open('$1')); print(eval(sys.argv[1], {}, {'d': d}))" "$2"; }
expect_rc() {  # expected-code description command...
  local want="$1" what="$2"; shift 2
  "$@" > "$T/out" 2> "$T/err"; local rc=$?
  [ "$rc" = "$want" ] || fail "$what: exit $rc, expected $want ($(cat "$T/err"))"
  if [ "$want" != 0 ]; then [ "$(wc -l < "$T/err")" = 1 ] || fail "$what: expected one line on stderr: $(cat "$T/err")"; fi
}

# --- render -----------------------------------------------------------------------------------
"$A" sky --sky-model hosek-wilkie --turbidity 4 --sun-zenith-deg 40 --sun-azimuth-deg 135 --size 400 \
  --exposure 0.03 -o "$T/hw.png" --json > "$T/sky.json" || fail "sky --sky-model hosek-wilkie"
[ -s "$T/hw.png" ] || fail "hosek-wilkie sky wrote nothing"
[ "$(num "$T/sky.json" "d['sky_model'] == 'hosek-wilkie' and d['ground_albedo'] == 0.2 and d['luminance_max'] > 0")" = True ] \
  || fail "sky json $(cat "$T/sky.json")"
"$A" sky --sky-model hosek-wilkie --ground-albedo 0.5 --turbidity 4 --sun-zenith-deg 40 --sun-azimuth-deg 135 \
  --size 64 -o "$T/hw.exr" > /dev/null || fail "sky hosek-wilkie exr with albedo"
"$A" sky --turbidity 3 --sun-zenith-deg 40 --sun-azimuth-deg 135 --size 400 --exposure 0.03 -o "$T/p.png" \
  > /dev/null || fail "sky preetham"

# --- estimate it back -------------------------------------------------------------------------
"$A" estimate "$T/hw.png" --sky-model hosek-wilkie --sun-zenith-deg 40 --sun-azimuth-deg 135 --runs 4 \
  --seed 7 --json > "$T/est.json" 2> "$T/est.err" || fail "estimate --sky-model hosek-wilkie"
# 8-bit frame, 100 samples: measured σ_T ≈ 0.004–0.006 between seeds and |T − 4| ≤ 0.012 over 50
# seeds (suns at zenith 20/40/60°, T = 2, 4, 7); 0.03 is ~6σ and 2.5× the worst seen.
[ "$(num "$T/est.json" "len(d['runs']) == 4 and all(abs(r['turbidity'] - 4) < 0.03 for r in d['runs'])")" = True ] \
  || fail "hosek-wilkie T $(cat "$T/est.json")"
for k in sky_model ground_albedo attenuation_turbidity attenuation_turbidity_sigma residual_rms model_sigma \
         circumsolar_excluded poor_fit warnings turbidity turbidity_sigma airlight_rgb; do
  [ "$(num "$T/est.json" "'$k' in d['runs'][0]")" = True ] || fail "estimate run key $k"
done
for k in sky_model ground_albedo attenuation_turbidity_mean attenuation_turbidity_std warnings turbidity_mean; do
  [ "$(num "$T/est.json" "'$k' in d")" = True ] || fail "estimate key $k"
done
r0="d['runs'][0]"
[ "$(num "$T/est.json" "d['sky_model'] == $r0['sky_model'] == 'hosek-wilkie' and $r0['ground_albedo'] == 0.2")" = True ] \
  || fail "estimate sky_model/ground_albedo"
# The Preetham equivalent of a Hosek–Wilkie T = 4 sky is lower (≈ 2.05 at sun zenith 40°): it is a
# different quantity, and a plain number in Preetham's domain.
[ "$(num "$T/est.json" "1.7 <= $r0['attenuation_turbidity'] < $r0['turbidity'] and $r0['attenuation_turbidity_sigma'] > 0")" = True ] \
  || fail "attenuation_turbidity $(cat "$T/est.json")"
[ "$(num "$T/est.json" "$r0['residual_rms'] < 0.02 and not $r0['poor_fit'] and $r0['warnings'] == [] and d['warnings'] == []")" = True ] \
  || fail "clean fit residual/warnings $(cat "$T/est.json")"
[ -s "$T/est.err" ] && fail "clean fit wrote to stderr: $(cat "$T/est.err")"
"$A" estimate "$T/hw.png" --sky-model hosek-wilkie --sun-zenith-deg 40 --sun-azimuth-deg 135 > "$T/human" \
  || fail "estimate human"
grep -q "attenuation T = " "$T/human" || fail "human output lacks attenuation T: $(cat "$T/human")"
"$A" estimate "$T/p.png" --sun-zenith-deg 40 --sun-azimuth-deg 135 --json > "$T/pe.json" || fail "estimate preetham"
[ "$(num "$T/pe.json" "d['sky_model'] == 'preetham' and $r0['attenuation_turbidity'] == $r0['turbidity'] and d['warnings'] == []")" = True ] \
  || fail "preetham attenuation_turbidity $(cat "$T/pe.json")"
"$A" estimate "$T/p.png" --sun-zenith-deg 40 --sun-azimuth-deg 135 > "$T/human" || fail "estimate preetham human"
grep -q "attenuation" "$T/human" && fail "preetham human output shows an attenuation T: $(cat "$T/human")"
"$A" estimate "$T/p.png" --sun-zenith-deg 40 --sun-azimuth-deg 135 --circumsolar-deg 0 --json > "$T/c0.json" \
  || fail "--circumsolar-deg 0"
[ "$(num "$T/c0.json" "$r0['circumsolar_excluded'] == 0")" = True ] || fail "circumsolar 0 excluded samples"

# --- a sun 60° from the rendered one (40°/135° → 40°/237.1°), no refinement ----------------------
# Measured: Preetham T = 21–23 for the true 3 with residual RMS 0.30–0.33 over 30 seeds (threshold
# 0.2); Hosek–Wilkie T on its bound 1 and RMS 0.22–0.48. Other geometries are not always flagged
# (see docs/cli.md): this test pins the flagged case. The renders are linear light encoded as sRGB,
# so the response is held (--response held): the default fits its exponent on 8-bit frames, which
# flags this sun too (checked after the loop) but for other reasons.
for sky in "p.png preetham" "hw.png hosek-wilkie"; do
  set -- $sky
  "$A" estimate "$T/$1" --sky-model "$2" --sun-zenith-deg 40 --sun-azimuth-deg 237.1 --response held --json > "$T/w.json" 2> "$T/w.err" \
    || fail "wrong sun ($2): exit $?"
  [ "$(num "$T/w.json" "len(d['warnings']) > 0 and $r0['poor_fit'] and $r0['warnings'] == d['warnings']")" = True ] \
    || fail "wrong sun ($2): no warnings $(cat "$T/w.json")"
  [ "$(num "$T/w.json" "any('high residual' in w for w in d['warnings']) and $r0['residual_rms'] > 0.2")" = True ] \
    || fail "wrong sun ($2): no high-residual warning $(cat "$T/w.json")"
  grep -q '^warning: high residual: RMS log-luminance residual' "$T/w.err" || fail "wrong sun ($2): stderr $(cat "$T/w.err")"
  # stderr: exactly the JSON warnings, each as 'warning: TEXT'
  python3 - "$T/w.json" "$T/w.err" <<'PY' || fail "wrong sun ($2): stderr differs from warnings[]"
import json, sys
d = json.load(open(sys.argv[1]))
lines = open(sys.argv[2], encoding="utf-8").read().splitlines()
assert lines == ["warning: " + w for w in d["warnings"]], (lines, d["warnings"])
PY
done
grep -q "model's bound \[1, 10\]" "$T/w.err" || fail "hosek-wilkie wrong sun: no at-bound warning $(cat "$T/w.err")"
"$A" estimate "$T/p.png" --sun-zenith-deg 40 --sun-azimuth-deg 237.1 --json > "$T/wf.json" 2> "$T/wf.err" \
  || fail "wrong sun, response fitted: exit $?"
[ "$(num "$T/wf.json" "$r0['poor_fit'] and len(d['warnings']) > 0")" = True ] \
  || fail "wrong sun, response fitted: not flagged $(cat "$T/wf.json")"
# With refinement the same start recovers the sun and says how far it moved.
"$A" estimate "$T/hw.png" --sky-model hosek-wilkie --sun-zenith-deg 40 --sun-azimuth-deg 237.1 --refine-sun \
  --response held --json > "$T/r.json" 2> "$T/r.err" || fail "refine from 60°"
[ "$(num "$T/r.json" "abs($r0['turbidity'] - 4) < 0.03 and any(w.startswith('refined sun moved') for w in d['warnings'])")" = True ] \
  || fail "refine from 60°: $(cat "$T/r.json")"
grep -q '^warning: refined sun moved 60\.' "$T/r.err" || fail "refine from 60°: stderr $(cat "$T/r.err")"
# several runs: one summary line per reason
"$A" estimate "$T/p.png" --sun-zenith-deg 40 --sun-azimuth-deg 237.1 --runs 3 --response held --json > "$T/w3.json" 2> "$T/w3.err" \
  || fail "wrong sun, 3 runs"
[ "$(num "$T/w3.json" "d['warnings'][0].startswith('3 of 3 runs') and all(r['warnings'] for r in d['runs'])")" = True ] \
  || fail "3 runs warnings $(cat "$T/w3.json")"
[ "$(wc -l < "$T/w3.err")" = 1 ] || fail "3 runs: expected one warning line: $(cat "$T/w3.err")"

# --- estimate-samples -------------------------------------------------------------------------
python3 - "$T/s.csv" <<'PY'
import math, sys
# Perez F for Y at T = 6 (docs/equations.md §2), sun at zenith 40°, azimuth 135°.
T = 6.0
A, B, C, D, E = 0.1787*T-1.4630, -0.3554*T+0.4275, -0.0227*T+5.3251, 0.1206*T-2.5771, -0.0670*T+0.3703
ts, ps = math.radians(40), math.radians(135)
with open(sys.argv[1], "w") as f:
    f.write("zenith_deg,azimuth_deg,luminance\n")
    for i in range(80):
        t, p = math.radians(5 + (i * 37) % 80), math.radians((i * 53) % 360)
        cg = math.cos(t)*math.cos(ts) + math.sin(t)*math.sin(ts)*math.cos(p - ps)
        g = math.acos(max(-1, min(1, cg)))
        F = (1 + A*math.exp(B/math.cos(t))) * (1 + C*math.exp(D*g) + E*cg*cg)
        f.write(f"{math.degrees(t)},{math.degrees(p)},{7.5*F}\n")
PY
"$A" estimate-samples "$T/s.csv" --sky-model preetham --sun-zenith-deg 40 --sun-azimuth-deg 135 --json > "$T/es.json" \
  || fail "estimate-samples --sky-model preetham"
[ "$(num "$T/es.json" "abs($r0['turbidity'] - 6) < 1e-3 and $r0['attenuation_turbidity'] == $r0['turbidity'] and d['warnings'] == [] and d['sky_model'] == 'preetham'")" = True ] \
  || fail "estimate-samples keys $(cat "$T/es.json")"
[ "$(num "$T/es.json" "$r0['circumsolar_excluded'] > 0 and 'airlight_rgb' not in $r0")" = True ] \
  || fail "estimate-samples circumsolar_excluded (rows from 0° of the sun are in the file) $(cat "$T/es.json")"
"$A" estimate-samples "$T/s.csv" --sky-model hosek-wilkie --sun-zenith-deg 40 --sun-azimuth-deg 135 --json > "$T/esh.json" \
  2> "$T/esh.err" || fail "estimate-samples --sky-model hosek-wilkie"
[ "$(num "$T/esh.json" "d['sky_model'] == 'hosek-wilkie' and 1 <= $r0['turbidity'] <= 10 and isinstance(d['warnings'], list)")" = True ] \
  || fail "estimate-samples hosek-wilkie $(cat "$T/esh.json")"

# --- track --------------------------------------------------------------------------------------
i=0
for t in 3 3 6 6; do
  "$A" sky --sky-model hosek-wilkie --turbidity $t --sun-zenith-deg 40 --sun-azimuth-deg 135 --size 192 -o "$T/f_$i.png" \
    > /dev/null || fail "sky frame $i"
  i=$((i + 1))
done
"$A" track "$T/f_*.png" --sky-model hosek-wilkie --sun-zenith-deg 40 --sun-azimuth-deg 135 --fps 5 --json > "$T/tr" 2> "$T/tr.err" \
  || fail "track --sky-model hosek-wilkie: $(cat "$T/tr.err")"
python3 - "$T/tr" <<'PY' || fail "track JSON Lines: $(cat "$T/tr")"
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
keys = {"turbidity", "attenuation_turbidity", "attenuation_turbidity_sigma", "sky_model", "ground_albedo",
        "frame_turbidity", "residual_rms", "circumsolar_excluded", "poor_fit", "warnings"}
assert len(rows) == 4 and all(keys <= set(r) for r in rows), rows
assert all(r["sky_model"] == "hosek-wilkie" and r["warnings"] == [] for r in rows), rows
# the filter runs on the attenuation T: `turbidity` is the filtered attenuation_turbidity
assert all(r["attenuation_turbidity"] == r["turbidity"] for r in rows), rows
assert [r["estimated"] for r in rows] == [True, False, True, False], rows
assert abs(rows[0]["frame_turbidity"] - 3) < 0.03 and abs(rows[2]["frame_turbidity"] - 6) < 0.03, rows
assert rows[1]["frame_turbidity"] is None and rows[1]["residual_rms"] is None, rows
# the step is held for a frame and the filter restarts at it when the next frame agrees
assert rows[2]["measurement_held"] and rows[3]["filter_restarted"], rows
assert rows[3]["attenuation_turbidity"] > rows[0]["attenuation_turbidity"], rows
PY
[ -s "$T/tr.err" ] && fail "clean track wrote to stderr: $(cat "$T/tr.err")"
"$A" track "$T/f_*.png" --sky-model hosek-wilkie --sun-zenith-deg 40 --sun-azimuth-deg 237.1 --fps 5 --response held --json > "$T/tr" 2> "$T/tr.err" \
  || fail "track wrong sun"
grep -q '^warning: frame 0: ' "$T/tr.err" || fail "track wrong sun: stderr $(cat "$T/tr.err")"
[ "$(head -1 "$T/tr" | python3 -c "import json,sys; r=json.load(sys.stdin); print(r['poor_fit'] and len(r['warnings']) > 0)")" = True ] \
  || fail "track wrong sun: $(head -1 "$T/tr")"

# --- usage errors -------------------------------------------------------------------------------
SUN="--sun-zenith-deg 40 --sun-azimuth-deg 135"
set -f  # the commands below are split into words; the track pattern must reach aerial unexpanded
for cmd in "sky --turbidity 4 $SUN --size 8 -o $T/x.png" "estimate $T/p.png $SUN" "estimate-samples $T/s.csv $SUN" \
           "track $T/f_*.png $SUN"; do
  # shellcheck disable=SC2086
  expect_rc 2 "bad sky model ($cmd)" "$A" $cmd --sky-model foo
  grep -q -- "--sky-model 'foo': expected preetham or hosek-wilkie" "$T/err" || fail "bad sky model message: $(cat "$T/err")"
  # shellcheck disable=SC2086
  expect_rc 2 "albedo out of range ($cmd)" "$A" $cmd --sky-model hosek-wilkie --ground-albedo 1.5
  grep -q "ground_albedo" "$T/err" || fail "albedo message: $(cat "$T/err")"
  # shellcheck disable=SC2086
  expect_rc 2 "albedo not a number ($cmd)" "$A" $cmd --ground-albedo x
  grep -q -- "--ground-albedo" "$T/err" || fail "albedo parse message: $(cat "$T/err")"
done
expect_rc 2 "sky model without value" "$A" estimate "$T/p.png" $SUN --sky-model
expect_rc 2 "hosek-wilkie T out of domain" "$A" sky --sky-model hosek-wilkie --turbidity 12 $SUN --size 8 -o "$T/x.png"
expect_rc 2 "circumsolar too wide" "$A" estimate "$T/p.png" $SUN --circumsolar-deg 60
grep -q -- "--circumsolar-deg 60" "$T/err" || fail "circumsolar message: $(cat "$T/err")"
expect_rc 2 "sun search too wide" "$A" estimate "$T/p.png" $SUN --refine-sun --sun-search-deg 200
expect_rc 2 "inlier fraction > 1" "$A" estimate "$T/p.png" $SUN --poor-fit-inlier-fraction 2
expect_rc 2 "track has no sun search" "$A" track "$T/f_*.png" $SUN --sun-search-deg 5
set +f

# --- --help lists the new flags; every flag of these --help texts is in docs/cli.md ---------------
for cmd in sky estimate estimate-samples track; do
  "$A" "$cmd" --help > "$T/help" || fail "$cmd --help"
  for f in --sky-model --ground-albedo; do grep -q -- "$f" "$T/help" || fail "$cmd --help lacks $f"; done
  for f in $(grep -o -- '--[a-z][a-z-]*' "$T/help" | sort -u); do
    grep -q -- "$f" "$DOCS" || fail "$cmd --help flag $f is not in docs/cli.md"
  done
done
for f in --circumsolar-deg --sun-search-deg --poor-fit-residual-rms --poor-fit-inlier-fraction --poor-fit-sun-moved-deg; do
  grep -q -- "$f" <("$A" estimate --help) || fail "estimate --help lacks $f"
done
echo "sky model CLI: ok"
