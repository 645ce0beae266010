"""The decoders' pixel limit through the binding (issue 10 row 7): the default is the header's
AERIAL_DEFAULT_MAX_IMAGE_PIXELS, a file whose header declares more pixels than the limit is refused
before decoding with the library's InvalidArgument error, and 0 restores the default."""
import numpy as np
import pytest

import aerial


def test_limit_default_set_and_restore(tmp_path):
    assert aerial.get_max_image_pixels() == aerial.DEFAULT_MAX_IMAGE_PIXELS == 2 ** 27
    path = str(tmp_path / "small.png")
    aerial.image_save(path, np.zeros((20, 30, 3), np.uint8))
    try:
        aerial.set_max_image_pixels(599)  # the file declares 600 pixels
        assert aerial.get_max_image_pixels() == 599
        with pytest.raises(aerial.InvalidArgumentError):
            aerial.image_load(path)
        aerial.set_max_image_pixels(600)
        assert aerial.image_load(path).shape == (20, 30, 3)
    finally:
        aerial.set_max_image_pixels(0)
    assert aerial.get_max_image_pixels() == aerial.DEFAULT_MAX_IMAGE_PIXELS
    with pytest.raises(aerial.InvalidArgumentError):
        aerial.set_max_image_pixels(-5)
