#!/usr/bin/env python3
"""The folders of core/ depend one way: samples, bindings → capi → core, and inside core by ORDER.

Every #include line ("..." and <...>) of core/ and capi/ is read and these rules are checked:
  1. core/ never includes the C ABI: no "capi/..." and no public "aerial/..." header (core's
     constants are core/common/constants.h, which the build publishes as aerial/constants.h);
  2. core/common/ includes nothing from another core folder (every folder may include common/);
  3. a core folder includes only itself and the folders before it in ORDER below; a folder that
     is not in ORDER fails too, so a new folder has to be given its place;
  4. the public header (capi/include/) includes neither core/ nor capi/src/.
Includes written relative to the including file ("x.hpp", "../y/z.hpp") are resolved first.
Each violation is printed with file, line and rule; then the folder graph that was found.

Run: python3 tests/layering/include_layering_test.py   (ctest: layering.includes)
AERIAL_CHECK_ROOT=DIR checks a copy of the tree instead (to show a broken copy failing).
"""

import os
import re
import sys

ROOT = os.path.abspath(os.environ.get("AERIAL_CHECK_ROOT") or
                       os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))

# The order of core's folders, lowest first: a folder may include itself and the folders before
# it, never one after it. The data flow of one frame sets it: shared types and checks
# (common), then the physics that needs no image (spectral data, camera projections, sky models
# that render through a projection, the atmosphere's scattering on the spectral grid, the sun),
# then what composes them (render: Γ, LUTs and the Eq. 16/18 kernels over the atmosphere;
# estimate: the turbidity fit over sky models and projections, the tracker checking Γ), then the
# edges: io (files, video, capture; the LUT's EXR), the optional media module that implements
# io's module interface, and context, the state behind aerial_context that ties the grid, camera
# response, decoder limits and render caches together.
ORDER = ["common", "spectral", "camera", "sky", "atmosphere", "sun", "render", "estimate", "io",
         "media", "context"]

EXTENSIONS = (".hpp", ".cpp", ".h", ".c", ".inc")
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^">]+)[">]')


def resolve(including, target, quoted):
    """The repository path of an include, or None for a system / third-party header."""
    if target.startswith(("core/", "capi/")):
        return target
    if quoted:
        local = os.path.normpath(os.path.join(os.path.dirname(including), target))
        if os.path.isfile(os.path.join(ROOT, local)):
            return local.replace(os.sep, "/")
    return None


def sources():
    for top in ("core", "capi"):
        for d, dirs, files in os.walk(os.path.join(ROOT, top)):
            dirs.sort()
            for f in sorted(files):
                if f.endswith(EXTENSIONS):
                    path = os.path.join(d, f)
                    yield os.path.relpath(path, ROOT).replace(os.sep, "/"), path


def folder(path):
    """core/<folder>/... → <folder>; None elsewhere."""
    parts = path.split("/")
    return parts[1] if parts[0] == "core" and len(parts) > 2 else None


def check():
    violations, edges, files = [], {}, 0
    for rel, path in sources():
        files += 1
        with open(path, encoding="utf-8", errors="replace") as fh:
            lines = fh.read().splitlines()
        src = folder(rel)
        for n, line in enumerate(lines, 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            quoted, target = m.group(1) == '"', m.group(2).strip()
            where = "%s:%d: #include %s" % (rel, n, m.group(0).split("include", 1)[1].strip())
            if rel.startswith("core/") and target.startswith("aerial/"):
                violations.append((where, "core includes the public C ABI header " + target))
                continue
            inc = resolve(rel, target, quoted)
            if inc is None:
                continue
            if rel.startswith("capi/include/") and inc.startswith(("core/", "capi/src/")):
                violations.append((where, "the public header includes " + inc))
                continue
            if not rel.startswith("core/"):
                continue
            if inc.startswith("capi/"):
                violations.append((where, "core includes capi (" + inc + ")"))
                continue
            dst = folder(inc)
            if src is None or dst is None or src == dst:
                continue
            edges.setdefault((src, dst), []).append(rel)
            if src == "common":
                violations.append((where, "common/ includes another core folder (%s/)" % dst))
            elif src not in ORDER or dst not in ORDER:
                missing = src if src not in ORDER else dst
                violations.append((where, "core/%s/ has no place in ORDER "
                                          "(tests/layering/include_layering_test.py)" % missing))
            elif ORDER.index(dst) > ORDER.index(src):
                violations.append((where, "upward include: %s/ comes before %s/ in ORDER %s"
                                   % (src, dst, " < ".join(ORDER))))
    return violations, edges, files


def main():
    violations, edges, files = check()
    print("layering: %d files of core/ and capi/ under %s; order %s" %
          (files, ROOT, " < ".join(ORDER)))
    print("folder graph (includes between core folders):")
    for (src, dst), where in sorted(edges.items(), key=lambda e: (ORDER.index(e[0][0])
                                                                  if e[0][0] in ORDER else 99,
                                                                  e[0][1])):
        print("  %-10s -> %-10s %3d include(s), e.g. %s" % (src, dst, len(where), where[0]))
    for where, why in violations:
        print("FAIL %s\n     %s" % (where, why))
    if violations:
        print("layering: %d violation(s)" % len(violations))
        return 1
    print("layering: no upward include")
    return 0


if __name__ == "__main__":
    sys.exit(main())
