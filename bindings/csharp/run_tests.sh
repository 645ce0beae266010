#!/usr/bin/env bash
# C# / Unity package tests (no Unity needed):
#  1. package layout (csharp-tools/check_package.py) and .meta files (csharp-tools/make_meta.py
#     --check, plus self-tests that it catches a missing .meta, an orphan and a GUID collision);
#  2. Shaders/AerialHazePass.hlsl (the haze pass) compiled with glslangValidator, with and without
#     UNITY_REVERSED_Z (skipped when glslangValidator is missing);
#  3. the P/Invoke + safe layer (Runtime/Native, the only `-unsafe` assembly) compiled with mcs;
#     its DllImport name checked for the players (__Internal on iOS/WebGL, "aerial" otherwise);
#  4. every Runtime, Editor and Samples~ script compiled with mcs (no -unsafe, warnings as errors)
#     against the UnityEngine/UnityEditor stubs in csharp-tools/unity-stubs;
#     and the docs' ```csharp examples (README.md, bindings/README.md, Documentation~/aerial.md)
#     compiled against the binding (csharp-tools/doc_examples.py);
#  5. the missing-library message (a process without libaerial on its search path);
#  6. the NUnit tests (Tests/Editor) on Mono against BUILD_DIR/libaerial.so, with C-side reference
#     values from csharp-tools/reference.c and struct layouts from tests/abi/header_model.py
#     (clang-14's AST of aerial.h, offsets from a generated C probe).
# Usage: bindings/csharp/run_tests.sh BUILD_DIR
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
tools="$repo/bindings/csharp-tools"
build="$(cd "${1:?usage: run_tests.sh BUILD_DIR}" && pwd)"
python="${AERIAL_PYTHON:-python3}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

for tool in mcs mono nunit-console; do
  command -v $tool >/dev/null || { echo "$tool missing (apt-get install mono-devel nunit-console libnunit-cil-dev)"; exit 2; }
done
command -v "${AERIAL_CLANG:-clang-14}" >/dev/null || { echo "clang-14 missing (apt-get install clang-14): the struct layouts come from its AST of aerial.h"; exit 2; }
nunit_dll="$(ls /usr/lib/cli/nunit.framework-2.6*/nunit.framework.dll 2>/dev/null | head -1)"
[ -n "$nunit_dll" ] || nunit_dll="$(find /usr/lib/cli /usr/lib/mono -name nunit.framework.dll 2>/dev/null | head -1)"
[ -n "$nunit_dll" ] || { echo "nunit.framework.dll not found (apt-get install libnunit-cil-dev)"; exit 2; }

echo "== package layout"
"$python" "$tools/check_package.py"

echo "== .meta files"
"$python" "$tools/make_meta.py" --check "$here"
# the checker itself: a copy with one .meta removed, one orphan and one duplicated GUID must fail
cp -r "$here" "$work/pkg"
rm -f "$work/pkg/Runtime/AerialHazeBlit.cs.meta"
cp "$work/pkg/Editor.meta" "$work/pkg/Runtime/Orphan.cs.meta"
if "$python" "$tools/make_meta.py" --check "$work/pkg" > "$work/meta.log"; then
  echo "FAIL make_meta.py --check passed a broken package"; cat "$work/meta.log"; exit 1
fi
for want in "missing .meta: Runtime/AerialHazeBlit.cs" ".meta without an asset (or for a name Unity ignores): Runtime/Orphan.cs.meta"; do
  grep -qF "$want" "$work/meta.log" || { echo "FAIL make_meta.py --check did not report: $want"; cat "$work/meta.log"; exit 1; }
done
rm "$work/pkg/Runtime/Orphan.cs.meta"
"$python" "$tools/make_meta.py" "$work/pkg" > /dev/null   # regenerates the deleted one
cmp "$here/Runtime/AerialHazeBlit.cs.meta" "$work/pkg/Runtime/AerialHazeBlit.cs.meta" \
  || { echo "FAIL a regenerated .meta differs (GUIDs not deterministic)"; exit 1; }
cp "$work/pkg/Shaders.meta" "$work/pkg/Shaders/AerialHaze.shader.meta"
"$python" "$tools/make_meta.py" --check "$work/pkg" > "$work/meta.log" && { echo "FAIL GUID collision not caught"; exit 1; }
grep -q "shared by" "$work/meta.log" || { echo "FAIL no collision message"; cat "$work/meta.log"; exit 1; }
echo "ok   make_meta.py --check catches a missing .meta, an orphan and a GUID collision; regeneration is deterministic"

echo "== haze pass shader (glslangValidator, HLSL → SPIR-V)"
if command -v glslangValidator >/dev/null; then
  for define in "" "-DUNITY_REVERSED_Z=1"; do
    if glslangValidator -D -V -e main -S frag $define -I"$here/Shaders" "$tools/haze_pass_wrapper.hlsl" \
         -o "$work/haze.spv" > "$work/log" 2>&1; then
      echo "ok   Shaders/AerialHazePass.hlsl ${define}"
    else
      echo "FAIL Shaders/AerialHazePass.hlsl ${define}"; cat "$work/log"; exit 1
    fi
  done
else
  echo "skip glslangValidator missing (apt-get install glslang-tools)"
  "$python" "$repo/.ci/skips.py" record shaders csharp-haze-pass "glslangValidator missing"
fi

