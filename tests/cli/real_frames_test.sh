#!/usr/bin/env bash
# Turbidity from real camera frames (the sky cameras of ../shared/data/cam, read in place: their
# licences keep them out of this repository; its README gives provenance, time zones and
# geometry). With only the geometry given as flags, the defaults must handle an uncalibrated
# camera:
#  - the Wolf clear day (pyclamster, 23 frames): at least 80 % not flagged poor, and frames at most
#    10 min apart consistent within their reported σ;
#  - its geometry from the hand-labelled suns (calibrate-geometry): the predicted sun within 0.5°
#    rms, and the names' UTC+1 read as UTC found as a −1 h clock offset, not a moved centre;
#  - a wrong geometry on a real frame (north 180° off, a fisheye read as equirectangular, a
#    mirrored image) is flagged;
#  - the thin overcast of the Wettermast (6 frames) never gives a confident T: each is flagged or
#    has σ_T ≥ 1.
# $1 = path of the aerial binary. AERIAL_CAM_DIR overrides the frames' folder.
set -u
A="$1"
here="$(cd "$(dirname "$0")" && pwd)"
CAM="${AERIAL_CAM_DIR:-$here/../../../shared/data/cam}"
if [ ! -f "$CAM/manifest.csv" ]; then
  echo "SKIP: the camera frames are not at $CAM (../shared/data/cam beside the checkout; set AERIAL_CAM_DIR)"
  exit 0
fi
PY="${AERIAL_PYTHON:-python3}"
exec "$PY" - "$A" "$CAM" <<'PY'
import datetime, glob, json, math, os, re, subprocess, sys

