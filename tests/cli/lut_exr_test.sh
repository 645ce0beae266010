#!/usr/bin/env bash
# aerial lut: --json prints the EXR header's aerial.* attributes under the names of docs/cli.md
# (aerial.maxDistanceM → max_distance_m, aerial.mapping → mapping.formula, aerial.rowOrder →
# row_order, aerial.textureFormat → texel_format, …), and --bottom-up flips the rows and says so.
# The header is parsed here with a few lines of Python (no OpenEXR module needed).
set -u
AERIAL=${1:?usage: lut_exr_test.sh path/to/aerial}
PY=${AERIAL_PYTHON:-python3}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fails=0
run() {  # run NAME ARGS...: lut --json into $TMP/NAME.json, file $TMP/NAME.exr
  local n=$1; shift
  "$AERIAL" lut "$@" -o "$TMP/$n.exr" --json >"$TMP/$n.json" 2>"$TMP/err" ||
    { echo "FAIL: lut $* ($(cat "$TMP/err"))"; fails=$((fails + 1)); }
}
run td --layout distance-turbidity --width 32 --height 8 --max-distance-m 50000 --turbidity-min 1 --turbidity-max 10
run bu --layout distance-turbidity --width 32 --height 8 --max-distance-m 50000 --turbidity-min 1 --turbidity-max 10 --bottom-up
run el --layout distance-elevation --turbidity 3 --width 32 --height 8 --max-distance-m 50000 --elevation-min-deg -5 --elevation-max-deg 60 --half
run d1 --layout distance --turbidity 2 --width 16 --max-distance-m 1000
"$PY" - "$TMP" <<'PYEOF' || fails=$((fails + 1))
import json, math, struct, sys
tmp = sys.argv[1]

def header(path):
    b = open(path, "rb").read()
    assert b[:4] == b"\x76\x2f\x31\x01", "not EXR"
    i, out = 8, {}
    while b[i] != 0:
        n = b.index(b"\0", i); name = b[i:n].decode(); i = n + 1
        t = b.index(b"\0", i); typ = b[i:t].decode(); i = t + 1
        size, = struct.unpack_from("<i", b, i); i += 4
        raw = b[i:i + size]; i += size
        out[name] = {"string": lambda r: r.decode(), "float": lambda r: struct.unpack("<f", r)[0],
                     "int": lambda r: struct.unpack("<i", r)[0]}.get(typ, lambda r: r)(raw)
    return out

NAMES = {"aerial.layout": "layout", "aerial.width": "width", "aerial.height": "height",
         "aerial.maxDistanceM": "max_distance_m", "aerial.turbidityMin": "turbidity_min",
         "aerial.turbidityMax": "turbidity_max", "aerial.elevationMinRad": "elevation_min_rad",
         "aerial.elevationMaxRad": "elevation_max_rad", "aerial.rowOrder": "row_order",
         "aerial.textureFormat": "texel_format", "aerial.version": "version"}
bad = 0
for n in ("td", "bu", "el", "d1"):
    h, j = header("%s/%s.exr" % (tmp, n)), json.load(open("%s/%s.json" % (tmp, n)))
    attrs = {k: v for k, v in h.items() if k.startswith("aerial.")}
    want = set(NAMES) | {"aerial.mapping"}
    if n != "td" and n != "bu": want -= {"aerial.turbidityMin", "aerial.turbidityMax"}
    if n != "el": want -= {"aerial.elevationMinRad", "aerial.elevationMaxRad"}
    if set(attrs) != want:
        print("FAIL %s: attributes %s != %s" % (n, sorted(attrs), sorted(want))); bad += 1
    for a, v in attrs.items():
        jv = j["mapping"]["formula"] if a == "aerial.mapping" else j.get(NAMES[a])
        ok = math.isclose(v, jv, rel_tol=1e-6, abs_tol=1e-7) if isinstance(v, float) else v == jv
        if not ok:
            print("FAIL %s: %s = %r but JSON %r" % (n, a, v, jv)); bad += 1
checks = [
    ("td", lambda h, j: j["bottom_up"] is False and j["row_order"].startswith("top-down: scanline 0 is row 0 = T_min")),
    ("bu", lambda h, j: j["bottom_up"] is True and j["row_order"].startswith("bottom-up: scanline 0 is row H-1 = T_max")),
    ("el", lambda h, j: j["row_order"].startswith("top-down: scanline 0 is row 0 = elevation min")
           and abs(j["elevation_min_rad"] + 5 * math.pi / 180) < 1e-12 and j["texel_format"] == "rgba16f"),
    ("d1", lambda h, j: j["height"] == 1 and j["mapping"]["formula"].startswith("cbrt-distance: u=cbrt(s/s_max)")),
]
for n, f in checks:
    if not f(header("%s/%s.exr" % (tmp, n)), json.load(open("%s/%s.json" % (tmp, n)))):
        print("FAIL %s: %s" % (n, open("%s/%s.json" % (tmp, n)).read())); bad += 1
# --bottom-up stores the same rows in reverse: compare the raw scanline blocks is overkill; the
# C ABI test (tests/capi/lut_exr_test.cpp) checks the pixels. Here: the files differ.
if open(tmp + "/td.exr", "rb").read() == open(tmp + "/bu.exr", "rb").read():
    print("FAIL: --bottom-up wrote the same file"); bad += 1
sys.exit(1 if bad else 0)
PYEOF
"$AERIAL" lut --help | grep -q -- "--bottom-up" || { echo "FAIL: --help lacks --bottom-up"; fails=$((fails + 1)); }
"$AERIAL" lut --layout distance --turbidity 2 --width 16 --max-distance-m 1000 -o "$TMP/h.exr" | grep -q "^rows: top-down" ||
  { echo "FAIL: human output lacks the row order"; fails=$((fails + 1)); }
if [ "$fails" = 0 ]; then echo "lut_exr_test: ok"; else echo "lut_exr_test: $fails failures"; exit 1; fi
