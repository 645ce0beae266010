"""The 0.2.0 estimate ABI through the binding: sky_model / ground_albedo / poor-fit options and
their defaults, the result's new fields, the poor-fit flags turned into `warnings` and
PoorFitWarning, the turbidity bounds' "0 = the model's domain", and the tracker's attenuation T."""

import math
import warnings

import numpy as np
import pytest

import aerial
import hosek_reference as hr
from aerial import _native as N
from support import requires

SUN = (math.radians(40.0), math.radians(135.0))
EST = ("aerial_turbidity_estimate_samples", "aerial_estimate_options_defaults",
       "aerial_estimate_result_defaults")


def perez_samples(T, sun=SUN, n=150, seed=3, min_gamma_deg=12.0):
    """Directions (N, 2) and numpy-Perez luminances (docs/equations.md §2) at any scale."""
    rng = np.random.default_rng(seed)
    dirs = []
    while len(dirs) < n:
        d = (math.acos(rng.uniform(math.cos(math.radians(84)), 1.0)), rng.uniform(0, 2 * math.pi))
        if hr.angle_between(d[0], d[1], sun[0], sun[1]) > math.radians(min_gamma_deg):
            dirs.append(d)
    dirs = np.array(dirs)
    g = hr.angle_between(dirs[:, 0], dirs[:, 1], sun[0], sun[1])
    return dirs, 41.0 * hr.preetham_F_Y(dirs[:, 0], g, T)


def hosek_samples(T, albedo, sun=SUN, n=150, seed=5):
    dirs, _ = perez_samples(2.0, sun, n, seed)
    g = hr.angle_between(dirs[:, 0], dirs[:, 1], sun[0], sun[1])
    return dirs, 683.0 * hr.hosek_luminance(dirs[:, 0], g, math.pi / 2 - sun[0], T, albedo)


@requires("aerial_estimate_options_defaults")
def test_option_defaults_are_the_documented_ones():
    o = aerial.estimate_options()
    assert (o.turbidity_min, o.turbidity_max) == (0.0, 0.0)  # 0: the sky model's domain
    assert o.sky_model == aerial.SKY_MODEL_PREETHAM
    assert o.ground_albedo == aerial.DEFAULT_GROUND_ALBEDO == 0.2
    assert o.sun_search_rad == pytest.approx(math.radians(25.0))
    assert o.circumsolar_rad == pytest.approx(math.radians(10.0))
    assert o.poor_fit_residual_rms == 0.2
    assert o.poor_fit_inlier_fraction == 0.5
    assert o.poor_fit_sun_moved_rad == pytest.approx(math.radians(20.0))
    # fields before the appended block keep their values (layout check beyond the size)
    assert o.sample_count == 100 and o.seed == 1 and o.ransac_threshold == 0.05
    assert list(o.luminance_weights) == [0.2126, 0.7152, 0.0722] and not o.sky_mask
    o = aerial.estimate_options(sky_model="hosek-wilkie", ground_albedo=0.7,
                                circumsolar_rad=0.1, poor_fit_residual_rms=0.3,
                                poor_fit_inlier_fraction=0.6, poor_fit_sun_moved_rad=0.2,
                                sun_search_rad=0.3)
    assert (o.sky_model, o.ground_albedo, o.circumsolar_rad) == (1, 0.7, 0.1)
    assert (o.poor_fit_residual_rms, o.poor_fit_inlier_fraction, o.poor_fit_sun_moved_rad,
            o.sun_search_rad) == (0.3, 0.6, 0.2, 0.3)
    assert aerial.estimate_options(sky_model=1).sky_model == 1
    assert aerial.estimate_options(sky_model="Preetham").sky_model == 0


@requires("aerial_sky_render_desc_defaults", "aerial_tracker_result_defaults")
def test_render_and_tracker_defaults():
    d = N.defaults(N.SkyRenderDesc_c, "aerial_sky_render_desc_defaults")
    assert (d.sky_model, d.ground_albedo, d.turbidity) == (0, 0.2, 2.5)
    r = N.defaults(N.TrackerResult_c, "aerial_tracker_result_defaults")
    assert (r.estimated, r.airlight_valid) == (0, 0)
    assert (r.attenuation_turbidity, r.attenuation_turbidity_sigma) == (0.0, 0.0)
    e = N.defaults(N.EstimateResult_c, "aerial_estimate_result_defaults")
    assert e.termination == N.TERMINATION_FAILURE and e.sky_model == 0


