"""The camera fields of the ABI through the binding, checked by what the library does with them:
the response exponent (response=, response_exponent=, the result's p, its σ and corr(T, p)), the
parts of σ_T, the sun-mismatch ratio, the flags RESPONSE_FITTED / NOT_SEPARABLE / NEAR_BOUND /
SUN_MISMATCH and their warnings, and the projection's centre offset, image-circle radius, radial
polynomial, pinhole kind and mirror. A field mirrored at the wrong place or under the wrong name
changes these values, which the layout check alone (test_header_bindings.py) would not see for
two fields of one type swapped."""

import math
import warnings

import numpy as np
import pytest

import aerial
from aerial import _native as N
from support import requires

SUN = (math.radians(40.0), math.radians(135.0))
T_TRUE = 3.0
SIZE = 256
SAMPLES = 1000
EST = ("aerial_turbidity_estimate", "aerial_sky_render", "aerial_estimate_options_defaults",
       "aerial_estimate_result_defaults")
PROJ = ("aerial_projection_defaults", "aerial_projection_pixel_to_direction",
        "aerial_projection_direction_to_pixel")

# A fitted exponent on these 8-bit frames is biased by the 8-bit steps and the clip at 255: up to
# 1.7 % of the p the frame was encoded with (p = 0.45); 3 % bounds that with a margin.
P_REL_TOL = 0.03
# T fitted with the right response on the rendered Preetham sky of T = 3 (8-bit, p = 0.45 or 0.6)
# is off by up to 1.5 % for the same reason; 2 % bounds it.
T_REL_TOL = 0.02
# A wrong response exponent held (p = 1 on a p = 0.45 frame) moves T by far more than that.
T_WRONG_RESPONSE_MIN_ERROR = 1.0
# pixel → direction → pixel in double arithmetic
ROUND_TRIP_PX = 1e-9


def linear_sky():
    return aerial.sky_render(SIZE, SIZE, turbidity=T_TRUE, sun=SUN, dtype=np.float32)


def tone_curved(p):
    """An 8-bit sRGB frame whose decoded values are (luminance / max)^p: a camera's tone curve."""
    lin = linear_sky()
    return np.round(np.clip(aerial.linear_to_srgb((lin / lin.max()) ** p), 0, 1) * 255) \
        .astype(np.uint8)


