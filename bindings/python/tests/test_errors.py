"""Bad input raises the status's exception, with aerial_last_error()'s message naming the argument.

Most cases go through the Pythonic API (which forwards NULL/None to the library rather than
catching it itself); the raw NULL cases call the C functions through ctypes directly.
"""

import ctypes
import math

import numpy as np
import pytest

import aerial
from aerial import _native as N
from support import requires

CTX = ("aerial_context_create",)


def _raises(exc, pattern, fn, *args, **kw):
    with pytest.raises(exc) as info:
        fn(*args, **kw)
    e = info.value
    assert isinstance(e, aerial.AerialError)
    assert e.message, "empty aerial_last_error()"
    import re
    assert re.search(pattern, e.message, re.IGNORECASE), \
        "message %r does not name %r" % (e.message, pattern)
    return e


@pytest.fixture
def ctx():
    with aerial.Context() as c:
        yield c


def test_import_works_and_missing_symbols_fail_at_call_time(monkeypatch):
    """A function the library lacks raises SymbolNotAvailableError when called, not at import."""
    monkeypatch.setitem(N.PROTOTYPES, "aerial_not_a_real_function", (ctypes.c_int, []))
    assert not aerial.has_symbol("aerial_not_a_real_function")
    with pytest.raises(aerial.SymbolNotAvailableError, match="aerial_not_a_real_function"):
        N.call("aerial_not_a_real_function")
    assert issubclass(aerial.SymbolNotAvailableError, NotImplementedError)


def test_status_names_and_classes():
    for status, cls in [(1, aerial.InvalidArgumentError), (2, aerial.OutOfDomainError),
                        (3, aerial.BufferTooSmallError), (4, aerial.AerialIOError),
                        (5, aerial.ParseError), (6, aerial.NotFoundError), (7, aerial.NoDataError),
                        (8, aerial.NotConvergedError), (9, aerial.UnsupportedError),
                        (10, aerial.OutOfMemoryError), (11, aerial.InternalError)]:
        e = aerial.errors.from_status(status, "msg")
        assert type(e) is cls and e.status == status
        if aerial.has_symbol("aerial_status_name"):
            assert aerial.status_name(status) == e.status_name
    if aerial.has_symbol("aerial_status_name"):
        assert aerial.status_name(12345) == "AERIAL_STATUS_UNKNOWN"
    assert issubclass(aerial.AerialIOError, OSError)


@requires(*CTX, "aerial_context_set_camera")
def test_unknown_camera(ctx):
    e = _raises(aerial.NotFoundError, "no-such-camera", ctx.set_camera, "no-such-camera")
    assert e.status == 6 and e.function == "aerial_context_set_camera"
    assert aerial.last_error() == e.message  # still the thread's last error


@requires(*CTX, "aerial_context_set_camera")
def test_null_camera_name(ctx):
    _raises(aerial.InvalidArgumentError, "name", ctx.set_camera, None)


@requires(*CTX, "aerial_attenuation_compute")
def test_attenuation_bad_distances(ctx):
    _raises(aerial.InvalidArgumentError, "distance", aerial.attenuation, [10.0, math.nan],
            turbidity=2.0, context=ctx)
    _raises(aerial.InvalidArgumentError, "distance", aerial.attenuation, [math.inf], context=ctx)
    _raises((aerial.InvalidArgumentError, aerial.OutOfDomainError), "distance",
            aerial.attenuation, [-1.0], context=ctx)
    _raises(aerial.InvalidArgumentError, "distance", aerial.attenuation, None, context=ctx)


@requires(*CTX, "aerial_attenuation_compute")
def test_attenuation_bad_turbidity(ctx):
    _raises(aerial.OutOfDomainError, "turbidity", aerial.attenuation, [1.0], turbidity=0.99,
            context=ctx)
    _raises(aerial.InvalidArgumentError, "turbidity", aerial.attenuation, [1.0],
            turbidity=math.nan, context=ctx)
    _raises((aerial.InvalidArgumentError, aerial.OutOfDomainError), "elevation",
            aerial.attenuation, [1.0], elevation_rad=2.0, context=ctx)


@requires("aerial_scattering_model_from_name")
def test_unknown_model():
    _raises(aerial.NotFoundError, "mars", aerial.model_from_name, "mars")
    _raises(aerial.NotFoundError, "mars", aerial.scattering_coefficients, 550.0, model="mars")


