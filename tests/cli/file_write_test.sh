#!/usr/bin/env bash
# Files are never lost. `lut`, `apply` and `sky` write through a
# temporary file + rename: a full disk leaves an existing file intact and exits non-zero; a
# symlink to /dev/full (not a regular file) is refused with a non-zero exit. The full disk is a
# 96 KiB tmpfs when this machine allows mounting (root); otherwise that part is skipped with a
# message. $1 = path of the aerial binary.
set -u
AERIAL="$1"
TMP="$(mktemp -d)"
MNT="$TMP/small"
mounted=0
cleanup() {
  if [ "$mounted" = 1 ]; then umount "$MNT" 2>/dev/null; fi
  rm -rf "$TMP"
}
trap cleanup EXIT
fails=0
check() {  # check NAME CONDITION...
  local name="$1"; shift
  if "$@"; then echo "ok   $name"; else echo "FAIL $name"; fails=$((fails + 1)); fi
}
sky_args=(--turbidity 3 --sun-zenith-deg 40 --sun-azimuth-deg 135)
lut_args=(--layout distance --turbidity 3 --width 4096 --max-distance-m 100000)

# inputs for apply: a 256×256 scene (a sky render) and a constant 1 km single-channel EXR depth
"$AERIAL" sky "${sky_args[@]}" --size 256 -o "$TMP/scene.png" >/dev/null || { echo "FAIL sky"; exit 1; }
python3 - "$TMP/depth.exr" <<'PY' || { echo "FAIL writing depth.exr"; exit 1; }
import struct, sys
w = h = 256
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
body = b"".join(struct.pack("<ii", y, 4 * w) + struct.pack("<%df" % w, *([1000.0] * w)) for y in range(h))
open(sys.argv[1], "wb").write(hdr + b"".join(struct.pack("<Q", start + y * block) for y in range(h)) + body)
PY
apply_to() { "$AERIAL" apply "$TMP/scene.png" --depth "$TMP/depth.exr" --turbidity 4 \
  --airlight 0.8,0.85,0.9 -o "$1" >/dev/null 2>"$TMP/err"; }

# 1. a symlink to /dev/full: refused, non-zero exit, the link left alone
for cmd in lut apply sky; do
  ext=png; [ "$cmd" = lut ] && ext=exr
  link="$TMP/full_$cmd.$ext"
  ln -s /dev/full "$link"
  case "$cmd" in
    lut) "$AERIAL" lut "${lut_args[@]}" -o "$link" >/dev/null 2>"$TMP/err" ;;
    sky) "$AERIAL" sky "${sky_args[@]}" --size 64 -o "$link" >/dev/null 2>"$TMP/err" ;;
    apply) apply_to "$link" ;;
  esac
  rc=$?
  check "$cmd -o symlink-to-/dev/full exits non-zero" test "$rc" -ne 0
  check "$cmd names the problem" grep -q "not a regular file" "$TMP/err"
  check "$cmd leaves the link" test -L "$link"
done

# 2. a full disk: a 96 KiB tmpfs
mkdir -p "$MNT"
if mount -t tmpfs -o size=96k tmpfs "$MNT" 2>/dev/null; then
  mounted=1
  printf 'keep me\n' >"$MNT/keep.png"
  printf 'keep me\n' >"$MNT/keep.exr"
  dd if=/dev/zero of="$MNT/filler" bs=1k count=200 2>/dev/null  # fills the rest (ENOSPC expected)
  "$AERIAL" sky "${sky_args[@]}" --size 512 -o "$MNT/keep.png" >/dev/null 2>"$TMP/err"
  check "sky on a full disk exits non-zero" test $? -ne 0
  check "sky keeps the old keep.png" test "$(cat "$MNT/keep.png")" = "keep me"
  "$AERIAL" lut "${lut_args[@]}" -o "$MNT/keep.exr" >/dev/null 2>"$TMP/err"
  check "lut on a full disk exits non-zero" test $? -ne 0
  check "lut keeps the old keep.exr" test "$(cat "$MNT/keep.exr")" = "keep me"
  apply_to "$MNT/a.png"
  check "apply on a full disk exits non-zero" test $? -ne 0
  check "apply leaves no (0-byte) a.png" test ! -e "$MNT/a.png"
  check "no temporary files left" test "$(ls -A "$MNT" | sort | tr '\n' ' ')" = "filler keep.exr keep.png "
  # with room again the same write succeeds and replaces keep.png
  rm -f "$MNT/filler"
  "$AERIAL" sky "${sky_args[@]}" --size 64 -o "$MNT/keep.png" >/dev/null 2>"$TMP/err"
  check "sky with room exits 0" test $? -eq 0
  check "sky replaced keep.png with a PNG" test "$(head -c 4 "$MNT/keep.png" | tail -c 3)" = "PNG"
else
  echo "skip full-disk (tmpfs) checks: mounting is not allowed here"
fi

[ "$fails" -eq 0 ] && echo "all file-write checks passed" || echo "$fails file-write check(s) failed"
exit $((fails > 0))
