#!/usr/bin/env python3
"""Times two render_bench binaries (say, a build of an older commit and this one) on the same cases,
alternating them round by round so that drift of a shared machine hits both alike, and prints per
case the median of each and the ratio new / old.

For a change to the fast kernels alone, bench/kernel_ab.py resolves much smaller differences
(both kernels in one process, timed call by call); this script times whole render calls, full
frames and anything else render_bench covers.

Usage: bench/render_ab.py OLD_BENCH NEW_BENCH [--filter REGEX] [--rounds 5]
Example (before/after):
  git worktree add /tmp/old eb0f417
  cmake -S /tmp/old -B /tmp/old/build -G Ninja -DCMAKE_BUILD_TYPE=Release
  cmake --build /tmp/old/build --target render_bench
  bench/render_ab.py /tmp/old/build/bin/render_bench build/bin/render_bench \
    --filter 'BM_AerialFormat/w:1920/h:1080/fmt:[0-3]/op:[0-2]/threads:1'
"""
import argparse
import json
import statistics
import subprocess


def run(binary, filt):
    out = subprocess.run([binary, f"--benchmark_filter={filt}", "--benchmark_min_time=0.15",
                          "--benchmark_format=json"], check=True, capture_output=True,
                         text=True).stdout
    return {b["run_name"]: b["real_time"] for b in json.loads(out)["benchmarks"]}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--filter", default="BM_AerialFormat/w:1920/h:1080/fmt:[0-3]/op:0/threads:1")
    ap.add_argument("--rounds", type=int, default=5)
    args = ap.parse_args()
    times = {args.old: {}, args.new: {}}
    for r in range(args.rounds):
        order = (args.old, args.new) if r % 2 == 0 else (args.new, args.old)
        for b in order:
            for name, t in run(b, args.filter).items():
                times[b].setdefault(name, []).append(t)
    print(f"medians of {args.rounds} alternating runs; old = {args.old}, new = {args.new}")
    print("| case | old ms | new ms | new / old |")
    print("|---|---|---|---|")
    for name in sorted(times[args.old]):
        if name not in times[args.new]:
            continue
        a = statistics.median(times[args.old][name])
        b = statistics.median(times[args.new][name])
        print(f"| {name} | {a:.2f} | {b:.2f} | {b / a:.2f} |")


if __name__ == "__main__":
    main()
