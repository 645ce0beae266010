"""The header's "Default X" comments checked against what the library's *_defaults() write.

The ABI defaults come from core's option structs (capi/src copies them, nothing is retyped there);
the comments in aerial.h are documentation of those values. Each struct field's trailing comment is
read from clang's AST of the header (tests/abi/header_model.py, field "comment"), its
`Default <value>` parsed, the struct's aerial_<name>_defaults() called through ctypes on a buffer of
the C compiler's sizeof, and the field read at the C compiler's offset (not through the Python
binding's ctypes mirrors). A comment that drifts from the library fails; a `Default` this parser
does not understand fails too (extend header_model.py's VALUE_WORDS or parse_default, don't
let it pass).

Values understood: numbers with optional `°` (degrees → radians), `π`, `a/b`, `a^b`; `(a,b,c)`
for arrays; `identity` for a 3×3 array; `zenith A°, azimuth B°` for an aerial_direction; an
enumerator or macro by its full name (AERIAL_SCATTERING_MODEL_MORALES2014), by its suffix in the field's
enum (MORALES2014, AUTO) or by its lower-case spelling (fisheye-equidistant); named vectors in
VALUE_WORDS. `AERIAL_CHECK_HEADER=/path/aerial.h` checks a copy of the header (docs/abi_checks.md).
"""

import ctypes
import math
import os
import struct
import sys

import pytest

from aerial import _native
from support import REPO

sys.path.insert(0, os.path.join(REPO, "tests", "abi"))
import header_model  # noqa: E402

SCALARS = {"double": "d", "float": "f", "int32_t": "i", "uint32_t": "I", "int64_t": "q",
           "uint64_t": "Q", "int": "i"}


@pytest.fixture(scope="module")
def model():
    try:
        return header_model.load_model()
    except header_model.ModelError as e:
        pytest.fail("header model: %s" % e)


def read_field(buf, field, model):
    """The field's value in the buffer, at the C compiler's offset."""
    spec = header_model.parse_type(field["type"])
    if spec["pointers"]:
        return None  # pointers have no numeric default in the comments
    if spec["base"] == "aerial_direction":
        return struct.unpack_from("<2d", buf, field["offset"])
    if spec["base"] in SCALARS:
        code = SCALARS[spec["base"]]
    elif header_model.enum_of(field["type"], model) is not None:
        code = "i"
    else:
        return None
    count = 1
    for d in spec["array"]:
        count *= d
    values = struct.unpack_from("<%d%s" % (count, code), buf, field["offset"])
    return values if spec["array"] else values[0]


def call_defaults(lib, s):
    fn = getattr(lib, s["name"] + "_defaults")
    fn.restype = ctypes.c_int
    fn.argtypes = [ctypes.c_void_p]
    buf = (ctypes.c_ubyte * s["size"])()
    assert fn(buf) == 0, "%s_defaults failed" % s["name"]
    return bytes(buf)


def test_comments_are_found(model):
    found = header_model.documented_defaults(model)
    structs = {s["name"] for s, _, _, _ in found}
    # every extensible struct with an aerial_*_defaults() that documents defaults is covered: the
    # input structs (outputs' defaults are zeros and say nothing)
    assert len(found) >= 60, len(found)
    for name in ("aerial_atmosphere", "aerial_context_options", "aerial_lut_desc",
                 "aerial_projection", "aerial_sun_query", "aerial_estimate_options",
                 "aerial_tracker_options", "aerial_sky_render_desc", "aerial_render_options"):
        assert name in structs, name


def test_header_default_comments_match_the_library(model):
    lib = ctypes.CDLL(_native.library_path())
    functions = {f["name"] for f in model["functions"]}
    bad, buffers = [], {}
    for s, f, text, want in header_model.documented_defaults(model):
        where = "%s.%s (comment: Default %s)" % (s["name"], f["name"], " ".join(text.split())[:40])
        if s["name"] + "_defaults" not in functions:
            bad.append("%s: the struct has no %s_defaults()" % (where, s["name"]))
            continue
        if want is None:
            bad.append("%s: the comment's value is not understood by this test" % where)
            continue
        if s["name"] not in buffers:
            buffers[s["name"]] = call_defaults(lib, s)
        got = read_field(buffers[s["name"]], f, model)
        if got is None:
            bad.append("%s: field type %s not read by this test" % (where, f["type"]))
            continue
        g = got if isinstance(got, tuple) else (got,)
        w = want if isinstance(want, tuple) else (want,)
        if len(w) == 1 and len(g) > 1:
            w = w * len(g)  # "Default 0" for an array: every element
        same = len(g) == len(w) and all(
            (a == b) if isinstance(a, int) and float(b).is_integer() else
            math.isclose(a, b, rel_tol=1e-12, abs_tol=1e-300) for a, b in zip(g, w))
        if not same:
            bad.append("%s: the header says %r, %s_defaults() writes %r" % (where, want, s["name"],
                                                                           got))
    assert not bad, "header Default comments vs the library:\n  " + "\n  ".join(bad)
