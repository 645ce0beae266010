"""The bindings checked mechanically against the header.

tests/abi/header_model.py reads capi/include/aerial/aerial.h with clang-14 (AST as JSON, and
`-dM -E` for the macros) and lays out its structs with the C compiler (a generated probe). These
tests compare that model with
  - the Python binding: aerial._native's PROTOTYPES (argument count, ctypes types, return type),
    its ctypes structs (field names, order, types, offsets, sizeof, alignment) and every constant
    the package exposes (enum values, flags, numeric macros; any module of the package);
  - the C# binding: every DllImport of AerialNative.cs (parameter count and types, return type) and
    every enum member / const it defines (struct layouts: the NUnit test FieldOffsetsMatchTheCCompiler
    gets them from header_model.py --layout-csv);
  - the shader includes (bindings/shaders/aerial.{glsl,hlsl}, the Unity copy): every AERIAL_* value.
A header item with no binding counterpart fails, unless it is in one of the commented allow-lists
below. The sources checked can be swapped for other files (AERIAL_CHECK_NATIVE_PY,
AERIAL_CHECK_CSHARP, AERIAL_CHECK_SHADERS: paths, ':'-separated for shaders) to show that a broken
copy fails (docs/abi_checks.md).
"""

import ctypes
import importlib
import importlib.util
import os
import pkgutil
import re
import sys

import pytest

from support import REPO

sys.path.insert(0, os.path.join(REPO, "tests", "abi"))
import header_model  # noqa: E402

CSHARP = os.environ.get("AERIAL_CHECK_CSHARP") or os.path.join(
    REPO, "bindings", "csharp", "Runtime", "Native", "AerialNative.cs")
SHADERS = [p for p in (os.environ.get("AERIAL_CHECK_SHADERS") or "").split(os.pathsep) if p] or [
    os.path.join(REPO, "bindings", "shaders", "aerial.glsl"),
    os.path.join(REPO, "bindings", "shaders", "aerial.hlsl"),
    os.path.join(REPO, "bindings", "csharp", "Shaders", "aerial.hlsl")]


# ------------------------------------------------------------------------------------------------
# Allow-lists: header items a binding deliberately does not mirror. Each entry says why.
# ------------------------------------------------------------------------------------------------
# Header constants the Python package does not define under their own name.
PY_CONSTANTS_NOT_MIRRORED = {
    # the library's version is read at run time (aerial.version(), aerial_version_string), not
    # copied from the header the binding was written against
    "AERIAL_VERSION_MAJOR": "run-time version", "AERIAL_VERSION_MINOR": "run-time version",
    "AERIAL_VERSION_PATCH": "run-time version",
    # weather classes are exposed by name (WEATHER_CLASS_NAMES, index = value; checked below)
    **{"AERIAL_WEATHER_CLASS_" + n: "WEATHER_CLASS_NAMES" for n in (
        "EXCEPTIONALLY_CLEAR", "VERY_CLEAR", "CLEAR", "LIGHT_HAZE", "HAZE", "FOG")},
    # statuses are errors.STATUS_NAMES (value -> name) and one exception class each (checked below)
    **{"AERIAL_ERROR_" + n: "errors.STATUS_NAMES" for n in (
        "INVALID_ARGUMENT", "OUT_OF_DOMAIN", "BUFFER_TOO_SMALL", "IO", "PARSE", "NOT_FOUND",
        "NO_DATA", "NOT_CONVERGED", "UNSUPPORTED", "OUT_OF_MEMORY", "INTERNAL", "BUSY")},
    # the row order is taken as the strings 'top-down' / 'bottom-up' (attenuation.LutDesc)
    "AERIAL_LUT_ROW_ORDER_TOP_DOWN": "strings", "AERIAL_LUT_ROW_ORDER_BOTTOM_UP": "strings",
}
# Python names that differ from the header's (AERIAL_ prefix dropped is the rule).
PY_CONSTANT_ALIASES = {"AERIAL_ABI_VERSION": "EXPECTED_ABI_VERSION", "AERIAL_OK": "AERIAL_OK"}

