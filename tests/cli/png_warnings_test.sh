#!/usr/bin/env bash
# A PNG with a malformed colour chunk (an iCCP profile that is too short, an sRGB
# chunk with an invalid rendering intent) makes libpng print "libpng warning: ..." to stderr through
# OpenCV, between the CLI's own lines. The loader decodes only the chunks that shape the pixels:
# stderr holds only the CLI's lines, and the pixels (hence the estimate) are those of the clean PNG.
set -u
AERIAL=${1:?usage: png_warnings_test.sh path/to/aerial}
PY=${AERIAL_PYTHON:-python3}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fails=0; pass=0
ok() { pass=$((pass + 1)); }
bad() { echo "FAIL: $*"; fails=$((fails + 1)); }
"$AERIAL" sky --turbidity 3 --sun-zenith-deg 40 --sun-azimuth-deg 135 --size 96 -o "$TMP/clean.png" >/dev/null || bad "sky"
for kind in iccp srgb; do
  "$PY" - "$TMP/clean.png" "$TMP/$kind.png" "$kind" <<'PY' || bad "crafting $kind"
import struct, sys, zlib
src, dst, kind = sys.argv[1:4]
b = open(src, "rb").read()
assert b[:8] == b"\x89PNG\r\n\x1a\n"
def chunk(t, d):
    return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xFFFFFFFF)
extra = (chunk(b"iCCP", b"bogus profile\x00\x00" + zlib.compress(b"\x00" * 200)) if kind == "iccp"
         else chunk(b"sRGB", b"\x09"))  # libpng: "iCCP: too short", "invalid sRGB rendering intent"
end = 8 + 8 + 13 + 4  # after IHDR
open(dst, "wb").write(b[:end] + extra + b[end:])
PY
  for img in clean "$kind"; do
    "$AERIAL" estimate "$TMP/$img.png" --sun-zenith-deg 40 --sun-azimuth-deg 135 --json >"$TMP/$img.out" 2>"$TMP/$img.err"
    echo "rc $?" >>"$TMP/$img.out"
  done
  if [ -s "$TMP/$kind.err" ]; then bad "estimate $kind.png: stray stderr: $(cat "$TMP/$kind.err")"; else ok; fi
  # the same pixels as the clean file: the same estimate, byte for byte (the timing field aside)
  if diff <(sed 's/"seconds[^,]*,//g' "$TMP/clean.out") <(sed 's/"seconds[^,]*,//g' "$TMP/$kind.out") >/dev/null; then ok
  else bad "estimate $kind.png differs from clean.png: $(cat "$TMP/$kind.out")"; fi
  cp "$TMP/$kind.png" "$TMP/f_$kind.png"
done
# image sequences load their frames the same way
"$AERIAL" track "$TMP/f_*.png" --sun-zenith-deg 40 --sun-azimuth-deg 135 >"$TMP/track.out" 2>"$TMP/track.err"
rc=$?
[ "$rc" = 0 ] && [ ! -s "$TMP/track.err" ] && ok || bad "track: rc $rc, stderr: $(cat "$TMP/track.err")"
# a file that is not a chunk sequence after the signature is still refused (exit 2, one line)
head -c 60 "$TMP/clean.png" >"$TMP/cut.png"
"$AERIAL" estimate "$TMP/cut.png" --sun-zenith-deg 40 --sun-azimuth-deg 135 >/dev/null 2>"$TMP/cut.err"
rc=$?
[ "$rc" = 2 ] && [ "$(wc -l <"$TMP/cut.err")" = 1 ] && ok || bad "cut PNG: rc $rc, stderr: $(cat "$TMP/cut.err")"
echo "$pass passed, $fails failed"
[ "$fails" = 0 ]
