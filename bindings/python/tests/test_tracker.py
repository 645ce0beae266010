"""aerial.Tracker and aerial.Video: a rendered sky sequence through the turbidity tracker, and
image sequences (glob patterns) as frame sources."""

import glob
import math
import os

import numpy as np
import pytest

import aerial
from support import requires

SUN = (math.radians(40.0), math.radians(135.0))
SIZE = 128
DT_S = 0.1  # frame spacing: far below max_skip_s (30 s), so only a sky change forces an estimate
# Float frames of the model sky itself carry no noise beyond float32 rounding: the estimate
# recovers the rendered T to Table 1's float accuracy (well under 0.01; the C ABI test
# tests/capi/tracker_test.cpp holds the tracker to the same 0.01).
FLOAT_T_TOLERANCE = 0.01

TRACKER_SYMBOLS = ("aerial_tracker_create", "aerial_tracker_update", "aerial_sky_render")
VIDEO_SYMBOLS = ("aerial_video_open", "aerial_video_read", "aerial_image_save")


def sky(turbidity, dtype=np.float32):
    return aerial.sky_render(SIZE, SIZE, turbidity=turbidity, sun=SUN, dtype=dtype)


@requires(*TRACKER_SYMBOLS)
def test_tracker_follows_a_turbidity_step():
    frames = [sky(3.0)] * 4 + [sky(6.0)] * 4
    results = []
    with aerial.Tracker() as tracker:
        for k, f in enumerate(frames):
            results.append(tracker.update(f, SUN, k * DT_S))
        # time going backwards is the library's InvalidArgument, naming time_s
        with pytest.raises(aerial.InvalidArgumentError) as e:
            tracker.update(frames[-1], SUN, 0.0)
        assert "time_s" in e.value.message
        assert e.value.function == "aerial_tracker_update"
    # re-estimated only where the sky changed: the first frame and the T = 3 → 6 step
    want = [True, False, False, False, True, False, False, False]
    assert [r.estimated for r in results] == want
    assert [r.sky_changed for r in results] == want
    # the step is a jump of hundreds of σ (float frames): held at the step, confirmed by the next
    # frame, which restarts the filter and rebuilds the LUT
    assert [r.lut_rebuilt for r in results] == [True, False, False, False, False, True, False, False]
    assert [r.measurement_held for r in results] == [k == 4 for k in range(8)]
    assert [r.filter_restarted for r in results] == [k == 5 for k in range(8)]
    assert abs(results[4].turbidity - 3.0) <= FLOAT_T_TOLERANCE  # the held jump moved nothing
    for k, r in enumerate(results):
        assert isinstance(r, aerial.TrackerResult)
        if r.estimated:
            assert r.estimate is not None and r.estimate.termination == "converged"
            rendered = 3.0 if k < 4 else 6.0
            assert abs(r.estimate.turbidity - rendered) <= FLOAT_T_TOLERANCE
        else:
            assert r.estimate is None
        if k and not r.lut_rebuilt:  # lut_rebuilt says exactly when lut_turbidity changed
            assert r.lut_turbidity == results[k - 1].lut_turbidity
        assert r.turbidity_sigma > 0
    assert abs(results[3].turbidity - 3.0) <= FLOAT_T_TOLERANCE
    assert abs(results[-1].turbidity - 6.0) <= FLOAT_T_TOLERANCE
    assert abs(results[-1].lut_turbidity - 6.0) <= FLOAT_T_TOLERANCE


@requires(*TRACKER_SYMBOLS)
def test_tracker_options_context_and_lifetime():
    with aerial.Context(camera="canon-eos-5d-mark-ii") as ctx:
        tracker = aerial.Tracker(ctx, probe_count=16, model="zhao")
    # the tracker copied the camera response: it works after the context is gone
    r = tracker.update(sky(4.0), SUN, 0.0, projection="fisheye-equidistant", sample_count=500)
    assert r.estimated and r.lut_rebuilt
    assert tracker.options.probe_count == 16
    assert tracker.options.scattering_model == aerial.model_from_name("zhao")
    tracker.close()
    tracker.close()
    with pytest.raises(aerial.InvalidArgumentError, match="after close"):
        tracker.update(sky(4.0), SUN, 1.0)
    with pytest.raises(aerial.InvalidArgumentError) as e:
        aerial.Tracker(probe_count=0)
    assert "probe_count" in e.value.message
    with pytest.raises(TypeError, match="no_such_option"):
        aerial.Tracker(no_such_option=1)
    with aerial.Tracker() as t, pytest.raises(TypeError, match="no_such_option"):
        t.update(sky(4.0), SUN, 0.0, no_such_option=1)


