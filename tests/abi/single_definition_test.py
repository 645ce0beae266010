#!/usr/bin/env python3
"""No default, bound or enum value is written twice: a grep of the tree for each one.

The one definition of each value:
  - a numeric constant (bound, default, flag): its macro in core/common/constants.h (installed
    as aerial/constants.h, which aerial.h includes) or aerial.h; core defines its constexpr from
    the macro;
  - an ABI default: the default member initialiser of core's option struct; capi/src copies it in
    aerial_*_defaults() (the header's "Default X" comment is documentation, checked against the
    library by bindings/python/tests/test_header_defaults.py);
  - an enum value: the header's enumerator; core's enum class repeats it, so each enumerator must
    be static_assert'ed against core in capi/src (or its enum be listed below with a reason).
The grep: every code line (comments and Python docstrings removed) of core/, capi/src/ and
bindings/ (the binding tests, which state expected values on purpose, left out) is scanned for
  A. a constant's value as a numeric literal on a line naming it (its name in any spelling:
     SKY_TURBIDITY_MIN, kSkyTurbidityMin, SkyTurbidityMin, or one of its words such as
     "turbidity", "albedo", "pixels"), except the mechanically checked binding mirrors (a binding
     constant of the header's name, compared with the header by test_header_bindings.py);
  B. a documented default's value assigned or initialised to a field of the same name
     (`sample_count = 100`, `RansacThreshold = 0.05`, `sun_search_rad = 25 * kDegree`): allowed
     once, in core/; anywhere else (capi/src, bindings, a second core place) it fails;
  C. every enumerator of the header static_assert'ed in capi/src.
Each hit is printed ("the grep"); a hit not in ALLOWED (file, text, reason) fails.

Run: python3 tests/abi/single_definition_test.py [--build DIR]   (ctest: abi.single_definition)
AERIAL_CHECK_ROOT=DIR scans a copy of the tree instead (to show a broken copy failing).
"""

import argparse
import math
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import header_model  # noqa: E402

ROOT = os.path.abspath(os.environ.get("AERIAL_CHECK_ROOT") or header_model.REPO)
SCAN = ["core", os.path.join("capi", "src"), "bindings"]
EXTENSIONS = (".hpp", ".cpp", ".h", ".c", ".inc", ".py", ".cs", ".glsl", ".hlsl")
# Left out of the scan, with the reason.
NOT_SCANNED = {
    "bindings/python/tests": "tests state expected values independently, on purpose",
    "bindings/csharp/Tests": "tests state expected values independently, on purpose",
    "bindings/shaders/tests": "tests state expected values independently, on purpose",
    "bindings/csharp-tools": "build/check tools of the C# package (reference.c prints offsets)",
    "core/spectral/data": "data tables",
    "core/common/constants.h": "the one definition of the numeric constants (the macros the "
                               "header model reads through aerial.h)",
}
# Header macros that are no domain value (versions) or have no core counterpart to repeat them.
CONSTANTS_NOT_CHECKED = {
    "AERIAL_VERSION_MAJOR": "version", "AERIAL_VERSION_MINOR": "version",
    "AERIAL_VERSION_PATCH": "version", "AERIAL_ABI_VERSION": "version (CMakeLists.txt)",
}
# Header enums with no core enum class to repeat their values (so nothing to static_assert).
ENUMS_NOT_ASSERTED = {
    "aerial_status": "mapped from core's ErrorKind by a switch (capi/src/status.cpp), not cast",
    "aerial_transfer_function": "translated by name (capi/src/status.cpp: SRGB -> Transfer::Srgb)",
}
# Words too general to name a constant on their own (a line must then use the full name).
GENERIC_WORDS = {"aerial", "default", "estimate", "refine"}

