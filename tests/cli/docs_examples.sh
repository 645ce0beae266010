#!/usr/bin/env bash
# Executed examples: every fenced example of README.md, bindings/README.md and
# bindings/python/README.md is run, by its fence's language tag.
#   docs_examples.sh sh     AERIAL_BINARY          ```sh blocks: each `aerial ...` command
#   docs_examples.sh python PYTHON BUILD_DIR       ```python blocks (AERIAL_LIBRARY=BUILD_DIR)
#   docs_examples.sh c      CC BUILD_DIR LIB INC   ```c blocks, wrapped in main(), compiled, run
# All run in one scratch folder holding the inputs the examples name (sky.png from the README's own
# `aerial sky` line; scene.png and depth.exr from `aerial demo`; frames/*.png from `aerial sky`).
# sh: lines that are not `aerial` commands (set-up, benchmarks) are listed and not run; a command
# whose line carries the comment `# needs a camera` (capture) must run, or exit 1 naming the missing
# camera/libcamera. python/c: the names an example uses without defining them (the inputs a reader
# has: image, depth, sky_image, directions, luminance, sky, projection, sun, atm; in C also image
# and depth) are provided by the preludes below, built with the library's own calls.
set -u
mode="$1"; shift
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
DOCS="$ROOT/README.md $ROOT/bindings/README.md $ROOT/bindings/python/README.md"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }

# blocks LANG: writes $T/blocks/N.LANG (one file per fenced block) and $T/blocks/N.where
blocks() {
  mkdir -p "$T/blocks"
  awk -v lang="$1" -v dir="$T/blocks" '
    FNR == 1 {file = FILENAME}
    /^```/ { if (inside) {inside = 0; close(out); next}
             tag = substr($0, 4); gsub(/[ \t]/, "", tag)
             if (tag == lang) {inside = 1; n++; out = dir "/" n "." lang
                               print file ":" FNR > (dir "/" n ".where"); close(dir "/" n ".where")}
             else skip = !skip; next }
    inside {print > out}' $DOCS
}

case "$mode" in
sh)
  A="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
  mkdir -p "$T/bin" "$T/work/frames" && ln -s "$A" "$T/bin/aerial"
  export PATH="$T/bin:$PATH"
  cd "$T/work"
  aerial demo -o demo > /dev/null || fail "aerial demo (inputs)"
  cp demo/scene_before.png scene.png && cp demo/depth.exr depth.exr
  for k in 0 1 2; do
    aerial sky --turbidity "$((3 + k))" --sun-zenith-deg 40 --sun-azimuth-deg 135 --size 256 \
      -o "frames/frame_00$k.png" > /dev/null || fail "frames"
  done
  blocks sh
  for b in "$T"/blocks/*.sh; do
    where=$(cat "${b%.sh}.where")
    # join continuation lines, drop blank ones
    sed -e ':a' -e '/\\$/N; s/\\\n//; ta' "$b" | grep -v '^[[:space:]]*$' > "$T/cmds"
    while IFS= read -r line; do
      case "$line" in
        aerial\ *) ;;
        *) echo "not run ($where, not an aerial command): $line"; continue ;;
      esac
      bash -c "$line" < /dev/null > "$T/out" 2> "$T/err"; rc=$?
      if [ "$rc" = 0 ]; then echo "ok ($where): $line"; continue; fi
      case "$line" in
        *"# needs a camera"*)
          if [ "$rc" = 1 ] && grep -qiE 'camera|libcamera' "$T/err"; then
            echo "ok ($where, no camera here: $(head -c 120 "$T/err")): $line"; continue
          fi ;;
      esac
      fail "$where: exit $rc: $line: $(head -c 400 "$T/err")"
    done < "$T/cmds"
  done
  ;;
python)
  PY="$1" BUILD="$2"
  "$PY" -c 'import numpy' 2> /dev/null || { echo "no numpy in $PY: skipped"; exit 77; }
  export AERIAL_LIBRARY="$BUILD" PYTHONPATH="$ROOT/bindings/python${PYTHONPATH:+:$PYTHONPATH}" MPLBACKEND=Agg
  mkdir -p "$T/work/frames" && cd "$T/work"
  cat > "$T/prelude.py" <<'PY'
import numpy as np, aerial
# The sun of the bindings README's example (12:45 in Tokyo): the frames are rendered under it.
_s = aerial.sun_position("2013-05-27T03:45:00Z", 35.66, 139.68)
_sun = (_s.zenith_rad, _s.azimuth_rad)
sky_image = aerial.sky_render(256, 256, turbidity=3.0, sun=_sun, dtype=np.uint8)
for _k in range(3):
    aerial.image_save("frames/frame_%03d.png" % _k, aerial.sky_render(128, 128, turbidity=3.0 + _k, sun=_sun, dtype=np.uint8))
image = np.full((48, 64, 3), 0.25, np.float32)
depth = np.linspace(100.0, 20000.0, 48 * 64, dtype=np.float32).reshape(48, 64)
_rng = np.random.default_rng(1)
directions = np.column_stack([_rng.uniform(0.1, 1.4, 200), _rng.uniform(0.0, 2 * np.pi, 200)])
# a Hosek–Wilkie sky (T = 4, albedo 0.2) sampled in those directions: Y of hosek_wilkie_xyz
_th, _ph = directions[:, 0], directions[:, 1]
_cosg = np.cos(_th) * np.cos(_sun[0]) + np.sin(_th) * np.sin(_sun[0]) * np.cos(_ph - _sun[1])
luminance = np.asarray(aerial.hosek_wilkie_xyz(4.0, 0.2, np.pi / 2 - _sun[0], _th, np.arccos(np.clip(_cosg, -1, 1))))[..., 1]
sun = _sun
PY
  blocks python
  for b in "$T"/blocks/*.python; do
    where=$(cat "${b%.python}.where")
    cat "$T/prelude.py" "$b" > "$T/run.py"
    if "$PY" -W error::RuntimeWarning "$T/run.py" > "$T/out" 2> "$T/err"; then
      echo "ok: python block at $where"
    else
      fail "python block at $where: $(tail -5 "$T/err")"
    fi
  done
  ;;
c)
  CC="$1" BUILD="$2" LIB="$3" INC="$4" SAN="${5:-}"
  cd "$T"
  blocks c
  for b in "$T"/blocks/*.c; do
    where=$(cat "${b%.c}.where")
    {
      echo '#include <stdint.h>'; echo '#include <stdio.h>'; echo '#include <stdlib.h>'
      grep '^#include' "$b"
      cat <<'C'
#include <aerial/aerial.h>
int main(void) {
  /* the inputs a reader has: a sky frame, its projection and sun, an atmosphere; a scene image
     (RGB8 sRGB) and its depth map (R32F metres, 100 m to 20 km) */
  aerial_image *sky_image = NULL, *image_image = NULL, *depth_image = NULL;
  aerial_image_view sky, image, depth;
  aerial_projection projection;
  aerial_direction sun = {0.698, 2.356};
  aerial_atmosphere atm;
  aerial_sky_render_desc sky_desc;
  aerial_atmosphere_defaults(&atm);
  aerial_projection_defaults(&projection);
  projection.width = projection.height = 256;
  aerial_sky_render_desc_defaults(&sky_desc);
  sky_desc.sun = sun;
  if (aerial_image_create(256, 256, AERIAL_PIXEL_FORMAT_RGB8, AERIAL_TRANSFER_FUNCTION_SRGB,
                          &sky_image) != AERIAL_OK ||
      aerial_image_borrow(sky_image, &sky) != AERIAL_OK ||
      aerial_sky_render(&sky_desc, &sky, NULL) != AERIAL_OK) return 3;
  if (aerial_image_create(64, 48, AERIAL_PIXEL_FORMAT_RGB8, AERIAL_TRANSFER_FUNCTION_SRGB,
                          &image_image) != AERIAL_OK ||
      aerial_image_create(64, 48, AERIAL_PIXEL_FORMAT_R32F, AERIAL_TRANSFER_FUNCTION_LINEAR,
                          &depth_image) != AERIAL_OK ||
      aerial_image_borrow(image_image, &image) != AERIAL_OK ||
      aerial_image_borrow(depth_image, &depth) != AERIAL_OK)
    return 3;
  {
    int i_;
    for (i_ = 0; i_ < 64 * 48 * 3; ++i_)
      ((unsigned char*)image.data)[i_] = (unsigned char)(40 + i_ % 160);
    for (i_ = 0; i_ < 64 * 48; ++i_)
      ((float*)depth.data)[i_] = 100.0f + (20000.0f - 100.0f) * i_ / (64 * 48 - 1);
  }
  {
C
      grep -v '^#include' "$b"
      cat <<'C'
  }
  (void)atm;
  aerial_image_destroy(sky_image);
  aerial_image_destroy(image_image);
  aerial_image_destroy(depth_image);
  return 0;
}
C
    } > "$T/ex.c"
    incs=""; IFS=':' read -ra dirs <<< "$INC"; for d in "${dirs[@]}"; do [ -n "$d" ] && incs="$incs -I$d"; done
    sanflags=""; [ -n "$SAN" ] && sanflags="-fsanitize=$(echo "$SAN" | tr ';' ',')"
    # shellcheck disable=SC2086
    if ! "$CC" -std=c99 -Wall $sanflags $incs "$T/ex.c" -o "$T/ex" "$LIB" -Wl,-rpath,"$(dirname "$LIB")" -lm 2> "$T/err"; then
      fail "C block at $where does not compile: $(grep -m5 error "$T/err")"; continue
    fi
    if (cd "$T" && ./ex > "$T/out" 2> "$T/err"); then
      echo "ok: C block at $where"
    else
      fail "C block at $where: exit $?: $(tail -3 "$T/err")"
    fi
  done
  ;;
*) echo "usage: docs_examples.sh sh|python|c ..." >&2; exit 2 ;;
esac
[ "$failures" = 0 ] || { echo "$failures failure(s)" >&2; exit 1; }
echo "docs_examples ($mode): all passed"
