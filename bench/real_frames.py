#!/usr/bin/env python3
"""Turbidity from the real camera frames of ../shared/data/cam: one markdown table per source.

    python3 bench/real_frames.py --aerial build/bin/aerial [--cam ../shared/data/cam]

Each frame is estimated by the CLI with its geometry only (the defaults otherwise: an
uncalibrated camera, the response exponent fitted); the table gives T, σ_T (and its two parts),
the response exponent p, the residual, the warnings and the estimator's time per frame
(`seconds_per_run`, the library call without decoding). The frames are read in place (their
licences keep them out of the repository); the geometry of each source is its README's.
"""
import argparse
import datetime
import glob
import json
import os
import re
import subprocess
import sys


def run(aerial, path, flags):
    p = subprocess.run([aerial, "estimate", path, "--json", *flags], capture_output=True, text=True)
    if p.returncode != 0:
        return None, p.stderr.strip().splitlines()[-1] if p.stderr.strip() else "exit %d" % p.returncode
    text = p.stdout.replace("Infinity", "1e999").replace("NaN", "null")
    return json.loads(text), None


def fmt(v, spec="%.3f"):
    return "—" if v is None else (spec % v if abs(v) < 1e300 else "∞")


SUMMARY = []


def table(title, rows, aerial):
    results = []
    print("\n### %s\n" % title)
    print("| frame | T | σ_T | σ fit / sky | p | residual | time ms | warnings |")
    print("|---|---|---|---|---|---|---|---|")
    for name, path, flags in rows:
        d, err = run(aerial, path, flags)
        if d is None:
            print("| %s | — | — | — | — | — | — | %s |" % (name, err))
            continue
        r = d["runs"][0]
        results.append((r, d["seconds_per_run"]))
        warn = "; ".join(w.split(":")[0][:48] for w in r["warnings"]) or "—"
        print("| %s | %s | %s | %s / %s | %s | %s | %.1f | %s |" % (
            name, fmt(r["turbidity"], "%.2f"), fmt(r["turbidity_sigma"], "%.2f"),
            fmt(r.get("turbidity_sigma_fit"), "%.2f"), fmt(r.get("turbidity_sigma_sky"), "%.2f"),
            fmt(r.get("response_exponent"), "%.2f"), fmt(r["residual_rms"]),
            1000 * d["seconds_per_run"], warn))
    SUMMARY.append((title.split(",")[0], len(rows), results))


def summary():
    def rng(v, spec="%.2f"):
        v = [x for x in v if x is not None and abs(x) < 1e300]
        return "—" if not v else (spec % min(v)) + "–" + (spec % max(v))
    print("\n### Summary\n")
    print("| source | frames | not flagged | T | σ_T | p | residual | ms / frame |")
    print("|---|---|---|---|---|---|---|---|")
    for name, n, res in SUMMARY:
        rs = [r for r, _ in res]
        print("| %s | %d | %d | %s | %s | %s | %s | %s |" % (
            name, n, sum(not r["poor_fit"] for r in rs), rng([r["turbidity"] for r in rs]),
            rng([r["turbidity_sigma"] for r in rs]), rng([r.get("response_exponent") for r in rs]),
            rng([r["residual_rms"] for r in rs], "%.3f"), rng([1000 * t for _, t in res], "%.1f")))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--aerial", required=True)
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--cam", default=os.path.join(here, "..", "..", "shared", "data", "cam"))
    a = ap.parse_args()
    if not os.path.isfile(os.path.join(a.cam, "manifest.csv")):
        sys.exit("real_frames: no camera frames at %s (../shared/data/cam; --cam DIR)" % a.cam)

    rows = []
    for f in sorted(glob.glob(os.path.join(a.cam, "pyclamster_uhh/wolf_20160530/*.jpg"))):
        m = re.search(r"Wolf_(\d{8})_(\d{6})_UTCp1", f)
        t = datetime.datetime.strptime(m.group(1) + m.group(2), "%Y%m%d%H%M%S") - datetime.timedelta(hours=1)
        rows.append((t.strftime("%H:%M UTC"), f, ["--utc", t.strftime("%Y-%m-%dT%H:%M:%SZ"), "--lat", "53.99777",
                                                  "--lon", "9.56673", "--fov-deg", "162.5", "--north-deg", "344.53"]))
    table("pyclamster Wolf, 2016-05-30, clear (23 frames, 1920², equidistant 11.816 px/deg, north 344.53°)",
          rows, a.aerial)

    labels = {}
    for line in open(os.path.join(a.cam, "pyclamster_uhh/sun_labels.csv")).read().splitlines()[1:]:
        c = line.split(",")
        labels[os.path.basename(c[0])] = c[3]
    rows = []
    for f in sorted(glob.glob(os.path.join(a.cam, "pyclamster_uhh/wettermast_20160615/*.jpg"))):
        utc = labels[os.path.basename(f)]
        rows.append((utc[11:16] + " UTC", f, ["--utc", utc, "--lat", "53.519917", "--lon", "10.105139", "--fov-deg", "180",
                                               "--radius-px", "1054.6", "--center-offset-px", "12.3,-4.5",
                                               "--north-deg", "359.53"]))
    table("pyclamster Wettermast, 2016-06-15, thin overcast 8/8 (6 frames)", rows, a.aerial)

    manifest = {}
    for line in open(os.path.join(a.cam, "manifest.csv")).read().splitlines()[1:]:
        manifest[line.split(",")[0]] = line
    rows = []
    for f in sorted(glob.glob(os.path.join(a.cam, "kider2014_cornell/*_crop722.jpg"))):
        key = "kider2014_cornell/" + os.path.basename(f)
        utc = re.search(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ", manifest[key]).group(0)
        rows.append((os.path.basename(f)[:13] + " EST", f,
                     ["--utc", utc, "--lat", "42.443441", "--lon", "-76.481638", "--projection", "fisheye-polynomial",
                      "--radial-poly", "0.7230,0.0252,-0.0499,-0.0004325", "--north-deg", "180"]))
    table("Kider et al. 2014 rig, Sigma 8 mm crops (722², polynomial lens, north down)", rows, a.aerial)

    f = os.path.join(a.cam, "skipd_stanford/20170520080000.jpg")
    table("SKIPP'D, Stanford, 2017-05-20 08:00 PDT, clear (2048², rim-fitted circle)",
          [("15:00 UTC", f, ["--utc", "2017-05-20T15:00:00Z", "--lat", "37.424107", "--lon", "-122.174199",
                              "--fov-deg", "180", "--radius-px", "966", "--center-offset-px", "-18.4,-59.5",
                              "--north-deg", "14.036"])], a.aerial)
    summary()


if __name__ == "__main__":
    main()
