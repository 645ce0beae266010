"""aerial.sky_mask (aerial_sky_mask_compute): occluders painted into model skies are masked and the
rest of the view kept, checked pixel by pixel against the geometry computed here with numpy; a
series keeps what moves; on WSISEG's hand labels (../shared/data/cam) the clear sky is kept and
the rim, masts and housing are masked."""

import math
import os

import numpy as np
import pytest

import aerial
from support import REPO, requires

SIZE = 256
SUN = (math.radians(50.0), math.radians(135.0))
# Daylit foliage and a grey mast, linear RGB: one to two orders below the sky beside them.
FOLIAGE = (0.02, 0.035, 0.012)
MAST = (0.012, 0.012, 0.013)
WSISEG = os.path.join(REPO, "..", "shared", "data", "cam", "wsiseg_hefei")


def sky(turbidity=4.0):
    return aerial.sky_render(SIZE, SIZE, turbidity=turbidity, sun=SUN, dtype=np.uint8)


def paint(img, where, linear):
    img[where] = aerial.linear_to_srgb(np.array(linear, dtype=np.float32), dtype=np.uint8)


def zenith_deg():
    """Zenith angle of each pixel centre of the default 180° equidistant fisheye, by numpy."""
    y, x = np.mgrid[0:SIZE, 0:SIZE] + 0.5
    r = np.hypot(x - SIZE / 2, y - SIZE / 2) / (SIZE / 2)
    return r * 90.0, x, y


@requires("aerial_sky_mask_compute")
def test_occluders_are_masked_and_the_rest_of_the_view_kept():
    z, x, y = zenith_deg()
    img = sky()
    trees = (z > 75) & (z <= 90) & (x < SIZE / 2)  # the western half of the lowest 15°
    mast = (np.abs(x - SIZE / 2) < 2) & (y > SIZE / 2 + 28) & (z <= 90)
    paint(img, trees, FOLIAGE)
    paint(img, mast, MAST)
    m = aerial.sky_mask(img, margin_px=0)
    assert m.dtype == np.uint8 and m.shape == (SIZE, SIZE)
    assert set(np.unique(m)) <= {0, 255}
    assert not m[trees | mast].any()
    # Everything else in view is kept; outside the circle nothing. A pixel whose centre lies within
    # half a pixel of the rim may fall either way (the library maps it with its own projection).
    rim = np.abs(z - 90) < 90.0 / (SIZE / 2) * 0.5
    view = (z < 90) & ~rim
    assert (m[view & ~trees & ~mast] == 255).all()
    assert not m[(z > 90) & ~rim].any()


@requires("aerial_sky_mask_compute")
def test_the_margin_grows_the_occluders_by_its_width():
    z, x, y = zenith_deg()
    img = sky()
    mast = (np.abs(x - SIZE / 2) < 2) & (y > SIZE / 2 + 28) & (z <= 90)
    paint(img, mast, MAST)
    for margin in (1, 3):
        m = aerial.sky_mask(img, margin_px=margin)
        row = m[SIZE - 60]
        cols = np.flatnonzero(row == 0)
        near = cols[np.abs(cols - SIZE / 2) < 20]
        painted = np.flatnonzero(mast[SIZE - 60])  # the mast's columns on that row
        # the mast's columns and `margin` more on each side
        assert near.min() == painted.min() - margin and near.max() == painted.max() + margin


@requires("aerial_sky_mask_compute")
def test_a_series_keeps_what_moves():
    frames = []
    yy, xx = np.mgrid[0:SIZE, 0:SIZE]
    for cx in (60, 128, 190):
        f = sky(3.0)
        paint(f, np.hypot(xx - cx, yy - 100) < 6, MAST)
        frames.append(f)
    one = aerial.sky_mask(frames[0], margin_px=0)
    series = aerial.sky_mask(frames, margin_px=0)
    assert one[100, 60] == 0
    assert all(series[100, cx] == 255 for cx in (60, 128, 190))
    every = aerial.sky_mask(frames, margin_px=0, min_sky_fraction=1.0)
    assert all(every[100, cx] == 0 for cx in (60, 128, 190))


@requires("aerial_sky_mask_compute")
def test_bad_arguments_are_named():
    img = sky()
    with pytest.raises(aerial.InvalidArgumentError, match="frames is empty"):
        aerial.sky_mask([])
    with pytest.raises(aerial.OutOfDomainError, match="dark_ratio"):
        aerial.sky_mask(img, dark_ratio=1.5)
    with pytest.raises(aerial.InvalidArgumentError, match="frames\\[1\\] size"):
        aerial.sky_mask([img, img[:128]])
    with pytest.raises(TypeError, match="darkratio"):
        aerial.sky_mask(img, darkratio=0.3)


@requires("aerial_sky_mask_compute")
@pytest.mark.skipif(not os.path.isdir(WSISEG), reason="../shared/data/cam is not beside the checkout")
def test_wsiseg_clear_sky_is_kept_and_the_undefined_masked():
    """WSISEG's labels: 100 clear sky, 255 cloud, 0 undefined (outside the view, the rim, masts,
    and the sun with its glare). The mask keeps the labelled clear sky (at least 99 %: the margin
    takes the pixels next to masts and the rim) and masks at least 80 % of the undefined pixels
    (the rest is the sun and its glare, which stay sky: the fit excludes the sun itself)."""
    for n in ("006", "008", "012", "024", "133"):
        img = aerial.image_load(os.path.join(WSISEG, "ASC100-1006_%s.png" % n))
        label = aerial.image_load(os.path.join(WSISEG, "ASC100-1006_%s_annotation.png" % n))[..., 0]
        m = aerial.sky_mask(img)
        kept_sky = (m[label == 100] > 0).mean()
        masked_undefined = (m[label == 0] == 0).mean()
        assert kept_sky >= 0.99, (n, kept_sky)
        assert masked_undefined >= 0.80, (n, masked_undefined)