@requires(*TRACKER_SYMBOLS)
def test_tracker_needs_a_sky_first():
    with aerial.Tracker() as tracker:
        with pytest.raises(aerial.NoDataError):
            tracker.update(np.zeros((SIZE, SIZE, 3), np.float32), SUN, 0.0)
        with pytest.raises(aerial.OutOfDomainError):  # sun below the horizon
            tracker.update(sky(3.0), (math.radians(100.0), 0.0), 0.0)


@requires(*VIDEO_SYMBOLS)
def test_video_yields_a_glob_in_sorted_order(tmp_path):
    # names whose sorted order differs from the order they are written in, and from numeric order
    names = ["frame_2.png", "frame_10.png", "frame_1.png", "frame_07.png"]
    written = {}
    for i, name in enumerate(names):
        a = sky(2.5 + i, dtype=np.uint8)
        a[0, 0] = (i, 255 - i, 7)  # each frame distinct even where the skies look alike
        aerial.image_save(str(tmp_path / name), a)
        written[name] = a
    pattern = str(tmp_path / "frame_*.png")
    expected = [written[os.path.basename(p)] for p in sorted(glob.glob(pattern))]
    assert [os.path.basename(p) for p in sorted(glob.glob(pattern))] != names  # order matters
    with aerial.Video(pattern) as video:
        assert video.fps == 0.0  # image sequences have no frame rate
        got = list(video)
        assert video.transfer == "srgb"
        assert video.read() is None  # stays at the end
    assert len(got) == len(expected)
    for g, w in zip(got, expected):
        assert g.dtype == np.uint8 and g.shape == w.shape
        np.testing.assert_array_equal(g, w)  # PNG is lossless
    with pytest.raises(aerial.InvalidArgumentError, match="after close"):
        video.read()


@requires(*VIDEO_SYMBOLS, *TRACKER_SYMBOLS)
def test_video_frames_feed_the_tracker(tmp_path):
    for i, t in enumerate((3.0, 3.0, 6.0, 6.0)):
        aerial.image_save(str(tmp_path / ("f%02d.png" % i)), sky(t, dtype=np.uint8))
    with aerial.Video(str(tmp_path / "f*.png")) as video, aerial.Tracker() as tracker:
        results = [tracker.update(f, SUN, k * DT_S) for k, f in enumerate(video)]
    assert [r.estimated for r in results] == [True, False, True, False]


@requires("aerial_video_open")
def test_video_missing_sources(tmp_path):
    missing = str(tmp_path / "no_such_clip.mp4")
    with pytest.raises(aerial.IOError) as e:
        aerial.Video(missing)
    assert isinstance(e.value, OSError)
    assert missing in e.value.message
    with pytest.raises(aerial.NotFoundError):
        aerial.Video(str(tmp_path / "nothing_*.png"))


@requires(*TRACKER_SYMBOLS)
def test_close_takes_the_lock_of_a_running_update(monkeypatch):
    """Tracker.close() from another thread waits for an update() in progress: the C tracker is
    destroyed only after its update has returned (the C side would answer a second call with
    AERIAL_ERROR_BUSY, or a destroy during an update would free a tracker in use)."""
    import threading
    import time
    from aerial import _handle, _native

    events = []
    real_call, real_close = _native.call, _handle.NativeHandle.close
    inside = threading.Event()

    def slow_call(name, *args):
        status = real_call(name, *args)
        if name == "aerial_tracker_update":
            inside.set()
            time.sleep(0.3)  # still inside update(), the lock held
            events.append("update returned")
        return status

    def recording_close(self):
        if self._handle is not None and isinstance(self, aerial.Tracker):
            events.append("destroy")
        real_close(self)

    monkeypatch.setattr(_native, "call", slow_call)
    monkeypatch.setattr(_handle.NativeHandle, "close", recording_close)
    tracker = aerial.Tracker()
    worker = threading.Thread(target=tracker.update, args=(sky(3.0), SUN, 0.0))
    worker.start()
    assert inside.wait(10)
    tracker.close()
    worker.join()
    assert events == ["update returned", "destroy"]
    with pytest.raises(aerial.InvalidArgumentError, match="used after close"):
        tracker.update(sky(3.0), SUN, 1.0)