@requires(*EST)
def test_bad_sky_model_and_albedo():
    dirs, lum = perez_samples(3.0)
    with pytest.raises(aerial.NotFoundError, match="sky_model"):
        aerial.estimate_turbidity_samples(dirs, lum, SUN, sky_model="cie-overcast")
    with pytest.raises(aerial.InvalidArgumentError) as e:
        aerial.estimate_turbidity_samples(dirs, lum, SUN, sky_model=5)  # checked by the library
    assert "sky_model" in e.value.message
    with pytest.raises(aerial.OutOfDomainError, match="albedo"):
        aerial.estimate_turbidity_samples(dirs, lum, SUN, sky_model="hosek-wilkie",
                                          ground_albedo=1.5)
    with pytest.raises(TypeError):
        aerial.estimate_options(sky_model=1.0)


@requires(*EST)
def test_turbidity_bounds_default_to_the_models_domain():
    assert aerial.effective_turbidity_bounds("preetham") == (1.7, 25.0)
    assert aerial.effective_turbidity_bounds("hosek-wilkie") == (1.0, 10.0)
    assert aerial.effective_turbidity_bounds(1, 2.0, 0.0) == (2.0, 10.0)
    dirs, lum = hosek_samples(1.3, 0.2)
    # T = 1.3 is inside Hosek–Wilkie's domain (the default bounds [1, 10]) …
    r = aerial.estimate_turbidity_samples(dirs, lum, SUN, sky_model="hosek-wilkie")
    assert r.turbidity == pytest.approx(1.3, abs=1e-3) and not r.flags & aerial.ESTIMATE_AT_BOUND
    # … and bounds outside a model's domain are refused, naming them
    with pytest.raises(aerial.OutOfDomainError, match="turbidity"):
        aerial.estimate_turbidity_samples(dirs, lum, SUN, sky_model="hosek-wilkie",
                                          turbidity_max=12.0)
    with pytest.raises(aerial.OutOfDomainError, match="turbidity"):
        aerial.estimate_turbidity_samples(dirs, lum, SUN, turbidity_min=1.2)  # Preetham: ≥ 1.7


@requires(*EST)
@pytest.mark.parametrize("T,albedo", [(1.5, 0.0), (3.0, 0.2), (5.25, 0.6), (9.5, 1.0)])
def test_hosek_wilkie_samples_give_their_turbidity_back(T, albedo):
    dirs, lum = hosek_samples(T, albedo)
    with warnings.catch_warnings():
        warnings.simplefilter("error", aerial.PoorFitWarning)  # a model sky is a good fit
        r = aerial.estimate_turbidity_samples(dirs, lum, SUN, sky_model="hosek-wilkie",
                                              ground_albedo=albedo)
    assert r.termination == "converged"
    assert r.turbidity == pytest.approx(T, abs=1e-3)
    assert r.sky_model == "hosek-wilkie" and r.ground_albedo == albedo
    assert r.residual_rms < 1e-3 and r.warnings == [] and not r.poor_fit
    assert r.circumsolar_excluded == 0  # no sample within 10° of the sun
    assert r.options["sky_model"] == "hosek-wilkie" and r.options["ground_albedo"] == albedo
    # attenuation_turbidity is the Preetham T of the noise-free Hosek–Wilkie sky (the estimate's
    # T, albedo and final sun) over a fixed even spread of directions: exactly
    # attenuation_turbidity_of_hosek_wilkie (core/estimate/attenuation_turbidity.hpp).
    assert r.attenuation_turbidity == pytest.approx(
        aerial.attenuation_turbidity_of_hosek_wilkie(r.turbidity, albedo, r.sun.zenith_rad),
        abs=1e-12)


@requires(*EST)
@pytest.mark.parametrize("mode,offset_deg", [("off", (0.0, 0.0)), ("full", (-6.0, 9.0)),
                                             ("azimuth", (0.0, 8.0))])
