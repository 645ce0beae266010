#!/usr/bin/env bash
# calibrate-response and merge-hdr end to end on a rendered bracket: a Preetham sky (T = 3) written
# by `aerial sky` as sRGB PNGs at five exposures (ratios 3.33 and 3 alternately):
#  - the profile is exactly the documented response section (3 × 256, monotone, 1 at code 255);
#  - known times (Debevec): the merged EXR gives T within T_TOLERANCE of 3;
#  - unknown ratios (Mitsunaga–Nayar, --gamma at the sRGB decode's own mid-tone slope): the ratios
#    within RATIO_TOLERANCE and T within T_TOLERANCE;
#  - a profile with a 17-entry table is read (resampled to the 256 codes);
#  - bad input: a status and a message naming the argument (exit 2).
# $1 = path of the aerial binary.
set -u
A="$1"
PY="${AERIAL_PYTHON:-python3}"
exec "$PY" - "$A" <<'PY'
import atexit, json, math, os, shutil, subprocess, sys, tempfile

aerial = sys.argv[1]
failures = []
# 8-bit rounding of five frames and the recovered curve move T by a few hundredths (a float
# render of this sky gives T = 3.000); 0.05 is the estimator's own repeatability on real frames.
T_TOLERANCE = 0.05
# The exposure ratios within 3 %: the 8-bit step at the sky's mid codes (about 2 % per code near
# code 100) plus the polynomial's fit to the sRGB toe.
RATIO_TOLERANCE = 0.03
EXPOSURES = [0.0003, 0.001, 0.003, 0.01, 0.03]
SUN = ["--sun-zenith-deg", "50", "--sun-azimuth-deg", "160"]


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


def t_of(exr):
    return run_json("estimate", exr, *SUN, "--samples", "2000", "--runs", "3")["turbidity_mean"]


def srgb_decode(v):
    return v / 12.92 if v <= 0.04045 else ((v + 0.055) / 1.055) ** 2.4


def mid_slope():  # the log-log slope over codes 0.1-0.9, least squares at 81 points (as the library)
    xs = [math.log(0.1 + 0.8 * k / 80) for k in range(81)]
    ys = [math.log(srgb_decode(0.1 + 0.8 * k / 80)) for k in range(81)]
    n, sx, sy = 81, sum(xs), sum(ys)
    return (n * sum(x * y for x, y in zip(xs, ys)) - sx * sy) / (n * sum(x * x for x in xs) - sx * sx)


tmp = tempfile.mkdtemp(prefix="aerial_response_")
atexit.register(shutil.rmtree, tmp, True)
frames = []
for e in EXPOSURES:
    f = os.path.join(tmp, "sky_%g.png" % e)
    run_json("sky", "--turbidity", "3", *SUN, "--size", "256", "--exposure", str(e), "-o", f)
    frames.append(f)
times = ",".join(str(e) for e in EXPOSURES)

# --- known times -----------------------------------------------------------------------------------
deb = os.path.join(tmp, "debevec.json")
d = run_json("calibrate-response", *frames, "-o", deb, "--exposure-times", times)
check(d["method"] == "debevec" and d["frames_used"] == 5, "known times: Debevec, 5 frames")
with open(deb) as f:
    text = f.read()
prof = json.loads(text)
inv = prof["response"]["inverse"]
check(sorted(prof) == ["aerial_camera_profile", "response"] and prof["aerial_camera_profile"] == 1
      and sorted(prof["response"]) == ["inverse", "kind"] and prof["response"]["kind"] == "table",
      "the profile is exactly {aerial_camera_profile: 1, response: {kind: table, inverse}}")
check(len(inv) == 3 and all(len(c) == 256 and c[-1] == 1 and
                            all(b >= a for a, b in zip(c, c[1:])) for c in inv),
      "inverse: 3 x 256, monotone, 1 at code 255")
exr = os.path.join(tmp, "debevec.exr")
m = run_json("merge-hdr", *frames, "-o", exr, "--response", deb, "--exposure-times", times)
check(m["unmeasured"] < 256 * 256 * 3 // 4, "merge: %d of %d pixel channels unmeasured (outside "
      "the image circle)" % (m["unmeasured"], 256 * 256 * 3))
