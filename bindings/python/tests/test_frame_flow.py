"""The frame loop through the Python binding: Tracker.update returns the
atmosphere and a filtered airlight that go straight into aerial.lut() and aerial.apply(). The C ABI
test tests/capi/tracker_frame_flow_test.cpp checks the same flow in full (band quantiles, struct
sizes); this one checks that the binding carries it unchanged."""

import math

import numpy as np

import aerial

SUN = (math.radians(40.0), math.radians(135.0))
SIZE = 128
DT_S = 0.1
TAU_S = 0.5


def sky(turbidity):
    return aerial.sky_render(SIZE, SIZE, turbidity=turbidity, sun=SUN, dtype=np.float32)


def test_tracker_result_goes_straight_into_lut_and_apply():
    a, b = sky(3.0), sky(6.0)
    results = []
    with aerial.Tracker(observer_height_m=250.0, model="zhao",
                        airlight_time_constant_s=TAU_S) as tracker:
        for k in range(25):  # 0.5 s of T = 3, then 2 s (4τ) of T = 6
            results.append(tracker.update(a if k < 5 else b, SUN, k * DT_S))
        dark = tracker.update(np.zeros_like(a), SUN, 2.5)  # no usable sky: everything held
    zhao = aerial.model_from_name("zhao")
    for r in results:
        assert isinstance(r.atmosphere, aerial.Atmosphere)
        assert r.atmosphere.turbidity == r.turbidity == r.attenuation_turbidity
        assert r.atmosphere.observer_height_m == 250.0 and r.atmosphere.model == zhao
        assert r.sky_model == "preetham"
        assert r.airlight_valid and r.airlight_rgb.shape == (3,)
    m_a, m_b = results[0].estimate.airlight_rgb, results[5].estimate.airlight_rgb
    assert np.all(np.abs(m_a - m_b) > 1e-3)  # premise: the step moves every channel
    t_last_a = 4 * DT_S
    for k, r in enumerate(results):
        if k < 5:
            np.testing.assert_array_equal(r.airlight_rgb, m_a)
        else:  # the exponential filter's step response, exactly (every B frame measures m_b)
            envelope = np.abs(m_a - m_b) * math.exp(-(k * DT_S - t_last_a) / TAU_S)
            assert np.all(np.abs(r.airlight_rgb - m_b) <= envelope * (1 + 1e-9) + 1e-15), k
    last = results[-1]
    assert not dark.estimated and dark.airlight_valid
    np.testing.assert_array_equal(dark.airlight_rgb, last.airlight_rgb)
    assert dark.atmosphere.turbidity == last.atmosphere.turbidity

    # The atmosphere as returned fills the same LUT and renders the same pixels as restating it.
    rebuilt = [r for r in results if r.lut_rebuilt][-1]
    by_hand = aerial.Atmosphere(rebuilt.lut_turbidity, 250.0, "zhao")
    np.testing.assert_array_equal(aerial.lut(atmosphere=rebuilt.atmosphere),
                                  aerial.lut(atmosphere=by_hand))
    assert not np.array_equal(aerial.lut(atmosphere=rebuilt.atmosphere),
                              aerial.lut(atmosphere=rebuilt.lut_turbidity))  # not the defaults
    scene = np.linspace(0.05, 0.9, 48 * 64 * 3, dtype=np.float32).reshape(48, 64, 3)
    depth = np.linspace(100.0, 1e6, 48 * 64, dtype=np.float32).reshape(48, 64)
    hazy = aerial.apply(scene, depth, last.atmosphere, last.airlight_rgb)
    np.testing.assert_array_equal(
        hazy, aerial.apply(scene, depth, by_hand.replace(turbidity=last.turbidity),
                           last.airlight_rgb))
    np.testing.assert_allclose(hazy[-1, -1], last.airlight_rgb, rtol=1e-3)  # 1000 km: all airlight


def test_airlight_options_and_defaults():
    o = aerial.tracker_options()
    assert o.airlight_time_constant_s > 0 and o.airlight_outlier_ratio > 1
    d = aerial.Atmosphere.defaults()
    assert (o.observer_height_m, o.scattering_model) == (d.observer_height_m, d.model)
    for bad in ({"airlight_time_constant_s": -1.0}, {"airlight_outlier_ratio": 1.0}):
        try:
            aerial.Tracker(**bad)
        except aerial.AerialError as e:
            assert "airlight_" in e.message
        else:
            raise AssertionError("accepted %r" % (bad,))
