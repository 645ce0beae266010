#!/usr/bin/env bash
# CLI contract of `aerial apply | remove | transfer` (docs/cli.md): JSON keys, pixel counts, exit codes
# and the one-line error naming the argument. $1 = path of the aerial binary.
set -u
AERIAL="$1"
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
fails=0
check() {  # check NAME CONDITION...
  local name="$1"; shift
  if "$@"; then echo "ok   $name"; else echo "FAIL $name"; fails=$((fails + 1)); fi
}

command -v python3 >/dev/null || { echo "python3 not found: needed to write the test images"; exit 1; }

# Inputs: a 64×32 RGB PNG; an uncompressed single-channel FLOAT EXR depth map whose left 16
# columns have no geometry (0), top row +inf, the rest 200 m … 50 km; a NaN depth map; a
# 63×32 depth map (size mismatch).
python3 - "$TMP" <<'EOF'
import math, struct, sys, zlib
out = sys.argv[1]
def png(path, w, h, px):
    raw = b"".join(b"\0" + bytes(px(x, y, c) for x in range(w) for c in range(3)) for y in range(h))
    def chunk(t, d): return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d))
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
                + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))
def exr(path, w, h, value):
    def attr(name, typ, data): return name.encode() + b"\0" + typ.encode() + b"\0" + struct.pack("<i", len(data)) + data
    hdr = b"\x76\x2f\x31\x01" + struct.pack("<i", 2)
    hdr += attr("channels", "chlist", b"R\0" + struct.pack("<iB3xii", 2, 0, 1, 1) + b"\0")
    hdr += attr("compression", "compression", b"\0")
    hdr += attr("dataWindow", "box2i", struct.pack("<iiii", 0, 0, w - 1, h - 1))
    hdr += attr("displayWindow", "box2i", struct.pack("<iiii", 0, 0, w - 1, h - 1))
    hdr += attr("lineOrder", "lineOrder", b"\0")
    hdr += attr("pixelAspectRatio", "float", struct.pack("<f", 1.0))
    hdr += attr("screenWindowCenter", "v2f", struct.pack("<ff", 0, 0))
    hdr += attr("screenWindowWidth", "float", struct.pack("<f", 1.0)) + b"\0"
    block = 8 + 4 * w
    start = len(hdr) + 8 * h
    body = b"".join(struct.pack("<ii", y, 4 * w) + struct.pack("<%df" % w, *[value(x, y) for x in range(w)])
                    for y in range(h))
    with open(path, "wb") as f:
        f.write(hdr + b"".join(struct.pack("<Q", start + y * block) for y in range(h)) + body)
png(out + "/scene.png", 64, 32, lambda x, y, c: (x * 4 + c * 40 + y) % 256)
def depth(x, y):
    if x < 16: return 0.0
    if y == 0: return math.inf
    return 200.0 * (250.0 ** ((x - 16) / 47.0))
exr(out + "/depth.exr", 64, 32, depth)
exr(out + "/depth_nan.exr", 64, 32, lambda x, y: math.nan if (x, y) == (40, 7) else 1000.0)
exr(out + "/depth_small.exr", 63, 32, lambda x, y: 1000.0)
EOF

# apply: JSON keys and counts (16 columns without geometry, one +inf row: 16·32 + 48 skipped at least)
"$AERIAL" apply "$TMP/scene.png" --depth "$TMP/depth.exr" --turbidity 4.36 --airlight 0.8,0.85,0.9 \
  -o "$TMP/hazy.png" --json >"$TMP/apply.json" 2>"$TMP/apply.err"
check "apply exits 0" test $? -eq 0
check "apply writes the file" test -s "$TMP/hazy.png"
for key in file pixels_processed pixels_skipped seconds; do
  check "apply json has $key" grep -q "\"$key\"" "$TMP/apply.json"
done
python3 - "$TMP/apply.json" <<'EOF' >"$TMP/counts"
import json, sys
j = json.load(open(sys.argv[1]))
print(j["pixels_processed"], j["pixels_skipped"])
EOF
read -r processed skipped <"$TMP/counts"
check "apply counts add up to 64x32" test $((processed + skipped)) -eq 2048
check "apply skips the no-geometry pixels" test "$skipped" -ge $((16 * 32 + 48))
check "apply processes the rest" test "$processed" -eq $((48 * 31))

