#!/usr/bin/env bash
# C# binding tests: compile Aerial.cs + Tests/*.cs with mcs against NUnit 2.6 and run them with
# nunit-console on Mono, against BUILD_DIR/libaerial.so. Also checks that the Unity package's
# Shaders/aerial.hlsl is the same file as bindings/shaders/aerial.hlsl.
# Usage: bindings/csharp/run_tests.sh BUILD_DIR
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
build="$(cd "${1:?usage: run_tests.sh BUILD_DIR}" && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

for tool in mcs mono nunit-console; do
  command -v $tool >/dev/null || { echo "$tool missing (apt-get install mono-devel nunit-console libnunit-cil-dev)"; exit 2; }
done
nunit_dll="$(ls /usr/lib/cli/nunit.framework-2.6*/nunit.framework.dll 2>/dev/null | head -1)"
[ -n "$nunit_dll" ] || nunit_dll="$(find /usr/lib/cli /usr/lib/mono -name nunit.framework.dll 2>/dev/null | head -1)"
[ -n "$nunit_dll" ] || { echo "nunit.framework.dll not found (apt-get install libnunit-cil-dev)"; exit 2; }

cmp "$here/Shaders/aerial.hlsl" "$repo/bindings/shaders/aerial.hlsl" || {
  echo "FAIL bindings/csharp/Shaders/aerial.hlsl differs from bindings/shaders/aerial.hlsl (copy it)"; exit 1; }

# C-side reference values through the same library
cc -std=c99 -O1 -Wall -Wextra -o "$work/reference" "$here/Tests/reference.c" \
   -I"$repo/capi/include" -I"$build/generated" -L"$build" -laerial -Wl,-rpath,"$build"
"$work/reference" > "$work/reference.csv"
"$work/reference" layout > "$work/layout.csv"   # sizeof/offsetof of the header's structs

mcs -nologo -unsafe -warnaserror+ -target:library -out:"$work/Aerial.dll" "$here/Aerial.cs"
mcs -nologo -target:library -out:"$work/Aerial.Tests.dll" -r:"$work/Aerial.dll" -r:"$nunit_dll" \
    "$here"/Tests/*.cs
cp "$nunit_dll" "$work/"
export LD_LIBRARY_PATH="$build${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
export AERIAL_CSHARP_REFERENCE="$work/reference.csv"
export AERIAL_CSHARP_LAYOUT="$work/layout.csv"
cd "$work"
nunit-console -nologo -labels "$work/Aerial.Tests.dll" -xml="$work/TestResult.xml"
