#!/usr/bin/env python3
"""Runs bench/render_bench (aerial, OpenCV expressions, memcpy) and bench/render_numpy.py on the same
frames and prints one table with ratios. Timings: median of --repetitions runs each.

Usage: bench/render_compare.py [--bench BUILD/bin/render_bench] [--repetitions 5] [--quick]
                               [--min-time 0.1]
Goals checked: float RGB ≥ 50 % of the memcpy roofline, ≥ 10× numpy, ≥ 3× OpenCV expressions;
30 % geometry ≥ 2× faster than full geometry; every 8-bit format (RGB8, RGBA8, BGR8, sRGB) within
1.2× of RGB32F for apply, remove and transfer, one thread. AERIAL_RENDER_ISA=avx2 (or
baseline) times a narrower kernel set than the CPU's widest. Exits 77 when this interpreter has no
numpy (the comparison needs it), 1 when a table row is missing (a case render_bench no longer
reports as this script reads it); ctest's bench.render_compare_smoke runs it with --repetitions 1
--min-time 0.01, so such a change fails a test instead of the next person who times it.
"""
import argparse
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def run_bench(path, reps, quick, min_time):
    args = [path, "--benchmark_format=json", f"--benchmark_repetitions={reps}",
            "--benchmark_report_aggregates_only=true", f"--benchmark_min_time={min_time}",
            # repetitions of all cases interleaved in random order: load drift (other jobs on
            # the machine) hits aerial and its baselines alike instead of one of them
            "--benchmark_enable_random_interleaving=true"]
    # the frame cases only (render_bench also times the encode alone, BM_EncodeSrgb)
    args.append("--benchmark_filter=w:1920/" if quick else "--benchmark_filter=/w:")
    if os.environ.get("AERIAL_RENDER_ISA"):
        print(f"AERIAL_RENDER_ISA={os.environ['AERIAL_RENDER_ISA']}", file=sys.stderr)
    out = subprocess.run(args, check=True, capture_output=True, text=True).stdout
    data = json.loads(out)
    times, context = {}, data["context"]
    for b in data["benchmarks"]:
        # one repetition reports no aggregates: its single run is the median
        if b.get("aggregate_name", "median" if reps == 1 else None) != "median":
            continue
        # BM_Aerial/w:1920/h:1080/u8:0/threads:1/real_time_median
        parts = b["run_name"].split("/")
        name = parts[0]
        vals = {p.split(":")[0]: int(p.split(":")[1]) for p in parts[1:] if ":" in p}
        if "w" not in vals:
            raise SystemExit(f"render_compare.py: unexpected case {b['run_name']} (no frame size)")
        if name == "BM_AerialFormat":
            key = (name, vals["w"], vals["h"], vals["fmt"], vals["op"], vals["threads"])
        else:
            key = (name, vals["w"], vals["h"], vals["u8"], vals["threads"])
        times[key] = b["real_time"]  # ms (Unit kMillisecond)
    return times, context


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bench", default=os.path.join(HERE, "..", "build", "bin", "render_bench"))
    ap.add_argument("--repetitions", type=int, default=5)
    ap.add_argument("--quick", action="store_true", help="1920x1080 only")
    ap.add_argument("--min-time", type=float, default=0.1,
                    help="seconds each C++ case runs at least, per repetition")
    args = ap.parse_args()
    try:
        import numpy  # noqa: F401  (render_numpy.py runs under this interpreter)
    except ImportError:
        print("render_compare.py: numpy is not installed for this python; skipped", file=sys.stderr)
        sys.exit(77)
    t, ctx = run_bench(args.bench, args.repetitions, args.quick, args.min_time)
    sizes = "1920x1080" if args.quick else "1920x1080,3840x2160"
    np_out = subprocess.run([sys.executable, os.path.join(HERE, "render_numpy.py"),
                             f"--repetitions={args.repetitions}", f"--sizes={sizes}"],
                            check=True, capture_output=True, text=True).stdout
    npj = json.loads(np_out)
    numpy_ms = npj["numpy"]

    print(f"host: {ctx.get('host_name', '?')}, {ctx.get('num_cpus')} CPUs @ {ctx.get('mhz_per_cpu')} MHz, "
          f"load avg {ctx.get('load_avg')}; render kernels {ctx.get('render_isa', '?')}; "
          f"numpy {npj['numpy_version']}; medians of {args.repetitions}")
    print()
    hdr = ("| frame | format | threads | memcpy ms | aerial ms | % of roofline | OpenCV ms | "
           "aerial × OpenCV | numpy ms (1 thread) | aerial × numpy |")
    print(hdr)
    print("|---|---|---|---|---|---|---|---|---|---|")
    goals = []
    for w, h in ([(1920, 1080)] if args.quick else [(1920, 1080), (3840, 2160)]):
        for u8 in (0, 1):
            for th in (1, 2):
                mc = t.get(("BM_Memcpy", w, h, u8, th))
                ae = t.get(("BM_Aerial", w, h, u8, th))
                cv = t.get(("BM_OpenCV", w, h, u8, th))
                npm = numpy_ms.get(f"{w}/{h}/{u8}")
                if None in (mc, ae, cv, npm):
                    continue
                roof = 100.0 * mc / ae
                print(f"| {w}×{h} | {'RGB8 sRGB' if u8 else 'RGB32F'} | {th} | {mc:.2f} | {ae:.2f} | "
                      f"{roof:.0f} % | {cv:.1f} | {cv / ae:.1f}× | {npm:.1f} | {npm / ae:.1f}× |")
                if not u8:
                    goals.append((f"{w}×{h} float, {th} thread(s)", roof, cv / ae, npm / ae))
    print()
    print("| frame | threads | full, out of place ms | 30 % band | 30 % scattered | full, in place ms | "
          "30 % band | 30 % scattered | in place: full / band | full / scattered |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    skip_goal = []
    for w, h in ([(1920, 1080)] if args.quick else [(1920, 1080), (3840, 2160)]):
        for th in (1, 2):
            k = lambda n: t.get((n, w, h, 0, th))
            vals = [k("BM_Aerial"), k("BM_AerialBand30"), k("BM_AerialScatter30"), k("BM_AerialInPlace"),
                    k("BM_AerialInPlaceBand30"), k("BM_AerialInPlaceScatter30")]
            if None in vals:
                continue
            print(f"| {w}×{h} | {th} | " + " | ".join(f"{v:.2f}" for v in vals) +
                  f" | {vals[3] / vals[4]:.1f}× | {vals[3] / vals[5]:.1f}× |")
            skip_goal.append((f"{w}×{h}, {th} thread(s)", vals[3] / vals[4], vals[3] / vals[5],
                              vals[0] / vals[1]))
    print()
    # Every 8-bit format and operation against RGB32F on the same frame, one thread; and
    # what a second thread gives.
    print("| frame | operation | RGB32F ms | RGB8 ms | × RGB32F | RGBA8 ms | × RGB32F | BGR8 ms | "
          "× RGB32F | 8-bit 2 threads / 1 (RGB8, RGBA8, BGR8) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    u8_goal = []
    for w, h in ([(1920, 1080)] if args.quick else [(1920, 1080), (3840, 2160)]):
        for op, op_name in enumerate(("apply", "remove", "transfer")):
            f = lambda fmt, th=1: t.get(("BM_AerialFormat", w, h, fmt, op, th))
            if None in (f(0), f(1), f(2), f(3)):
                continue
            ratios = [f(k) / f(0) for k in (1, 2, 3)]
            scaling = [f(k, 2) / f(k) if f(k, 2) else float("nan") for k in (1, 2, 3)]
            print(f"| {w}×{h} | {op_name} | {f(0):.2f} | {f(1):.2f} | {ratios[0]:.2f} | {f(2):.2f} | "
                  f"{ratios[1]:.2f} | {f(3):.2f} | {ratios[2]:.2f} | " +
                  ", ".join(f"{x:.2f}" for x in scaling) + " |")
            u8_goal.append((f"{w}×{h} {op_name}", max(ratios)))
    print()
    # Every table row must have come out: a row is left out when one of its cases is missing from
    # render_bench's output (a renamed case, a parse that no longer matches).
    n_sizes = 1 if args.quick else 2
    missing = [f"{what}: {len(rows)} of {want} rows" for what, rows, want in
               (("frames", goals, 2 * n_sizes), ("skipping", skip_goal, 2 * n_sizes),
                ("8-bit formats", u8_goal, 3 * n_sizes)) if len(rows) != want]
    if missing:
        raise SystemExit("render_compare.py: cases missing from render_bench's output (" +
                         "; ".join(missing) + ")")
    for name, worst in u8_goal:
        print(f"goal 8-bit {name}: slowest 8-bit format {worst:.2f}× RGB32F, one thread "
              f"(≤ 1.2: {'met' if worst <= 1.2 else 'NOT met'})")
    for name, roof, xcv, xnp in goals:
        print(f"goal {name}: roofline {roof:.0f} % (≥ 50: {'met' if roof >= 50 else 'NOT met'}), "
              f"× OpenCV {xcv:.1f} (≥ 3: {'met' if xcv >= 3 else 'NOT met'}), "
              f"× numpy {xnp:.1f} (≥ 10: {'met' if xnp >= 10 else 'NOT met'})")
    for name, band, scat, oop in skip_goal:
        print(f"goal skipping {name}: in place full/30 % band {band:.1f}×, full/30 % scattered {scat:.1f}×, "
              f"out of place full/band {oop:.1f}× (≥ 2: {'met' if band >= 2 else 'NOT met'} for the band)")


if __name__ == "__main__":
    main()
