#!/usr/bin/env python3
"""Layout checks of the UPM package in bindings/csharp (run by bindings/csharp/run_tests.sh):
package.json (reverse-DNS name, version = the library's project() version, unity 2021.3, samples
that exist), the standard folders, no C/C++ sources inside the package, asmdefs (only the P/Invoke
assembly "Aerial" allows unsafe code; tests use references to the TestRunner assemblies, not the
deprecated optionalUnityReferences), Shaders/aerial.hlsl identical to bindings/shaders/aerial.hlsl."""
import filecmp
import json
import os
import re
import sys

here = os.path.dirname(os.path.abspath(__file__))
repo = os.path.normpath(os.path.join(here, "..", ".."))
pkg = os.path.join(repo, "bindings", "csharp")
fails = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        fails.append(what)


with open(os.path.join(pkg, "package.json"), encoding="utf-8") as fh:
    manifest = json.load(fh)
cmake = open(os.path.join(repo, "CMakeLists.txt"), encoding="utf-8").read()
lib_version = re.search(r"project\(aerial VERSION (\d+\.\d+\.\d+)", cmake).group(1)
check(re.fullmatch(r"com\.[a-z0-9-]+\.[a-z0-9.-]+", manifest["name"]) is not None,
      "package name %s is reverse-DNS, lower case" % manifest["name"])
check(manifest["version"] == lib_version, "package version %s = library version %s" % (manifest["version"], lib_version))
check(manifest.get("unity") == "2021.3", "unity 2021.3")
check(bool(manifest.get("displayName")) and bool(manifest.get("description")), "displayName and description")
for s in manifest.get("samples", []):
    check(os.path.isdir(os.path.join(pkg, s["path"])) and s["path"].startswith("Samples~/"),
          "sample %r at %s" % (s["displayName"], s["path"]))
check(len(manifest.get("samples", [])) >= 1, "at least one sample")
for d in ("Runtime", "Runtime/Plugins", "Editor", "Shaders", "Tests", "Samples~", "Documentation~"):
    check(os.path.isdir(os.path.join(pkg, d)), "folder " + d)
check(os.path.isfile(os.path.join(pkg, "Documentation~", "aerial.md")), "Documentation~/aerial.md")
sources = [os.path.relpath(os.path.join(dp, f), pkg) for dp, _, fs in os.walk(pkg) for f in fs
           if re.search(r"\.(c|cc|cpp|cxx|h|hpp|m|mm)$", f)]
check(not sources, "no C/C++ sources in the package" + (": " + ", ".join(sources) if sources else ""))
binaries = [os.path.relpath(os.path.join(dp, f), pkg) for dp, _, fs in os.walk(pkg) for f in fs
            if re.search(r"\.(so(\.\d+)*|dll|dylib|a)$", f)]
print("note native libraries present (not committed): " + ", ".join(binaries) if binaries else
      "ok   no native binaries in the package tree")
asmdefs = {}
for dp, _, fs in os.walk(pkg):
    for f in fs:
        if f.endswith(".asmdef"):
            with open(os.path.join(dp, f), encoding="utf-8") as fh:
                a = json.load(fh)
            asmdefs[a["name"]] = (os.path.relpath(os.path.join(dp, f), pkg), a)
check(set(asmdefs) == {"Aerial", "Aerial.Runtime", "Aerial.Editor", "Aerial.Tests"},
      "asmdefs Aerial, Aerial.Runtime, Aerial.Editor, Aerial.Tests: %s" % sorted(asmdefs))
for name, (path, a) in sorted(asmdefs.items()):
    check(a.get("allowUnsafeCode", False) == (name == "Aerial"),
          "%s (%s): allowUnsafeCode %s" % (name, path, a.get("allowUnsafeCode", False)))
    check("optionalUnityReferences" not in a, "%s: no deprecated optionalUnityReferences" % name)
if "Aerial.Tests" in asmdefs:
    t = asmdefs["Aerial.Tests"][1]
    check({"UnityEngine.TestRunner", "UnityEditor.TestRunner"} <= set(t.get("references", [])),
          "Aerial.Tests references UnityEngine.TestRunner and UnityEditor.TestRunner")
    check("nunit.framework.dll" in t.get("precompiledReferences", []) and t.get("overrideReferences") is True,
          "Aerial.Tests: precompiled nunit.framework.dll")
    check("UNITY_INCLUDE_TESTS" in t.get("defineConstraints", []), "Aerial.Tests: UNITY_INCLUDE_TESTS")
    check(t.get("includePlatforms") == ["Editor"], "Aerial.Tests: Editor only")
if "Aerial.Editor" in asmdefs:
    check(asmdefs["Aerial.Editor"][1].get("includePlatforms") == ["Editor"], "Aerial.Editor: Editor only")
if "Aerial" in asmdefs:
    check(asmdefs["Aerial"][1].get("noEngineReferences") is True, "Aerial (P/Invoke layer): noEngineReferences")
check(filecmp.cmp(os.path.join(pkg, "Shaders", "aerial.hlsl"), os.path.join(repo, "bindings", "shaders", "aerial.hlsl"),
                  shallow=False),
      "Shaders/aerial.hlsl is identical to bindings/shaders/aerial.hlsl (the source; copy it after edits)")
sys.exit(1 if fails else 0)
