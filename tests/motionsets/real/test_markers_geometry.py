"""Measured reach geometry: the pure helpers against hand-computed values, a trial of known geometry, and the
artifact's round trip."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from markers_files import FORWARD_TARGET, START, Arm, posture_points, write_subject

from motionsets.real.markers.files import find_subject_files
from motionsets.real.markers.geometry import path_metrics, reach_geometry
from motionsets.real.markers.motion import lowpass, movement_bounds, speed_m_s
from motionsets.real.markers.subject import load_subject
from schemas import dump_json
from schemas.reach_geometry import ReachGeometry


def test_movement_bounds_at_3_percent_of_the_peak():
    speed = np.array([0.0, 0.01, 0.02, 0.5, 1.0, 0.4, 0.03, 0.02, 0.0, 0.5])
    b = movement_bounds(speed)
    # 3 % of 1.0 = 0.03: the run around the peak at or above it is frames 3..6; the later bump is not this movement
    assert (b.onset, b.peak, b.offset, b.peak_speed_m_s) == (3, 4, 6, 1.0)
    assert movement_bounds(np.zeros(5)) is None


def test_speed_and_path_metrics_by_hand():
    p = np.array([[0.0, 0, 0], [0.3, 0, 0], [0.3, 0.4, 0]])  # a right angle: 0.7 m of path over a 0.5 m chord
    length, straightness, deviation = path_metrics(p)
    assert length == pytest.approx(0.7) and straightness == pytest.approx(1.4)
    assert deviation == pytest.approx(0.3 * 0.4 / 0.5)  # the corner's distance from the hypotenuse
    line = np.outer(np.arange(10) / 100.0, [1.0, 0, 0])  # 1 cm per frame at 100 Hz
    np.testing.assert_allclose(speed_m_s(line, 100.0), 1.0)
    assert path_metrics(line)[1:] == (pytest.approx(1.0), pytest.approx(0.0))


def test_lowpass_keeps_slow_motion_removes_fast_and_keeps_gaps():
    t = np.arange(400) / 100.0
    slow, fast = np.sin(2 * np.pi * 1.0 * t), 0.2 * np.sin(2 * np.pi * 30.0 * t)
    x = (slow + fast)[:, None].repeat(3, 1)
    x[100:105] = np.nan
    y = lowpass(x, 100.0)
    assert np.isnan(y[100:105]).all()
    away = np.r_[20:85, 120:380]  # away from the ends and from the bridged gap
    assert np.max(np.abs(y[away, 0] - slow[away])) < 0.01  # 30 Hz attenuated 20-fold, 1 Hz kept


@pytest.fixture
def geometry(tmp_path: Path) -> tuple[ReachGeometry, dict]:
    truth = write_subject(tmp_path, "XYZ901", trials={"FR1": FORWARD_TARGET})
    files, _ = find_subject_files(tmp_path)
    return reach_geometry([load_subject(files["XYZ901"])], tmp_path.name), truth


def test_geometry_of_a_known_reach(geometry):
    g, truth = geometry
    (subject,) = g.subjects
    (trial,) = subject.trials
    arm = Arm()
    tip = truth["XYZ901FR1.csv"]["fingertip"]
    start_true, _ = posture_points(arm, np.array([START]))
    end_true, _ = posture_points(arm, np.array([FORWARD_TARGET]))
    # onset and offset fall in the rests' last/first frames of the 3 % crossing: within 1 mm of the postures
    np.testing.assert_allclose(trial.start_m, start_true["fingertip"][0], atol=1e-3)
    np.testing.assert_allclose(trial.target_m, end_true["fingertip"][0], atol=1e-3)
    assert trial.table_below_shoulder_m == pytest.approx(-start_true["fingertip"][0][2], abs=1e-3)
    # the move takes 100 frames (1 s); a minimum-jerk speed stays above 3 % of its peak for 0.885 of it
    tau = np.linspace(0, 1, 10001)
    v = 30 * tau**2 * (1 - tau) ** 2 / 1.875
    assert trial.movement_time_s == pytest.approx(np.mean(v >= 0.03), abs=0.03)
    assert trial.time_to_peak_fraction == pytest.approx(0.5, abs=0.15)  # joint-space min-jerk: near-symmetric
    seg = tip[trial.onset_frame - 1 : trial.offset_frame]
    assert trial.path_length_m == pytest.approx(path_metrics(seg)[0], rel=1e-3)
    assert trial.reach_fraction_of_arm == pytest.approx(
        np.linalg.norm(end_true["fingertip"][0]) / 0.70, abs=2e-3
    )
    assert subject.segment_lengths.arm_m == pytest.approx(0.70, abs=1e-4)
    assert subject.frame.forward_axis_lab == "+Y" and subject.glenohumeral.method == "score"
    assert subject.medians["reach_forward"]["peak_speed_m_s"] == pytest.approx(trial.peak_speed_m_s)
    stats = {(p.task, p.metric): p for p in g.population}
    assert stats[("reach_forward", "movement_time_s")].median == pytest.approx(trial.movement_time_s)
    assert stats[("reach_forward", "movement_time_s")].n_subjects == 1


def test_the_artifact_round_trips_through_json(geometry):
    g, _ = geometry
    again = ReachGeometry.model_validate_json(dump_json(g))
    assert again == g and again.schema_version == "1.0"