aerial, cam = sys.argv[1], sys.argv[2]
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def estimate(path, *flags):
    p = subprocess.run([aerial, "estimate", path, "--json", *flags], capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit("FAIL: aerial estimate %s: exit %d: %s" % (path, p.returncode, p.stderr))
    return json.loads(p.stdout)["runs"][0]


# --- Wolf clear day: equidistant, 11.816 px/deg (162.5° across 1920 px), north 344.53° ------------
WOLF = ["--lat", "53.99777", "--lon", "9.56673", "--fov-deg", "162.5", "--north-deg", "344.53"]
frames = []
for f in sorted(glob.glob(os.path.join(cam, "pyclamster_uhh/wolf_20160530/*.jpg"))):
    m = re.search(r"Wolf_(\d{8})_(\d{6})_UTCp1", f)
    t = datetime.datetime.strptime(m.group(1) + m.group(2), "%Y%m%d%H%M%S") - datetime.timedelta(hours=1)
    utc = t.strftime("%Y-%m-%dT%H:%M:%SZ")
    frames.append((t, estimate(f, "--utc", utc, *WOLF)))
check(len(frames) == 23, "Wolf: 23 frames found (%d)" % len(frames))
print("  UTC    T      sigma  p      rms    flags")
for t, r in frames:
    print("  %s  %.3f  %.3f  %.3f  %.3f  %s" % (
        t.strftime("%H:%M"), r["turbidity"], r["turbidity_sigma"], r["response_exponent"],
        r["residual_rms"], "poor" if r["poor_fit"] else "-"))
good = sum(not r["poor_fit"] for _, r in frames)
check(good >= 0.8 * len(frames), "Wolf: %d of %d Preetham fits not flagged poor (>= 80 %%)" % (good, len(frames)))
for (t1, a), (t2, b) in zip(frames, frames[1:]):
    if (t2 - t1).total_seconds() > 600:
        continue
    d = abs(b["attenuation_turbidity"] - a["attenuation_turbidity"])
    s = math.hypot(a["attenuation_turbidity_sigma"], b["attenuation_turbidity_sigma"])
    check(d <= 2 * s, "Wolf %s-%s: |dT| %.3f within 2 sigma (%.3f)" % (t1.strftime("%H:%M"), t2.strftime("%H:%M"), d, 2 * s))

# --- the Wolf geometry from its hand-labelled suns, and a clock read one hour wrong -----------------
import csv, tempfile
labels_rows = [r for r in csv.DictReader(open(os.path.join(cam, "pyclamster_uhh/sun_labels.csv")))
               if r["site"] == "hungriger_wolf"]
with tempfile.TemporaryDirectory() as tmp:
    for name, column, suffix, offset in [("UTC", "timestamp_utc", "", 0),
                                          ("the names' UTC+1 read as UTC", "time_in_name_utc_plus_1", "Z", -1)]:
        path = os.path.join(tmp, "fixes.csv")
        with open(path, "w") as f:
            f.write("utc,x,y\n")
            for r in labels_rows:  # label = pixel index: its centre is index + 0.5
                f.write("%s%s,%s,%s\n" % (r[column], suffix, float(r["sun_col"]) + 0.5, float(r["sun_row"]) + 0.5))
        p = subprocess.run([aerial, "calibrate-geometry", path, "--size", "1920x1920", "--lat", "53.99777",
                            "--lon", "9.56673", "--json"], capture_output=True, text=True)
        check(p.returncode == 0, "calibrate-geometry (%s): exit %d %s" % (name, p.returncode, p.stderr.strip()))
        if p.returncode == 0:
            g = json.loads(p.stdout)
            check(g["rms_deg"] <= 0.5, "Wolf geometry (%s): predicted sun %.3f deg rms from the labels (<= 0.5)" % (name, g["rms_deg"]))
            check(g["clock_offset_h"] == offset, "Wolf geometry (%s): clock offset %+d h (expected %+d)" % (name, g["clock_offset_h"], offset))
            check(abs(g["north_deg"] - 344.53) < 0.5 and not g["mirrored"] and
                  max(abs(c) for c in g["center_offset_px"]) < 8,
                  "Wolf geometry (%s): north %.2f, centre offset %s, mirrored %s" % (
                      name, g["north_deg"], g["center_offset_px"], g["mirrored"]))

# --- a wrong geometry on a real frame is flagged ----------------------------------------------------
f = glob.glob(os.path.join(cam, "pyclamster_uhh/wolf_20160530/*_120400_*.jpg"))[0]
base = ["--utc", "2016-05-30T11:04:00Z", "--lat", "53.99777", "--lon", "9.56673", "--fov-deg", "162.5"]
for name, flags in [("north 180 deg off", ["--north-deg", "164.53"]),
                    ("read as equirectangular", ["--north-deg", "344.53", "--projection", "equirectangular"]),
                    ("mirrored", ["--north-deg", "344.53", "--mirrored"])]:
    r = estimate(f, *base, *flags)
    check(r["poor_fit"] and r["warnings"], "Wolf 11:04 %s: flagged (%s)" % (name, "; ".join(w[:40] for w in r["warnings"])))
r = estimate(f, *base, "--north-deg", "344.53")
check(not r["poor_fit"], "Wolf 11:04 right geometry: not flagged")

# --- thin overcast: never a confident T ------------------------------------------------------------
labels = {}
for line in open(os.path.join(cam, "pyclamster_uhh/sun_labels.csv")).read().splitlines()[1:]:
    c = line.split(",")
    labels[os.path.basename(c[0])] = c[3]
# Fit of the README: 11.718 px/deg, centre (972.3, 955.5) in a 1920 px frame, north 359.53°.
WM = ["--lat", "53.519917", "--lon", "10.105139", "--fov-deg", "180", "--radius-px", "1054.6",
      "--center-offset-px", "12.3,-4.5", "--north-deg", "359.53"]
wm = sorted(glob.glob(os.path.join(cam, "pyclamster_uhh/wettermast_20160615/*.jpg")))
check(len(wm) == 6, "Wettermast: 6 frames found (%d)" % len(wm))
for f in wm:
    r = estimate(f, "--utc", labels[os.path.basename(f)], *WM)
    sigma = r["turbidity_sigma"] if r["turbidity_sigma"] is not None else math.inf
    check(r["poor_fit"] or sigma >= 1, "Wettermast %s: T %.2f, sigma %s, %s" % (
        os.path.basename(f)[12:27], r["turbidity"], r["turbidity_sigma"],
        "flagged" if r["poor_fit"] else "not flagged"))

if failures:
    print("FAIL: %d check(s) failed" % len(failures))
    sys.exit(1)
PY
