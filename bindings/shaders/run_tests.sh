#!/usr/bin/env bash
# Shader tests: compile aerial.glsl (GLSL ES 3.00/3.10, GLSL 3.30/4.50, every depth convention:
# AERIAL_DEPTH_ZERO_TO_ONE 0/1/empty, AERIAL_DEPTH_REVERSED 1) and aerial.hlsl (HLSL → SPIR-V through
# glslang, the same macros, UNITY_REVERSED_Z, the Shader Graph _float variants; the removed
# AERIAL_DEPTH_MINUS_ONE_TO_ONE must fail) with glslangValidator, then build and run the LUT render
# test on Mesa llvmpipe headless (EGL surfaceless + OpenGL ES 3), for aerial.glsl and for
# aerial.hlsl's arithmetic translated to GLSL, with a conventional and a reversed depth buffer.
# Usage: bindings/shaders/run_tests.sh BUILD_DIR     (BUILD_DIR holds libaerial.so)
#        The translation script needs only the standard library: $AERIAL_PYTHON, else python3.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
build="$(cd "${1:?usage: run_tests.sh BUILD_DIR}" && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
fail=0

command -v glslangValidator >/dev/null || { echo "glslangValidator missing (apt-get install glslang-tools)"; exit 2; }

echo "== GLSL compile (glslangValidator)"
for version in "300 es" "310 es" "330" "450"; do
  k=0
  for define in "" "#define AERIAL_DEPTH_ZERO_TO_ONE" "#define AERIAL_DEPTH_ZERO_TO_ONE 1" \
                "#define AERIAL_DEPTH_ZERO_TO_ONE 0" "#define AERIAL_DEPTH_REVERSED 1"; do
    k=$((k + 1))
    f="$work/glsl_${version// /_}_$k.frag"
    { echo "#version $version"; echo "precision highp float; precision highp int;";
      echo "$define"; cat "$here/aerial.glsl" "$here/tests/compile_wrapper.frag.in"; } > "$f"
    if glslangValidator -S frag "$f" > "$work/log" 2>&1; then
      echo "ok   GLSL $version ${define:+($define)}"
    else
      echo "FAIL GLSL $version ${define}"; cat "$work/log"; fail=1
    fi
  done
done

echo "== HLSL compile (glslangValidator -D -e main -S frag, SPIR-V)"
for entry in main main_shader_graph; do
  for define in "" "-DAERIAL_DEPTH_ZERO_TO_ONE=0" "-DAERIAL_DEPTH_ZERO_TO_ONE=1" "-DAERIAL_DEPTH_ZERO_TO_ONE=" \
                "-DUNITY_REVERSED_Z=1" "-DAERIAL_DEPTH_REVERSED=1"; do
    if glslangValidator -D -V -e $entry -S frag $define "$here/tests/compile_wrapper.hlsl" \
         -o "$work/hlsl.spv" > "$work/log" 2>&1; then
      echo "ok   HLSL $entry ${define}"
    else
      echo "FAIL HLSL $entry ${define}"; cat "$work/log"; fail=1
    fi
  done
done
# the 0.1 macro name is gone: using it must stop the compile with the #error naming the new one
if glslangValidator -D -V -e main -S frag -DAERIAL_DEPTH_MINUS_ONE_TO_ONE "$here/tests/compile_wrapper.hlsl" \
     -o "$work/hlsl.spv" > "$work/log" 2>&1; then
  echo "FAIL HLSL -DAERIAL_DEPTH_MINUS_ONE_TO_ONE compiled (should be an #error)"; fail=1
elif grep -q "AERIAL_DEPTH_ZERO_TO_ONE 0" "$work/log"; then
  echo "ok   HLSL -DAERIAL_DEPTH_MINUS_ONE_TO_ONE is an #error naming AERIAL_DEPTH_ZERO_TO_ONE 0"
else
  echo "FAIL HLSL -DAERIAL_DEPTH_MINUS_ONE_TO_ONE: no #error message"; cat "$work/log"; fail=1