t = t_of(exr)
check(abs(t - 3) <= T_TOLERANCE, "known times: T %.3f within %.2f of 3" % (t, T_TOLERANCE))

# --- unknown ratios --------------------------------------------------------------------------------
mn = os.path.join(tmp, "mn.json")
g = mid_slope()
c = run_json("calibrate-response", *frames, "-o", mn, "--gamma", "%.6f" % g)
check(c["method"] == "mitsunaga-nayar", "unknown ratios: Mitsunaga-Nayar (--gamma %.4f)" % g)
for e, r in zip(EXPOSURES, c["exposure_ratios"]):
    check(r is not None and abs(r / (e / EXPOSURES[-1]) - 1) <= RATIO_TOLERANCE,
          "exposure %g: recovered %s, true %.4g" % (e, r, e / EXPOSURES[-1]))
exr = os.path.join(tmp, "mn.exr")
run_json("merge-hdr", *frames, "-o", exr, "--response", mn)
t = t_of(exr)
check(abs(t - 3) <= T_TOLERANCE, "unknown ratios: T %.3f within %.2f of 3" % (t, T_TOLERANCE))

# --- a coarser table -------------------------------------------------------------------------------
coarse = os.path.join(tmp, "coarse.json")
with open(coarse, "w") as f:
    json.dump({"aerial_camera_profile": 1, "response": {"kind": "table", "inverse": [
        [srgb_decode(k / 16) for k in range(17)] for _ in range(3)]}}, f)
exr = os.path.join(tmp, "coarse.exr")
run_json("merge-hdr", *frames, "-o", exr, "--response", coarse, "--exposure-times", times)
t = t_of(exr)
check(abs(t - 3) <= T_TOLERANCE, "a 17-entry sRGB table: T %.3f within %.2f of 3" % (
    t, T_TOLERANCE))

# --- bad input -------------------------------------------------------------------------------------
bad = os.path.join(tmp, "bad.json")
with open(bad, "w") as f:
    json.dump({"aerial_camera_profile": 1, "response": {"kind": "table", "inverse": [
        [0, 0.5, 0.2, 1]] * 3}}, f)
small = os.path.join(tmp, "small.png")
run_json("sky", "--turbidity", "3", *SUN, "--size", "128", "-o", small)
out = os.path.join(tmp, "x.json")
for args, needle in [
        (["calibrate-response", frames[0], "-o", out], "at least 2 needed"),
        (["calibrate-response", *frames], "-o PROFILE.json is required"),
        (["calibrate-response", *frames, "-o", out, "--exposure-times", "1,2"], "2 times for 5"),
        (["calibrate-response", *frames, "-o", out, "--exposure-times", "1,2,0,4,5"],
         "time 3 is 0"),
        (["calibrate-response", *frames, "-o", out, "--method", "foo"], "--method 'foo'"),
        (["calibrate-response", *frames, "-o", out, "--method", "robertson"],
         "needs --exposure-times"),
        (["calibrate-response", *frames, "-o", out, "--degree", "1"], "degree = 1"),
        (["calibrate-response", *frames, "-o", out, "--clip-code", "5"], "clip_code = 5"),
        (["calibrate-response", frames[0], small, "-o", out], "frames[1]"),
        (["merge-hdr", *frames, "-o", out + ".exr", "--response", bad], "inverse[0][2]"),
        (["merge-hdr", *frames, "-o", out + ".exr", "--response", os.path.join(tmp, "none")],
         "cannot read"),
        (["merge-hdr", os.path.join(tmp, "debevec.exr"), "-o", out + ".exr", "--response", deb],
         "not an 8-bit frame")]:
    p = run(*args)
    check(p.returncode == 2 and needle in p.stderr,
          "%s: exit %d, '%s' in: %s" % (" ".join(a if tmp not in a else os.path.basename(a)
                                                 for a in args[:2]), p.returncode, needle,
                                        p.stderr.strip()))
if failures:
    print("%d check(s) failed" % len(failures))
    sys.exit(1)
print("all checks passed")
PY
