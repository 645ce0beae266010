#!/usr/bin/env python3
"""Vectorised numpy version of the CPU rendering benchmark, for bench/render_compare.py.

Same frames and the same work as bench/render_bench.cpp's baselines: Eq. 16 with Γ_c = exp(−β_c·s)
(one β per channel, fitted to Γ(1 km) at T = 4.36), pixels without geometry left as they are;
8-bit frames decoded through a 256-entry table and re-encoded with the sRGB formula.
Prints one JSON object: {"numpy": {"W/H/u8": median_ms, ...}, "numpy_version": ...}.
Usage: render_numpy.py [--repetitions N] [--sizes 1920x1080,3840x2160]
"""
import argparse
import json
import sys
import time

import numpy as np

BETA = np.array([3.13e-4, 3.88e-4, 5.63e-4], dtype=np.float32)
AIRLIGHT = np.array([0.8, 0.85, 0.9], dtype=np.float32)


def frame(w, h, u8):
    """Pixel (x, y, c) = ((3x + 5y + 7c) mod 256) [/255]; depth 100 m · 600^(((7x + 13y) mod 1000)/999)."""
    y, x = np.mgrid[0:h, 0:w]
    c = np.arange(3)
    codes = ((3 * x[..., None] + 5 * y[..., None] + 7 * c) % 256).astype(np.uint8)
    img = codes if u8 else (codes.astype(np.float32) / np.float32(255.0))
    depth = (100.0 * 600.0 ** (((7 * x + 13 * y) % 1000) / 999.0)).astype(np.float32)
    return np.ascontiguousarray(img), depth


DECODE = np.array([v / 12.92 if v <= 0.04045 else ((v + 0.055) / 1.055) ** 2.4
                   for v in np.arange(256) / 255.0], dtype=np.float32)


def apply_float(img, depth):
    gamma = np.exp(-depth[..., None] * BETA)
    hazed = img * gamma + AIRLIGHT * (np.float32(1.0) - gamma)
    geometry = (depth > 0) & np.isfinite(depth)
    return np.where(geometry[..., None], hazed, img)


def apply_u8(img, depth):
    linear = DECODE[img]
    hazed = np.clip(apply_float(linear, depth), 0.0, 1.0)
    encoded = np.where(hazed <= 0.0031308, 12.92 * hazed, 1.055 * hazed ** (1 / 2.4) - 0.055)
    out = np.rint(encoded * 255.0).astype(np.uint8)
    geometry = (depth > 0) & np.isfinite(depth)
    return np.where(geometry[..., None], out, img)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repetitions", type=int, default=5)
    ap.add_argument("--sizes", default="1920x1080,3840x2160")
    args = ap.parse_args()
    results = {}
    for size in args.sizes.split(","):
        w, h = (int(v) for v in size.split("x"))
        for u8 in (0, 1):
            img, depth = frame(w, h, u8)
            fn = apply_u8 if u8 else apply_float
            fn(img, depth)  # warm-up
            times = []
            for _ in range(args.repetitions):
                t0 = time.perf_counter()
                fn(img, depth)
                times.append(time.perf_counter() - t0)
            results[f"{w}/{h}/{u8}"] = 1e3 * float(np.median(times))
            print(f"numpy {w}x{h} u8={u8}: {results[f'{w}/{h}/{u8}']:.1f} ms", file=sys.stderr)
    json.dump({"numpy": results, "numpy_version": np.__version__}, sys.stdout)
    print()


if __name__ == "__main__":
    main()