# Header constants with no C# counterpart.
CS_CONSTANTS_NOT_MIRRORED = {
    "AERIAL_VERSION_MAJOR": "run-time version (Api.VersionString)",
    "AERIAL_VERSION_MINOR": "run-time version (Api.VersionString)",
    "AERIAL_VERSION_PATCH": "run-time version (Api.VersionString)",
    # the C# binding has no LUT row-order enum: LutDesc.RowOrder is an int (0 top-down, 1 bottom-up)
    "AERIAL_LUT_ROW_ORDER_TOP_DOWN": "int field", "AERIAL_LUT_ROW_ORDER_BOTTOM_UP": "int field",
    # the default pixel limit is documented on ContextOptions.MaxImagePixels, not a constant
    "AERIAL_DEFAULT_MAX_IMAGE_PIXELS": "doc comment only",
}
# C# names for header macros: macro prefix -> C# enum holding them; other macros are consts of
# class Native named in PascalCase without AERIAL_ (AERIAL_SKY_TURBIDITY_MIN -> SkyTurbidityMin).
CS_MACRO_ENUMS = {"AERIAL_ESTIMATE_": "EstimateFlags", "AERIAL_REFINE_SUN_": "RefineSunMode"}
CS_CONSTANT_ALIASES = {"AERIAL_ABI_VERSION": "ExpectedAbiVersion"}
# C# enum members with no header enumerator.
CS_EXTRA_ENUM_MEMBERS = {("EstimateFlags", "None")}  # the empty flag set

# Shader macros that are the shaders' own (not header values).
SHADER_OWN_MACROS = {"AERIAL_DEPTH_ZERO_TO_ONE", "AERIAL_DEPTH_REVERSED"}  # depth conventions


@pytest.fixture(scope="module")
def model():
    try:
        return header_model.load_model()
    except header_model.ModelError as e:
        pytest.fail("header model: %s" % e)


def _load_native():
    """aerial._native, or the file named by AERIAL_CHECK_NATIVE_PY loaded in its place."""
    import aerial
    from aerial import _native
    path = os.environ.get("AERIAL_CHECK_NATIVE_PY")
    if not path:
        return _native
    spec = importlib.util.spec_from_file_location("aerial._native_checked", path,
                                                  submodule_search_locations=None)
    mod = importlib.util.module_from_spec(spec)
    mod.__package__ = "aerial"
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def native():
    return _load_native()


def _pascal(snake):
    return "".join(p[:1].upper() + p[1:] for p in snake.split("_") if p)


def _norm(name):
    return name.replace("_", "").lower()


def _typedefs(model):
    """name -> ("struct"|"enum"|"opaque", entry) for tags and typedef names."""
    out = {}
    for s in model["structs"]:
        out[s["name"]] = ("struct", s)
        if s["typedef"]:
            out[s["typedef"]] = ("struct", s)
    for e in model["enums"]:
        if e["name"]:
            out[e["name"]] = ("enum", e)
        if e["typedef"]:
            out[e["typedef"]] = ("enum", e)
    for o in model["opaque_structs"]:
        out[o] = ("opaque", o)
    return out


# ------------------------------------------------------------------------------------------------
# Python: C type -> acceptable ctypes types
# ------------------------------------------------------------------------------------------------
SCALARS = {"int8_t": ctypes.c_int8, "uint8_t": ctypes.c_uint8, "int16_t": ctypes.c_int16,
           "uint16_t": ctypes.c_uint16, "int32_t": ctypes.c_int32, "uint32_t": ctypes.c_uint32,
           "int64_t": ctypes.c_int64, "uint64_t": ctypes.c_uint64, "int": ctypes.c_int,
           "unsigned int": ctypes.c_uint, "double": ctypes.c_double, "float": ctypes.c_float,
           "char": ctypes.c_char, "size_t": ctypes.c_size_t}


def ctypes_struct(native, c_name):
    """The ctypes class mirroring a header struct: aerial_camera_info -> CameraInfo_c."""
    return getattr(native, _pascal(c_name[len("aerial_"):]) + "_c", None)


