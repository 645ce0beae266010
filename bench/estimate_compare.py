#!/usr/bin/env python3
"""The turbidity fit in C++ (ceres::TinySolver) against scipy.optimize.least_squares(method='lm')
on the same 100 sky samples, in one run.

Both solve Eq. 9 on log luminance with a fitted scale, r_i(T, a) = log F(θ_i, γ_i; T) + a − log y_i
(core/estimate/turbidity_fit.hpp), with the same 32-point coarse scan of Err(T) before LM; scipy gets
the analytic Jacobian too. The C++ time is BM_FitSamplesTinySolver's median (Google Benchmark); the scipy time is
the median of repeated timeit runs of scan + least_squares.

  python3 bench/estimate_compare.py build-h1/bin/estimate_bench
"""
import json
import math
import subprocess
import sys
import tempfile
import timeit

import numpy as np
from scipy.optimize import least_squares

# Preetham Y coefficients (docs/equations.md §2): value = slope·T + intercept, rows A..E.
SLOPE = np.array([0.1787, -0.3554, -0.0227, 0.1206, -0.0670])
INTERCEPT = np.array([-1.4630, 0.4275, 5.3251, -2.5771, 0.3703])
T_MIN, T_MAX, SCAN = 1.7, 25.0, 32
MIN_COS = 1e-3


def main():
    bench = sys.argv[1] if len(sys.argv) > 1 else "build-h1/bin/estimate_bench"
    with tempfile.NamedTemporaryFile(suffix=".csv") as f:
        ours_T = float(subprocess.run([bench, "--export-samples", f.name], check=True,
                                      capture_output=True, text=True).stdout.strip())
        header = open(f.name).readline()
        data = np.loadtxt(f.name, delimiter=",", comments="#", skiprows=2)
    sun_zenith, sun_azimuth = (float(v) for v in header.split()[-2:])
    v, lum = data[:, :3], data[:, 3]
    sun = np.array([math.sin(sun_zenith) * math.sin(sun_azimuth),
                    math.sin(sun_zenith) * math.cos(sun_azimuth), math.cos(sun_zenith)])
    c = np.maximum(v[:, 2], MIN_COS)
    cg = np.clip(v @ sun, -1, 1)
    g, c2 = np.arccos(cg), cg * cg
    y = lum / np.median(lum)

    def F_and_dF(T):
        A, B, C, D, E = SLOPE * T + INTERCEPT
        e1, e2 = np.exp(B / c), np.exp(D * g)
        f1, f2 = 1 + A * e1, 1 + C * e2 + E * c2
        df1 = SLOPE[0] * e1 + A * e1 * SLOPE[1] / c
        df2 = SLOPE[2] * e2 + C * e2 * g * SLOPE[3] + SLOPE[4] * c2
        return f1 * f2, df1 * f2 + f1 * df2

    ly = np.log(y)

    def residuals(p):
        return np.log(F_and_dF(min(max(p[0], T_MIN), T_MAX))[0]) + p[1] - ly

    def jac(p):
        F, dF = F_and_dF(min(max(p[0], T_MIN), T_MAX))
        return np.column_stack([dF / F, np.ones_like(F)])

    grid = np.linspace(T_MIN, T_MAX, SCAN)

    def fit():
        errs = []
        for T in grid:  # Err(T) with a eliminated, as the C++ scan
            d = ly - np.log(F_and_dF(T)[0])
            errs.append(np.sum((d - d.mean()) ** 2))
        T0 = grid[int(np.argmin(errs))]
        return least_squares(residuals, [T0, np.mean(ly - np.log(F_and_dF(T0)[0]))], jac=jac,
                             method="lm",
                             xtol=1e-10, ftol=1e-14, gtol=1e-15)

    sol = fit()
    reps = 200
    scipy_s = sorted(timeit.repeat(fit, number=reps, repeat=7))[3] / reps

    out = subprocess.run([bench, "--benchmark_filter=BM_FitSamplesTinySolver$",
                          "--benchmark_repetitions=7", "--benchmark_format=json"],
                         check=True, capture_output=True, text=True).stdout
    runs = json.loads(out)["benchmarks"]
    med = [b for b in runs if b.get("aggregate_name") == "median"][0]
    ours_s = med["real_time"] * {"ns": 1e-9, "us": 1e-6, "ms": 1e-3}[med["time_unit"]]
    print(f"samples: {len(y)}; T (C++ TinySolver) = {ours_T:.6f}, T (scipy lm) = {sol.x[0]:.6f}, "
          f"|diff| = {abs(ours_T - sol.x[0]):.2e}")
    print(f"median time per fit: C++ {ours_s * 1e6:.1f} us, scipy {scipy_s * 1e6:.1f} us, "
          f"ratio scipy/C++ = {scipy_s / ours_s:.1f}x")


if __name__ == "__main__":
    main()
