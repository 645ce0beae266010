#!/usr/bin/env bash
# CLI contract of estimation: sky → estimate round trip, estimate-samples, sun, and bad input exit codes.
# $1 = path of the aerial binary.
set -u
A="$1"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
num() { python3 -c "import json,sys; d=json.load(open('$1')); print(eval(sys.argv[1], {}, {'d': d}))" "$2"; }

"$A" sky --turbidity 3 --sun-zenith-deg 40 --sun-azimuth-deg 135 --size 400 --exposure 0.03 -o "$T/sky.png" --json > "$T/sky.json" || fail "sky png"
[ -s "$T/sky.png" ] || fail "sky wrote nothing"
[ "$(num "$T/sky.json" "d['file'].endswith('sky.png')")" = True ] || fail "sky json file"
"$A" sky --turbidity 3 --sun-zenith-deg 40 --sun-azimuth-deg 135 --size 256x128 --projection equirectangular -o "$T/sky.exr" > /dev/null || fail "sky exr"

"$A" estimate "$T/sky.png" --sun-zenith-deg 40 --sun-azimuth-deg 135 --runs 4 --seed 7 --json > "$T/est.json" || fail "estimate"
# 8-bit, 100 samples: Table 1 gives sd ≈ 0.01 at T = 3–5; 0.05 is five of them.
[ "$(num "$T/est.json" "abs(d['turbidity_mean'] - 3) < 0.05 and len(d['runs']) == 4")" = True ] || fail "estimate value $(cat "$T/est.json")"
for k in turbidity turbidity_sigma samples_used inliers iterations cost termination sun_zenith_deg sun_azimuth_deg airlight_rgb robust_used; do
  [ "$(num "$T/est.json" "'$k' in d['runs'][0]")" = True ] || fail "estimate key $k"
done
[ "$(num "$T/est.json" "'seconds_per_run' in d and 'turbidity_std' in d")" = True ] || fail "estimate summary keys"
"$A" estimate "$T/sky.exr" --projection equirectangular --sun-zenith-deg 40 --sun-azimuth-deg 135 --json > "$T/eq.json" || fail "estimate equirect"
[ "$(num "$T/eq.json" "abs(d['turbidity_mean'] - 3) < 0.01")" = True ] || fail "equirect value $(cat "$T/eq.json")"

cat > "$T/s.csv" <<CSV
# sky scanner, relative luminance
zenith_deg,azimuth_deg,luminance
CSV
python3 - "$T/s.csv" <<'PY'
import math, sys
# Perez F for Y at T = 6 (docs/equations.md §2), sun at zenith 40°, azimuth 135°.
T = 6.0
A, B, C, D, E = 0.1787*T-1.4630, -0.3554*T+0.4275, -0.0227*T+5.3251, 0.1206*T-2.5771, -0.0670*T+0.3703
ts, ps = math.radians(40), math.radians(135)
with open(sys.argv[1], "a") as f:
    for i in range(80):
        t, p = math.radians(5 + (i * 37) % 80), math.radians((i * 53) % 360)
        cg = math.cos(t)*math.cos(ts) + math.sin(t)*math.sin(ts)*math.cos(p - ps)
        g = math.acos(max(-1, min(1, cg)))
        if g < math.radians(6): continue
        F = (1 + A*math.exp(B/math.cos(t))) * (1 + C*math.exp(D*g) + E*cg*cg)
        f.write(f"{math.degrees(t)},{math.degrees(p)},{7.5*F}\n")
PY
"$A" estimate-samples "$T/s.csv" --sun-zenith-deg 40 --sun-azimuth-deg 135 --json > "$T/es.json" || fail "estimate-samples"
[ "$(num "$T/es.json" "abs(d['turbidity_mean'] - 6) < 1e-3 and 'airlight_rgb' not in d['runs'][0]")" = True ] || fail "estimate-samples value $(cat "$T/es.json")"

"$A" sun --utc 2003-10-17T19:30:30Z --lat 39.742476 --lon -105.1786 --elevation-m 1830.14 --json > "$T/sun.json" || fail "sun"
[ "$(num "$T/sun.json" "abs(d['azimuth_deg'] - 194.340241) < 1e-4 and 'zenith_deg' in d and 'algorithm' in d")" = True ] || fail "sun value $(cat "$T/sun.json")"

expect_rc() {  # expected-code description command...
  local want="$1" what="$2"; shift 2
  "$@" > "$T/out" 2> "$T/err"; local rc=$?
  [ "$rc" = "$want" ] || fail "$what: exit $rc, expected $want ($(cat "$T/err"))"
  if [ "$want" != 0 ]; then [ -s "$T/err" ] || fail "$what: no message on stderr"; fi
}
expect_rc 2 "unreadable file" "$A" estimate "$T/missing.png" --sun-zenith-deg 40 --sun-azimuth-deg 135
expect_rc 2 "no sun" "$A" estimate "$T/sky.png"
expect_rc 2 "sun below horizon" "$A" estimate "$T/sky.png" --sun-zenith-deg 100 --sun-azimuth-deg 135
expect_rc 2 "N = 0" "$A" estimate "$T/sky.png" --sun-zenith-deg 40 --sun-azimuth-deg 135 --samples 0
expect_rc 2 "bad robust" "$A" estimate "$T/sky.png" --sun-zenith-deg 40 --sun-azimuth-deg 135 --robust maybe
expect_rc 2 "bad utc" "$A" sun --utc 2003-10-17 --lat 0 --lon 0
expect_rc 2 "bad latitude" "$A" sun --utc 2003-10-17T00:00:00Z --lat 91 --lon 0
expect_rc 2 "turbidity out of domain" "$A" sky --turbidity 0.5 --sun-zenith-deg 40 --sun-azimuth-deg 0 --size 8 -o "$T/x.png"
printf 'K: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n' > "$T/noD.yaml"
expect_rc 2 "calibration without D" "$A" estimate "$T/sky.png" --projection kannala-brandt --calib "$T/noD.yaml" --sun-zenith-deg 40 --sun-azimuth-deg 135
expect_rc 2 "bad csv" "$A" estimate-samples "$T/sky.png" --sun-zenith-deg 40 --sun-azimuth-deg 135
echo "estimate CLI: ok"