def _same(a, b):
    if a is b:
        return True
    # pointer types: POINTER(x) is cached, but compare structurally anyway
    if hasattr(a, "_type_") and hasattr(b, "_type_") and issubclass(a, ctypes._Pointer) \
            and issubclass(b, ctypes._Pointer):
        return _same(a._type_, b._type_)
    return False


def ctypes_matches(native, model, c_type, ct, where):
    """None if the ctypes type ct can carry the C type c_type, else the reason."""
    t = header_model.parse_type(c_type)
    kinds = _typedefs(model)
    base = t["base"]

    def base_ctype():
        if base == "void":
            return "void"
        if base in SCALARS:
            return SCALARS[base]
        k = kinds.get(base)
        if k is None:
            return None
        if k[0] == "enum":
            return ctypes.c_int  # a C enum is an int
        if k[0] == "struct":
            return ctypes_struct(native, k[1]["name"])
        return "opaque"

    bc = base_ctype()
    if bc is None:
        return "%s: C type %r not understood by the test (add it to SCALARS)" % (where, c_type)
    if t["array"]:  # a struct field of array type
        want = bc
        for n in reversed(t["array"]):
            if not (hasattr(ct, "_length_") and ct._length_ == n and not issubclass(ct, ctypes._Pointer)):
                return "%s: %s is not a ctypes array of %d (C %s)" % (where, ct, n, c_type)
            ct = ct._type_
        return None if _same(ct, want) else "%s: array of %s, C %s" % (where, ct, c_type)
    depth = len(t["pointers"])
    if depth == 0:
        if bc in ("void", "opaque"):
            return "%s: %s by value" % (where, base)
        return None if _same(ct, bc) else "%s: ctypes %s for C %s (expected %s)" % (
            where, getattr(ct, "__name__", ct), c_type, getattr(bc, "__name__", bc))
    # pointers: char* <- c_char_p; void* / opaque handles <- c_void_p; T* <- POINTER(T);
    # T** <- POINTER(POINTER(T)) or POINTER(c_void_p) for opaque handles
    ok = []
    if depth == 1 and base == "char":
        ok = [ctypes.c_char_p, ctypes.POINTER(ctypes.c_char)]
    elif depth == 1 and bc in ("void", "opaque"):
        ok = [ctypes.c_void_p]
    elif depth == 2 and bc == "opaque":
        ok = [ctypes.POINTER(ctypes.c_void_p)]
    elif bc not in ("void", "opaque"):
        p = bc
        for _ in range(depth):
            p = ctypes.POINTER(p)
        ok = [p]
    if any(_same(ct, o) for o in ok):
        return None
    return "%s: ctypes %s for C %s (expected one of %s)" % (
        where, getattr(ct, "__name__", ct), c_type, [getattr(o, "__name__", o) for o in ok])


def test_every_header_function_has_a_matching_python_prototype(model, native):
    problems = []
    header = {f["name"]: f for f in model["functions"]}
    for name, fn in header.items():
        proto = native.PROTOTYPES.get(name)
        if proto is None:
            problems.append("%s: no entry in PROTOTYPES" % name)
            continue
        restype, argtypes = proto
        if fn["return"] == "void":
            if restype is not None:
                problems.append("%s: returns void, restype %s" % (name, restype))
        else:
            r = ctypes_matches(native, model, fn["return"], restype, name + " return")
            if r:
                problems.append(r)
        if len(argtypes) != len(fn["params"]):
            problems.append("%s: %d argtypes, the header has %d parameters (%s)" % (
                name, len(argtypes), len(fn["params"]),
                ", ".join("%s %s" % (p["type"], p["name"]) for p in fn["params"])))
            continue
        for i, (p, ct) in enumerate(zip(fn["params"], argtypes)):
            r = ctypes_matches(native, model, p["type"], ct, "%s argument %d (%s)" % (name, i + 1, p["name"]))
            if r:
                problems.append(r)
    for name in native.PROTOTYPES:
        if name not in header:
            problems.append("%s: in PROTOTYPES but not a function of aerial.h" % name)
    assert not problems, "\n".join(problems)


