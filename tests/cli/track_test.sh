#!/usr/bin/env bash
# `aerial track` on a rendered image sequence: JSON Lines with the contract keys, skipping of
# unchanged frames, LUT rebuilds only on change, errors as one line with exit 2.
set -u
AERIAL=${1:?usage: track_test.sh path/to/aerial}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fails=0; pass=0
ok() { pass=$((pass + 1)); }
bad() { echo "FAIL: $*"; fails=$((fails + 1)); }
i=0
for T in 3 3 3 6 6 6; do
  "$AERIAL" sky --turbidity $T --sun-zenith-deg 40 --sun-azimuth-deg 135 --size 192 -o "$TMP/f_$i.png" >/dev/null || bad "sky $T"
  i=$((i + 1))
done
"$AERIAL" track "$TMP/f_*.png" --sun-zenith-deg 40 --sun-azimuth-deg 135 --fps 5 --height-m 250 --model zhao --json >"$TMP/out" 2>"$TMP/err" || bad "track failed: $(cat "$TMP/err")"
python3 - "$TMP/out" <<'PY' && ok || bad "track JSON Lines: $(cat "$TMP/out")"
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
# the atmosphere and airlight to render each frame with: the flags' height and model, and a
# filtered airlight (linear RGB, 0-1 for 8-bit frames) that changes when the sky does
assert all(r["observer_height_m"] == 250 and r["model"] == "zhao" for r in rows), rows
assert all(r["sky_model"] == "preetham" for r in rows), rows
assert all(len(r["airlight_rgb"]) == 3 and all(0 < c <= 1 for c in r["airlight_rgb"]) for r in rows), rows
assert rows[1]["airlight_rgb"] == rows[0]["airlight_rgb"] != rows[3]["airlight_rgb"], rows
keys = {"frame", "turbidity", "turbidity_sigma", "estimated", "lut_rebuilt", "seconds"}
assert len(rows) == 6 and all(keys <= set(r) for r in rows), rows
assert [r["estimated"] for r in rows] == [True, False, False, True, False, False], rows
# the step to T = 6 is hundreds of σ: held at frame 3, confirmed at 4 (the filter restarts, the
# LUT is rebuilt); one frame alone never moves the state
assert [r["lut_rebuilt"] for r in rows] == [True, False, False, False, True, False], rows
assert [r["measurement_held"] for r in rows] == [False, False, False, True, False, False], rows
assert [r["filter_restarted"] for r in rows] == [False, False, False, False, True, False], rows
# 8-bit frames of model skies: Table 1's 8-bit accuracy (0.02) plus the filter's lag (none: reset)
assert abs(rows[2]["turbidity"] - 3) < 0.02 and abs(rows[5]["turbidity"] - 6) < 0.03, rows
PY
"$AERIAL" track "$TMP/none_*.png" --sun-zenith-deg 40 --sun-azimuth-deg 135 >"$TMP/o2" 2>"$TMP/e2"
[ $? = 2 ] && [ "$(wc -l <"$TMP/e2")" = 1 ] && grep -q "none_" "$TMP/e2" && ok || bad "missing frames: $(cat "$TMP/e2")"
"$AERIAL" track "$TMP/f_*.png" >"$TMP/o3" 2>"$TMP/e3"
[ $? = 2 ] && grep -q "sun" "$TMP/e3" && ok || bad "no sun: $(cat "$TMP/e3")"
"$AERIAL" track "$TMP/f_*.png" --utc-start 2013-05-27T03:45:00Z --lat 35.7 --lon 139.7 >"$TMP/o4" 2>"$TMP/e4"
[ $? = 2 ] && grep -q -- "--fps" "$TMP/e4" && ok || bad "utc without fps: $(cat "$TMP/e4")"
echo "$pass passed, $fails failed"
[ "$fails" = 0 ]
