#!/usr/bin/env python3
"""End-to-end wall time of `aerial apply` (load → apply → save) against the kernel time of the
same run (the `seconds` of its --json report: the aerial_render_apply call alone), for an EXR
image with each compression and for a PNG image.

    python3 bench/cli_wall.py --aerial build/bin/aerial [--size 3840x2160] [--repetitions 5]
                              [--png-levels]

The inputs are synthetic and made here: a float RGB image (smooth gradients with per-pixel noise,
like a photograph) and a depth map (200 m to 20 km), both written as uncompressed EXR by this
script; the EXR input of each compression row is that image re-saved by `aerial apply
--compression C`, and the PNG input by `aerial apply -o in.png`. The depth map stays uncompressed
in every row. Each row prints the median wall time, the median kernel time, their ratio and the
output's size; a second table splits each row's wall time into stages (the run's --json stage
times, and the output's bytes written and fsync'ed apart: fsync is what AERIAL_FSYNC=1 adds).
Timings are printed, not asserted (ctest bench.cli_wall_smoke only checks that the
runs succeed and their reports parse).
"""
import argparse
import json
import math
import os
import random
import statistics
import struct
import subprocess
import sys
import tempfile
import time

COMPRESSIONS = ("none", "rle", "zips", "zip", "piz")
APPLY_ARGS = ["--turbidity", "3", "--airlight", "0.8,0.85,0.9"]


def write_exr_none(path, width, height, channels, pixel, header_only=False):
    """A scanline EXR, NO_COMPRESSION, FLOAT channels; pixel(x, y) → tuple of `channels` floats
    in the order of `names` (EXR stores channels sorted by name: B, G, R or Y)."""
    names = ["B", "G", "R"] if channels == 3 else ["Y"]

    def attr(name, kind, data):
        return name.encode() + b"\0" + kind.encode() + b"\0" + struct.pack("<i", len(data)) + data

    chlist = b"".join(n.encode() + b"\0" + struct.pack("<iB3xii", 2, 0, 1, 1) for n in names) + b"\0"
    box = struct.pack("<iiii", 0, 0, width - 1, height - 1)
    header = (struct.pack("<ii", 20000630, 2) + attr("channels", "chlist", chlist) +
              attr("compression", "compression", b"\0") + attr("dataWindow", "box2i", box) +
              attr("displayWindow", "box2i", box) + attr("lineOrder", "lineOrder", b"\0") +
              attr("pixelAspectRatio", "float", struct.pack("<f", 1.0)) +
              attr("screenWindowCenter", "v2f", struct.pack("<ff", 0, 0)) +
              attr("screenWindowWidth", "float", struct.pack("<f", 1.0)) + b"\0")
    line_bytes = width * 4 * len(names)
    first = len(header) + 8 * height
    offsets = struct.pack("<%dQ" % height, *[first + y * (8 + line_bytes) for y in range(height)])
    with open(path, "wb") as f:
        f.write(header + offsets)
        if header_only:
            return
        for y in range(height):
            rows = [[0.0] * width for _ in names]
            for x in range(width):
                v = pixel(x, y)
                for c, n in enumerate(names):
                    rows[c][x] = v[2 - c] if channels == 3 else v[0]  # B, G, R from R, G, B
            f.write(struct.pack("<ii", y, line_bytes))
            for r in rows:
                f.write(struct.pack("<%df" % width, *r))


def write_planes(path, width, height, planes):
    """Like write_exr_none, from numpy float32 planes (height × width each, in R, G, B or Y order)."""
    import numpy as np
    names = ["B", "G", "R"] if len(planes) == 3 else ["Y"]
    ordered = planes[::-1] if len(planes) == 3 else planes
    write_exr_none(path, width, height, len(planes), None, header_only=True)
    with open(path, "ab") as f:
        line_bytes = width * 4 * len(names)
        for y in range(height):
            f.write(struct.pack("<ii", y, line_bytes))
            f.write(np.ascontiguousarray(np.stack([p[y] for p in ordered])).astype("<f4").tobytes())


def make_inputs(folder, width, height, aerial):
    rnd = random.Random(1)
    img = os.path.join(folder, "image_none.exr")
    depth = os.path.join(folder, "depth.exr")

    def colour(x, y):
        u, v = x / width, y / height
        base = (u, v, 0.5 + 0.5 * math.sin(x / 97.0) * math.cos(y / 53.0))
        return tuple(min(1.0, max(0.0, 0.8 * b + rnd.gauss(0, 0.02))) for b in base)

    try:
        import numpy as np
    except ImportError:
        np = None
    if np is not None:  # the same images, fast
        y, x = np.mgrid[0:height, 0:width].astype(np.float64)
        g = np.random.default_rng(1)
        base = [x / width, y / height, 0.5 + 0.5 * np.sin(x / 97.0) * np.cos(y / 53.0)]
        write_planes(img, width, height,
                     [np.clip(0.8 * b + g.normal(0, 0.02, b.shape), 0, 1).astype(np.float32)
                      for b in base])
        write_planes(depth, width, height, [(200.0 + 20000.0 * (y / height) ** 2 +
                                             100 * np.sin(x / 200)).astype(np.float32)])
    else:
        write_exr_none(img, width, height, 3, colour)
        write_exr_none(depth, width, height, 1,
                       lambda x, y: (200.0 + 20000.0 * (y / height) ** 2 + 100 * math.sin(x / 200),))
    inputs = {}
    for c in COMPRESSIONS:
        path = os.path.join(folder, "image_%s.exr" % c)
        run([aerial, "apply", img, "--depth", depth] + APPLY_ARGS + ["--compression", c, "-o", path])
        inputs[c] = path
    inputs["png"] = os.path.join(folder, "image.png")
    run([aerial, "apply", img, "--depth", depth] + APPLY_ARGS + ["-o", inputs["png"]])
    return inputs, depth


