#!/usr/bin/env bash
# Solar position against pvlib's NREL SPA (pvlib.spa.solar_position) at 300 random times
# (1950–2050) and places: |Δzenith|, |Δapparent zenith| and the angle between the two sun
# directions must stay within 0.01° (the SPA itself claims ±0.0003°). The 300 cases go
# through libaerial's aerial_sun_position_compute by ctypes (the library the binary loads, found
# with ldd); the first 5 also through `aerial sun --json`, the CLI contract. Skips (exit 0 with a
# note) when pvlib is not installed. $1 = path of the aerial binary. Python: $AERIAL_PYTHON (CMake's
# AERIAL_PYTHON, the test venv under .ci/test.sh), else python3 on PATH.
set -u
A="$1"
PY="${AERIAL_PYTHON:-python3}"
"$PY" -c "import pvlib" 2>/dev/null || { echo "SKIP: pvlib not installed in $PY (pip install pvlib)"; exit 0; }
LIB=$(ldd "$A" | awk '/libaerial/ {print $3}')
[ -f "$LIB" ] || { echo "FAIL: libaerial not found from $A"; exit 1; }
"$PY" - "$A" "$LIB" <<'PY'
import ctypes, json, math, random, subprocess, sys
import numpy as np, pandas as pd, pvlib

aerial = sys.argv[1]
rng = random.Random(2014)
TOL_DEG = 0.01
n = 300
dt = 69.0
cases = []
for i in range(n):
    unix = math.floor(rng.uniform(-20 * 365.25 * 86400, 80 * 365.25 * 86400))  # 1950..2050
    cases.append((unix, rng.uniform(-89.5, 89.5), rng.uniform(-180, 180), rng.uniform(0, 4000)))
u, la, lo, el = (np.array(c, dtype=float) for c in zip(*cases))
# pvlib's numpy SPA, all cases at once (pressure in mbar here, 12 °C, refraction cut 0.5667°).
app_ref, z_ref, _, _, az_ref, _ = pvlib.spa.solar_position(u, la, lo, el, 1013.25, 12.0, dt, 0.5667)
worst = [0.0, 0.0, 0.0]
def vec(z, a):
    z, a = math.radians(z), math.radians(a)
    return np.array([math.sin(z) * math.sin(a), math.sin(z) * math.cos(a), math.cos(z)])
class Query(ctypes.Structure):
    _fields_ = [("struct_size", ctypes.c_uint32)] + [(f, ctypes.c_double) for f in (
        "unix_time_s", "latitude_deg", "longitude_deg", "elevation_m", "pressure_mbar",
        "temperature_c", "delta_t_s")]
class Position(ctypes.Structure):
    _fields_ = [("struct_size", ctypes.c_uint32), ("zenith_rad", ctypes.c_double),
                ("azimuth_rad", ctypes.c_double), ("apparent_zenith_rad", ctypes.c_double)]
lib = ctypes.CDLL(sys.argv[2])
lib.aerial_sun_position_compute.argtypes = [ctypes.POINTER(Query), ctypes.POINTER(Position)]
lib.aerial_last_error.restype = ctypes.c_char_p
for i, (unix, lat, lon, elev) in enumerate(cases):
    q = Query(ctypes.sizeof(Query), unix, lat, lon, elev, 1013.25, 12.0, dt)
    p = Position(ctypes.sizeof(Position), 0, 0, 0)
    st = lib.aerial_sun_position_compute(ctypes.byref(q), ctypes.byref(p))
    if st != 0:
        print("FAIL: status", st, lib.aerial_last_error()); sys.exit(1)
    d = {"zenith_deg": math.degrees(p.zenith_rad), "azimuth_deg": math.degrees(p.azimuth_rad),
         "apparent_zenith_deg": math.degrees(p.apparent_zenith_rad)}
    if i < 5:
        t = pd.Timestamp(unix, unit="s", tz="UTC")
        out = subprocess.run([aerial, "sun", "--utc", t.strftime("%Y-%m-%dT%H:%M:%SZ"), "--lat",
                              repr(lat), "--lon", repr(lon), "--elevation-m", repr(elev),
                              "--delta-t-s", repr(dt), "--json"], capture_output=True, text=True)
        if out.returncode != 0:
            print("FAIL: aerial sun exit", out.returncode, out.stderr); sys.exit(1)
        c = json.loads(out.stdout)
        if abs(c["zenith_deg"] - d["zenith_deg"]) > 1e-6 or abs(c["azimuth_deg"] - d["azimuth_deg"]) > 1e-6:
            print("FAIL: CLI and library disagree", c, d); sys.exit(1)
    dz = abs(d["zenith_deg"] - z_ref[i])
    dapp = abs(d["apparent_zenith_deg"] - app_ref[i])
    ang = math.degrees(math.acos(min(1.0, float(vec(d["zenith_deg"], d["azimuth_deg"]) @ vec(z_ref[i], az_ref[i])))))
    worst = [max(worst[0], dz), max(worst[1], dapp), max(worst[2], ang)]
    if dz > TOL_DEG or dapp > TOL_DEG or ang > TOL_DEG:
        print(f"FAIL at {t} lat {lat} lon {lon}: ours {d} pvlib z {z_ref[i]} app {app_ref[i]} az {az_ref[i]}")
        sys.exit(1)
print(f"sun vs pvlib SPA, {n} cases: max |dzenith| {worst[0]:.2e} deg, |dapparent| {worst[1]:.2e} deg, "
      f"angle {worst[2]:.2e} deg (tolerance {TOL_DEG} deg)")
PY
