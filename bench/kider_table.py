"""Measured-sky table for bench/RESULTS.md: each Kider et al. 2014 capture of 2013-05-27
(tests/data/kider) estimated through the Python binding as a user would (all 81 samples, sun from
aerial's SPA at the capture's UTC time, refine_sun="azimuth", robust auto), for both sky models.

Per capture and model: T, σ_T, the RMS log residual over the inliers, the refined azimuth offset, and
the RMS log residual of the circumsolar samples (within 10° of the refined sun: not fitted) under the
fitted model — the models' numpy implementations of bindings/python/tests/hosek_reference.py with the
fit's scale (the median log ratio over the fitted samples). Prints a Markdown table.

    AERIAL_LIBRARY=build build/venv/bin/python bench/kider_table.py
"""
import math
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "bindings", "python"))
sys.path.insert(0, os.path.join(HERE, "..", "bindings", "python", "tests"))

import aerial  # noqa: E402
import hosek_reference as hr  # noqa: E402
import kider_reference as kr  # noqa: E402

LAT, LON, ELEV = kr.SITE_LATITUDE, kr.SITE_LONGITUDE, kr.SITE_ALTITUDE_M
ALBEDO = 0.2
CIRCUMSOLAR = math.radians(10)


def model_log(model, T, sun, theta, gamma):
    if model == "preetham":
        return np.log(np.clip(hr.preetham_F_Y(theta, gamma, T), 1e-300, None))
    return np.log(np.clip(hr.hosek_luminance(theta, gamma, math.pi / 2 - sun.zenith_rad, T, ALBEDO),
                          1e-300, None))


def main():
    rows = []
    for path in kr.capture_files():
        c = kr.load_capture(path)
        sun = aerial.sun_position(kr.capture_utc(path), LAT, LON, elevation_m=ELEV)
        given = aerial.Direction(sun.apparent_zenith_rad, sun.azimuth_rad)
        theta, phi = np.radians(c["zenith_deg"]), np.radians(c["azimuth_deg"])
        dirs = np.stack([theta, phi], axis=1)
        row = [os.path.basename(path)[11:16]]
        for model in ("preetham", "hosek-wilkie"):
            r = aerial.estimate_turbidity_samples(dirs, c["Y"], given, refine_sun="azimuth",
                                                  sky_model=model, ground_albedo=ALBEDO)
            s = r.sun
            gamma = np.arccos(np.clip(np.cos(theta) * math.cos(s.zenith_rad) + np.sin(theta) *
                                      math.sin(s.zenith_rad) * np.cos(phi - s.azimuth_rad), -1, 1))
            lm = model_log(model, r.turbidity, s, theta, gamma)
            d = np.log(c["Y"]) - lm
            fitted, cs = gamma >= CIRCUMSOLAR, gamma < CIRCUMSOLAR
            a = np.median(d[fitted])
            cs_rms = math.sqrt(np.mean((d[cs] - a) ** 2)) if cs.any() else float("nan")
            daz = (math.degrees(s.azimuth_rad - given.azimuth_rad) + 180) % 360 - 180
            row += [r.turbidity, r.turbidity_sigma, r.residual_rms, daz, cs_rms, int(cs.sum()),
                    r.attenuation_turbidity]
        rows.append(row)
    print("| capture (EDT) | P: T | P: σ_T | P: rms | P: Δφ° | P: circumsolar rms | HW: T | HW: σ_T | "
          "HW: rms | HW: Δφ° | HW: circumsolar rms | HW: attenuation T |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print("| %s | %.3f | %.3f | %.3f | %.1f | %.3f (%d) | %.3f | %.3f | %.3f | %.1f | %.3f (%d) | %.3f |"
              % (r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[8], r[9], r[10], r[11], r[12], r[13], r[14]))
    col = lambda k: np.array([r[k] for r in rows])  # noqa: E731
    print()
    print("mean ± sd over the 15 captures: Preetham T %.3f ± %.3f (rms %.3f, circumsolar %.3f); "
          "Hosek–Wilkie T %.3f ± %.3f (rms %.3f, circumsolar %.3f), attenuation T %.3f ± %.3f; "
          "max |ΔT_att| between models %.3f"
          % (col(1).mean(), col(1).std(ddof=1), col(3).mean(), np.nanmean(col(5)), col(8).mean(),
             col(8).std(ddof=1), col(10).mean(), np.nanmean(col(12)), col(14).mean(),
             col(14).std(ddof=1), np.max(np.abs(col(14) - col(1)))))


if __name__ == "__main__":
    main()
