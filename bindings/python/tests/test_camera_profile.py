"""aerial.CameraProfile (docs/camera_profile.md): load and read back a profile, its errors naming
the file and the key, and estimation and tracking through it (camera_profile=)."""

import math

import numpy as np
import pytest

import aerial
from support import requires

SUN = (math.radians(40.0), math.radians(135.0))
SIZE = 128
GAMMA = 2.2  # the simulated camera's response: stored value = linear^(1/GAMMA)
# Float frames of the model sky hold T to well under 0.01 (test_tracker.py); the gamma encode and
# the profile's decode are exact inverses up to float32 rounding, so the same tolerance holds.
FLOAT_T_TOLERANCE = 0.01

PROFILE = """{"aerial_camera_profile": 1, "name": "python test", "sensitivity": "srgb",
  "response": {"kind": "gamma", "exponent": %g},
  "vignetting": {"center_px": [64, 64], "radius_px": 64, "coefficients": [-0.1]},
  "geometry": {"kind": "fisheye-equisolid", "width": 128, "height": 128},
  "exposure": {"iso": 400}}""" % GAMMA

SYMBOLS = ("aerial_camera_profile_load", "aerial_camera_profile_from_json", "aerial_sky_render")


def gamma_sky(turbidity=3.0):
    proj = aerial.Projection(kind="fisheye-equisolid", width=SIZE, height=SIZE)
    linear = aerial.sky_render(SIZE, SIZE, turbidity=turbidity, sun=SUN, projection=proj)
    return (linear / (1.01 * linear.max())) ** (1 / GAMMA)


@requires(*SYMBOLS)
def test_profile_reads_back(tmp_path):
    path = tmp_path / "cam.json"
    path.write_text(PROFILE)
    with aerial.CameraProfile.load(path) as p:
        assert p.version == 1 and p.name == "python test" and p.sensitivity == "srgb"
        assert p.response_kind == "gamma" and p.response_exponent == GAMMA
        assert p.vignetting.coefficients == (-0.1, 0.0, 0.0)
        assert p.has_geometry and p.exposure["iso"] == 400 and math.isnan(p.exposure["time_s"])
        proj = p.projection()
        assert proj.width == SIZE and proj.kind == aerial._native.PROJECTION_KIND_FISHEYE_EQUISOLID
        frame = np.full((SIZE, SIZE, 3), 0.5, dtype=np.float32)
        rgb, clipped = p.linear_rgb(frame, 64, 64)
        rho2 = 2 * 0.5 ** 2 / 64.0 ** 2
        assert not clipped
        assert rgb == pytest.approx(0.5 ** GAMMA / (1 - 0.1 * rho2), rel=1e-12)
    t = aerial.CameraProfile.from_json('{"aerial_camera_profile": 1, "response": {"kind": '
                                       '"table", "inverse": [[0, 0.3, 1], [0, 0.5, 1], [0, 0.7, 1]]}}')
    assert t.response_kind == "table" and t.response_table.shape == (3, 3)
    assert t.response_table[2, 1] == 0.7 and not t.has_geometry
    with pytest.raises(aerial.NoDataError):
        t.projection()


@requires(*SYMBOLS)
def test_errors_name_the_file_and_the_key(tmp_path):
    path = tmp_path / "typo.json"
    path.write_text('{"aerial_camera_profile": 1, "vignetting": {"centre_px": [1, 2]}}')
    with pytest.raises(aerial.ParseError) as e:
        aerial.CameraProfile.load(path)
    assert str(path) + ": vignetting.centre_px: unknown key" in e.value.message
    with pytest.raises(aerial.ParseError) as e:
        aerial.CameraProfile.from_json('{"aerial_camera_profile": 7}')
    assert "newer aerial" in e.value.message
    with pytest.raises(aerial.AerialIOError) as e:
        aerial.CameraProfile.load(tmp_path / "absent.json")
    assert "absent.json" in e.value.message


@requires(*SYMBOLS)
def test_estimate_and_track_through_the_profile():
    frame = gamma_sky(3.0)
    proj = aerial.Projection(kind="fisheye-equisolid", width=SIZE, height=SIZE)
    # without the profile a float frame is taken as linear: T comes out wrong
    without = aerial.estimate_turbidity(frame, SUN, proj, sample_count=300)
    assert abs(without.turbidity - 3.0) > 0.3
    profile = aerial.CameraProfile.from_json(PROFILE.replace('"coefficients": [-0.1]',
                                                             '"coefficients": [0.0]'))
    # projection None: the profile's geometry
    r = aerial.estimate_turbidity(frame, SUN, camera_profile=profile, sample_count=300)
    assert r.turbidity == pytest.approx(3.0, abs=FLOAT_T_TOLERANCE)
    assert r.response_exponent == 1.0 and not r.response_fitted
    with aerial.Tracker(camera_profile=profile) as tracker:
        res = tracker.update(frame, SUN, 0.0, sample_count=300)
    assert res.turbidity == pytest.approx(3.0, abs=FLOAT_T_TOLERANCE)
