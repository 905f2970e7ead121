"""Benchmark metrics against values computed by hand."""

import math

import numpy as np
import pytest

from motionsets.bench.metrics import (
    MetricInputError,
    fingertip_position_m,
    pearson_r,
    reaching_error_cm,
    rmse_deg,
    summarize,
)


def test_rmse_per_joint_hand_computed():
    t = np.array([[0.0, 10.0], [0.0, 10.0], [0.0, 10.0], [0.0, 10.0]])
    p = np.array([[1.0, 10.0], [-1.0, 12.0], [1.0, 8.0], [-1.0, 10.0]])
    # joint 0: errors +-1 -> 1; joint 1: errors 0, 2, -2, 0 -> sqrt(8/4) = sqrt(2)
    np.testing.assert_allclose(rmse_deg(t, p), [1.0, math.sqrt(2.0)])


def test_pearson_hand_computed_and_constant_prediction():
    t = np.array([1.0, 2.0, 3.0])
    # p = [1, 3, 2]: centred t = [-1,0,1], centred p = [-1,1,0] -> cov 1, norms sqrt2*sqrt2 -> r = 0.5
    np.testing.assert_allclose(pearson_r(t, np.array([1.0, 3.0, 2.0])), [0.5])
    np.testing.assert_allclose(pearson_r(t, 2 * t + 5), [1.0])
    assert np.isnan(pearson_r(t, np.full(3, 7.0))[0])


def test_nan_prediction_and_shape_mismatch_are_refused():
    with pytest.raises(MetricInputError, match="non-finite"):
        rmse_deg(np.zeros((3, 2)), np.array([[0, 0], [np.nan, 0], [0, 0]]))
    with pytest.raises(MetricInputError, match="shape"):
        rmse_deg(np.zeros((3, 2)), np.zeros((3, 1)))
    with pytest.raises(MetricInputError, match="empty"):
        rmse_deg(np.zeros((0, 2)), np.zeros((0, 2)))


def test_fingertip_zero_posture_and_forward_reach():
    # zero posture: arm hanging, fingertip straight below the shoulder at -(L_upper + L_distal)
    np.testing.assert_allclose(
        fingertip_position_m([[0, 0, 0]], [0], 0.3, 0.25, 0.15), [[0, 0, -0.7]], atol=1e-12
    )
    # shoulder flexed 90 deg, elbow straight: arm points forward (+x)
    np.testing.assert_allclose(
        fingertip_position_m([[90, 0, 0]], [0], 0.3, 0.25, 0.15), [[0.7, 0, 0]], atol=1e-12
    )
    # arm hanging, elbow flexed 90 deg: forearm forward, elbow at -0.3 z
    np.testing.assert_allclose(
        fingertip_position_m([[0, 0, 0]], [90], 0.3, 0.25, 0.15), [[0.4, 0, -0.3]], atol=1e-12
    )
    # right arm abducted 90 deg: points to the right (-y)
    np.testing.assert_allclose(
        fingertip_position_m([[0, 90, 0]], [0], 0.3, 0.25, 0.15), [[0, -0.7, 0]], atol=1e-12
    )
    # elbow flexed 90 deg + internal rotation 90 deg: forearm across the body (+y, medial for a right arm)
    np.testing.assert_allclose(
        fingertip_position_m([[0, 0, 90]], [90], 0.3, 0.25, 0.15), [[0, 0.4, -0.3]], atol=1e-12
    )


def test_reaching_error_is_chord_of_elbow_error_at_reach_end():
    sh = np.zeros((3, 3))
    true_el = np.array([0.0, 30.0, 90.0])
    pred_el = np.array([50.0, 50.0, 60.0])  # only the last sample counts: 30 deg error at the end
    # forearm of 0.4 m swung by 30 deg: chord 2 * 0.4 * sin(15 deg)
    expected_cm = 100 * 2 * 0.4 * math.sin(math.radians(15))
    assert reaching_error_cm(sh, true_el, pred_el, 0.3, 0.25, 0.15) == pytest.approx(expected_cm)


def test_summarize_over_subjects_and_seeds():
    v = {("A", 0): 1.0, ("A", 1): 3.0, ("B", 0): 5.0, ("B", 1): 7.0}
    s = summarize(v)
    # per subject means 2, 6 -> mean 4, std 2; per seed means 3, 5 -> std 1
    assert s["mean"] == pytest.approx(4.0)
    assert s["std_subjects"] == pytest.approx(2.0)
    assert s["std_seeds"] == pytest.approx(1.0)
    assert (s["n_subjects"], s["n_seeds"]) == (2, 2)
    with pytest.raises(MetricInputError):
        summarize({("A", 0): 1.0, ("B", 1): 2.0})
