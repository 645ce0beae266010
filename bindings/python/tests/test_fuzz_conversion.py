"""Fuzz of the Python conversion layer: arrays, ints, strings and
options of every kind go through the binding's conversions; the binding must never crash and
every error must be one of the package's error types or a TypeError/ValueError/OverflowError.
A fixed, derandomized budget keeps it a few seconds in CI."""

import numpy as np
import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

import aerial  # noqa: E402

FUZZ = settings(max_examples=200, deadline=None, derandomize=True, database=None,
                suppress_health_check=list(HealthCheck))

ALLOWED = (aerial.AerialError, TypeError, ValueError, OverflowError)

ints = st.one_of(st.integers(-3, 70), st.integers(-(2**70), 2**70),
                 st.sampled_from([2**31 - 1, 2**31, -(2**31), -(2**31) - 1, 2**32 + 256, 2**63,
                                  2**64]))
floats = st.one_of(st.floats(allow_nan=True, allow_infinity=True),
                   st.sampled_from([0.0, -0.0, 1e-300, 1e-45, 3.4e38, 1e39, 1.7e308]))
numbers = st.one_of(ints, floats, st.none(), st.booleans(), st.text(max_size=3))
dtypes = st.sampled_from([np.uint8, np.float32, np.float64, np.int32, np.float16, np.int8])
shapes = st.one_of(st.tuples(st.integers(0, 5), st.integers(0, 5)),
                   st.tuples(st.integers(0, 5), st.integers(0, 5), st.integers(0, 5)),
                   st.tuples(st.integers(0, 4)))


@st.composite
def arrays(draw):
    shape = draw(shapes)
    a = np.zeros(shape, dtype=draw(dtypes))
    if a.size:
        a.flat[:] = draw(st.sampled_from([0, 1, 7, 100]))
    kind = draw(st.sampled_from(["plain", "readonly", "fortran", "strided", "bytes", "list"]))
    if kind == "readonly":
        a.flags.writeable = False
    elif kind == "fortran":
        a = np.asfortranarray(a)
    elif kind == "strided" and a.ndim >= 2 and a.shape[1] > 1:
        a = a[:, ::2]
    elif kind == "bytes":
        return a.tobytes()
    elif kind == "list":
        return a.tolist()
    return a


def _guard(fn, *args, **kw):
    try:
        fn(*args, **kw)
    except ALLOWED:
        pass


@FUZZ
@given(img=arrays(), depth=arrays(), out=st.one_of(st.none(), arrays()),
       op=st.sampled_from(["apply", "remove", "transfer"]), t=numbers, floor=numbers,
       air=st.one_of(numbers, st.lists(floats, max_size=4)))
def test_render_conversions(img, depth, out, op, t, floor, air):
    if op == "apply":
        _guard(aerial.apply, img, depth, turbidity=t, airlight_rgb=air, out=out)
    elif op == "remove":
        _guard(aerial.remove, img, depth, turbidity=t, remove_gamma_floor=floor, out=out)
    else:
        _guard(aerial.transfer, img, depth, t, 3.0, from_airlight_rgb=air, out=out)


@FUZZ
@given(width=ints, height=ints, layout=st.one_of(ints, st.sampled_from(
    ["distance", "distance-turbidity", "distance-elevation", "x\0y", ""])),
       half=st.booleans(), out=st.one_of(st.none(), arrays()), t=numbers)
def test_lut_conversions(width, height, layout, half, out, t):
    if isinstance(width, int) and abs(width) > 4096:  # keep the work bounded: big sizes are
        width = width  # only checked, never filled (the buffer cannot be allocated)
        out = np.zeros((1, 1, 4), np.float32)
    if isinstance(height, int) and abs(height) > 4096:
        out = np.zeros((1, 1, 4), np.float32)
    _guard(aerial.lut, width=width, height=height, layout=layout, half=half, out=out,
           turbidity=t)
    _guard(aerial.lut_size_bytes, width=width, height=height, layout=layout)


@FUZZ
@given(options=st.dictionaries(st.sampled_from(
    ["sample_count", "seed", "robust_mode", "ransac_iterations", "ransac_threshold",
     "refine_sun", "saturation_level", "dark_level", "turbidity_min", "turbidity_max",
     "sky_model"]), numbers, max_size=4), sky=arrays(), sun=st.lists(floats, min_size=2,
                                                                      max_size=2))
def test_estimate_conversions(options, sky, sun):
    if isinstance(options.get("sample_count"), int) and options["sample_count"] > 2000:
        options["sample_count"] = 2000
    _guard(aerial.estimate_turbidity, sky, tuple(sun), **options)


@FUZZ
@given(options=st.dictionaries(st.sampled_from(
    ["process_noise_per_sqrt_s", "measurement_sigma_min", "probe_count", "max_skip_s",
     "reset_sigma", "model"]), numbers, max_size=3))
def test_tracker_option_conversions(options):
    _guard(aerial.tracker_options, **options)


@FUZZ
@given(text=st.one_of(st.text(max_size=20), st.binary(max_size=20), ints, st.none()))
def test_string_conversions(text):
    _guard(aerial.parse_utc, text)
    _guard(aerial.model_from_name, text)
    _guard(aerial.projection_from_name, text)
    _guard(aerial.image_load, text)


@FUZZ
@given(width=ints, height=ints, kind=st.one_of(ints, st.sampled_from(
    ["equirectangular", "fisheye-equidistant", "nope"])), fov=numbers)
def test_projection_conversions(width, height, kind, fov):
    def go():
        p = aerial.Projection(kind=kind, width=width, height=height, fov_rad=fov)
        p.pixel_to_direction(0.5, 0.5)
    _guard(go)