fi

echo "== GLSL and HLSL declare the same functions"
# (the Shader Graph wrappers aerial_*_float are HLSL only; each must wrap a shared function)
fns() { grep -oE '^[a-z0-9]+ aerial_[a-z0-9_]+\(' "$1" | sed -E 's/^[a-z0-9]+ //; s/\($//' | grep -v '_float$' | sort; }
for sg in $(grep -oE '^void aerial_[a-z0-9_]+_float\(' "$here/aerial.hlsl" | sed -E 's/^void //; s/_float\($//'); do
  if ! fns "$here/aerial.glsl" | grep -qx "$sg"; then echo "FAIL ${sg}_float wraps no shared function"; fail=1; fi
done
if diff <(fns "$here/aerial.glsl") <(fns "$here/aerial.hlsl") > "$work/log"; then
  echo "ok   $(fns "$here/aerial.glsl" | tr '\n' ' ')"
else
  echo "FAIL function sets differ:"; cat "$work/log"; fail=1
fi

echo "== LUT render test (EGL + OpenGL ES 3 on Mesa)"
lib="$(ls "$build"/libaerial.so 2>/dev/null || true)"
if [ -z "$lib" ]; then echo "FAIL no libaerial.so in $build"; exit 1; fi
cc -std=c99 -O1 -Wall -Wextra -o "$work/lut_render_test" "$here/tests/lut_render_test.c" \
   -I"$repo/capi/include" -I"$build/generated" -L"$build" -laerial -Wl,-rpath,"$build" \
   -lEGL -lGLESv2 -lm
# Headless software GL: Mesa's surfaceless EGL platform and llvmpipe.
export EGL_PLATFORM=surfaceless LIBGL_ALWAYS_SOFTWARE=1 GALLIUM_DRIVER=llvmpipe
if "$work/lut_render_test" "$here/aerial.glsl"; then
  echo "ok   LUT render test (aerial.glsl)"
else
  rc=$?; echo "FAIL LUT render test (aerial.glsl, exit $rc)"; fail=1
fi

echo "== LUT render test of aerial.hlsl's arithmetic, translated to GLSL (tests/hlsl_to_glsl.py)"
# the render test's inverse projection is an OpenGL one: select the HLSL include's GL clip space
{ echo "#define AERIAL_DEPTH_ZERO_TO_ONE 0";
  "${AERIAL_PYTHON:-python3}" "$here/tests/hlsl_to_glsl.py" "$here/aerial.hlsl"; } > "$work/aerial_hlsl_as.glsl"
if "$work/lut_render_test" "$work/aerial_hlsl_as.glsl"; then
  echo "ok   LUT render test (aerial.hlsl mapping)"
else
  rc=$?; echo "FAIL LUT render test (aerial.hlsl mapping, exit $rc)"; fail=1
fi

echo "== Reversed depth buffer (AERIAL_DEPTH_REVERSED; UNITY_REVERSED_Z for the HLSL arithmetic)"
{ echo "#define AERIAL_DEPTH_REVERSED 1"; cat "$here/aerial.glsl"; } > "$work/aerial_reversed.glsl"
{ echo "#define UNITY_REVERSED_Z 1"; echo "#define AERIAL_DEPTH_ZERO_TO_ONE 0";
  "${AERIAL_PYTHON:-python3}" "$here/tests/hlsl_to_glsl.py" "$here/aerial.hlsl"; } > "$work/aerial_hlsl_reversed.glsl"
for inc in aerial_reversed.glsl aerial_hlsl_reversed.glsl; do
  if AERIAL_TEST_REVERSED_DEPTH=1 "$work/lut_render_test" "$work/$inc" > "$work/log" 2>&1 \
     && grep -q "reversed depth → view distance.*ok" "$work/log"; then
    echo "ok   reversed-depth render test ($inc): $(grep 'reversed depth' "$work/log")"
  else
    echo "FAIL reversed-depth render test ($inc)"; cat "$work/log"; fail=1
  fi
done
exit $fail
