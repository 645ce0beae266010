#!/usr/bin/env python3
"""Waits for a quiet machine, then runs bench/render_compare.py (its 8-bit/float ratios).

Why: on a shared machine the one-thread float apply is memory-bound and the 8-bit one is not, so
load from neighbours moves their ratio either way, by more than the differences worth measuring. A run is worth quoting only when the machine is quiet; this script finds such windows
instead of a person re-running by hand.

How: every --interval seconds, a probe (render_bench: the one-thread memcpy of the 1080p float
frame and the RGB32F apply, medians of 5). When both are at or under their limits (--memcpy-ms,
--float-ms: this repository's quiet figures on its 2-core EPYC VM, bench/RESULTS.md; another
machine needs its own), render_compare.py runs with the given arguments and its output is saved
to OUT/compare_HHMMSS.txt; a probe right after is logged too, so a window that closed during the
run shows. Every probe goes to OUT/probe.log. Stops after --runs quiet runs or --hours.

Usage: bench/quiet_run.py [--bench build/bin/render_bench] [--out quiet-runs] [--runs 1]
                          [--hours 2] [--interval 120] [--memcpy-ms 1.45] [--float-ms 1.70]
                          [-- render_compare.py arguments, e.g. --repetitions 7 --quick]
Exits 0 after --runs quiet runs, 3 when --hours passed first, 2 on a usage error, and
render_compare.py's status when that fails (77: no numpy).
"""
import argparse
import datetime
import json
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
PROBE = ("(BM_AerialFormat/w:1920/h:1080/fmt:0/op:0/threads:1"
         "|BM_Memcpy/w:1920/h:1080/u8:0/threads:1)/")


def probe(bench):
    """Median ms of the one-thread float-frame memcpy and RGB32F apply at 1080p."""
    out = subprocess.run([bench, f"--benchmark_filter={PROBE}", "--benchmark_format=json",
                          "--benchmark_repetitions=5", "--benchmark_report_aggregates_only=true"],
                         check=True, capture_output=True, text=True).stdout
    ms = {}
    for b in json.loads(out)["benchmarks"]:
        if b.get("aggregate_name") == "median":
            ms["memcpy" if b["run_name"].startswith("BM_Memcpy") else "float"] = b["real_time"]
    if set(ms) != {"memcpy", "float"}:
        raise SystemExit(f"quiet_run.py: {bench} no longer reports the probe's cases ({PROBE})")
    return ms["memcpy"], ms["float"]


def main():
    argv = sys.argv[1:]
    rest = argv[argv.index("--") + 1:] if "--" in argv else []
    argv = argv[:argv.index("--")] if "--" in argv else argv
    ap = argparse.ArgumentParser()
    ap.add_argument("--bench", default=os.path.join(HERE, "..", "build", "bin", "render_bench"))
    ap.add_argument("--out", default="quiet-runs", help="directory for the log and the runs")
    ap.add_argument("--runs", type=int, default=1, help="quiet runs to make before stopping")
    ap.add_argument("--hours", type=float, default=2.0, help="give up after this long")
    ap.add_argument("--interval", type=float, default=120.0, help="seconds between probes")
    ap.add_argument("--memcpy-ms", type=float, default=1.45)
    ap.add_argument("--float-ms", type=float, default=1.70)
    args = ap.parse_args(argv)
    if args.runs < 1 or args.hours <= 0 or args.interval < 0:
        ap.error("--runs ≥ 1, --hours > 0 and --interval ≥ 0 expected")
    if not os.path.exists(args.bench):
        ap.error(f"--bench {args.bench}: not built (cmake --build build --target render_bench)")
    os.makedirs(args.out, exist_ok=True)
    log = open(os.path.join(args.out, "probe.log"), "a", buffering=1)
    deadline = time.monotonic() + 3600 * args.hours
    done = 0
    while True:
        now = datetime.datetime.now(datetime.timezone.utc).strftime("%H:%M:%S")
        mc, fl = probe(args.bench)
        quiet = mc <= args.memcpy_ms and fl <= args.float_ms
        log.write(f"{now} memcpy {mc:.2f} ms, float apply {fl:.2f} ms{' quiet' if quiet else ''}\n")
        if quiet:
            name = os.path.join(args.out, f"compare_{now.replace(':', '')}.txt")
            r = subprocess.run([sys.executable, os.path.join(HERE, "render_compare.py"),
                                "--bench", args.bench, *rest], capture_output=True, text=True)
            with open(name, "w") as f:
                f.write(r.stdout + r.stderr)
            mc2, fl2 = probe(args.bench)
            log.write(f"  {name} (exit {r.returncode}); after it memcpy {mc2:.2f} ms, "
                      f"float apply {fl2:.2f} ms\n")
            print(f"quiet_run.py: {name}", file=sys.stderr)
            if r.returncode != 0:  # 77: no numpy for this interpreter (a skip); else a failure
                sys.stderr.write(r.stderr)
                return r.returncode
            done += 1
            if done >= args.runs:
                return 0
        if time.monotonic() + args.interval > deadline:
            print(f"quiet_run.py: no{' further' if done else ''} quiet window in {args.hours} h "
                  f"({os.path.join(args.out, 'probe.log')})", file=sys.stderr)
            return 3
        time.sleep(args.interval)


if __name__ == "__main__":
    sys.exit(main())
