"""Kinematic metrics against hand-computed values."""

import math

import numpy as np
import pytest

from motionsets import kinematics as k


def test_minimum_jerk_endpoints_midpoint_and_peak_speed():
    p = k.minimum_jerk([0.0, 0.0, 0.0], [0.3, -0.1, 0.2], 101)
    assert p.shape == (101, 3)
    np.testing.assert_allclose(p[0], [0, 0, 0])
    np.testing.assert_allclose(p[-1], [0.3, -0.1, 0.2])
    # s(1/2) = 10/8 - 15/16 + 6/32 = 1/2: the midpoint is reached at half time
    np.testing.assert_allclose(p[50], [0.15, -0.05, 0.1], atol=1e-12)
    # peak speed = 1.875 * distance / T, at mid time; T = 100 samples / 100 Hz = 1 s
    v = k.speed(p, fs=100.0)
    dist = math.sqrt(0.3**2 + 0.1**2 + 0.2**2)
    assert k.peak_speed(v) == pytest.approx(1.875 * dist, rel=1e-3)
    assert int(np.argmax(v)) == 50


def test_minimum_jerk_speed_matches_differentiated_positions():
    p = k.minimum_jerk([0.0, 0.0, 0.0], [0.5, 0.0, 0.0], 501)
    v_num = k.speed(p, fs=250.0)  # 500 intervals at 250 Hz = 2 s
    v_ref = k.minimum_jerk_speed(0.5, 2.0, 501)
    np.testing.assert_allclose(v_num[1:-1], v_ref[1:-1], atol=1e-4)
    assert v_ref[0] == 0 and v_ref[-1] == 0


def test_speed_of_constant_velocity():
    t = np.arange(50) / 100.0
    pos = np.stack([0.3 * t, 0.4 * t, 0 * t], axis=1)  # |v| = 0.5 m/s
    np.testing.assert_allclose(k.speed(pos, 100.0), 0.5)


def test_sparc_of_an_impulse_is_minus_one():
    # flat normalised spectrum: the arc is a straight line of normalised length 1
    v = np.zeros(64)
    v[7] = 1.0
    assert k.sparc(v, fs=100.0) == pytest.approx(-1.0, abs=1e-9)


def test_sparc_of_minimum_jerk_is_duration_independent_and_beats_two_submovements():
    one = [
        k.sparc(k.speed(k.minimum_jerk([0, 0, 0], [0.3, 0, 0], n), 100.0), 100.0) for n in (100, 200, 1000)
    ]
    assert one == pytest.approx([-1.40] * 3, abs=0.01)
    # two minimum-jerk sub-movements in a row (a stop half way) are less smooth
    half = k.minimum_jerk([0, 0, 0], [0.15, 0, 0], 100)
    two = np.concatenate([half, half[1:] + np.array([0.15, 0, 0])])
    assert k.sparc(k.speed(two, 100.0), 100.0) < one[0] - 0.3


def test_ldlj_of_minimum_jerk_is_minus_ln_204_8():
    # integral of jerk^2 = 720 A^2 / T^5, v_peak = 1.875 A / T  ->  T^3/v^2 * integral = 720 / 1.875^2 = 204.8
    for amplitude, n, fs in [(0.3, 2001, 1000.0), (0.05, 3001, 2000.0)]:
        p = k.minimum_jerk([0, 0, 0], [amplitude, 0, 0], n)
        assert k.log_dimensionless_jerk(p, fs) == pytest.approx(-math.log(204.8), abs=0.02)


def test_path_straightness_line_and_half_circle():
    line = np.linspace([0, 0, 0], [0.2, 0.1, -0.3], 40)
    assert k.path_straightness(line) == pytest.approx(1.0)
    th = np.linspace(0, np.pi, 2001)
    arc = np.stack([np.cos(th), np.sin(th), 0 * th], axis=1)
    assert k.path_straightness(arc) == pytest.approx(np.pi / 2, rel=1e-5)
    with pytest.raises(ValueError, match="coincide"):
        k.path_straightness(np.concatenate([line, line[::-1]]))


def test_duration_whole_record_and_thresholded():
    v = np.array([0, 0, 1, 2, 4, 2, 1, 0, 0], dtype=float)
    assert k.duration(v, fs=10.0) == pytest.approx(0.8)
    # samples >= 0.5 * 4 = 2: indices 3..5 -> 2 intervals
    assert k.duration(v, fs=10.0, rel_threshold=0.5) == pytest.approx(0.2)


def test_active_segments_split_at_pauses():
    v = np.array([0, 1, 2, 1, 0, 0, 0, 2, 3, 2, 0, 5, 0], dtype=float)
    assert k.active_segments(v, rel_threshold=0.1, min_samples=3) == [(1, 4), (7, 10)]


def test_bad_input_is_refused():
    with pytest.raises(ValueError, match="fs"):
        k.speed(np.zeros((5, 3)), fs=0)
    with pytest.raises(ValueError, match="zeros"):
        k.sparc(np.zeros(10), fs=100.0)
    with pytest.raises(ValueError, match="at least 2"):
        k.minimum_jerk([0, 0, 0], [1, 0, 0], 1)


def test_pearson_r_by_hand_and_nan_for_a_constant_series():
    from motionsets.correlation import pearson_r

    a, b = np.array([1.0, 2.0, 3.0, 4.0]), np.array([2.0, 1.0, 4.0, 3.0])
    # cov = (1.5*0.5 + 0.5*-1.5 + -0.5*1.5 + -1.5*-0.5)/... : hand-computed r = 0.6
    assert pearson_r(a, b) == pytest.approx(0.6)
    assert np.isnan(pearson_r(a, np.full(4, 7.0)))
    both = pearson_r(np.stack([a, a], 1), np.stack([b, np.full(4, 1.0 + 1e-13)], 1), axis=0)
    assert both[0] == pytest.approx(0.6) and np.isnan(both[1])
