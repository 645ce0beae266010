"""A dark foreground at the horizon (tree silhouettes, a building) is an outlier to drop, not a
reason to give up: a T = 4 sky whose lowest 15° are cut by a saw-tooth of trees at 0.02 (linear)
fits T within 1 % without a warning, from a float frame and from an 8-bit one."""
import numpy as np
import pytest

import aerial

SUN = (np.radians(40.0), np.radians(135.0))
SIZE = 512
TREE_LINEAR = 0.02                      # a sunlit leaf canopy against the sky, linear
TREE_CODE = 38                          # its sRGB code: 255·(1.055·0.02^(1/2.4) − 0.055) ≈ 38
RELATIVE_TOLERANCE = 0.01               # the must: T within 1 %


def with_trees(dtype):
    img = np.array(aerial.sky_render(SIZE, SIZE, turbidity=4.0, sun=SUN, dtype=dtype))
    yy, xx = np.mgrid[0:SIZE, 0:SIZE]
    r = np.hypot(xx + 0.5 - SIZE / 2, yy + 0.5 - SIZE / 2) / (SIZE / 2)  # equidistant, fov 180°
    azimuth = np.arctan2(yy - SIZE / 2, xx - SIZE / 2)
    trees = (r * 90 > 75) & (r <= 1) & (np.sin(7 * azimuth) > -0.2)     # 7 crowns, 60 % cover
    img[trees] = TREE_CODE if dtype == np.uint8 else TREE_LINEAR
    return img, trees


@pytest.mark.parametrize("dtype", [np.float32, np.uint8])
def test_trees_at_the_horizon_are_dropped_not_fatal(dtype):
    img, trees = with_trees(dtype)
    assert trees.mean() > 0.05  # the silhouettes cover a real part of the frame
    r = aerial.estimate_turbidity(img, SUN, sample_count=100)
    assert abs(r.turbidity - 4.0) <= RELATIVE_TOLERANCE * 4.0, (r.turbidity, r.flags)
    assert r.usable and np.isfinite(r.turbidity_sigma)
    assert r.warnings == [], r.warnings
