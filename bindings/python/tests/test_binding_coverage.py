"""The binding covers the whole public header: every AERIAL_API function of aerial.h has a
ctypes prototype (Python) and a DllImport (C#), and the struct layouts agree with the library's
own struct_size values."""

import ctypes
import os
import re

import pytest

import aerial
from aerial import _native as N
from support import REPO, require_exports

HEADER = os.path.join(REPO, "capi", "include", "aerial", "aerial.h")
CSHARP = os.path.join(REPO, "bindings", "csharp", "Runtime", "Native", "AerialNative.cs")


def header_functions():
    text = open(HEADER, encoding="utf-8").read()
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    return sorted(set(re.findall(r"AERIAL_API\s+[\w\s\*]+?\b(aerial_\w+)\s*\(", text)))


def test_every_header_function_has_a_python_prototype():
    fns = header_functions()
    assert len(fns) > 60
    missing = [f for f in fns if f not in N.PROTOTYPES]
    extra = [f for f in N.PROTOTYPES if f not in fns]
    assert not missing, "no ctypes prototype for: %s" % missing
    assert not extra, "prototypes for functions not in aerial.h: %s" % extra


def test_every_header_function_has_a_csharp_dllimport():
    text = open(CSHARP, encoding="utf-8").read()
    declared = set(re.findall(r"static extern \S+ (aerial_\w+)\(", text))
    declared |= set(re.findall(r'EntryPoint = "(aerial_\w+)"', text))
    missing = [f for f in header_functions() if f not in declared]
    assert not missing, "no DllImport for: %s" % missing


def header_structs():
    text = open(HEADER, encoding="utf-8").read()
    return sorted(set(re.findall(r"typedef struct (aerial_\w+) \{", text)))


# The C# layout test's field list (sizeof/offsetof of every field of every struct) is no longer a
# hand-written list in bindings/csharp-tools/reference.c: tests/abi/header_model.py derives it from
# clang's AST of aerial.h (checked in test_header_bindings.py and by the NUnit layout test).


def test_exported_symbols_are_declared():
    """Every function of the header is exported by the loaded libaerial (a dropped export fails,
    naming it). The other direction, exports absent from the header, is check_exports.cmake's."""
    fns = header_functions()
    assert len(fns) > 60
    missing = [name for name in fns if not aerial.has_symbol(name)]
    assert not missing, "header functions libaerial does not export: %s" % missing


STRUCTS = [
    ("aerial_atmosphere_defaults", N.Atmosphere_c),
    ("aerial_context_options_defaults", N.ContextOptions_c),
    ("aerial_lut_desc_defaults", N.LutDesc_c),
    ("aerial_projection_defaults", N.Projection_c),
    ("aerial_sun_query_defaults", N.SunQuery_c),
    ("aerial_estimate_options_defaults", N.EstimateOptions_c),
    ("aerial_estimate_result_defaults", N.EstimateResult_c),
    ("aerial_tracker_options_defaults", N.TrackerOptions_c),
    ("aerial_tracker_result_defaults", N.TrackerResult_c),
    ("aerial_sky_render_desc_defaults", N.SkyRenderDesc_c),
    ("aerial_render_options_defaults", N.RenderOptions_c),
    ("aerial_render_report_defaults", N.RenderReport_c),
    ("aerial_image_save_options_defaults", N.ImageSaveOptions_c),
    ("aerial_sun_fit_options_defaults", N.SunFitOptions_c),
    ("aerial_sun_fit_result_defaults", N.SunFitResult_c),
    ("aerial_sky_mask_options_defaults", N.SkyMaskOptions_c),
]


def header_struct_fields(name):
    """Field names of `typedef struct name { … } name;` in header order."""
    text = re.sub(r"/\*.*?\*/", "", open(HEADER, encoding="utf-8").read(), flags=re.S)
    m = re.search(r"typedef struct %s \{(.*?)\} %s;" % (name, name), text, flags=re.S)
    assert m, name
    out = []
    for decl in m.group(1).split(";"):
        decl = decl.strip()
        if decl:
            out.append(re.match(r".*?(\w+)\s*(\[[^\]]*\])?$", decl, flags=re.S).group(1))
    return out


CTYPES_MIRRORS = {
    "aerial_atmosphere": N.Atmosphere_c, "aerial_direction": N.Direction_c,
    "aerial_context_options": N.ContextOptions_c, "aerial_camera_info": N.CameraInfo_c,
    "aerial_lut_desc": N.LutDesc_c, "aerial_image_view": N.ImageView_c,
    "aerial_projection": N.Projection_c, "aerial_sun_query": N.SunQuery_c,
    "aerial_sun_position": N.SunPosition_c, "aerial_estimate_options": N.EstimateOptions_c,
    "aerial_estimate_result": N.EstimateResult_c, "aerial_tracker_options": N.TrackerOptions_c,
    "aerial_tracker_result": N.TrackerResult_c, "aerial_sky_render_desc": N.SkyRenderDesc_c,
    "aerial_render_options": N.RenderOptions_c, "aerial_render_report": N.RenderReport_c,
    "aerial_image_save_options": N.ImageSaveOptions_c, "aerial_sun_fix": N.SunFix_c,
    "aerial_sun_fit_options": N.SunFitOptions_c, "aerial_sun_fit_result": N.SunFitResult_c,
    "aerial_camera_profile_info": N.CameraProfileInfo_c,
    "aerial_sky_mask_options": N.SkyMaskOptions_c,
}


def test_every_header_struct_has_a_ctypes_mirror_in_header_order():
    assert sorted(CTYPES_MIRRORS) == header_structs()
    for name, struct in CTYPES_MIRRORS.items():
        assert [f for f, _ in struct._fields_] == header_struct_fields(name), name


@pytest.mark.parametrize("fn,struct", STRUCTS, ids=[s[0] for s in STRUCTS])
def test_struct_size_matches_library(fn, struct):
    """*_defaults() sets struct_size = sizeof(the C struct): equal to the ctypes size, so the
    ctypes layout has every field of the header (an appended field would show here)."""
    require_exports(fn)  # a missing export fails, naming it
    s = struct()
    s.struct_size = 0
    status = N.LIB.function(fn)(ctypes.byref(s))
    assert status == 0, aerial.last_error()
    assert s.struct_size == ctypes.sizeof(struct)


def test_image_views_do_not_copy():
    """C-contiguous arrays and row crops are viewed in place; other layouts are copied for inputs
    and refused for outputs."""
    import numpy as np
    from aerial.images import View
    a = np.zeros((10, 12, 3), np.float32)
    v = View(a, "a")
    assert v.c.data == a.ctypes.data and v.c.stride_bytes == 12 * 3 * 4
    assert (v.c.width, v.c.height, v.c.format) == (12, 10, N.PIXEL_FORMAT_RGB32F)
    crop = a[2:7, 3:9]
    v = View(crop, "crop", writable=True)
    assert v.c.data == crop.ctypes.data and v.c.stride_bytes == 12 * 3 * 4
    t = np.zeros((12, 10, 3), np.float32).transpose(1, 0, 2)  # pixels not contiguous in a row
    assert View(t, "t").c.data != t.ctypes.data
    with pytest.raises(aerial.InvalidArgumentError, match="contiguous"):
        View(t, "t", writable=True)
    d = np.zeros((4, 5), np.float32)
    assert View(d, "depth").c.format == N.PIXEL_FORMAT_R32F
    u = np.zeros((4, 5, 4), np.uint8)
    vu = View(u, "u")
    assert vu.c.format == N.PIXEL_FORMAT_RGBA8 and vu.c.transfer == N.TRANSFER_FUNCTION_SRGB