def quiet_estimate(frame, sun=SUN, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", aerial.PoorFitWarning)
        return aerial.estimate_turbidity(frame, sun, sample_count=SAMPLES, **kw)


# ------------------------------------------------------------------------------------------------
# Options
# ------------------------------------------------------------------------------------------------
@requires("aerial_estimate_options_defaults")
def test_response_options_defaults_and_names():
    o = aerial.estimate_options()
    assert o.response_mode == N.RESPONSE_MODE_AUTO == 0 and o.response_exponent == 1.0
    # the field before the appended block keeps its value (an offset check beyond the size)
    assert o.poor_fit_sun_moved_rad == pytest.approx(math.radians(20.0))
    for name, value in (("auto", 0), ("held", 1), ("fit", 2), ("fit-exponent", 2), ("FIT", 2),
                        (1, 1)):
        assert aerial.estimate_options(response=name).response_mode == value
    assert aerial.estimate_options(response_exponent=0.5).response_exponent == 0.5
    with pytest.raises(aerial.InvalidArgumentError, match="response = 'linear'"):
        aerial.estimate_options(response="linear")
    with pytest.raises(TypeError, match="did you mean 'response'"):
        aerial.estimate_options(respons="fit")


@requires(*EST)
def test_an_unknown_response_mode_is_refused_by_the_library_naming_the_field():
    with pytest.raises(aerial.InvalidArgumentError, match="response_mode"):
        aerial.estimate_turbidity(linear_sky(), SUN, response=7)


# ------------------------------------------------------------------------------------------------
# The response exponent
# ------------------------------------------------------------------------------------------------
@requires(*EST)
def test_library_rendered_8bit_sky_fits_a_linear_response():
    frame = aerial.sky_render(SIZE, SIZE, turbidity=T_TRUE, sun=SUN, dtype=np.uint8)
    r = quiet_estimate(frame, response="fit")
    assert r.flags & aerial.ESTIMATE_RESPONSE_FITTED and r.response_fitted
    assert r.response_exponent == pytest.approx(1.0, rel=P_REL_TOL)
    assert 0 < r.response_exponent_sigma < 0.01
    assert 0 < abs(r.turbidity_response_correlation) <= aerial.RESPONSE_SEPARABLE_CORRELATION
    assert r.turbidity == pytest.approx(T_TRUE, rel=T_REL_TOL)
    assert r.options["response"] == "fit"
    # auto fits p on an 8-bit frame, and holds it on a float one
    assert quiet_estimate(frame).response_fitted
    held = quiet_estimate(linear_sky())
    assert not held.response_fitted and held.response_exponent == 1.0
    assert held.response_exponent_sigma == 0.0 and held.turbidity_response_correlation == 0.0


@requires(*EST)
@pytest.mark.parametrize("p", [0.45, 0.6])
def test_a_tone_curve_exponent_is_fitted_with_t(p):
    r = quiet_estimate(tone_curved(p), response="fit")
    assert r.response_fitted and r.response_exponent == pytest.approx(p, rel=P_REL_TOL)
    assert r.turbidity == pytest.approx(T_TRUE, rel=T_REL_TOL)
    assert not r.poor_fit, r.warnings


@requires(*EST)
def test_a_held_response_exponent_reaches_the_fit():
    p = 0.45
    frame = tone_curved(p)
    right = quiet_estimate(frame, response="held", response_exponent=p)
    assert not right.response_fitted and right.response_exponent == p
    assert right.response_exponent_sigma == 0.0 and right.turbidity_response_correlation == 0.0
    assert right.turbidity == pytest.approx(T_TRUE, rel=T_REL_TOL)
    assert right.options["response"] == "held" and right.options["response_exponent"] == p
    wrong = quiet_estimate(frame, response="held")  # p = 1: the tone curve read as linear
    assert wrong.response_exponent == 1.0
    assert abs(wrong.turbidity - T_TRUE) > T_WRONG_RESPONSE_MIN_ERROR


@requires(*EST)
def test_turbidity_sigma_is_the_larger_of_its_parts():
    # held p = 1 on a p = 0.6 frame: model error, so the sector jackknife runs
    r = quiet_estimate(tone_curved(0.6), response="held")
    assert np.isfinite(r.turbidity_sigma_sky) and r.turbidity_sigma_fit > 0
    assert r.turbidity_sigma_sky != r.turbidity_sigma_fit
    assert r.turbidity_sigma == max(r.turbidity_sigma_fit, r.turbidity_sigma_sky)
    # a sky the model fits within its noise (the 8-bit steps): no jackknife, σ_T the curvature's
    ok = quiet_estimate(aerial.sky_render(SIZE, SIZE, turbidity=T_TRUE, sun=SUN, dtype=np.uint8),
                        response="fit")
    assert math.isnan(ok.turbidity_sigma_sky) and ok.turbidity_sigma == ok.turbidity_sigma_fit > 0
    assert ok.sun_mismatch_cost_ratio == 1.0


# ------------------------------------------------------------------------------------------------
# The new poor-fit flags and their warnings
# ------------------------------------------------------------------------------------------------
def _warned(frame, sun=SUN, **kw):
    with pytest.warns(aerial.PoorFitWarning) as record:
        r = aerial.estimate_turbidity(frame, sun, sample_count=SAMPLES, **kw)
    assert r.poor_fit and r.warnings
    (w,) = [x for x in record if issubclass(x.category, aerial.PoorFitWarning)]
    assert all(reason in str(w.message) for reason in r.warnings)
    assert not any(x.startswith("poor fit (flags") for x in r.warnings)  # every flag has a reason
    return r


@requires(*EST)
def test_not_separable_warns_with_the_exponent_and_correlation():
    mask = np.zeros((SIZE, SIZE), np.uint8)
    mask[20:60, 100:140] = 255  # a small patch of sky: T and p change it alike
    r = _warned(tone_curved(0.6), response="fit", sky_mask=mask)
    assert r.flags & aerial.ESTIMATE_NOT_SEPARABLE
    assert abs(r.turbidity_response_correlation) > aerial.RESPONSE_SEPARABLE_CORRELATION
    (w,) = [x for x in r.warnings if "cannot be told apart" in x]
    assert ("%.3f" % r.response_exponent) in w and ("%.2f" % r.turbidity_response_correlation) in w
    assert "response='held'" in w


@requires(*EST)
def test_near_bound_warns_with_sigma_and_range():
    r = _warned(tone_curved(0.6), response="held", turbidity_max=3.2)
    assert r.flags & aerial.ESTIMATE_NEAR_BOUND and not r.flags & aerial.ESTIMATE_AT_BOUND
    assert 3.2 - r.turbidity < r.turbidity_sigma
    (w,) = [x for x in r.warnings if "within one sigma" in x]
    assert ("%.3f" % r.turbidity_sigma) in w and "[1.7, 3.2]" in w


@requires(*EST)
def test_sun_mismatch_warns_with_the_cost_ratio():
    sky = aerial.sky_render(SIZE, SIZE, turbidity=4.0, sun=SUN, sky_model="hosek-wilkie",
                            dtype=np.float32)
    r = _warned(sky, (SUN[0], SUN[1] + math.pi))  # the sun given 180° off
    assert r.flags & aerial.ESTIMATE_SUN_MISMATCH
    assert r.sun_mismatch_cost_ratio < aerial.SUN_MISMATCH_COST_RATIO
    (w,) = [x for x in r.warnings if "another sun" in x]
    assert ("%.0f %%" % (100 * r.sun_mismatch_cost_ratio)) in w
    assert quiet_estimate(sky).sun_mismatch_cost_ratio == 1.0  # the right sun: no better one


@requires(*EST, "aerial_tracker_update")
def test_the_tracker_takes_the_response_options():
    p = 0.45
    with aerial.Tracker() as tracker, warnings.catch_warnings():
        warnings.simplefilter("ignore", aerial.PoorFitWarning)
        r = tracker.update(tone_curved(p), SUN, 0.0, response="held", response_exponent=p,
                           sample_count=SAMPLES)
    assert r.estimate is not None and r.estimate.response_exponent == p
    assert not r.estimate.response_fitted
    assert r.estimate.turbidity == pytest.approx(T_TRUE, rel=T_REL_TOL)


# ------------------------------------------------------------------------------------------------
# Projections
# ------------------------------------------------------------------------------------------------
W, H = 200, 100


def proj(**kw):
    return aerial.Projection(width=W, height=H, **kw)


@requires(*PROJ)
def test_projection_defaults_of_the_new_fields():
    c = proj().to_c()
    assert list(c.center_offset_px) == [0.0, 0.0] and c.radius_px == 0.0
    assert list(c.radial_polynomial) == [0.0] * 6 and c.mirrored == 0
    assert c.kind == N.PROJECTION_KIND_FISHEYE_EQUIDISTANT


@requires(*PROJ)
def test_mirrored_reflects_east_and_west_and_round_trips():
    plain, mirror = proj(), proj(mirrored=True)
    for x, y in ((130.5, 40.5), (80.25, 70.0), (101.0, 20.0)):
        a, b = plain.pixel_to_direction(x, y), mirror.pixel_to_direction(x, y)
        assert a.zenith_rad == pytest.approx(b.zenith_rad, abs=1e-12)
        # north 0: the map of the sky has each azimuth φ where the view from below has −φ
        assert math.remainder(a.azimuth_rad + b.azimuth_rad, 2 * math.pi) == \
            pytest.approx(0.0, abs=1e-12)
        assert a.azimuth_rad != pytest.approx(b.azimuth_rad, abs=1e-3)
        for p, d in ((plain, a), (mirror, b)):
            assert p.direction_to_pixel(d) == pytest.approx((x, y), abs=ROUND_TRIP_PX)
    east = (math.radians(45.0), math.radians(90.0))
    (xp, yp), (xm, ym) = plain.direction_to_pixel(east), mirror.direction_to_pixel(east)
    assert xp < W / 2 < xm and xm == pytest.approx(W - xp) and ym == pytest.approx(yp)
    with pytest.raises(aerial.InvalidArgumentError, match="mirrored"):
        proj(mirrored=2).pixel_to_direction(100, 50)


@requires(*PROJ)
def test_center_offset_and_radius_move_the_image_circle():
    zenith, east_horizon = (0.0, 0.0), (math.pi / 2, math.pi / 2)
    assert proj(center_offset_px=[10, -5]).direction_to_pixel(zenith) == \
        pytest.approx((W / 2 + 10, H / 2 - 5), abs=ROUND_TRIP_PX)
    # equidistant, fov 180°: the horizon on the image circle; east on the left seen from below
    assert proj(radius_px=40.0).direction_to_pixel(east_horizon) == \
        pytest.approx((W / 2 - 40, H / 2), abs=ROUND_TRIP_PX)
    with pytest.raises(aerial.InvalidArgumentError, match="center_offset_px"):
        proj(center_offset_px=[1, 2, 3]).to_c()


@requires(*PROJ, "aerial_projection_kind_name")
def test_fisheye_polynomial_and_pinhole_kinds():
    assert aerial.projection_name(N.PROJECTION_KIND_FISHEYE_POLYNOMIAL) == "fisheye-polynomial"
    assert aerial.projection_name(N.PROJECTION_KIND_PINHOLE) == "pinhole"
    assert aerial.projection_from_name("pinhole") == 5
    c = [0.7230, 0.0252, -0.0499, -0.0004325, 0.0, 0.0]  # the header's Sigma 8 mm
    radius = 50.0
    theta = math.radians(60.0)
    r_px = radius * sum(ck * theta ** (k + 1) for k, ck in enumerate(c))
    p = proj(kind="fisheye-polynomial", radius_px=radius, radial_polynomial=c)
    x, y = p.direction_to_pixel((theta, math.pi / 2))  # east: left of centre
    assert (x, y) == pytest.approx((W / 2 - r_px, H / 2), abs=1e-9)
    d = p.pixel_to_direction(x, y)
    assert (d.zenith_rad, d.azimuth_rad) == pytest.approx((theta, math.pi / 2), abs=1e-9)
    # pinhole looking up, f = 100 px, no distortion: 30° east of the axis lands f·tan 30° left of
    # the principal point (OpenCV's cx, cy name a pixel's centre: + 0.5 in this ABI's pixels)
    f, cx, cy = 100.0, W / 2, H / 2
    pin = proj(kind="pinhole", camera_matrix=[f, 0, cx, 0, f, cy, 0, 0, 1])
    x, y = pin.direction_to_pixel((math.radians(30.0), math.pi / 2))
    assert (x, y) == pytest.approx((cx + 0.5 - f * math.tan(math.radians(30.0)), cy + 0.5),
                                   abs=1e-9)
    d = pin.pixel_to_direction(x, y)
    assert d.zenith_rad == pytest.approx(math.radians(30.0), abs=1e-9)
