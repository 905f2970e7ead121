"""Rigid cluster fits, the static calibration and the landmarks through a trial: a round trip from known
landmarks through markers and CSV files back to the same landmarks, and the bad input of each step."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from markers_files import (
    FORWARD_TARGET,
    START,
    Arm,
    minimum_jerk,
    posture_points,
    write_subject,
    write_vicon_csv,
)

from motionsets import conventions
from motionsets.real import RealDataImportError
from motionsets.real.markers.clusters import (
    MAX_CLUSTER_RESIDUAL_M,
    calibrate,
    fit_rigid,
    reconstruct_landmarks,
)
from motionsets.real.markers.files import find_subject_files
from motionsets.real.markers.model import CLUSTERS
from motionsets.real.markers.shoulder import GH_LANDMARK, estimate_glenohumeral_centre, rab_offset_centre
from motionsets.real.markers.subject import load_subject
from motionsets.real.vicon import MissingMarkersError, read_trajectories

REF = np.array([[0.0, 0.0, 0.0], [0.05, 0.0, 0.01], [0.0, 0.04, 0.0], [0.01, 0.01, 0.05]])


def test_fit_rigid_recovers_a_known_motion_with_a_marker_hidden():
    rot = conventions.rot("z", 30.0) @ conventions.rot("x", -50.0)
    trans = np.array([0.1, -0.2, 0.3])
    cur = np.repeat((REF @ rot.T + trans)[None], 3, axis=0)
    cur[1, 2] = np.nan  # one of four hidden: three still fix the pose
    cur[2, :2] = np.nan  # two hidden: no pose
    poses = fit_rigid(REF, cur)
    for t in (0, 1):
        np.testing.assert_allclose(poses.rotation[t], rot, atol=1e-12)
        np.testing.assert_allclose(poses.translation_m[t], trans, atol=1e-12)
        assert poses.rms_residual_m[t] < 1e-12
    assert np.isnan(poses.rotation[2]).all() and np.isnan(poses.rms_residual_m[2])
    np.testing.assert_allclose(poses.apply(np.array([0.02, 0.0, 0.0]))[0], rot @ [0.02, 0, 0] + trans)


def test_fit_rigid_never_returns_a_reflection():
    mirrored = REF * [-1, 1, 1]  # the best orthogonal fit of a mirror image is a reflection
    poses = fit_rigid(REF, mirrored[None])
    assert np.linalg.det(poses.rotation[0]) == pytest.approx(1.0)
    assert poses.rms_residual_m[0] > 0.005  # and the residual says the cluster does not fit


@pytest.fixture
def subject(tmp_path: Path):
    truth = write_subject(tmp_path, "XYZ901")
    files, problems = find_subject_files(tmp_path)
    assert problems == []
    return tmp_path, files["XYZ901"], truth


def test_round_trip_known_landmarks_to_csv_and_back(subject):
    """Known landmarks -> markers -> CSV -> reader -> calibration -> the same landmarks (thorax frame)."""
    _, files, truth = subject
    rec = load_subject(files)
    assert rec.problems == []
    assert rec.glenohumeral.method == "score"
    lengths = rec.segment_lengths_m()
    arm = Arm()
    assert lengths["upper_arm_m"] == pytest.approx(arm.upper_arm_m, abs=1e-5)
    assert lengths["forearm_m"] == pytest.approx(arm.forearm_m, abs=1e-5)
    assert lengths["hand_m"] == pytest.approx(arm.hand_m, abs=1e-5)
    assert len(rec.trials) == 3
    for t in rec.trials:
        for name in ("glenohumeral_centre", "elbow_centre", "wrist_centre", "fingertip"):
            # 0.1 mm: the CSV's micrometre precision and the 10 Hz low-pass of a smooth reach
            np.testing.assert_allclose(
                t.thorax_m[name], truth[t.file.path.name][name], atol=1e-4, err_msg=name
            )


def test_score_finds_the_true_centre_and_rab_is_the_fallback(subject):
    _, files, _ = subject
    static = read_trajectories(files.static)
    cal = calibrate(static)
    arm = Arm()
    up = np.array([0.0, 0.0, 1.0])
    trials = [read_trajectories(f.path) for f in files.trials]

    def poses(cluster):
        return [
            fit_rigid(
                cal.cluster_reference_m[cluster], np.stack([t.positions_m[m] for m in CLUSTERS[cluster]], 1)
            )
            for t in trials
        ]

    gh = estimate_glenohumeral_centre(cal, up, poses("shoulder"), poses("upper_arm"))
    assert gh.method == "score" and gh.frames_used == 3 * 200
    np.testing.assert_allclose(gh.position_m, arm.origin_lab_m, atol=1e-6)  # the true centre, lab frame
    fallback = estimate_glenohumeral_centre(cal, up, [], [])
    assert fallback.method == "rab_offset" and "Rab" in fallback.note
    np.testing.assert_allclose(fallback.position_m, rab_offset_centre(cal, up))
    # Rab: straight below the acromion cluster by 17 % of its distance to the lateral epicondyle
    acromion = cal.cluster_reference_m["shoulder"].mean(axis=0)
    depth = 0.17 * np.linalg.norm(cal.landmark_static_m["lateral_epicondyle"] - acromion)
    np.testing.assert_allclose(fallback.position_m, acromion - [0, 0, depth])


def test_a_deformed_cluster_is_reported_with_file_frames_and_marker(subject):
    root, files, _ = subject
    arm = Arm()
    _, mk = posture_points(arm, minimum_jerk(START, FORWARD_TARGET))
    mk = {k: arm.to_lab(v) for k, v in mk.items()}
    mk["RUAR2"][80:90] += [0.0, 0.0, 0.05]  # a marker swapped in for 10 frames
    path = write_vicon_csv(root / "XYZ901" / "XYZ901FR3.csv", mk, "XYZ901")
    cal = calibrate(read_trajectories(files.static)).with_landmark(GH_LANDMARK, "shoulder", arm.origin_lab_m)
    lm = reconstruct_landmarks(cal, read_trajectories(path))
    (problem,) = lm.problems
    assert problem.file == str(path) and problem.line == 6 + 80
    assert "cluster upper_arm: frames 81-90" in problem.message
    assert "marker RUAR2 off the cluster" in problem.message
    assert np.isnan(lm.positions_m["elbow_centre"][80:90]).all()
    assert not np.isnan(lm.positions_m["elbow_centre"][:80]).any()
    assert lm.rms_residual_m["upper_arm"][85] > MAX_CLUSTER_RESIDUAL_M


def test_a_trial_missing_a_marker_is_reported_and_the_others_kept(subject):
    root, _, _ = subject
    arm = Arm()
    _, mk = posture_points(arm, minimum_jerk(START, FORWARD_TARGET))
    mk = {k: arm.to_lab(v) for k, v in mk.items() if k not in ("RLAR3", "RFTP")}  # e.g. renamed in Nexus
    write_vicon_csv(root / "XYZ901" / "XYZ901FR3.csv", mk, "XYZ901")
    files, _ = find_subject_files(root)
    rec = load_subject(files["XYZ901"])
    assert sorted(t.file.path.name for t in rec.trials) == ["XYZ901AR1.csv", "XYZ901FR1.csv", "XYZ901FR2.csv"]
    (problem,) = rec.problems
    assert problem.file.endswith("XYZ901FR3.csv") and problem.line == 3
    assert "marker(s) not in the file: RFTP, RLAR3" in problem.message


def test_a_gap_longer_than_the_fill_limit_is_reported_and_the_cluster_fits_without_it(subject):
    root, _, _ = subject
    arm = Arm()
    lm_true, mk = posture_points(arm, minimum_jerk(START, FORWARD_TARGET))
    mk = {k: arm.to_lab(v) for k, v in mk.items()}
    mk["RUAR1"][60:80] = np.nan  # 0.2 s: twice the fill limit
    write_vicon_csv(root / "XYZ901" / "XYZ901FR3.csv", mk, "XYZ901")
    files, _ = find_subject_files(root)
    rec = load_subject(files["XYZ901"])
    (problem,) = rec.problems
    assert problem.file.endswith("XYZ901FR3.csv") and problem.line == 6 + 60
    assert (
        "marker RUAR1: gap of 20 frame(s), frames 61-80" in problem.message
        and "not filled" in problem.message
    )
    trial = next(t for t in rec.trials if t.file.trial == 3)
    # three markers of four still fix the upper arm: the elbow is where it was
    np.testing.assert_allclose(trial.thorax_m["elbow_centre"], lm_true["elbow_centre"], atol=1e-4)


def test_a_static_trial_without_an_anatomical_marker_names_it(tmp_path: Path):
    arm = Arm()
    _, mk = posture_points(arm, np.repeat(np.array([[90.0, 0, 0, 5]]), 10, 0))
    del mk["RMEP"], mk["RSPU"]
    path = write_vicon_csv(tmp_path / "XYZ901_static.csv", {k: arm.to_lab(v) for k, v in mk.items()})
    with pytest.raises(MissingMarkersError) as err:
        calibrate(read_trajectories(path))
    assert err.value.absent == ["RMEP", "RSPU"] and "static calibration" in str(err.value)
    assert isinstance(err.value, RealDataImportError)