def test_hosek_wilkie_attenuation_turbidity_uses_the_final_sun(mode, offset_deg):
    """Samples up to the sun and, for refine_sun, a given sun that is off: the circumsolar samples
    left out are those of the estimate's final sun, and attenuation_turbidity is the conversion at
    that sun, not the given one."""
    T, albedo = 4.0, 0.2
    dirs, _ = perez_samples(2.0, SUN, 300, 5, min_gamma_deg=0.5)
    g = hr.angle_between(dirs[:, 0], dirs[:, 1], SUN[0], SUN[1])
    lum = 683.0 * hr.hosek_luminance(dirs[:, 0], g, math.pi / 2 - SUN[0], T, albedo)
    given = (SUN[0] + math.radians(offset_deg[0]), SUN[1] + math.radians(offset_deg[1]))
    with warnings.catch_warnings():
        warnings.simplefilter("error", aerial.PoorFitWarning)
        r = aerial.estimate_turbidity_samples(dirs, lum, given, sky_model="hosek-wilkie",
                                              ground_albedo=albedo, refine_sun=mode)
    assert r.turbidity == pytest.approx(T, abs=1e-3)
    assert hr.angle_between(r.sun.zenith_rad, r.sun.azimuth_rad, *SUN) < math.radians(0.01)
    cs = r.options["circumsolar_rad"]
    assert r.circumsolar_excluded == int(np.sum(g < cs)) > 0
    if mode != "off":  # the given sun's cap holds other samples than the final sun's
        g_given = hr.angle_between(dirs[:, 0], dirs[:, 1], given[0], given[1])
        assert int(np.sum(g_given < cs)) != r.circumsolar_excluded
    assert r.attenuation_turbidity == pytest.approx(
        aerial.attenuation_turbidity_of_hosek_wilkie(r.turbidity, albedo, r.sun.zenith_rad),
        abs=1e-12)
    if mode == "full":  # the given zenith is 6° off: the conversion there would differ
        assert r.attenuation_turbidity != pytest.approx(
            aerial.attenuation_turbidity_of_hosek_wilkie(r.turbidity, albedo, given[0]), abs=1e-6)


@requires(*EST)
def test_circumsolar_samples_are_counted():
    dirs, lum = perez_samples(3.0, min_gamma_deg=0.5, n=400)
    g = hr.angle_between(dirs[:, 0], dirs[:, 1], SUN[0], SUN[1])
    r = aerial.estimate_turbidity_samples(dirs, lum, SUN)
    assert r.circumsolar_excluded == int(np.sum(g < math.radians(10.0))) > 0
    r0 = aerial.estimate_turbidity_samples(dirs, lum, SUN, circumsolar_rad=0.0)
    assert r0.circumsolar_excluded == 0
    assert r.turbidity == pytest.approx(3.0, abs=1e-3) and r0.turbidity == pytest.approx(3.0,
                                                                                       abs=1e-3)


# ------------------------------------------------------------------------------------------------
# Poor fits: flags → warnings → PoorFitWarning
# ------------------------------------------------------------------------------------------------
def _estimate_warned(*args, **kw):
    with pytest.warns(aerial.PoorFitWarning) as record:
        r = aerial.estimate_turbidity_samples(*args, **kw)
    assert r.poor_fit and r.flags & aerial.ESTIMATE_POOR_FIT and r.warnings
    w = [x for x in record if issubclass(x.category, aerial.PoorFitWarning)]
    assert len(w) == 1
    assert w[0].message.result is r and w[0].message.reasons == r.warnings
    text = str(w[0].message)
    assert "poor fit" in text and all(reason in text for reason in r.warnings)
    assert w[0].filename == __file__  # points at the caller
    return r


@requires(*EST)
def test_turbidity_at_a_bound_warns():
    dirs, lum = perez_samples(2.0)
    r = _estimate_warned(dirs, lum, SUN, turbidity_min=3.0)
    assert r.flags & aerial.ESTIMATE_AT_BOUND and r.turbidity == pytest.approx(3.0)
    (w,) = [x for x in r.warnings if "bound" in x]  # (the misfit may also be a high residual)
    assert "T = 3.000" in w and "[3, 25]" in w


@requires(*EST)
def test_high_residual_warns_with_value_and_threshold():
    dirs, lum = perez_samples(3.0, n=200)
    noisy = lum * np.exp(np.random.default_rng(1).normal(0.0, 0.4, lum.shape))
    r = _estimate_warned(dirs, noisy, SUN, robust_mode="off", ransac_threshold=5.0)
    limit = r.options["poor_fit_residual_rms"]
    assert r.flags & aerial.ESTIMATE_HIGH_RESIDUAL and r.residual_rms > limit
    (w,) = [x for x in r.warnings if "residual" in x]
    assert ("%.3f" % r.residual_rms) in w and ("%.3f" % limit) in w
    # a looser threshold: no flag, no warning
    with warnings.catch_warnings():
        warnings.simplefilter("error", aerial.PoorFitWarning)
        ok = aerial.estimate_turbidity_samples(dirs, noisy, SUN, robust_mode="off",
                                               ransac_threshold=5.0, poor_fit_residual_rms=1.0)
    assert not ok.poor_fit and ok.warnings == []