def test_busy_status_is_its_own_exception():
    from aerial import errors
    e = errors.from_status(12, "tracker is in use by another thread")
    assert isinstance(e, aerial.BusyError) and e.status_name == "AERIAL_ERROR_BUSY"


@requires(*TRACKER_SYMBOLS)
def test_close_during_update_from_another_thread_is_a_clear_exception():
    """Tracker.close() while other threads keep calling update(): no crash; each update either
    ran before the close or raises InvalidArgumentError "used after close()"."""
    import threading

    tracker = aerial.Tracker()
    frame = sky(3.0)
    errors_seen, crashes = [], []
    started = threading.Barrier(3)

    def keep_updating(offset):
        started.wait()
        for k in range(200):
            try:
                tracker.update(frame, SUN, offset + k * DT_S)
            except aerial.InvalidArgumentError as e:
                errors_seen.append(e.message)
                return
            except Exception as e:  # any other outcome is a failure of the contract
                crashes.append(repr(e))
                return

    workers = [threading.Thread(target=keep_updating, args=(1000.0 * i,)) for i in range(2)]
    for w in workers:
        w.start()
    started.wait()
    tracker.close()
    for w in workers:
        w.join()
    assert not crashes
    assert all("used after close" in m for m in errors_seen), errors_seen


@requires(*VIDEO_SYMBOLS)
def test_four_threads_reading_one_video_share_its_frames(tmp_path):
    """Four threads read one Video (an image sequence) at once: each frame comes out exactly once
    (the wrapper serialises reads with the video's lock; the C video answers a second concurrent
    call with AERIAL_ERROR_BUSY), and a close() from a fifth thread meanwhile ends the reads with
    a clear exception, never a crash or a double free."""
    import threading

    frames = 12
    for k in range(frames):
        img = np.full((16, 16, 3), k * 20, dtype=np.uint8)
        aerial.image_save(str(tmp_path / ("f_%02d.png" % k)), img)
    video = aerial.Video(str(tmp_path / "f_*.png"))
    got, bad = [], []
    lock = threading.Lock()

    def reader():
        try:
            for a in video:
                with lock:
                    got.append(int(a[0, 0, 0]))
        except Exception as e:
            bad.append(repr(e))

    threads = [threading.Thread(target=reader) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not bad
    assert sorted(got) == [k * 20 for k in range(frames)]

    video = aerial.Video(str(tmp_path / "f_*.png"))
    closed = []

    def reader_until_closed():
        try:
            while video.read() is not None:
                pass
        except aerial.InvalidArgumentError as e:
            closed.append(e.message)
        except Exception as e:
            bad.append(repr(e))

    threads = [threading.Thread(target=reader_until_closed) for _ in range(4)]
    for t in threads:
        t.start()
    video.close()
    for t in threads:
        t.join()
    assert not bad
    assert all("used after close" in m for m in closed), closed


@requires("aerial_context_create", "aerial_context_destroy", "aerial_render_apply")
def test_context_close_while_a_call_uses_it_is_busy_and_keeps_the_context():
    """Context.close() while a call on another thread uses the context: BusyError (the library's
    destroy refuses), and the context stays usable; once idle, close() destroys it."""
    import threading

    ctx = aerial.Context()
    depth = np.full((256, 512), 1000.0, dtype=np.float32)
    scene = np.full((256, 512, 3), 0.4, dtype=np.float32)
    busy_messages = []

    def apply_once():
        while True:  # BUSY while a probe below changes the context, before the apply began
            try:
                return aerial.apply(scene, depth, turbidity=3.0, context=ctx, exact=True,
                                    thread_count=1)
            except aerial.BusyError:
                pass

    for _ in range(20):
        worker = threading.Thread(target=apply_once)
        worker.start()
        while worker.is_alive() and not busy_messages:
            try:
                ctx.set_camera("srgb")  # BUSY only while the apply uses the context
            except aerial.BusyError:
                try:
                    ctx.close()
                except aerial.BusyError as e:
                    busy_messages.append(e.message)
                else:
                    break  # the apply had just returned: closed while idle
        worker.join()
        if busy_messages or ctx._handle is None:
            break
    assert busy_messages, "close() never met a running call"
    assert "not destroyed" in busy_messages[0]
    assert ctx.camera == "srgb"  # still alive and usable
    ctx.close()
    with pytest.raises(aerial.InvalidArgumentError, match="used after close"):
        ctx.set_camera("srgb")
