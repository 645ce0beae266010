#!/usr/bin/env bash
# The SkyCam exposure bracket (../shared/data/cam/skycam_csem_alpnach: 13 exposures of one
# moment, no published exposure times; read in place, its licence keeps it out of this
# repository): the response is recovered with unknown ratios (calibrate-response, Mitsunaga–Nayar)
# and then
#  - the linearised frames' pixel-wise ratios are constant across the sky: for each pair of frames
#    adjacent in exposure, the robust relative spread of the log ratio is below
#    RATIO_SPREAD_TOLERANCE, and the sRGB decode's is at least SRGB_SPREAD_FACTOR times larger;
#  - T from each linearised frame with at least 20 % usable sky agrees within an sd of 0.1, and
#    with the merged HDR (merge-hdr) within 0.1 (estimate on the linear EXRs, response held);
#  - a frame with under 5 % usable sky or over 90 % saturated gets a status, not a T, both as its
#    8-bit frame and linearised.
# The response is calibrated on the whole frames (every frame that shows something mid-range, the
# mountains included: more frames and pixels fix the curve better); the sky the estimator samples
# (a mask: in view, 20° above the horizon, 15° from the sun) is where the ratios are checked, the
# usable shares counted and T estimated. A bracket gives the response only up to an exponent (f^g
# with ratios R^g fit as well); the sky fixes it: the merged HDR of a first pass is fitted with
# the response exponent free (estimate --response fit), and the second pass's --gamma divides the
# reference by it.
# Geometry from the bracket's README: the view circle's centre (149.3, 140.6) and radius 125 px;
# the sun's pixel in frame 00 (the centroid of the disc above half its peak, measured on this
# thumbnail: 83.9, 81.5) and the sun's position at the name's time (aerial sun) give the
# equidistant scale and north; the handedness is not known (the Preetham sky is symmetric about
# the sun's vertical, so T does not depend on it). The site is the town of Alpnach (approximate).
# $1 = path of the aerial binary. AERIAL_CAM_DIR overrides the frames' folder.
set -u
A="$1"
here="$(cd "$(dirname "$0")" && pwd)"
CAM="${AERIAL_CAM_DIR:-$here/../../../shared/data/cam}"
if [ ! -f "$CAM/skycam_csem_alpnach/README.md" ]; then
  echo "SKIP: the SkyCam bracket is not at $CAM/skycam_csem_alpnach (../shared/data/cam beside the checkout; set AERIAL_CAM_DIR)"
  exit 0
fi
PY="${AERIAL_PYTHON:-python3}"
exec "$PY" - "$A" "$CAM/skycam_csem_alpnach" <<'PY'
import atexit, glob, json, math, os, shutil, statistics, struct, subprocess, sys, tempfile, zlib

aerial, folder = sys.argv[1], sys.argv[2]
failures = []

# The ratio of two linearised frames is constant to 5 % of its logarithm (robust sigma of ln r
# over |ln r|; for the bracket's adjacent frames, ratios of 2.7-60, that is a ratio within 5-20 %
# at one sigma). The 8-bit rounding alone gives 1-2 % of ln r at the sky's codes (20-60 in the
# frames that see it mid-range); the rest is the thumbnails' resampling and the sensor's noise.
RATIO_SPREAD_TOLERANCE = 0.05
# The sRGB decode (the library's reading of an 8-bit frame) must drift at least twice as much,
# over all pairs together (pixel-weighted).
SRGB_SPREAD_FACTOR = 2.0
T_SD_TOLERANCE = 0.1        # sd of T over the frames with >= 20 % usable sky
T_HDR_TOLERANCE = 0.1       # each such frame's T against the merged HDR's
USABLE_FOR_AGREEMENT = 0.20
MIN_USABLE, MAX_SATURATED = 0.05, 0.90  # the estimator's refusal
MIN_ELEVATION_DEG, SUN_EXCLUSION_DEG = 20, 15
REFERENCE_GAMMA = 2.2       # calibrate-response's default --gamma
SIZE, CX, CY, RADIUS_PX = 300, 149.3, 140.6, 125.0
SUN_PX = (83.9, 81.5)
UTC, LAT, LON = "2018-01-29T11:09:20Z", "46.94", "8.28"


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def run(*args):
    return subprocess.run([aerial, *args], capture_output=True, text=True)


def run_json(*args):
    p = run(*args, "--json")
    if p.returncode != 0:
        raise SystemExit("FAIL: aerial %s: exit %d: %s" % (" ".join(args), p.returncode, p.stderr))
    return json.loads(p.stdout)