def test_every_header_struct_has_a_ctypes_mirror_with_its_layout(model, native):
    problems = []
    for s in model["structs"]:
        cls = ctypes_struct(native, s["name"])
        if cls is None:
            problems.append("%s: no ctypes class %s_c" % (s["name"], _pascal(s["name"][7:])))
            continue
        fields = cls._fields_
        names = [f[0] for f in fields]
        want = [f["name"] for f in s["fields"]]
        if names != want:
            problems.append("%s: ctypes fields %s, header fields %s" % (s["name"], names, want))
            continue
        for (fname, ct), f in zip(fields, s["fields"]):
            where = "%s.%s" % (s["name"], fname)
            r = ctypes_matches(native, model, f["type"], ct, where)
            if r:
                problems.append(r)
            off = getattr(cls, fname).offset
            if off != f["offset"]:
                problems.append("%s: ctypes offset %d, C offset %d" % (where, off, f["offset"]))
            if ctypes.sizeof(ct) != f["size"]:
                problems.append("%s: ctypes size %d, C size %d" % (where, ctypes.sizeof(ct), f["size"]))
        if ctypes.sizeof(cls) != s["size"]:
            problems.append("%s: sizeof ctypes %d, C %d" % (s["name"], ctypes.sizeof(cls), s["size"]))
        if ctypes.alignment(cls) != s["align"]:
            problems.append("%s: alignment ctypes %d, C %d" % (s["name"], ctypes.alignment(cls), s["align"]))
    assert not problems, "\n".join(problems)


def _python_modules(native):
    """Every module of the aerial package (the checked _native in place of the real one)."""
    import aerial
    mods = [native, aerial]
    for info in pkgutil.iter_modules(aerial.__path__):
        if info.name in ("_native", "plot"):  # plot needs matplotlib; it defines no header value
            continue
        mods.append(importlib.import_module("aerial." + info.name))
    return mods


def test_every_header_constant_the_python_package_defines_is_equal(model, native):
    """Each enumerator and numeric macro AERIAL_X is defined as X (or its alias) in some module of
    the package with the header's value; every definition of that name anywhere agrees."""
    problems = []
    mods = _python_modules(native)
    for name, value in sorted(header_model.constants(model).items()):
        py = PY_CONSTANT_ALIASES.get(name, name[len("AERIAL_"):])
        found = [(m.__name__, getattr(m, py)) for m in mods if hasattr(m, py)]
        if not found:
            if name not in PY_CONSTANTS_NOT_MIRRORED:
                problems.append("%s = %r: no Python constant %s (nor allow-listed)" % (name, value, py))
            continue
        for mod, v in found:
            if v != value or type(v) is bool:
                problems.append("%s = %r, but %s.%s = %r" % (name, value, mod, py, v))
    # the allow-listed groups, checked in the form the package keeps them
    from aerial import errors
    status = next(e for e in model["enums"] if e["typedef"] == "aerial_status")
    want = {c["value"]: c["name"] for c in status["constants"]}
    if errors.STATUS_NAMES != want:
        problems.append("errors.STATUS_NAMES %s != aerial_status %s" % (errors.STATUS_NAMES, want))
    for c in status["constants"]:
        if c["value"] and c["value"] not in errors._BY_STATUS:
            problems.append("%s: no exception class with status %d" % (c["name"], c["value"]))
    weather = next(e for e in model["enums"] if e["typedef"] == "aerial_weather_class")
    if len(native.WEATHER_CLASS_NAMES) != len(weather["constants"]) or \
            [c["value"] for c in weather["constants"]] != list(range(len(weather["constants"]))):
        problems.append("WEATHER_CLASS_NAMES %s does not index aerial_weather_class %s" % (
            native.WEATHER_CLASS_NAMES, weather["constants"]))
    for name in PY_CONSTANTS_NOT_MIRRORED:
        if name not in header_model.constants(model):
            problems.append("allow-list entry %s is not in the header any more" % name)
    assert not problems, "\n".join(problems)