@requires("aerial_atmosphere_scattering_coefficients")
def test_bad_wavelength_and_height():
    _raises((aerial.InvalidArgumentError, aerial.OutOfDomainError), "wavelength",
            aerial.scattering_coefficients, 1500.0)
    _raises(aerial.InvalidArgumentError, "wavelength", aerial.scattering_coefficients, math.nan)
    _raises((aerial.InvalidArgumentError, aerial.OutOfDomainError), "height",
            aerial.scattering_coefficients, 550.0, observer_height_m=1e6)


@requires(*CTX, "aerial_context_load_camera_csv")
def test_camera_csv_errors(ctx, tmp_path):
    missing = tmp_path / "missing.csv"
    _raises(aerial.AerialIOError, "missing.csv", ctx.load_camera_csv, str(missing))
    bad = tmp_path / "bad.csv"
    bad.write_text("wavelength_nm,r,g,b\n400,0.1,0.2,0.3\n410,0.1,oops,0.3\n")
    _raises(aerial.ParseError, "bad.csv|line|oops", ctx.load_camera_csv, str(bad))
    short = tmp_path / "short.csv"
    short.write_text("# comment\nwavelength_nm,r,g\n400,0.1,0.2\n")
    _raises(aerial.ParseError, "short.csv|header|column|b", ctx.load_camera_csv, str(short))
    # a good CSV loads and renames the camera
    good = tmp_path / "good.csv"
    wl = np.arange(380, 781, 10)
    good.write_text("# test\nWavelength_nm,R,G,B\n" + "".join(
        "%d,%g,%g,%g\n" % (w, 1.0, 0.5, 0.25) for w in wl))
    ctx.load_camera_csv(str(good))
    assert "good.csv" in ctx.camera


@requires(*CTX, "aerial_context_set_camera_sensitivity")
def test_camera_sensitivity_errors(ctx):
    wl = np.array([400.0, 500.0, 600.0])
    _raises(aerial.InvalidArgumentError, "wavelength", ctx.set_camera_sensitivity,
            [400.0, 400.0, 600.0], np.ones((3, 3)))
    _raises(aerial.InvalidArgumentError, "rgb", ctx.set_camera_sensitivity, wl,
            [[1, 1, 1], [1, -1, 1], [1, 1, 1]])
    _raises(aerial.InvalidArgumentError, "rgb", ctx.set_camera_sensitivity, wl,
            [[1, 1, 1], [1, math.nan, 1], [1, 1, 1]])


@requires(*CTX, "aerial_lut_fill", "aerial_lut_size_bytes")
def test_lut_buffer_too_small(ctx):
    need = aerial.lut_size_bytes(width=64)
    assert need == 64 * 1 * 4 * 4
    small = np.empty((1, 63, 4), dtype=np.float32)
    _raises(aerial.BufferTooSmallError, "capacity", aerial.lut, width=64, out=small, context=ctx)
    _raises(aerial.InvalidArgumentError, "width", aerial.lut, width=1, context=ctx)
    _raises(aerial.InvalidArgumentError, "max_distance", aerial.lut, max_distance_m=-5.0,
            context=ctx)


@requires(*CTX, "aerial_context_camera_name")
def test_camera_name_buffer_too_small(ctx):
    buf = ctypes.create_string_buffer(2)
    status = N.LIB.function("aerial_context_camera_name")(ctx.handle, buf, 2)
    assert status == 3, aerial.last_error()
    assert "capacity" in aerial.last_error()


@requires("aerial_attenuation_compute", "aerial_atmosphere_defaults")
def test_raw_null_pointers():
    atm = N.defaults(N.Atmosphere_c, "aerial_atmosphere_defaults")
    d = (ctypes.c_double * 1)(100.0)
    out = (ctypes.c_double * 3)()
    fn = N.LIB.function("aerial_attenuation_compute")
    assert fn(None, ctypes.byref(atm), 0.0, d, 1, out) == 1
    assert "context" in aerial.last_error()
    with aerial.Context() as ctx:
        assert fn(ctx.handle, None, 0.0, d, 1, out) == 1
        assert "atmosphere" in aerial.last_error()
        assert fn(ctx.handle, ctypes.byref(atm), 0.0, d, 1, None) == 1
        assert "gamma" in aerial.last_error()
        assert fn(ctx.handle, ctypes.byref(atm), 0.0, d, -1, out) == 1
        assert "count" in aerial.last_error()
        atm.struct_size = 0
        assert fn(ctx.handle, ctypes.byref(atm), 0.0, d, 1, out) == 1
        assert "struct_size" in aerial.last_error()


