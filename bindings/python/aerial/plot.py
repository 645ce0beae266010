"""Diagnostic plot of a turbidity fit: the samples against the fitted sky model.

    r = aerial.estimate_turbidity_samples(dirs, lum, sun, sky_model="hosek-wilkie")
    aerial.plot_fit(r, dirs, lum, path="fit.png")       # pip install aerial[plot] (matplotlib)

The model luminance at each sample is recomputed through the C ABI (Preetham:
aerial_sky_luminance_ratio; Hosek–Wilkie: the Y of aerial_sky_hosek_wilkie_xyz) at the result's T
and sun; its free scale is the least-squares fit on log luminance over the inliers, as the
estimator's. Outliers are the samples whose |log residual| exceeds the threshold the library used,
max(ransac_threshold, 3·model_sigma); circumsolar samples (within circumsolar_rad of the sun) were
not fitted. matplotlib is imported only when a plot is made.
"""

from __future__ import annotations

import math
from typing import Any, Dict, Optional

import numpy as np
from numpy.typing import ArrayLike

from . import _native as N
from .errors import InvalidArgumentError
from .sky import as_direction, hosek_wilkie_xyz, luminance_ratio, sky_model_from



def _estimate_option_default(name: str) -> float:
    """The library's default of an aerial_estimate_options field (its *_defaults() function)."""
    return float(getattr(N.defaults(N.EstimateOptions_c, "aerial_estimate_options_defaults"), name))


def _gamma(theta, azimuth, sun):
    c = (np.sin(theta) * np.sin(sun.zenith_rad) * np.cos(azimuth - sun.azimuth_rad)
         + np.cos(theta) * np.cos(sun.zenith_rad))
    return np.arccos(np.clip(c, -1.0, 1.0))


def _model_luminance(model, turbidity, albedo, sun, theta, azimuth, gamma):
    """Relative model luminance at each direction (any fixed scale), and at the zenith."""
    if model == N.SKY_MODEL_HOSEK_WILKIE:
        eta = math.pi / 2 - sun.zenith_rad
        y = hosek_wilkie_xyz(turbidity, albedo, eta, theta, gamma)[..., 1]
        y0 = float(hosek_wilkie_xyz(turbidity, albedo, eta, 0.0, sun.zenith_rad)[1])
        return y, y0
    y = np.array([luminance_ratio(turbidity, sun, (t, a), (0.0, 0.0))
                  for t, a in zip(theta, azimuth)])
    return y, 1.0


def fit_samples(result: Any, directions: ArrayLike, luminance: ArrayLike,
                sun: Any = None) -> Dict[str, Any]:
    """The fit of `result` (an EstimateResult) at its samples, recomputed through the ABI.

    directions: (N, 2) [zenith_rad, azimuth_rad]; luminance: (N,) any positive scale (the
    samples the estimate used). sun: the sun the model is evaluated at (default result.sun: the one
    the fit used, refined if asked). Returns a dict of arrays over the samples: theta_rad,
    gamma_rad, luminance (normalised: the fitted model's zenith luminance is 1), model (same
    normalisation), log_residual (log model − log sample), circumsolar, outlier (bool masks), and
    the scalars threshold (|log residual| above it is an outlier), log_scale, sky_model.
    """
    d = np.asarray(directions, dtype=np.float64)
    y = np.asarray(luminance, dtype=np.float64).reshape(-1)
    if d.ndim != 2 or d.shape[1] != 2 or d.shape[0] != y.shape[0]:
        raise InvalidArgumentError("directions: shape %s, expected (%d, 2) to match luminance"
                                   % (d.shape, y.shape[0]))
    if not np.all(np.isfinite(y)) or not np.all(y > 0):
        raise InvalidArgumentError("luminance: every value must be finite and > 0")
    s = as_direction(sun if sun is not None else result.sun, "sun")
    opts = result.options or {}
    threshold = opts["ransac_threshold"] if "ransac_threshold" in opts else \
        _estimate_option_default("ransac_threshold")
    threshold = max(float(threshold), 3.0 * float(result.model_sigma))
    circumsolar_rad = float(opts["circumsolar_rad"] if "circumsolar_rad" in opts else
                            _estimate_option_default("circumsolar_rad"))
    model = sky_model_from(result.sky_model)
    theta, azimuth = d[:, 0], d[:, 1]
    gamma = _gamma(theta, azimuth, s)
    m, m0 = _model_luminance(model, result.turbidity, result.ground_albedo, s, theta, azimuth,
                             gamma)
    log_ratio = np.log(y) - np.log(m)  # log k that would make the model match each sample
    circumsolar = gamma < circumsolar_rad if circumsolar_rad > 0 else np.zeros(y.shape, bool)
    fitted = ~circumsolar
    if not fitted.any():
        fitted = np.ones(y.shape, bool)
    log_k = float(np.median(log_ratio[fitted]))  # robust start, then least squares on inliers
    outlier = np.zeros(y.shape, bool)
    for _ in range(3):
        r = log_k - log_ratio  # log(k·model) − log(sample)
        outlier = fitted & (np.abs(r) > threshold)
        inl = fitted & ~outlier
        if not inl.any():
            break
        new = float(np.mean(log_ratio[inl]))
        if new == log_k:
            break
        log_k = new
    r = log_k - log_ratio
    outlier = fitted & (np.abs(r) > threshold)
    norm = math.exp(log_k) * m0  # the fitted model's zenith luminance, in the samples' units
    return {
        "theta_rad": theta, "gamma_rad": gamma, "luminance": y / norm,
        "model": math.exp(log_k) * m / norm, "log_residual": r, "circumsolar": circumsolar,
        "outlier": outlier, "threshold": threshold, "log_scale": log_k,
        "circumsolar_rad": circumsolar_rad,
        "sky_model": N.decode(N.call_value("aerial_sky_model_name", model)) or str(model),
    }