# ------------------------------------------------------------------------------------------------
# C#: AerialNative.cs parsed
# ------------------------------------------------------------------------------------------------
def _strip_cs_comments(text):
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    return re.sub(r"//[^\n]*", "", text)


def cs_source():
    return _strip_cs_comments(open(CSHARP, encoding="utf-8").read())


def cs_dllimports(text):
    """[(entry point, C# return type, [parameter declarations])] of every DllImport."""
    out = []
    for m in re.finditer(r"\[DllImport\(([^\]]*)\)\]\s*(?:\[[^\]]*\]\s*)*public static extern\s+"
                         r"([\w\.\[\]]+)\s+(\w+)\s*\(([^)]*)\)\s*;", text):
        attrs, ret, method, params = m.groups()
        ep = re.search(r'EntryPoint\s*=\s*"(\w+)"', attrs)
        plist = [p.strip() for p in params.split(",")] if params.strip() else []
        out.append((ep.group(1) if ep else method, method, ret, plist))
    return out


def cs_enums(text):
    """C# enum name -> {member: value}."""
    out = {}
    for m in re.finditer(r"enum\s+(\w+)\s*(?::\s*\w+)?\s*\{([^}]*)\}", text):
        members = {}
        for item in m.group(2).split(","):
            item = item.strip()
            if not item:
                continue
            k, _, v = item.partition("=")
            members[k.strip()] = int(v.strip().rstrip("uU"), 0) if v.strip() else None
        out[m.group(1)] = members
    return out


def cs_consts(text):
    out = {}
    for m in re.finditer(r"public const (\w+) (\w+)\s*=\s*([^;]+);", text):
        v = header_model._int_literal(m.group(3).rstrip("uUdDfF") if m.group(1) != "string" else "x")
        if v is not None:
            out[m.group(2)] = (m.group(1), v)
    return out


CS_SCALARS = {"int32_t": "int", "uint32_t": "uint", "int64_t": "long", "uint64_t": "ulong",
              "double": "double", "float": "float", "int": "int", "uint8_t": "byte",
              "int16_t": "short", "uint16_t": "ushort", "int8_t": "sbyte"}


def cs_struct_name(c_name, cs_types):
    """The C# mirror of a header struct: aerial_lut_desc -> LutDesc (or LutDescNative)."""
    base = _pascal(c_name[len("aerial_"):])
    for cand in (base, base + "Native"):
        if cand in cs_types:
            return cand
    return None


def cs_param_matches(model, c_type, decl, cs_types, cs_enum_names, where):
    """None if the C# parameter declaration (or return type) carries the C type, else why."""
    words = decl.replace("[In]", "").replace("[Out]", "").split()
    mod = words[0] if words and words[0] in ("ref", "out", "in") else None
    cs = words[1] if mod else (words[0] if words else "")
    t = header_model.parse_type(c_type)
    base, depth = t["base"], len(t["pointers"])
    kinds = _typedefs(model)
    k = kinds.get(base)
    if base in CS_SCALARS:
        scalar = {CS_SCALARS[base]}
    elif k and k[0] == "enum":
        scalar = {"int", _pascal(k[1]["name"][len("aerial_"):])} & ({"int"} | cs_enum_names) \
            | ({"Status"} if k[1]["typedef"] == "aerial_status" else set())
    elif k and k[0] == "struct":
        scalar = {cs_struct_name(k[1]["name"], cs_types)} - {None}
    else:
        scalar = set()
    ok = set()
    if depth == 0:
        ok = {(None, s) for s in scalar}
    elif depth == 1 and base == "char":
        ok = {(None, "byte[]"), (None, "IntPtr"), (None, "string"), (None, "StringBuilder")}
    elif depth == 1 and base == "void":
        ok = {(None, "IntPtr")}
    elif depth == 1 and k and k[0] == "opaque":
        ok = {(None, "IntPtr")} | {(None, h) for h in cs_types if h.endswith("Handle")}
    elif depth == 2 and k and k[0] == "opaque":
        ok = {("out", "IntPtr"), ("ref", "IntPtr")} | {
            (m, h) for h in cs_types if h.endswith("Handle") for m in ("out", "ref")}
    elif depth == 1 and scalar:
        ok = {(None, "IntPtr")} | {(m, s) for s in scalar for m in ("ref", "out", "in")} | {
            (None, s + "[]") for s in scalar}
    if (mod, cs) in ok:
        return None
    return "%s: C# %r for C %s (expected one of %s)" % (
        where, decl, c_type, sorted("%s %s" % (m, s) if m else s for m, s in ok))