@requires("aerial_context_create")
def test_context_options_checked():
    _raises(aerial.InvalidArgumentError, "wavelength_step", aerial.Context, wavelength_step_nm=7.0)
    _raises(aerial.InvalidArgumentError, "wavelength_step", aerial.Context,
            wavelength_step_nm=math.nan)
    c = aerial.Context()
    c.close()
    c.close()  # idempotent
    with pytest.raises(aerial.InvalidArgumentError, match="close"):
        c.set_camera("srgb")


@requires(*CTX, "aerial_lut_write_exr", "aerial_lut_fill")
def test_unwritable_exr(ctx, tmp_path):
    t = aerial.lut(width=16, context=ctx)
    _raises(aerial.AerialIOError, "nonexistent-dir", aerial.lut_write_exr,
            str(tmp_path / "nonexistent-dir" / "x.exr"), t, width=16)


@requires("aerial_image_load")
def test_image_load_errors(tmp_path):
    _raises(aerial.AerialIOError, "nothing.png", aerial.image_load, str(tmp_path / "nothing.png"))
    p = tmp_path / "truncated.png"
    p.write_bytes(b"\x89PNG\r\n\x1a\n\x00\x00")
    _raises((aerial.AerialIOError, aerial.ParseError), "truncated.png", aerial.image_load, str(p))


@requires(*CTX, "aerial_render_apply")
def test_apply_bad_images(ctx):
    img = np.zeros((8, 8, 3), dtype=np.float32)
    depth = np.ones((8, 9), dtype=np.float32)
    _raises(aerial.InvalidArgumentError, "depth|size", aerial.apply, img, depth, context=ctx)
    depth = np.ones((8, 8), dtype=np.float32)
    depth[3, 3] = math.nan
    _raises(aerial.InvalidArgumentError, "depth", aerial.apply, img, depth, context=ctx)
    depth[3, 3] = -2.0
    _raises(aerial.InvalidArgumentError, "depth", aerial.apply, img, depth, context=ctx)
    # binding-side: a dtype or shape that cannot be an image never reaches the library (float64
    # converts to float32: see test_conversion.py)
    with pytest.raises(aerial.InvalidArgumentError, match="image"):
        aerial.apply(np.zeros((8, 8, 3), np.complex64), np.ones((8, 8), np.float32), context=ctx)
    with pytest.raises(aerial.InvalidArgumentError, match="image"):
        aerial.apply(np.zeros((8, 8, 2), np.float64), np.ones((8, 8), np.float32), context=ctx)


@requires("aerial_turbidity_estimate", "aerial_projection_defaults",
          "aerial_estimate_options_defaults")
def test_estimate_bad_input():
    black = np.zeros((64, 64, 3), dtype=np.uint8)
    _raises(aerial.NoDataError, "sky|sample|pixel", aerial.estimate_turbidity, black,
            (0.5, 3.0))
    sky = np.full((64, 64, 3), 120, dtype=np.uint8)
    _raises(aerial.OutOfDomainError, "sun|horizon|zenith", aerial.estimate_turbidity, sky,
            (math.radians(100.0), 0.0))
    _raises((aerial.InvalidArgumentError, aerial.OutOfDomainError), "sample_count",
            aerial.estimate_turbidity, sky, (0.5, 0.0), sample_count=0)


@requires("aerial_capture_available", "aerial_capture_camera_count", "aerial_capture_frame")
def test_capture_statuses():
    """Without libcamera: UNSUPPORTED; with it but no camera: count 0 and a bad index fails."""
    if not aerial.capture_available():
        _raises(aerial.UnsupportedError, "libcamera", aerial.capture_cameras)
        _raises(aerial.UnsupportedError, "libcamera", aerial.capture_frame, 0, 100)
    else:
        ids = aerial.capture_cameras()
        with pytest.raises((aerial.InvalidArgumentError, aerial.NotFoundError,
                            aerial.OutOfDomainError)):
            aerial.capture_frame(len(ids), 100)
