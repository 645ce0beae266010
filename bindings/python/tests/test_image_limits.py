"""The decoders' pixel limit through the binding: a context's (default: the header's
AERIAL_DEFAULT_MAX_IMAGE_PIXELS); a file whose header declares more pixels than the limit is
refused before decoding with the library's InvalidArgument error."""
import ctypes

import numpy as np
import pytest

import aerial


def test_without_a_context_the_limit_is_the_default(tmp_path):
    """No process-wide setting: without a context the loaders use DEFAULT_MAX_IMAGE_PIXELS (the
    header's AERIAL_DEFAULT_MAX_IMAGE_PIXELS)."""
    assert aerial.DEFAULT_MAX_IMAGE_PIXELS == 2 ** 27
    assert not hasattr(aerial, "set_max_image_pixels")
    path = str(tmp_path / "small.png")
    aerial.image_save(path, np.zeros((20, 30, 3), np.uint8))
    assert aerial.image_load(path).shape == (20, 30, 3)
    with aerial.Context() as ctx:
        assert ctx.max_image_pixels == aerial.DEFAULT_MAX_IMAGE_PIXELS


def test_limit_per_context(tmp_path):
    """The limit is configurable in the context, independent of other contexts and of the
    loaders without a context; image sequences opened through the context use it too."""
    png = str(tmp_path / "small.png")
    exr = str(tmp_path / "frame_0.exr")
    aerial.image_save(png, np.zeros((20, 30, 3), np.uint8))
    aerial.image_save(exr, np.full((20, 30, 3), 0.25, np.float32))
    with aerial.Context(max_image_pixels=599) as tight, aerial.Context() as roomy:
        assert tight.max_image_pixels == 599
        assert roomy.max_image_pixels == aerial.DEFAULT_MAX_IMAGE_PIXELS
        for path in (png, exr):
            with pytest.raises(aerial.InvalidArgumentError, match="more than the limit of 599"):
                aerial.image_load(path, context=tight)
            assert aerial.image_load(path, context=roomy).shape == (20, 30, 3)
            assert aerial.image_load(path).shape == (20, 30, 3)  # no context: untouched
        with aerial.Video(str(tmp_path / "frame_*.exr"), context=tight) as v:
            with pytest.raises(aerial.InvalidArgumentError, match="limit of 599"):
                v.read()
        with aerial.Video(str(tmp_path / "frame_*.exr"), context=roomy) as v:
            frame = v.read()
            assert frame.shape == (20, 30, 3) and float(frame[0, 0, 0]) == 0.25
    for bad in (-1, 2 ** 32 + 1):
        with pytest.raises(aerial.InvalidArgumentError, match="max_image_pixels"):
            aerial.Context(max_image_pixels=bad)
    with pytest.raises(OverflowError, match="max_image_pixels"):
        aerial.Context(max_image_pixels=2 ** 63)


def test_loaded_array_owns_the_decoded_pixels(tmp_path):
    """A loaded image is the decoder's buffer handed over (no copy): writable, C-contiguous, and
    it stays valid after everything else referring to the load is gone."""
    import gc
    path = str(tmp_path / "a.exr")
    ref = np.arange(7 * 5 * 4, dtype=np.float32).reshape(7, 5, 4)
    aerial.image_save(path, ref)
    a = aerial.image_load(path)
    view = a[2:, 1:]
    del a
    gc.collect()
    np.testing.assert_array_equal(view, ref[2:, 1:])
    view[0, 0, 0] = -1.0
    assert view.flags.writeable
    # the memory is the library's buffer (a ctypes array over it), not a numpy copy of it
    root = view
    while isinstance(root, np.ndarray):
        root = root.base
    assert isinstance(root, ctypes.Array), type(root)
    depth = str(tmp_path / "d.exr")
    aerial.image_save(depth, np.linspace(0, 1, 12, dtype=np.float32).reshape(3, 4))
    d = aerial.image_load(depth)
    assert d.shape == (3, 4) and d.flags.c_contiguous
    np.testing.assert_array_equal(d, np.linspace(0, 1, 12, dtype=np.float32).reshape(3, 4))