def test_every_header_function_has_a_matching_csharp_dllimport(model):
    text = cs_source()
    imports = cs_dllimports(text)
    cs_types = set(re.findall(r"\b(?:struct|class|enum)\s+(\w+)", text))
    cs_enum_names = set(cs_enums(text))
    by_entry = {}
    for ep, method, ret, params in imports:
        by_entry.setdefault(ep, []).append((method, ret, params))
    problems = []
    header = {f["name"]: f for f in model["functions"]}
    for name, fn in header.items():
        decls = by_entry.get(name)
        if not decls:
            problems.append("%s: no DllImport" % name)
            continue
        for method, ret, params in decls:
            where = "%s (C# %s)" % (name, method)
            if fn["return"] == "const char *":
                if ret != "IntPtr":
                    problems.append("%s: returns %s, C const char* (expected IntPtr)" % (where, ret))
            else:
                r = cs_param_matches(model, fn["return"], ret, cs_types, cs_enum_names, where + " return")
                if r:
                    problems.append(r)
            if len(params) != len(fn["params"]):
                problems.append("%s: %d parameters, the header has %d (%s)" % (
                    where, len(params), len(fn["params"]),
                    ", ".join("%s %s" % (p["type"], p["name"]) for p in fn["params"])))
                continue
            for i, (p, decl) in enumerate(zip(fn["params"], params)):
                r = cs_param_matches(model, p["type"], decl, cs_types, cs_enum_names,
                                     "%s parameter %d (%s)" % (where, i + 1, p["name"]))
                if r:
                    problems.append(r)
    for ep in by_entry:
        if ep not in header:
            problems.append("DllImport of %s: not a function of aerial.h" % ep)
    assert len(imports) >= len(header)
    assert not problems, "\n".join(problems)


def test_every_header_constant_the_csharp_binding_defines_is_equal(model):
    text = cs_source()
    enums = cs_enums(text)
    consts = cs_consts(text)
    problems, used = [], set()

    def member_for(cs_enum, c_name):
        """The member of cs_enum whose name is the longest suffix of the C name (normalised)."""
        best = None
        for member in enums.get(cs_enum, {}):
            if _norm(c_name).endswith(_norm(member)) and (best is None or len(member) > len(best)):
                best = member
        return best

    for e in model["enums"]:
        cs_enum = _pascal((e["typedef"] or e["name"])[len("aerial_"):])
        if cs_enum not in enums:
            missing = [c["name"] for c in e["constants"] if c["name"] not in CS_CONSTANTS_NOT_MIRRORED]
            if missing:
                problems.append("%s: no C# enum %s (for %s)" % (e["typedef"] or e["name"], cs_enum, missing))
            continue
        for c in e["constants"]:
            m = member_for(cs_enum, c["name"])
            if m is None:
                problems.append("%s = %d: no member of C# enum %s" % (c["name"], c["value"], cs_enum))
                continue
            used.add((cs_enum, m))
            if enums[cs_enum][m] != c["value"]:
                problems.append("%s = %d, but C# %s.%s = %s" % (c["name"], c["value"], cs_enum, m,
                                                                 enums[cs_enum][m]))
    for name, value in sorted(model["macros"].items()):
        prefix = next((p for p in CS_MACRO_ENUMS if name.startswith(p)), None)
        if prefix:
            cs_enum = CS_MACRO_ENUMS[prefix]
            m = member_for(cs_enum, name[len(prefix):])
            if m is None or _norm(m) != _norm(name[len(prefix):]):
                problems.append("%s = %r: no member of C# enum %s" % (name, value, cs_enum))
                continue
            used.add((cs_enum, m))
            if enums[cs_enum][m] != value:
                problems.append("%s = %r, but C# %s.%s = %s" % (name, value, cs_enum, m, enums[cs_enum][m]))
            continue
        cs = CS_CONSTANT_ALIASES.get(name, _pascal(name[len("AERIAL_"):].lower()))
        if cs not in consts:
            if name not in CS_CONSTANTS_NOT_MIRRORED:
                problems.append("%s = %r: no C# const Native.%s (nor allow-listed)" % (name, value, cs))
            continue
        if consts[cs][1] != value:
            problems.append("%s = %r, but C# const %s = %r" % (name, value, cs, consts[cs][1]))
    # C# enums that mirror a header group may not have members the header lacks
    mirrored = {c for c, _ in used}
    for cs_enum in mirrored:
        for m in enums[cs_enum]:
            if (cs_enum, m) not in used and (cs_enum, m) not in CS_EXTRA_ENUM_MEMBERS:
                problems.append("C# %s.%s: no such value in aerial.h" % (cs_enum, m))
    assert not problems, "\n".join(problems)


