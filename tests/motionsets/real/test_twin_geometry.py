"""Leave-subject-out statistics of the marker trials for the synthetic twins: by hand on made-up trials, and on
the real recordings (../shared/realdata/ue_adl_markers or $MOTIONSETS_UE_ADL_MARKERS_DIR)."""

import shutil

import numpy as np
import pytest

from motionsets.paths import RealDataNotFoundError, ue_adl_markers_dir
from motionsets.reach_paths import minimum_jerk_shape
from motionsets.real.twin_geometry import (
    MeasuredReach,
    NoDonorsError,
    leave_subject_out,
    read_measured_reaches,
)

TASKS = ("reach_forward", "reach_across")


def _reach(subject, task, trial, arm_m, start, target, time_s, lift=0.0):
    shape = minimum_jerk_shape(11)
    shape[:, 2] = lift * np.sin(np.pi * np.linspace(0, 1, 11))
    return MeasuredReach(
        subject=subject,
        task=task,
        trial=trial,
        trial_id=f"{subject}_{task[6].upper()}R{trial}",
        arm_m=arm_m,
        start_m=np.array(start),
        target_m=np.array(target),
        reach_fraction_of_arm=0.9 + 0.01 * trial,
        movement_time_s=time_s,
        peak_speed_m_s=0.5 * arm_m,
        time_to_peak_fraction=0.4,
        shape=shape,
    )


@pytest.fixture
def reaches():
    """Donors A (arm 0.5 m) and B (arm 1 m), two trials per task; S, the twin's own subject, wildly different."""
    out = []
    for task in TASKS:
        out += [
            _reach("A", task, 1, 0.5, (0.30, 0.0, -0.20), (0.40, 0.0, -0.20), 1.0, lift=0.1),
            _reach("A", task, 2, 0.5, (0.32, 0.0, -0.20), (0.40, 0.02, -0.20), 1.2, lift=0.3),
            _reach("B", task, 1, 1.0, (0.50, -0.1, -0.40), (1.00, 0.0, -0.40), 0.8),
            _reach("B", task, 2, 1.0, (0.54, -0.1, -0.40), (1.00, 0.0, -0.40), 0.8),
            _reach("S", task, 1, 0.7, (9.0, 9.0, -9.0), (0.0, 9.0, -9.0), 9.0, lift=5.0),
        ]
    return out


def test_statistics_of_the_other_subjects_by_hand(reaches):
    g = leave_subject_out(reaches, "S", TASKS)
    assert g.subject == "S" and g.donors == ("A", "B")
    # start / arm: A's median (0.62, 0, -0.4), B's (0.52, -0.1, -0.4); median of the two
    assert g.start.start_fraction_of_arm == pytest.approx((0.57, -0.05, -0.4))
    assert g.start.table_below_shoulder_fraction_of_arm == pytest.approx(0.4)
    assert g.start.n_trials == 8
    # within-subject sd of start x / arm: A sd(0.60, 0.64) = 0.02 sqrt(2), B sd(0.50, 0.54) the same
    assert g.start.start_sd_fraction_of_arm[0] == pytest.approx(0.02 * np.sqrt(2), abs=1e-4)
    fwd = g.tasks["reach_forward"]
    assert fwd.movement_time_s == pytest.approx(np.median([1.1, 0.8]))
    assert fwd.movement_time_cv == pytest.approx(np.median([np.std([1.0, 1.2], ddof=1) / 1.1, 0.0]), abs=1e-4)
    assert fwd.target_reach_fraction_of_arm == pytest.approx(0.915)
    assert fwd.peak_speed_fraction_of_arm_per_s == pytest.approx(0.5)
    assert fwd.target_heading_deg == pytest.approx(
        np.median([np.degrees(np.arctan2(0.01, 0.4)), 0.0]), abs=0.01
    )
    # the path: A's mean lift 0.2, B's 0, pointwise median 0.1 at mid-movement
    assert np.array(fwd.path_shape)[5] == pytest.approx((0.5, 0.0, 0.1))
    residuals = dict(g.path_residuals["reach_forward"])
    assert set(residuals) == {"A_FR1", "A_FR2", "B_FR1", "B_FR2"}
    assert residuals["A_FR1"][5] == pytest.approx((0.0, 0.0, -0.1))


def test_the_subjects_own_trials_change_nothing(reaches):
    without = [r for r in reaches if r.subject != "S"]
    assert leave_subject_out(reaches, "S", TASKS) == leave_subject_out(without, "S", TASKS)


def test_a_task_no_other_subject_has_is_refused(reaches):
    only_s = [r for r in reaches if r.subject == "S" or r.task == "reach_forward"]
    with pytest.raises(NoDonorsError, match=r"reach_across"):
        leave_subject_out(only_s, "S", TASKS)


@pytest.fixture(scope="module")
def markers_dir():
    try:
        return ue_adl_markers_dir()
    except RealDataNotFoundError as error:  # absent on a machine without the recordings
        pytest.skip(f"UE_ADL marker recordings not available: {error}")


def test_real_recordings_without_the_subject_give_the_same_statistics(markers_dir, tmp_path):
    reaches, _, _ = read_measured_reaches(markers_dir)
    subjects = sorted({r.subject for r in reaches})
    assert len(subjects) >= 3
    subject = subjects[0]
    copy = tmp_path / "markers"
    copy.mkdir()
    for folder in markers_dir.iterdir():
        if folder.is_dir() and folder.name != subject:
            (copy / folder.name).symlink_to(folder)
    # the subject's folder holds another subject's recordings under the subject's names
    other = subjects[1]
    (copy / subject).mkdir()
    for f in (markers_dir / other).glob("*.csv"):
        shutil.copy(f, copy / subject / f.name.replace(other, subject))
    changed, _, _ = read_measured_reaches(copy)
    assert {r.subject for r in changed} == set(subjects)
    assert [r.start_m.tolist() for r in changed if r.subject == subject] != [
        r.start_m.tolist() for r in reaches if r.subject == subject
    ]
    original = leave_subject_out(reaches, subject, TASKS)
    assert leave_subject_out(changed, subject, TASKS) == original
    assert subject not in original.donors
    # and in the measured ranges of issue 10: hand 35-48 cm in front of and 20-35 cm below the shoulder
    start = np.array(original.start.start_fraction_of_arm)
    assert 0.45 < start[0] < 0.7 and 0.25 < -start[2] < 0.45
