#!/usr/bin/env bash
# All binding tests: Python (pytest), shaders (glslang + Mesa llvmpipe render), C# (NUnit on Mono).
# Usage: bindings/run_tests.sh BUILD_DIR      (BUILD_DIR holds libaerial.so; built with the
#        `aerial` target). Installs what it needs when missing: Debian packages for glslang,
#        EGL/GLES/Mesa and Mono/NUnit (apt-get update first; sudo only when not root), and the
#        Python venv the tests run in (.ci/venv.sh: ${AERIAL_VENV:-build/venv} with numpy, scipy,
#        pytest, pvlib, …; nothing is pip-installed into a system Python). Every Python run here
#        and in the suites' scripts is the venv's ($AERIAL_PYTHON). Exits non-zero if any suite fails.
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/.." && pwd)"
build="$(cd "${1:?usage: bindings/run_tests.sh BUILD_DIR}" && pwd)" || exit 2
[ -e "$build/libaerial.so" ] || { echo "no libaerial.so in $build (cmake --build $build --target aerial)"; exit 2; }

sudo_cmd=""
[ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
apt_updated=0
need_apt() {  # need_apt CHECK-COMMAND PACKAGES...
  local check="$1"; shift
  if ! eval "$check" >/dev/null 2>&1; then
    if [ $apt_updated -eq 0 ]; then $sudo_cmd apt-get update -qq; apt_updated=1; fi
    DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq "$@"
  fi
}
need_apt "command -v glslangValidator" glslang-tools
need_apt "test -e /usr/include/EGL/egl.h -a -e /usr/include/GLES3/gl3.h" libegl-dev libgles-dev
need_apt "ls /usr/share/glvnd/egl_vendor.d/50_mesa.json" libegl-mesa0 libgl1-mesa-dri
need_apt "command -v mcs && command -v mono" mono-devel
need_apt "command -v nunit-console" nunit-console
need_apt "ls /usr/lib/cli/nunit.framework-2.6*/nunit.framework.dll" libnunit-cil-dev
need_apt "command -v clang-14" clang-14   # tests/abi/header_model.py (the header's AST)
python="$(bash "$repo/.ci/venv.sh")" || { echo "could not set up the Python venv (.ci/venv.sh)"; exit 2; }
export AERIAL_PYTHON="$python"

status=0
summary=()
run() {  # run NAME COMMAND...
  local name="$1"; shift
  echo "=================== $name"
  if "$@"; then summary+=("PASS $name"); else summary+=("FAIL $name (exit $?)"); status=1; fi
}
run python env AERIAL_LIBRARY="$build" "$python" -m pytest -q -rs "$repo/bindings/python/tests"
run shaders "$here/shaders/run_tests.sh" "$build"
run csharp "$here/csharp/run_tests.sh" "$build"
echo "=================== summary"
printf '%s\n' "${summary[@]}"
exit $status