def _import_matplotlib():
    try:
        import matplotlib  # noqa: F401
        from matplotlib.figure import Figure
    except ImportError as e:
        raise ImportError("aerial.plot_fit needs matplotlib: pip install 'aerial[plot]' "
                          "(or pip install matplotlib)") from e
    return Figure


def plot_fit(result: Any, directions: ArrayLike, luminance: ArrayLike, sun: Any = None,
             path: Any = None, ax: Any = None, *, title: Optional[str] = None,
             dpi: int = 100) -> Any:
    """Plot the samples of an estimate against its fitted model: two panels, luminance
    (normalised to the model's zenith) over the angle to the sun γ and over the view zenith θ,
    log y-axis. Inliers, outliers (|log residual| above the library's threshold) and circumsolar
    samples (not fitted) are marked apart; the model at each sample is drawn with a stick to the
    sample. The title gives the model, T ± σ_T, the attenuation T and the RMS log residual.

    result: the EstimateResult of estimate_turbidity_samples(directions, luminance, ...) (or of
    a frame with the samples it used). sun: where the model is evaluated (default result.sun).
    path: write a PNG there. ax: two matplotlib Axes to draw into (default: a new Figure, made
    without pyplot, so no window opens). Returns the Figure. Needs matplotlib
    (pip install 'aerial[plot]').
    """
    Figure = _import_matplotlib()
    f = fit_samples(result, directions, luminance, sun)
    if ax is None:
        fig = Figure(figsize=(11, 4.6), dpi=dpi)
        axes = fig.subplots(1, 2, sharey=True)
    else:
        axes = list(ax) if not hasattr(ax, "plot") else [ax]
        if len(axes) != 2:
            raise ValueError("plot_fit: ax must be two Axes (γ panel, θ panel)")
        fig = axes[0].figure
    inl = ~f["outlier"] & ~f["circumsolar"]
    groups = [
        (inl, dict(marker="o", color="tab:blue", ms=5, ls="none"), "samples (inliers)"),
        (f["outlier"], dict(marker="x", color="tab:red", ms=7, mew=1.6, ls="none"),
         "outliers (|log residual| > %.3f)" % f["threshold"]),
        (f["circumsolar"], dict(marker="^", color="tab:orange", ms=6, ls="none"),
         "circumsolar (< %.0f° from the sun, not fitted)" % math.degrees(f["circumsolar_rad"])),
    ]
    for a, (x, xlabel) in zip(axes, ((np.degrees(f["gamma_rad"]), "angle to the sun γ (°)"),
                                     (np.degrees(f["theta_rad"]), "view zenith θ (°)"))):
        a.vlines(x, f["luminance"], f["model"], colors="0.75", lw=0.8, zorder=1)
        a.plot(x, f["model"], marker="s", mfc="none", mec="k", ms=4, ls="none", zorder=2,
               label="%s model at the samples" % f["sky_model"])
        for mask, style, label in groups:
            if mask.any():
                a.plot(x[mask], f["luminance"][mask], zorder=3, label=label, **style)
        a.set_yscale("log")
        a.set_xlabel(xlabel)
        a.grid(True, which="both", alpha=0.3)
    axes[0].set_xlim(left=0)
    axes[1].set_xlim(0, 90)
    axes[0].set_ylabel("luminance / fitted model's zenith luminance")
    axes[0].legend(loc="best", fontsize="small", framealpha=0.85)
    if title is None:
        title = ("%s fit: T = %.3f ± %.3f (attenuation T = %.3f ± %.3f), RMS log residual %.3f, "
                 "%d inliers of %d fitted" % (f["sky_model"], result.turbidity, result.turbidity_sigma,
                                              result.attenuation_turbidity,
                                              result.attenuation_turbidity_sigma,
                                              result.residual_rms, result.inliers,
                                              result.samples_used - result.circumsolar_excluded))
        if result.warnings:
            title += "\nPOOR FIT: " + "; ".join(result.warnings)
    fig.suptitle(title, fontsize="medium")
    if ax is None:
        fig.tight_layout()
    if path is not None:
        fig.savefig(path, format="png", dpi=dpi)
    return fig


__all__ = ["fit_samples", "plot_fit"]