def run(cmd):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        sys.exit("cli_wall: %s: exit %d: %s" % (" ".join(cmd), p.returncode, p.stderr.strip()))
    return p.stdout


def time_write(path, repetitions):
    """Median seconds to write the bytes of `path` to a new file beside it (to the page cache, as
    the library does by default) and, apart, to fsync that file (what AERIAL_FSYNC=1 adds)."""
    with open(path, "rb") as f:
        data = f.read()
    writes, syncs = [], []
    for _ in range(repetitions):
        copy = path + ".copy"
        t0 = time.perf_counter()
        fd = os.open(copy, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
        view = memoryview(data)
        while view:
            view = view[os.write(fd, view):]
        t1 = time.perf_counter()
        os.fsync(fd)
        t2 = time.perf_counter()
        os.close(fd)
        os.unlink(copy)
        writes.append(t1 - t0)
        syncs.append(t2 - t1)
    return statistics.median(writes), statistics.median(syncs)


STAGES = ("image_load_seconds", "depth_load_seconds", "seconds", "save_seconds")


def time_apply(aerial, image, depth, out, extra, repetitions, threads):
    walls, kernels, stages = [], [], []
    for _ in range(repetitions):
        cmd = [aerial, "apply", image, "--depth", depth] + APPLY_ARGS + extra + \
            ["--threads", str(threads), "-o", out, "--json"]
        t0 = time.perf_counter()
        stdout = run(cmd)
        walls.append(time.perf_counter() - t0)
        report = json.loads(stdout)
        kernels.append(float(report["seconds"]))
        stages.append([float(report[k]) for k in STAGES])
        if report["pixels_processed"] + report["pixels_skipped"] <= 0:
            sys.exit("cli_wall: %s: the report counts no pixels" % " ".join(cmd))
    medians = [statistics.median(column) for column in zip(*stages)]
    return statistics.median(walls), statistics.median(kernels), os.path.getsize(out), medians


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--aerial", required=True, help="the aerial CLI binary")
    ap.add_argument("--size", default="3840x2160", help="WxH of the synthetic image")
    ap.add_argument("--repetitions", type=int, default=5, help="runs per row (median)")
    ap.add_argument("--threads", type=int, default=0, help="--threads of each run (0: all cores)")
    ap.add_argument("--png-levels", action="store_true",
                    help="also a row per --png-level 0 to 9 (the PNG output's level)")
    ap.add_argument("--work", help="folder for the inputs and outputs (default: a temporary one)")
    a = ap.parse_args()
    width, height = (int(v) for v in a.size.lower().split("x"))
    with tempfile.TemporaryDirectory(dir=a.work) as folder:
        inputs, depth = make_inputs(folder, width, height, a.aerial)
        print("aerial apply %dx%d, %d repetitions (median), --threads %d, depth EXR uncompressed"
              % (width, height, a.repetitions, a.threads))
        print("%-16s %9s %9s %7s %9s" % ("case", "wall_s", "kernel_s", "ratio", "out_MB"))
        rows = [("exr " + c, inputs[c], ".exr", ["--compression", c]) for c in COMPRESSIONS]
        rows.append(("png default", inputs["png"], ".png", []))
        if a.png_levels:
            rows += [("png level %d" % k, inputs["png"], ".png", ["--png-level", str(k)])
                     for k in range(10)]
        breakdown = []
        for name, image, ext, extra in rows:
            out = os.path.join(folder, "out" + ext)
            wall, kernel, size, stages = time_apply(a.aerial, image, depth, out, extra,
                                                    a.repetitions, a.threads)
            ratio = wall / kernel if kernel > 0 else float("inf")
            print("%-16s %9.4f %9.4f %7.1f %9.2f" % (name, wall, kernel, ratio, size / 1e6))
            sys.stdout.flush()
            breakdown.append((name, wall, stages, time_write(out, a.repetitions)))
        # Where the wall time goes (medians, seconds): the run's own --json stage times; write and
        # fsync timed apart on the output's bytes (encode = save − write); other = wall − stages
        # (process start, allocation, parsing).
        print("\nstages (s)       %7s %7s %7s %7s %7s %7s %7s %7s" %
              ("image", "depth", "kernel", "save", "encode", "write", "other", "fsync"))
        for name, wall, (image_s, depth_s, kernel_s, save_s), (write_s, sync_s) in breakdown:
            other = wall - image_s - depth_s - kernel_s - save_s
            print("%-16s %7.3f %7.3f %7.3f %7.3f %7.3f %7.3f %7.3f %7.3f" %
                  (name, image_s, depth_s, kernel_s, save_s, save_s - write_s, write_s, other,
                   sync_s))
    return 0


if __name__ == "__main__":
    sys.exit(main())
