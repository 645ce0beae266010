#!/usr/bin/env bash
# Hostile input through the CLI: skies without structure, integer flags that must not wrap,
# statuses, exit codes and messages. $1 = path of the aerial binary.
set -u
A=${1:?usage: hardening_test.sh path/to/aerial}
PY=${AERIAL_PYTHON:-python3}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0; pass=0
ok() { pass=$((pass + 1)); }
bad() { echo "FAIL: $*"; fails=$((fails + 1)); }
SUN="--sun-zenith-deg 40 --sun-azimuth-deg 135"

# Test images written with the standard library only: uniform grey, per-pixel noise, 2×2, dark.
"$PY" - "$T" <<'EOF'
import random, struct, sys, zlib
out = sys.argv[1]
def png(path, w, h, px):
    raw = b"".join(b"\0" + bytes(px(x, y, c) for x in range(w) for c in range(3)) for y in range(h))
    def chunk(t, d): return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d))
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
                + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))
rng = random.Random(1)
png(out + "/uniform.png", 192, 192, lambda x, y, c: 128)
png(out + "/noise.png", 192, 192, lambda x, y, c: rng.randrange(20, 250))
png(out + "/tiny.png", 2, 2, lambda x, y, c: 100 + 10 * x + 20 * y + 30 * c)
png(out + "/dark.png", 192, 192, lambda x, y, c: 0)
with open(out + "/big.csv", "w") as f:
    f.write("wavelength_nm,r,g,b\n380," + "x" * 100000 + ",0.1,0.1\n")
EOF

# ---- no "converged" on skies without structure -------------------------------------------
for sky in uniform noise tiny; do
  "$A" estimate "$T/$sky.png" $SUN --json >"$T/$sky.json" 2>"$T/$sky.err"
  rc=$?
  "$PY" - "$T/$sky.json" <<'PY' && [ $rc = 0 ] && grep -q "no usable sky structure" "$T/$sky.err" && ok \
    || bad "$sky sky: rc $rc $(cat "$T/$sky.json" "$T/$sky.err")"
import json, sys
r = json.load(open(sys.argv[1]))["runs"][0]
assert r["termination"] != "converged", r
assert r["turbidity_sigma"] is None and r["poor_fit"], r  # σ = inf (JSON null)
assert any("no usable sky structure" in w for w in r["warnings"]), r
PY
done
"$A" sky --turbidity 3 $SUN --size 160 -o "$T/sky.jpg" >/dev/null || bad "sky jpg"
head -c 2500 "$T/sky.jpg" >"$T/cut.jpg"
"$A" estimate "$T/cut.jpg" $SUN >"$T/o" 2>"$T/e"
[ $? = 2 ] && grep -q "cut.jpg" "$T/e" && grep -q "truncated JPEG" "$T/e" && [ "$(wc -l <"$T/e")" = 1 ] && ok \
  || bad "truncated jpeg: $(cat "$T/e")"
"$A" estimate "$T/sky.jpg" $SUN --json >"$T/o" 2>"$T/e" && grep -q '"converged"' "$T/o" && ok \
  || bad "complete jpeg: $(cat "$T/e")"

# ---- integers never wrap -----------------------------------------------------------------
"$A" sky --turbidity 3 $SUN --size 4294967306 -o "$T/wrap.png" >"$T/o" 2>"$T/e"
[ $? = 2 ] && grep -q -- "--size" "$T/e" && [ ! -e "$T/wrap.png" ] && ok || bad "--size 4294967306: $(cat "$T/e")"
"$A" sky --turbidity 3 $SUN --size 16x4294967312 -o "$T/wrap.png" >"$T/o" 2>"$T/e"
[ $? = 2 ] && [ ! -e "$T/wrap.png" ] && ok || bad "--size 16x4294967312: $(cat "$T/e")"

# ---- statuses, exit codes, messages ------------------------------------------------------
"$A" >"$T/o" 2>"$T/e"
[ $? = 2 ] && grep -q "usage" "$T/e" && [ ! -s "$T/o" ] && ok || bad "bare aerial: usage on stderr, exit 2"
"$A" estimate "$T" $SUN >"$T/o" 2>"$T/e"
[ $? = 2 ] && [ "$(wc -l <"$T/e")" = 1 ] && ok || bad "directory: exit 2 expected: $(cat "$T/e")"
cp "$T/uniform.png" "$T/u.xyz"
"$A" estimate "$T/u.xyz" $SUN >"$T/o" 2>"$T/e"
[ $? = 2 ] && grep -q "u.xyz" "$T/e" && ok || bad "unknown extension: exit 2 expected: $(cat "$T/e")"
"$A" attenuation --turbidity 3 --distance-m 100 --model >"$T/o" 2>"$T/e"
[ $? = 2 ] && grep -q -- "--model" "$T/e" && ok || bad "--model without value: $(cat "$T/e")"
"$A" attenuation --turbidity 3 --model --distance-m 100 >"$T/o" 2>"$T/e"
[ $? = 2 ] && grep -q -- "--model" "$T/e" && ok || bad "--model followed by a flag: $(cat "$T/e")"
"$A" attenuation --turbidity 3 --distance-m 100 --turbidity 5 >"$T/o" 2>"$T/e"
[ $? = 2 ] && grep -q -- "--turbidity" "$T/e" && grep -q "more than once" "$T/e" && ok \
  || bad "repeated flag: $(cat "$T/e")"
"$A" apply "$T/uniform.png" --depth "$T/uniform.png" --turbidity 3 --airlight -1,1,1 -o "$T/x.png" >"$T/o" 2>"$T/e"
[ $? = 2 ] && ! grep -q "unknown flag" "$T/e" && ok || bad "--airlight -1,1,1: $(cat "$T/e")"
"$A" attenuation --turbidity 2 --distance-m 1 --camera-csv "$T/big.csv" >"$T/o" 2>"$T/e"
[ $? = 2 ] && [ "$(wc -c <"$T/e")" -lt 400 ] && grep -q "bytes" "$T/e" && ok \
  || bad "CSV error echoes the whole field: $(wc -c <"$T/e") bytes"

# track: a dark first frame is reported, not fatal
cp "$T/dark.png" "$T/f_0.png"
"$A" sky --turbidity 3 $SUN --size 192 -o "$T/f_1.png" >/dev/null || bad "sky f_1"
cp "$T/f_1.png" "$T/f_2.png"
"$A" track "$T/f_*.png" $SUN --fps 5 --json >"$T/o" 2>"$T/e"
rc=$?
"$PY" - "$T/o" <<'PY' && [ $rc = 0 ] && grep -q "frame 0" "$T/e" && ok || bad "track dark first frame: rc $rc $(cat "$T/o" "$T/e")"
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
assert len(rows) == 3, rows
assert rows[0]["estimated"] is False and rows[0]["turbidity"] is None, rows
assert rows[1]["estimated"] is True and abs(rows[1]["turbidity"] - 3) < 0.05, rows
PY
rm -f "$T"/f_*.png
cp "$T/dark.png" "$T/f_0.png"; cp "$T/dark.png" "$T/f_1.png"
"$A" track "$T/f_*.png" $SUN --fps 5 >"$T/o" 2>"$T/e"
[ $? = 2 ] && grep -q "no usable sky" "$T/e" && ok || bad "track all dark: $(cat "$T/e")"

echo "$pass passed, $fails failed"
[ "$fails" = 0 ]