# (path, text the line contains, reason): hits that are not a second definition.
ALLOWED = [
    # --- A: constants ----------------------------------------------------------------------------
    ("core/render/lut.hpp", "double turbidity_min = 1",
     "LutDesc's own default row range [1, 20] (aerial_lut_desc.turbidity_min), not the "
     "Hosek-Wilkie bound that happens to be 1 too"),
    ("core/estimate/sky_shape.hpp", "kHosekTurbidityMax) - 1",
     "the last table segment's index (T_max - 1), arithmetic on the constant"),
    ("core/sky/hosek_wilkie.hpp", "kHosekTurbidityMax) - 1",
     "the last table segment's index (T_max - 1), arithmetic on the constant"),
    ("core/estimate/attenuation_turbidity.cpp", "1e-12",
     "a step below the constant (T_dual - 1e-12), no bound of its own"),
    # --- B: defaults ---------------------------------------------------------------------------
    ("bindings/csharp/Runtime/AerialAttenuationSource.cs", "lutWidth = 256",
     "a Unity component's serialized field: its initialiser must be a compile-time constant, and "
     "it is the app's setting (the inspector's), not the ABI default"),
    ("bindings/csharp/Runtime/AerialAttenuationSource.cs", "maxDistanceM = 100000f",
     "a Unity component's serialized field: its initialiser must be a compile-time constant, and "
     "it is the app's setting (the inspector's), not the ABI default"),
    ("core/estimate/sky_sampler.hpp", "std::uint64_t seed = 1;",
     "the ABI's one seed feeds the sampler and the fit: capi copies the estimator's and "
     "static_asserts the sampler's equal (capi/src/estimate_convert.cpp)"),
    ("core/estimate/airlight.hpp", "std::uint64_t seed = 1)",
     "estimate_airlight's own parameter (the airlight band's sampler), no ABI option"),
    ("core/sun/sun_detect.hpp", "double saturation_level = 0.98)",
     "detect_sun's own parameter (the clip level of the sun disk), no ABI option"),
    ("capi/src/attenuation.cpp", "*layout = AERIAL_LUT_LAYOUT_DISTANCE;",
     "aerial_lut_layout_from_name: the value of the name \"distance\", not a default"),
    # --- error messages: an ABI value is frozen (changing it breaks the ABI), so a message that
    # quotes it next to its name cannot drift from it
    ("capi/src/estimate_convert.cpp", '": expected AERIAL_REFINE_SUN_OFF (0), _FULL (1)',
     "error message quoting frozen ABI values"),
]


def strip_comments(text, path):
    """The text with comments (and Python docstrings) blanked, line structure kept."""
    def blank(m):
        return re.sub(r"[^\n]", " ", m.group(0))
    if path.endswith(".py"):
        text = re.sub(r'"""[\s\S]*?"""|\'\'\'[\s\S]*?\'\'\'', blank, text)
        return re.sub(r"#[^\n]*", blank, text)
    # C-like: block comments, line comments (a // inside a string is rare here and harmless)
    text = re.sub(r"/\*[\s\S]*?\*/", blank, text)
    return re.sub(r"//[^\n]*", blank, text)


LITERAL = re.compile(r"(?<![\w.])(0[xX][0-9a-fA-F]+[uUlL]*|(?:\d+\.\d*|\.\d+|\d+)"
                     r"(?:[eE][+-]?\d+)?[uUlLfFdDmM]*)(?![\w.])")


def literal_values(line):
    out = []
    for m in LITERAL.finditer(line):
        t = m.group(1)
        try:
            if t[:2].lower() == "0x":
                out.append(float(int(t.rstrip("uUlL"), 16)))
            else:
                out.append(float(t.rstrip("uUlLfFdDmM")))
        except ValueError:
            pass
    return out


def spelling_regex(snake):
    """One name in every spelling: sky_turbidity_min, SKY_TURBIDITY_MIN, kSkyTurbidityMin,
    SkyTurbidityMin (case-insensitive, underscores optional)."""
    words = "_?".join(map(re.escape, snake.split("_")))
    return re.compile(r"(?i)(?<![A-Za-z0-9_])(?:k|AERIAL_)?" + words + r"(?![A-Za-z0-9])")


def source_files():
    for top in SCAN:
        for d, dirs, files in os.walk(os.path.join(ROOT, top)):
            rel_d = os.path.relpath(d, ROOT)
            dirs[:] = sorted(x for x in dirs
                             if os.path.join(rel_d, x).replace(os.sep, "/") not in NOT_SCANNED)
            for f in sorted(files):
                rel = os.path.relpath(os.path.join(d, f), ROOT).replace(os.sep, "/")
                if f.endswith(EXTENSIONS) and rel not in NOT_SCANNED:
                    yield rel, open(os.path.join(d, f), encoding="utf-8", errors="replace").read()


# The binding mirrors of the header's constants, compared with the header value by value by
# bindings/python/tests/test_header_bindings.py: Python constants named as the header without
# AERIAL_ (any module of the package), the C# enums and Native consts of AerialNative.cs
# (PascalCase), the shaders' #defines. Their definitions are blanked before the scan.
MIRRORS = {
    "bindings/python/aerial/": "python",
    "bindings/csharp/Runtime/Native/AerialNative.cs": "csharp",
    "bindings/shaders/aerial.glsl": "shader", "bindings/shaders/aerial.hlsl": "shader",
    "bindings/csharp/Shaders/aerial.hlsl": "shader",
}