frames = sorted(glob.glob(os.path.join(folder, "*_ExposureStack_Image_*_image.png")))
check(len(frames) == 13, "13 bracket frames found (%d)" % len(frames))

# --- geometry --------------------------------------------------------------------------------------
sun = run_json("sun", "--utc", UTC, "--lat", LAT, "--lon", LON)
sun_zenith, sun_azimuth = sun["zenith_deg"], sun["azimuth_deg"]
dx, dy = SUN_PX[0] - CX, SUN_PX[1] - CY
rim_deg = sun_zenith * RADIUS_PX / math.hypot(dx, dy)     # equidistant: zenith ∝ radius
angle_cw = math.degrees(math.atan2(dx, -dy))              # image angle, clockwise from up
north = (sun_azimuth + angle_cw) % 360                    # seen from below: azimuth = north - angle
GEOMETRY = ["--projection", "fisheye-equidistant", "--fov-deg", "%.4f" % (2 * rim_deg),
            "--radius-px", "%g" % RADIUS_PX,
            "--center-offset-px", "%g,%g" % (CX - SIZE / 2, CY - SIZE / 2),
            "--north-deg", "%.4f" % north, "--sun-zenith-deg", "%.4f" % sun_zenith,
            "--sun-azimuth-deg", "%.4f" % sun_azimuth]
ESTIMATE = GEOMETRY + ["--min-elevation-deg", str(MIN_ELEVATION_DEG), "--sun-exclusion-deg",
                       str(SUN_EXCLUSION_DEG), "--samples", "2000", "--runs", "3"]
print("geometry: rim %.2f deg, north %.2f deg, sun zenith %.2f azimuth %.2f" %
      (rim_deg, north, sun_zenith, sun_azimuth))


def direction(x, y):
    r = math.hypot(x - CX, y - CY)
    if r >= RADIUS_PX:
        return None
    th = math.radians(r / RADIUS_PX * rim_deg)
    az = math.radians(north - math.degrees(math.atan2(x - CX, -(y - CY))))
    return (math.sin(th) * math.sin(az), math.sin(th) * math.cos(az), math.cos(th))


# The sky the estimator samples: in view, above MIN_ELEVATION_DEG, SUN_EXCLUSION_DEG from the sun.
zs, az = math.radians(sun_zenith), math.radians(sun_azimuth)
s_vec = (math.sin(zs) * math.sin(az), math.sin(zs) * math.cos(az), math.cos(zs))
rows = []
for y in range(SIZE):
    row = bytearray(SIZE)
    for x in range(SIZE):
        v = direction(x + 0.5, y + 0.5)
        if v and v[2] > math.sin(math.radians(MIN_ELEVATION_DEG)) and \
                sum(a * b for a, b in zip(v, s_vec)) < math.cos(math.radians(SUN_EXCLUSION_DEG)):
            row[x] = 255
    rows.append(bytes(row))


def write_grey_png(path, rows):
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(
            ">I", zlib.crc32(kind + data) & 0xffffffff)
    raw = b"".join(b"\0" + r for r in rows)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", len(rows[0]),
                len(rows), 8, 0, 0, 0, 0)) + chunk(b"IDAT", zlib.compress(raw)) +
                chunk(b"IEND", b""))


tmp = tempfile.mkdtemp(prefix="aerial_skycam_")
atexit.register(shutil.rmtree, tmp, True)
mask = os.path.join(tmp, "sky_mask.png")
write_grey_png(mask, rows)

# --- pass 1: the default exponent; the sky's own exponent from the merged HDR ---------------------
first = os.path.join(tmp, "first.json")
run_json("calibrate-response", *frames, "-o", first)
run_json("merge-hdr", *frames, "-o", os.path.join(tmp, "first.exr"), "--response", first)
fit = run_json("estimate", os.path.join(tmp, "first.exr"), *ESTIMATE, "--response", "fit")
p = statistics.mean(r["response_exponent"] for r in fit["runs"])
gamma = REFERENCE_GAMMA / p
print("pass 1: the merged sky fits with response exponent p = %.3f: --gamma %.3f" % (p, gamma))

# --- pass 2: the profile ---------------------------------------------------------------------------
profile = os.path.join(tmp, "profile.json")
cal = run_json("calibrate-response", *frames, "-o", profile, "--gamma", "%.6f" % gamma)
# The merged HDR, and with it the profile's view of the sky (the mask): each frame's usable and
# saturated share, each adjacent pair's ratio spread.
hdr = os.path.join(tmp, "hdr.exr")
sky = run_json("merge-hdr", *frames, "-o", hdr, "--response", profile, "--mask", mask)
with open(profile) as f:
    prof = json.load(f)
