"""Owned images and the save options through the binding: aerial_image_create/_load hand an
aerial_image to Python, viewed without a copy and destroyed with the last array over it; the save
options (aerial_image_save_options) are validated by the library, each bad field named."""
import gc

import numpy as np
import pytest

import aerial


def test_save_options_defaults_and_names():
    o = aerial.image_save_options()
    assert (o.exr_compression, o.png_level, o.jpeg_quality, o.thread_count) == (3, 1, 95, 0)
    assert aerial.EXR_COMPRESSIONS[o.exr_compression] == "zip"
    assert aerial.image_save_options(exr_compression="piz").exr_compression == 4
    with pytest.raises(aerial.NotFoundError, match="lzw"):
        aerial.image_save_options(exr_compression="lzw")


@pytest.mark.parametrize("field,value", [("png_level", 10), ("png_level", -1),
                                         ("jpeg_quality", 0), ("jpeg_quality", 101),
                                         ("thread_count", -1), ("exr_compression", 5)])
def test_bad_save_options_are_refused_naming_the_field(tmp_path, field, value):
    path = tmp_path / "x.exr"
    with pytest.raises(aerial.InvalidArgumentError, match="options->" + field):
        aerial.image_save(str(path), np.zeros((4, 4, 3), np.float32), **{field: value})
    assert not path.exists()


@pytest.mark.parametrize("compression", aerial.EXR_COMPRESSIONS)
def test_every_exr_compression_round_trips(tmp_path, compression):
    path = str(tmp_path / ("c_%s.exr" % compression))
    ref = np.linspace(0, 1, 8 * 6 * 3, dtype=np.float32).reshape(8, 6, 3)
    aerial.image_save(path, ref, exr_compression=compression, thread_count=1)
    np.testing.assert_array_equal(aerial.image_load(path), ref)  # all lossless


def test_created_image_is_owned_and_outlives_its_handle():
    a = aerial.image_create(5, 4, "rgba8")
    assert a.shape == (4, 5, 4) and a.dtype == np.uint8 and not a.any()
    view = a[1:, 2:]
    del a
    gc.collect()
    view[...] = 7  # the library's buffer is still alive while an array over it is
    assert (view == 7).all()