def mirror_spellings(model):
    """Python names (the header's without AERIAL_) and C# names (PascalCase of every suffix of
    them: AERIAL_ESTIMATE_RANSAC_SKIPPED -> EstimateRansacSkipped, RansacSkipped, ...)."""
    py, cs = set(), set()
    for name in header_model.constants(model):
        x = name[len("AERIAL_"):]
        py.add(x)
        parts = x.split("_")
        for i in range(len(parts)):
            cs.add("".join(p[:1] + p[1:].lower() for p in parts[i:]))
    return py, cs


def blank_mirrors(path, lines, model):
    kind = next((k for prefix, k in MIRRORS.items() if path.startswith(prefix)), None)
    if kind is None:
        return lines
    py, cs = mirror_spellings(model)
    lit = LITERAL.pattern
    out = []
    for line in lines:
        if kind == "shader":
            line = re.sub(r"#define\s+AERIAL_\w+\s+" + lit, "", line)
        elif kind == "python":
            m = re.match(r"\s*(\w+)\s*=\s*" + lit + r"\s*$", line)
            if m and m.group(1) in py:
                line = ""
        else:
            line = re.sub(r"\b(\w+)\s*=\s*" + lit,
                          lambda m: "" if m.group(1) in cs else m.group(0), line)
        out.append(line)
    return out


def close(a, b):
    return math.isclose(a, b, rel_tol=1e-12, abs_tol=1e-300)


def allowed(path, line):
    for p, text, reason in ALLOWED:
        if p == path and text in line:
            return reason
    return None


def scan_constants(model, files, hits):
    for name, value in sorted(model["macros"].items()):
        if name in CONSTANTS_NOT_CHECKED or isinstance(value, str):
            continue
        snake = name[len("AERIAL_"):].lower()
        full = spelling_regex(snake)
        words = [w for w in snake.split("_") if len(w) >= 5 and w not in GENERIC_WORDS]
        # a common value (an integer up to 16: 0, 1, 10, the small flags) only next to its full
        # name; a distinctive one (1.7, 0.25, 134217728, 0x200) next to one of its words too
        common = float(value).is_integer() and abs(value) <= 16
        word_res = [] if common else [re.compile(r"(?i)" + re.escape(w)) for w in words]
        for path, lines in files:
            for no, line in enumerate(lines, 1):
                if not any(close(v, float(value)) for v in literal_values(line)):
                    continue
                if not (full.search(line) or any(w.search(line) for w in word_res)):
                    continue
                hits.append(("A", name, value, path, no, line.strip()))


def degree_expressions(value_deg):
    d = r"%s(?:\.0*)?" % re.escape(("%g" % value_deg))
    return [d + r"\s*\*\s*(?:kDeg(?:ree)?|M_PI\s*/\s*180(?:\.0*)?|\(M_PI\s*/\s*180(?:\.0*)?\))"]


def scan_defaults(model, files, hits):
    seen = set()
    consts = header_model.constants(model)
    for s, f, text, value in header_model.documented_defaults(model):
        key = (s["name"], f["name"])
        if value is None or key in seen:
            continue  # not understood: test_header_defaults.py fails on those
        seen.add(key)
        first = value[0] if isinstance(value, tuple) else value
        named = bool(re.match(r"\s*[A-Za-z]", text)) and isinstance(value, int)  # an enumerator
        if first == 0 and not named:
            continue  # zero: the "unset" value everywhere (memset); not a definition to find
        field = spelling_regex(f["name"]).pattern
        deg = re.match(r"\s*([0-9.]+)°", " ".join(text.split()))
        exprs = degree_expressions(float(deg.group(1))) if deg else []
        if not isinstance(value, tuple) and close(float(first), math.pi):
            exprs.append(r"M_PI(?!\s*/)|Math\.PI(?!\s*/)|np\.pi(?!\s*/)|math\.pi(?!\s*/)")
        if not isinstance(value, tuple) and close(float(first), math.pi / 2):
            exprs.append(r"M_PI_2\b|(?:M_PI|Math\.PI|np\.pi|math\.pi)\s*/\s*2(?:\.0*)?(?![\d.])")
        alternatives = ["(?P<deg>%s)" % "|".join(exprs)] if exprs else []
        rx = re.compile(field + r"\s*(?:=|\{|:)\s*\{?\s*(?:" +
                        "|".join(alternatives + [r"(?P<lit>%s)" % LITERAL.pattern]) + r")")
        # an enum-valued default: the enumerator (or macro) of that value assigned to the field
        enum = header_model.enum_of(f["type"], model)
        pool = {c["name"]: c["value"] for c in enum["constants"]} if enum else consts
        names = [n for n, v in pool.items() if v == first] if named else []
        erx = re.compile(field + r"\s*=\s*(?:" + "|".join(map(re.escape, names)) + r")\b") \
            if names else None
        for path, lines in files:
            for no, line in enumerate(lines, 1):
                hit = False
                for m in (rx.finditer(line) if not named else ()):
                    if m.group("lit") is None and exprs:
                        hit = True  # N * kDegree, N * M_PI / 180, M_PI, M_PI / 2
                    elif m.group("lit") is not None:
                        lit = literal_values(m.group("lit"))
                        hit = hit or bool(lit and close(lit[0], float(first)))
                if erx is not None and erx.search(line):
                    hit = True
                if hit:
                    hits.append(("B", "%s.%s" % key, value, path, no, line.strip()))