inv = prof["response"]["inverse"]
check(prof["aerial_camera_profile"] == 1 and prof["response"]["kind"] == "table" and
      len(inv) == 3 and all(len(c) == 256 and c[-1] == 1 and
                            all(b >= a for a, b in zip(c, c[1:])) for c in inv),
      "the profile holds a monotone 256-entry inverse table per channel, 1 at code 255")
print("exposure ratios (longest = 1): " + ", ".join(
    "-" if e is None else "%.4g" % e for e in cal["exposure_ratios"]))

pairs = sky["pairs"]
check(len(pairs) >= 3, "%d adjacent pairs share enough usable sky" % len(pairs))
print("  pair     pixels  ratio     spread  spread_srgb")
for q in pairs:
    print("  %02d->%02d  %6d  %8.3f  %.4f  %.4f" % (q["frames"][0], q["frames"][1], q["pixels"],
                                                  q["ratio"], q["spread"], q["spread_srgb"]))
    check(q["spread"] < RATIO_SPREAD_TOLERANCE, "frames %02d/%02d: ratio spread %.4f < %.2f" % (
        q["frames"][0], q["frames"][1], q["spread"], RATIO_SPREAD_TOLERANCE))
n = sum(q["pixels"] for q in pairs)
pooled = sum(q["pixels"] * q["spread"] for q in pairs) / n
pooled_srgb = sum(q["pixels"] * q["spread_srgb"] for q in pairs) / n
check(pooled_srgb >= SRGB_SPREAD_FACTOR * pooled,
      "the sRGB decode's ratio spread %.4f >= %.1f x the recovered response's %.4f" % (
          pooled_srgb, SRGB_SPREAD_FACTOR, pooled))

# --- T from each linearised frame and from the merged HDR ------------------------------------------
h = run_json("estimate", hdr, *ESTIMATE, "--response", "held")
t_hdr = h["turbidity_mean"]
print("merged HDR: T %.3f (sd over runs %.3f, sigma %.3f)" % (
    t_hdr, h["turbidity_std"], h["runs"][0]["turbidity_sigma"] or float("nan")))
print("  frame  usable  saturated  T       sigma_T  status")
agree = []
for i, (path, fr) in enumerate(zip(frames, sky["frames"])):
    lin = os.path.join(tmp, "frame%02d.exr" % i)
    run_json("merge-hdr", path, "-o", lin, "--response", profile)
    usable, saturated = fr["usable_fraction"], fr["saturated_fraction"]
    e = run("estimate", lin, *ESTIMATE, "--response", "held", "--json")
    if e.returncode == 0:
        d = json.loads(e.stdout)
        t, sig = d["turbidity_mean"], d["runs"][0]["turbidity_sigma"]
        print("  %02d     %5.1f%%  %5.1f%%     %.3f   %s" % (
            i, 100 * usable, 100 * saturated, t, "%.3f" % sig if sig else "inf"))
        if usable >= USABLE_FOR_AGREEMENT:
            agree.append((i, t))
    else:
        status = e.stderr.strip().split(": ")[1] if ": " in e.stderr else e.stderr.strip()
        print("  %02d     %5.1f%%  %5.1f%%     -       -        %s" % (
            i, 100 * usable, 100 * saturated, status))
    if usable < MIN_USABLE or saturated > MAX_SATURATED:
        eight = run("estimate", path, *ESTIMATE)
        check(e.returncode == 2 and "AERIAL_ERROR_NO_DATA" in e.stderr and
              eight.returncode == 2 and "AERIAL_ERROR_NO_DATA" in eight.stderr,
              "frame %02d (%.1f%% usable, %.1f%% saturated): a status, not a T (linearised: exit "
              "%d; 8-bit: exit %d)" % (i, 100 * usable, 100 * saturated, e.returncode,
                                       eight.returncode))
    elif usable >= USABLE_FOR_AGREEMENT:
        check(e.returncode == 0, "frame %02d (%.1f%% usable): a T" % (i, 100 * usable))
check(len(agree) >= 3, "%d frames with >= 20%% usable sky" % len(agree))
ts = [t for _, t in agree]
if len(ts) >= 2:
    check(statistics.stdev(ts) <= T_SD_TOLERANCE, "T of frames %s: sd %.3f <= %.1f" % (
        [i for i, _ in agree], statistics.stdev(ts), T_SD_TOLERANCE))
for i, t in agree:
    check(abs(t - t_hdr) <= T_HDR_TOLERANCE,
          "frame %02d: |T %.3f - merged %.3f| <= %.1f" % (i, t, t_hdr, T_HDR_TOLERANCE))
if failures:
    print("%d check(s) failed" % len(failures))
    sys.exit(1)
print("all checks passed")
PY