# ------------------------------------------------------------------------------------------------
# Shaders
# ------------------------------------------------------------------------------------------------
def shader_defines(path):
    text = open(path, encoding="utf-8").read()
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    text = re.sub(r"//[^\n]*", "", text)
    out = []
    for m in re.finditer(r"^\s*#\s*define\s+(AERIAL_\w+)(?:[ \t]+([^\n]*))?$", text, flags=re.M):
        out.append((m.group(1), (m.group(2) or "").strip()))
    return out


@pytest.mark.parametrize("path", SHADERS, ids=[os.path.relpath(p, REPO) for p in SHADERS])
def test_shader_constants_equal_the_header(model, path):
    """Every AERIAL_* value a shader include defines equals the header's; a header enum the shader
    mirrors in part is mirrored whole (a LUT layout added to aerial.h must reach the shaders)."""
    consts = header_model.constants(model)
    problems, seen = [], {}
    for name, body in shader_defines(path):
        if name in SHADER_OWN_MACROS or name.endswith("_INCLUDED"):
            continue
        if name not in consts:
            problems.append("%s: #define %s %s is not a header value (nor a shader-own macro)"
                            % (os.path.basename(path), name, body))
            continue
        v = header_model._int_literal(body)
        if v is None or v != consts[name] or isinstance(v, float) != isinstance(consts[name], float):
            problems.append("%s: #define %s %s, header %r" % (os.path.basename(path), name, body, consts[name]))
        seen[name] = v
    assert seen, "%s mirrors no header value" % path
    for e in model["enums"]:
        names = [c["name"] for c in e["constants"]]
        if any(n in seen for n in names):
            missing = [n for n in names if n not in seen]
            if missing:
                problems.append("%s mirrors %s in part: missing %s" % (os.path.basename(path), e["typedef"], missing))
    assert not problems, "\n".join(problems)


def test_the_model_sees_every_declaration(model):
    """The model itself: every `AERIAL_API` function, `typedef struct`/`enum` and `#define AERIAL_`
    that a plain text scan of the header finds is in the model (clang output understood)."""
    text = re.sub(r"/\*.*?\*/", "", open(header_model.HEADER, encoding="utf-8").read(), flags=re.S)
    fns = set(re.findall(r"AERIAL_API\s+[\w\s\*]+?\b(aerial_\w+)\s*\(", text))
    assert fns == {f["name"] for f in model["functions"]}
    structs = set(re.findall(r"typedef struct (aerial_\w+) \{", text))
    assert structs == {s["name"] for s in model["structs"]}
    enums = set(re.findall(r"typedef enum (aerial_\w+) \{", text))
    assert enums == {e["name"] for e in model["enums"]}
    macros = set(re.findall(r"#define (AERIAL_\w+)\s+[0-9]", text))
    assert macros <= set(model["macros"])
    for s in model["structs"]:
        assert all("offset" in f and "size" in f for f in s["fields"]), s["name"]