def check_enums(model, sources, problems):
    capi = "\n".join(t for p, t in sources if p.startswith("capi/src/"))
    capi = strip_comments(capi, "x.cpp")
    for e in model["enums"]:
        name = e["typedef"] or e["name"]
        if name in ENUMS_NOT_ASSERTED or e["name"] in ENUMS_NOT_ASSERTED:
            continue
        for c in e["constants"]:
            if not re.search(r"static_assert\(\s*%s\s*==" % re.escape(c["name"]), capi):
                problems.append("C %s (%s = %d): no static_assert against core in capi/src"
                                % (c["name"], name, c["value"]))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", help="the build folder (generated/aerial/version.h)")
    args = ap.parse_args(argv)
    model = header_model.load_model(args.build)
    sources = list(source_files())
    files = [(p, blank_mirrors(p, strip_comments(t, p).split("\n"), model)) for p, t in sources]
    hits, problems = [], []
    scan_constants(model, files, hits)
    scan_defaults(model, files, hits)
    check_enums(model, sources, problems)

    print("the grep: values of the header's constants and defaults in the code of %s" %
          ", ".join(SCAN))
    by_default = {}
    for kind, name, value, path, no, line in set(hits):
        if kind == "B" and not allowed(path, line):
            by_default.setdefault(name, []).append(path)
    for kind, name, value, path, no, line in sorted(set(hits), key=lambda h: (h[1], h[3], h[4])):
        why = allowed(path, line)
        verdict = "ok"
        if why:
            verdict = "allowed: " + why
        elif kind == "A":
            defines = re.search(r"(?i)constexpr|#define|\bconst\b", line)
            verdict = "SECOND DEFINITION" if defines or not path.startswith("core/") else \
                "SECOND DEFINITION (a use of the value instead of the constant)"
            problems.append("A %s = %r written again: %s:%d: %s" % (name, value, path, no, line))
        else:
            core_hits = [p for p in by_default[name] if p.startswith("core/")]
            if not path.startswith("core/"):
                verdict = "SECOND DEFINITION (outside core)"
                problems.append("B default %s = %r written outside core: %s:%d: %s"
                                % (name, value, path, no, line))
            elif len(core_hits) > 1:
                verdict = "SECOND DEFINITION (twice in core)"
                problems.append("B default %s = %r written %d times in core: %s:%d: %s"
                                % (name, value, len(core_hits), path, no, line))
            else:
                verdict = "ok: the one definition"
        print("  %-34s %-12r %s:%d: %s\n  %34s -> %s" % (name, value, path, no, line[:90], "",
                                                         verdict))
    n_enum = sum(len(e["constants"]) for e in model["enums"]
                 if (e["typedef"] or e["name"]) not in ENUMS_NOT_ASSERTED)
    print("enumerators static_assert'ed in capi/src: %d checked (%s not: %s)"
          % (n_enum, len(ENUMS_NOT_ASSERTED), "; ".join("%s: %s" % kv
                                                       for kv in ENUMS_NOT_ASSERTED.items())))
    if problems:
        print("\nFAILED: %d value(s) written twice or not asserted:" % len(problems))
        for p in problems:
            print("  " + p)
        return 1
    print("\nok: every default, bound and enum value has one definition")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except header_model.ModelError as e:
        print("header model: %s" % e, file=sys.stderr)
        sys.exit(1)