@requires(*EST)
def test_few_inliers_warns():
    dirs, lum = perez_samples(3.0, n=200)
    cloudy = lum.copy()
    cloudy[::4] *= 2.5  # 25 % bright clouds: RANSAC keeps ~75 %
    r = _estimate_warned(dirs, cloudy, SUN, robust_mode="ransac", poor_fit_inlier_fraction=0.9)
    assert r.flags & aerial.ESTIMATE_FEW_INLIERS and r.robust_used
    assert r.turbidity == pytest.approx(3.0, abs=0.01)
    (w,) = [x for x in r.warnings if "inliers" in x]
    assert ("%d of %d" % (r.inliers, r.samples_used - r.circumsolar_excluded)) in w and "90 %" in w


@requires(*EST)
def test_sun_moved_warns_with_the_angle():
    true_sun = SUN
    given = (true_sun[0], true_sun[1] + math.radians(12.0) / math.sin(true_sun[0]))
    dirs, lum = perez_samples(3.0, sun=true_sun, n=300)
    r = _estimate_warned(dirs, lum, given, refine_sun=True, poor_fit_sun_moved_rad=math.radians(5))
    assert r.flags & aerial.ESTIMATE_SUN_MOVED and r.flags & aerial.ESTIMATE_SUN_REFINED
    moved = math.degrees(hr.angle_between(r.sun.zenith_rad, r.sun.azimuth_rad, *given))
    (w,) = [x for x in r.warnings if "sun moved" in x]
    assert ("%.1f°" % moved) in w and "5.0°" in w
    assert 9.0 < moved < 15.0
    assert r.turbidity == pytest.approx(3.0, abs=0.02)


def library_preetham_samples(T, sun, n=150, seed=11):
    """Directions (N, 2) over the sky (zenith < 84°) and the library's own Preetham luminance Y
    (aerial.xyY, cd/m²) there."""
    rng = np.random.default_rng(seed)
    dirs = np.column_stack([np.arccos(rng.uniform(math.cos(math.radians(84)), 1.0, n)),
                            rng.uniform(0.0, 2 * math.pi, n)])
    return dirs, np.array([aerial.xyY(T, sun, d)[2] for d in dirs])


@requires(*EST, "aerial_sky_xyY")
def test_refine_sun_azimuth_keeps_the_zenith_and_recovers_the_azimuth():
    T = 3.0
    dirs, lum = library_preetham_samples(T, SUN)
    for err in (12.0, -12.0):
        given = (SUN[0], SUN[1] + math.radians(err))  # a compass (heading) error of 12°
        r = aerial.estimate_turbidity_samples(dirs, lum, given, refine_sun="azimuth")
        assert r.options["refine_sun"] == "azimuth"
        assert r.flags & aerial.ESTIMATE_SUN_REFINED and r.termination == "converged"
        assert r.sun.zenith_rad == given[0]  # exactly: only the azimuth is refined
        assert abs(math.degrees(r.sun.azimuth_rad - SUN[1])) < 0.1, r.sun
        assert r.turbidity == pytest.approx(T, abs=1e-3) and not r.poor_fit
        assert r.residual_rms < 1e-6  # the library's own sky, fitted at its sun
        # without refinement the 12° stay and the sky does not fit
        off = aerial.estimate_turbidity_samples(dirs, lum, given, refine_sun="off")
        assert off.sun == given and not off.flags & aerial.ESTIMATE_SUN_REFINED
        assert off.residual_rms > 0.05
    # A given zenith 2° off stays exactly as given with "azimuth"; "full" (= True) moves it back.
    given = (SUN[0] + math.radians(2.0), SUN[1] + math.radians(12.0))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", aerial.PoorFitWarning)
        az = aerial.estimate_turbidity_samples(dirs, lum, given, refine_sun="azimuth")
    assert az.sun.zenith_rad == given[0]
    assert abs(math.degrees(az.sun.azimuth_rad - SUN[1])) < 1.0
    for full_mode in ("full", "FULL", True):
        full = aerial.estimate_turbidity_samples(dirs, lum, given, refine_sun=full_mode)
        assert full.options["refine_sun"] == "full"
        assert abs(math.degrees(full.sun.zenith_rad - SUN[0])) < 0.1
        assert abs(math.degrees(full.sun.azimuth_rad - SUN[1])) < 0.1
    assert aerial.estimate_options(refine_sun=False).refine_sun == N.REFINE_SUN_OFF
    assert aerial.estimate_options(refine_sun="Azimuth").refine_sun == N.REFINE_SUN_AZIMUTH


