#!/usr/bin/env bash
# The Python wheel carries its library: builds the wheel of bindings/python with
# scikit-build-core (libaerial compiled into aerial/_lib/), installs it into a venv of its own and,
# from outside the checkout and with no AERIAL_LIBRARY, makes a call and checks that the library
# it loaded is the packaged one; then runs the Python suite against the installed package.
#   AERIAL_WHEEL_VENV  the venv (default: build/wheel-venv; made and reused by .ci/venv.sh, with
#                      scikit-build-core added so the wheel builds without pip's build isolation)
#   AERIAL_WHEEL_SUITE=0  only the smoke call, not the suite
# The CMake build folder is build/wheel (bindings/python/pyproject.toml): a second run recompiles
# only what changed. Wheels land in build/wheelhouse.
set -euo pipefail
cd "$(dirname "$0")/.."
repo="$PWD"
venv="${AERIAL_WHEEL_VENV:-$repo/build/wheel-venv}"
py="$(AERIAL_VENV="$venv" bash .ci/venv.sh)"
# Without build isolation scikit-build-core keeps build/wheel between runs (an isolated build
# environment has a new path each time, and scikit-build-core then clears the CMake cache).
if ! "$py" -c "import scikit_build_core" 2>/dev/null; then
  echo "wheel: pip install scikit-build-core (into $venv)" >&2
  "$py" -m pip install -q --disable-pip-version-check --no-input "scikit-build-core>=0.10" >&2
fi
rm -rf build/wheelhouse
echo "wheel: pip wheel ./bindings/python (CMake build folder build/wheel)"
"$py" -m pip wheel -q --disable-pip-version-check --no-input --no-deps --no-build-isolation \
  -w build/wheelhouse ./bindings/python
whl="$(ls build/wheelhouse/aerial-*.whl)"
echo "wheel: $whl ($(du -k "$whl" | cut -f1) KiB); installing it into $venv"
"$py" -m pip install -q --disable-pip-version-check --no-input --force-reinstall --no-deps "$whl"
echo "wheel: smoke call outside the checkout, no environment variables"
site="$("$py" -c 'import sysconfig; print(sysconfig.get_paths()["platlib"])')"
(cd /tmp && env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin "$py" - "$site" <<'PY')
import sys
import aerial
from aerial import _native
g = aerial.attenuation([0, 1000], turbidity=3)
lib = _native.library_path()
print("wheel: aerial.attenuation([0, 1000], turbidity=3) =", g.tolist(), "from", lib)
assert lib.startswith(sys.argv[1] + "/aerial/_lib/"), "not the packaged library: " + lib
assert g.shape == (2, 3) and 0 < g[1].min() < g[1].max() < 1
# the media component (PNG/JPEG, video) is packaged beside libaerial and found there
import os, tempfile
import numpy as np
media = os.path.join(os.path.dirname(lib), "libaerial_media.so")
assert os.path.exists(media), "not packaged: " + media
png = os.path.join(tempfile.mkdtemp(), "wheel.png")
aerial.image_save(png, np.full((4, 6, 3), 128, dtype=np.uint8), transfer="srgb")
back = aerial.image_load(png)
assert back.shape == (4, 6, 3) and int(back[0, 0, 0]) == 128, back.shape
print("wheel: PNG round trip through", media)
PY
if [ "${AERIAL_WHEEL_SUITE:-1}" != "0" ]; then
  echo "wheel: Python suite against the installed package"
  # (CI and the skip ledger pass through: the suite's skips are judged as in the other runs)
  (cd /tmp && env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin HOME="${HOME:-/tmp}" CI="${CI:-}" \
    AERIAL_STRICT_SKIPS="${AERIAL_STRICT_SKIPS:-}" AERIAL_SKIP_LEDGER="${AERIAL_SKIP_LEDGER:-}" \
    "$py" -m pytest -q -p no:cacheprovider "$repo/bindings/python/tests")
fi
