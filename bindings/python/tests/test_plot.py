"""aerial.plot_fit / aerial.fit_samples: the fit diagnostics of a measured (Kider) capture, the model
recomputed through the ABI, and the PNG it writes (matplotlib, Agg)."""

import math
import sys

import numpy as np
import pytest

import aerial
import kider_reference as kr
from support import requires

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
pytestmark = requires("aerial_turbidity_estimate_samples", "aerial_sky_hosek_wilkie_xyz",
                      "aerial_sky_luminance_ratio", "aerial_sun_position_compute")


def kider_capture(index=9):
    path = kr.capture_files()[index]
    cap = kr.load_capture(path)
    sp = aerial.sun_position(kr.capture_utc(path), kr.SITE_LATITUDE, kr.SITE_LONGITUDE,
                             elevation_m=kr.SITE_ALTITUDE_M)
    dirs = np.stack([np.radians(cap["zenith_deg"]), np.radians(cap["azimuth_deg"])], axis=1)
    return dirs, cap["Y"], (sp.apparent_zenith_rad, sp.azimuth_rad)


@pytest.mark.parametrize("model", ["preetham", "hosek-wilkie"])
def test_fit_samples_reproduces_the_library_fit(model):
    dirs, lum, sun = kider_capture()
    r = aerial.estimate_turbidity_samples(dirs, lum, sun, refine_sun=True, sky_model=model)
    f = aerial.fit_samples(r, dirs, lum)
    assert f["sky_model"] == model
    assert f["threshold"] == pytest.approx(max(0.05, 3 * r.model_sigma))
    fitted = ~f["circumsolar"]
    assert int(np.sum(f["circumsolar"])) == r.circumsolar_excluded
    # the inliers found here are the library's (same threshold, same log-luminance scale fit)
    assert abs(int(np.sum(fitted & ~f["outlier"])) - r.inliers) <= 2
    inl = fitted & ~f["outlier"]
    rms = math.sqrt(np.mean(f["log_residual"][inl] ** 2))
    assert rms == pytest.approx(r.residual_rms, rel=0.05, abs=0.005)
    assert np.all(f["luminance"] > 0) and np.all(f["model"] > 0)
    # normalised to the fitted model's zenith luminance: the model near the zenith is ≈ 1
    near_zenith = f["theta_rad"] < math.radians(13)
    assert np.all(np.abs(np.log(f["model"][near_zenith])) < 0.2)


@pytest.mark.parametrize("model", ["preetham", "hosek-wilkie"])
def test_plot_fit_writes_a_png(tmp_path, model):
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    dirs, lum, sun = kider_capture()
    r = aerial.estimate_turbidity_samples(dirs, lum, sun, refine_sun=True, sky_model=model,
                                          ground_albedo=0.2)
    path = tmp_path / ("fit-%s.png" % model)
    fig = aerial.plot_fit(r, dirs, lum, path=str(path))
    data = path.read_bytes()
    assert len(data) > 10000 and data[:8] == PNG_SIGNATURE
    ax_gamma, ax_theta = fig.axes[:2]
    assert "γ" in ax_gamma.get_xlabel() and "°" in ax_gamma.get_xlabel()
    assert "θ" in ax_theta.get_xlabel() and "°" in ax_theta.get_xlabel()
    assert ax_gamma.get_yscale() == "log" and ax_theta.get_yscale() == "log"
    labels = [t.get_text() for t in ax_gamma.get_legend().get_texts()]
    assert any("outlier" in t for t in labels) or not np.any(
        aerial.fit_samples(r, dirs, lum)["outlier"])
    assert any("model" in t for t in labels)
    title = fig._suptitle.get_text()
    assert model in title and ("%.3f" % r.turbidity) in title and "RMS" in title


def test_plot_fit_into_given_axes():
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    from matplotlib.figure import Figure
    dirs, lum, sun = kider_capture(0)
    r = aerial.estimate_turbidity_samples(dirs, lum, sun, refine_sun=True)
    fig = Figure()
    axes = fig.subplots(1, 2)
    assert aerial.plot_fit(r, dirs, lum, ax=axes) is fig
    with pytest.raises(ValueError, match="two Axes"):
        aerial.plot_fit(r, dirs, lum, ax=axes[0])


def test_plot_fit_without_matplotlib_says_how_to_install(monkeypatch):
    dirs, lum, sun = kider_capture(0)
    r = aerial.estimate_turbidity_samples(dirs, lum, sun)
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # import matplotlib → ImportError
    monkeypatch.setitem(sys.modules, "matplotlib.figure", None)
    with pytest.raises(ImportError, match=r"aerial\[plot\]"):
        aerial.plot_fit(r, dirs, lum)