@requires(*EST)
def test_bad_refine_sun_is_invalid_argument():
    dirs, lum = perez_samples(3.0)
    with pytest.raises(aerial.InvalidArgumentError) as e:
        aerial.estimate_turbidity_samples(dirs, lum, SUN, refine_sun="bogus")
    assert "refine_sun" in e.value.message and "bogus" in e.value.message
    with pytest.raises(aerial.InvalidArgumentError) as e:  # an int out of range: the library's
        aerial.estimate_turbidity_samples(dirs, lum, SUN, refine_sun=3)
    assert "refine_sun" in e.value.message
    assert e.value.function == "aerial_turbidity_estimate_samples"


@requires(*EST)
def test_poor_fit_warning_can_be_an_error():
    dirs, lum = perez_samples(2.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error", aerial.PoorFitWarning)
        with pytest.raises(aerial.PoorFitWarning):
            aerial.estimate_turbidity_samples(dirs, lum, SUN, turbidity_min=3.0)
    assert issubclass(aerial.PoorFitWarning, UserWarning)


# ------------------------------------------------------------------------------------------------
# Sky synthesis and the tracker with either model
# ------------------------------------------------------------------------------------------------
@requires("aerial_sky_render")
def test_sky_render_model_keywords():
    a = aerial.sky_render(64, 64, turbidity=4.0, sun=SUN, sky_model="hosek-wilkie",
                          ground_albedo=0.4)
    b = aerial.sky_render(64, 64, turbidity=4.0, sun=SUN, sky_model=1, ground_albedo=0.4)
    np.testing.assert_array_equal(a, b)
    c = aerial.sky_render(64, 64, turbidity=4.0, sun=SUN, sky_model=1, ground_albedo=0.0)
    assert not np.array_equal(a, c)  # the albedo reaches the renderer
    p = aerial.sky_render(64, 64, turbidity=4.0, sun=SUN)
    np.testing.assert_array_equal(p, aerial.sky_render(64, 64, turbidity=4.0, sun=SUN,
                                                       sky_model="preetham"))
    assert not np.allclose(a, p)
    with pytest.raises(aerial.OutOfDomainError, match="turbidity"):
        aerial.sky_render(16, 16, turbidity=12.0, sun=SUN, sky_model="hosek-wilkie")


@requires("aerial_tracker_update", "aerial_sky_render", "aerial_attenuation_turbidity_from_hosek_wilkie")
def test_tracker_filters_the_attenuation_turbidity():
    T = 4.0
    frame = aerial.sky_render(128, 128, turbidity=T, sun=SUN, sky_model="hosek-wilkie")
    # The estimate's attenuation_turbidity is the conversion of its own T at its sun; the fitted
    # T is within 0.05 of 4 (8-bit frame), so compare with the conversion of that T.
    with aerial.Tracker() as tracker:
        r = [tracker.update(frame, SUN, 0.1 * k, sky_model="hosek-wilkie", ground_albedo=0.2)
             for k in range(3)]
    assert r[0].estimated and r[0].estimate.sky_model == "hosek-wilkie"
    e = r[0].estimate
    assert e.turbidity == pytest.approx(T, abs=0.05)
    assert e.attenuation_turbidity == pytest.approx(
        aerial.attenuation_turbidity_of_hosek_wilkie(e.turbidity, 0.2, e.sun.zenith_rad), abs=1e-12)
    # the first frame starts the filter at its measurement; skipped frames keep it
    assert r[0].attenuation_turbidity == pytest.approx(e.attenuation_turbidity, abs=1e-12)
    for x in r:
        assert x.attenuation_turbidity == x.turbidity  # the filter runs on attenuation T
        assert x.attenuation_turbidity_sigma == pytest.approx(x.turbidity_sigma)
        assert x.attenuation_turbidity_sigma > 0
    # the first frame's filtered value is its estimate's attenuation T; the unchanged frames after
    # it are skipped and keep it
    assert r[0].attenuation_turbidity == e.attenuation_turbidity
    assert not any(x.estimated for x in r[1:])
    assert all(x.attenuation_turbidity == r[0].attenuation_turbidity for x in r[1:])
    assert r[-1].lut_turbidity == pytest.approx(e.attenuation_turbidity, abs=1e-9)