echo "== mcs: P/Invoke layer, Unity stubs, Runtime / Editor / Samples~ scripts"
unity_defines="-define:UNITY_5_3_OR_NEWER;UNITY_2021_3_OR_NEWER;UNITY_EDITOR"
mcs -nologo -unsafe -warnaserror+ -target:library -out:"$work/Aerial.dll" "$here"/Runtime/Native/*.cs
for variant in "UNITY_IOS:__Internal" "UNITY_WEBGL:__Internal" "UNITY_IOS;UNITY_EDITOR:aerial" "UNITY_ANDROID:aerial"; do
  defs="${variant%%:*}"; want="${variant##*:}"
  mkdir -p "$work/variant_${defs//;/_}"
  mcs -nologo -unsafe -warnaserror+ -target:library -define:"$defs" \
      -out:"$work/variant_${defs//;/_}/Aerial.dll" "$here"/Runtime/Native/*.cs
done
mcs -nologo -warnaserror+ -target:library -nowarn:0067,0414,0649 -out:"$work/UnityEngine.dll" "$tools/unity-stubs/UnityEngine.cs"
mcs -nologo -warnaserror+ -target:library -out:"$work/UnityEditor.dll" -r:"$work/UnityEngine.dll" "$tools/unity-stubs/UnityEditor.cs"
mcs -nologo -warnaserror+ -target:library $unity_defines -out:"$work/Aerial.Runtime.dll" \
    -r:"$work/Aerial.dll" -r:"$work/UnityEngine.dll" "$here"/Runtime/*.cs
echo "ok   Runtime/*.cs (Aerial.Runtime, no -unsafe)"
mcs -nologo -warnaserror+ -target:library $unity_defines -out:"$work/Aerial.Editor.dll" \
    -r:"$work/Aerial.dll" -r:"$work/Aerial.Runtime.dll" -r:"$work/UnityEngine.dll" -r:"$work/UnityEditor.dll" \
    "$here"/Editor/*.cs
echo "ok   Editor/*.cs (Aerial.Editor, no -unsafe)"
mapfile -t samples < <(find "$here/Samples~" -name '*.cs' | sort)
mcs -nologo -warnaserror+ -target:library $unity_defines -out:"$work/Samples.dll" \
    -r:"$work/Aerial.dll" -r:"$work/Aerial.Runtime.dll" -r:"$work/UnityEngine.dll" "${samples[@]}"
echo "ok   Samples~ scripts (${#samples[@]}, no -unsafe)"
# The docs' C# examples (README.md, bindings/README.md, Documentation~/aerial.md), one method each,
# compiled against the binding: an example that no longer matches the API fails here, naming the
# doc and line (csharp-tools/doc_examples.py; unused results allowed: CS0219, CS0168).
"$python" "$tools/doc_examples.py" "$work/DocExamples.cs" > "$work/doc_examples.log"
if mcs -nologo -warnaserror+ -nowarn:219,168 -target:library -out:"$work/DocExamples.dll" \
       -r:"$work/Aerial.dll" -r:"$work/UnityEngine.dll" "$work/DocExamples.cs"; then
  echo "ok   docs' C# examples compile ($(wc -l < "$work/doc_examples.log") blocks)"
else
  echo "FAIL docs' C# examples (blocks: $(tr '\n' ' ' < "$work/doc_examples.log"))"; exit 1
fi
mcs -nologo -warnaserror+ -out:"$work/LibraryChecks.exe" -r:"$work/Aerial.dll" "$tools/LibraryChecks.cs"
mkdir -p "$work/libname" && mcs -nologo -warnaserror+ -define:LIBNAME_ONLY -out:"$work/libname/LibName.exe" "$tools/LibraryChecks.cs"
mono "$work/libname/LibName.exe" libname "$work/Aerial.dll" aerial
for variant in "UNITY_IOS:__Internal" "UNITY_WEBGL:__Internal" "UNITY_IOS;UNITY_EDITOR:aerial" "UNITY_ANDROID:aerial"; do
  defs="${variant%%:*}"
  mono "$work/libname/LibName.exe" libname "$work/variant_${defs//;/_}/Aerial.dll" "${variant##*:}"
done

echo "== missing native library"
(cd "$work" && env -u LD_LIBRARY_PATH mono "$work/LibraryChecks.exe" missing)

echo "== NUnit (Mono) against $build/libaerial.so"
# C-side reference values through the same library
cc -std=c99 -O1 -Wall -Wextra -o "$work/reference" "$tools/reference.c" \
   -I"$repo/capi/include" -I"$build/generated" -L"$build" -laerial -Wl,-rpath,"$build"
"$work/reference" > "$work/reference.csv"
# sizeof/offsetof of every field of every header struct, from clang's AST of aerial.h and a C
# probe generated from it (tests/abi/header_model.py; nothing listed by hand)
"$python" "$repo/tests/abi/header_model.py" --build "$build" --layout-csv > "$work/layout.csv"
mapfile -t tests < <(find "$here/Tests" -name '*.cs' | sort)
mcs -nologo -target:library -out:"$work/Aerial.Tests.dll" -r:"$work/Aerial.dll" -r:"$nunit_dll" "${tests[@]}"
cp "$nunit_dll" "$work/"
export LD_LIBRARY_PATH="$build${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
export AERIAL_CSHARP_REFERENCE="$work/reference.csv"
export AERIAL_CSHARP_LAYOUT="$work/layout.csv"
cd "$work"
nunit-console -nologo -labels "$work/Aerial.Tests.dll" -xml="$work/TestResult.xml"
# ignored and not-run tests (Assert.Ignore, [Ignore]) listed and judged (.ci/skips.py; in CI an
# ignore that .ci/skip-allowlist.txt does not list fails the suite)
"$python" "$repo/.ci/skips.py" nunit "$work/TestResult.xml"