# airlight from a sky frame (aerial sky renders one; aerial_airlight_estimate reads its horizon band)
"$AERIAL" sky --turbidity 3 --sun-zenith-deg 40 --sun-azimuth-deg 180 --size 128 -o "$TMP/sky.png" >/dev/null
check "sky frame for --sky" test -s "$TMP/sky.png"
"$AERIAL" apply "$TMP/scene.png" --depth "$TMP/depth.exr" --turbidity 3 --sky "$TMP/sky.png" \
  -o "$TMP/hazy_sky.png" --json >"$TMP/sky.json" 2>"$TMP/sky.err"
check "apply --sky exits 0" test $? -eq 0
check "apply --sky reports the airlight" grep -q '"airlight_rgb":\[0\.' "$TMP/sky.json"

# remove and transfer run, human summary without --json
"$AERIAL" remove "$TMP/hazy.png" --depth "$TMP/depth.exr" --turbidity 4.36 --airlight 0.8,0.85,0.9 \
  -o "$TMP/clear.exr" >"$TMP/remove.out" 2>&1
check "remove exits 0" test $? -eq 0
check "remove writes EXR" test -s "$TMP/clear.exr"
check "remove prints a summary" grep -q "pixels processed" "$TMP/remove.out"
"$AERIAL" transfer "$TMP/scene.png" --depth "$TMP/depth.exr" --from-turbidity 1.9 --to-turbidity 4.36 \
  --from-airlight 0.8,0.85,0.9 --to-airlight 0.9,0.9,0.92 -o "$TMP/t.png" --json >"$TMP/t.json" 2>&1
check "transfer exits 0" test $? -eq 0
check "transfer json has file" grep -q '"file"' "$TMP/t.json"

# remove with the floor as an error: far pixels (50 km at T = 8) → exit 2, message names the floor
"$AERIAL" remove "$TMP/hazy.png" --depth "$TMP/depth.exr" --turbidity 8 --airlight 0.8,0.85,0.9 \
  --fail-below-floor -o "$TMP/x.png" 2>"$TMP/floor.err" >/dev/null
check "remove below floor exits 2" test $? -eq 2
check "remove below floor names the floor" grep -q "remove_gamma_floor" "$TMP/floor.err"

# bad input: exit 2, one line on stderr naming the argument
expect_usage() {  # expect_usage NAME NEEDLE ARGS...
  local name="$1" needle="$2"; shift 2
  "$AERIAL" "$@" >/dev/null 2>"$TMP/err"
  local rc=$?
  check "$name exits 2" test $rc -eq 2
  check "$name names '$needle'" grep -q -- "$needle" "$TMP/err"
}
expect_usage "NaN depth" "depth(40, 7)" apply "$TMP/scene.png" --depth "$TMP/depth_nan.exr" \
  --turbidity 3 --airlight 1,1,1 -o "$TMP/x.png"
expect_usage "size mismatch" "depth size 63x32" apply "$TMP/scene.png" --depth "$TMP/depth_small.exr" \
  --turbidity 3 --airlight 1,1,1 -o "$TMP/x.png"
expect_usage "missing depth" "--depth" apply "$TMP/scene.png" --turbidity 3 --airlight 1,1,1 -o "$TMP/x.png"
expect_usage "missing airlight" "--airlight" apply "$TMP/scene.png" --depth "$TMP/depth.exr" \
  --turbidity 3 -o "$TMP/x.png"
expect_usage "bad airlight" "--airlight" apply "$TMP/scene.png" --depth "$TMP/depth.exr" \
  --turbidity 3 --airlight 1,1 -o "$TMP/x.png"
expect_usage "negative airlight" "airlight_rgb" apply "$TMP/scene.png" --depth "$TMP/depth.exr" \
  --turbidity 3 --airlight 1,-1,1 -o "$TMP/x.png"
expect_usage "airlight and sky" "not both" apply "$TMP/scene.png" --depth "$TMP/depth.exr" \
  --turbidity 3 --airlight 1,1,1 --sky "$TMP/sky.png" -o "$TMP/x.png"
expect_usage "unknown flag" "--bogus" apply "$TMP/scene.png" --depth "$TMP/depth.exr" \
  --turbidity 3 --airlight 1,1,1 -o "$TMP/x.png" --bogus
expect_usage "turbidity below 1" "turbidity" transfer "$TMP/scene.png" --depth "$TMP/depth.exr" \
  --from-turbidity 0.5 --to-turbidity 3 --from-airlight 1,1,1 --to-airlight 1,1,1 -o "$TMP/x.png"
"$AERIAL" apply --help >/dev/null
check "apply --help exits 0" test $? -eq 0

echo "$fails failure(s)"
test "$fails" -eq 0
