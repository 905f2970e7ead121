"""``ue-adl-v2`` against the markers: the subject geometry measured from markers written from known geometry, the
check command's round trip (known landmarks -> markers and v2 angle files -> reader -> forward kinematics ->
the same landmarks), a subject recorded facing the other way, and the figures of the real database."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from markers_angles import CUT_DELAY_FRAMES, write_v2_angle_files
from markers_files import Arm, real_markers_dir, write_subject
from numpy.lib.stride_tricks import sliding_window_view
from ue_adl_files import real_ue_adl_dir, write_table

from motionsets import conventions as cv
from motionsets.real.markers.angles import MIN_ALIGNMENT_R, align_to_angle_file, elbow_flexion_deg
from motionsets.real.markers.check import CheckConfig, load_recordings, run
from motionsets.real.markers.convention_check import FK_VARIANTS, population_references
from motionsets.real.markers.files import find_subject_files
from motionsets.real.markers.reference import lab_to_thorax, subject_reference
from motionsets.real.markers.subject import load_subject
from motionsets.real.ue_adl import read_subjects, read_trial, trial_files


def _recording(root: Path, subject: str, arm: Arm):
    write_subject(root, subject, arm)
    files, problems = find_subject_files(root)
    assert problems == []
    return load_subject(files[subject])


def test_subject_reference_measures_the_known_geometry(tmp_path: Path):
    # the simulated elbow's x rotation tilts the forearm medially: -12 is a 12 deg valgus carrying angle
    arm = Arm(carrying_angle_deg=-12.0)
    rec = _recording(tmp_path, "XYZ901", arm)
    ref = subject_reference(rec)
    assert ref.carrying_deg == pytest.approx(12.0, abs=0.05)
    assert ref.carrying_slope == pytest.approx(0.0, abs=1e-3)
    assert ref.hand_roll_deg == pytest.approx(0.0, abs=0.05)  # the written hand moves with the forearm
    # static posture: the arm straight forward (markers_files.STATIC), the hand along the forearm
    np.testing.assert_allclose(ref.humerus_static, cv.humerus_orientation(90.0, 0.0, 0.0), atol=1e-6)
    flexion, carrying, _ = ref.static_elbow_deg()
    assert flexion == pytest.approx(5.0, abs=1e-3) and carrying == pytest.approx(12.0, abs=1e-3)
    np.testing.assert_allclose(lab_to_thorax(rec.frame), np.eye(3), atol=1e-6)


@pytest.mark.parametrize("heading_deg", [90.0, 270.0], ids=["lab-plus-y", "lab-minus-y"])
def test_check_reproduces_known_landmarks_through_v2(tmp_path: Path, heading_deg: float):
    """Markers and v2 angle files written from the same postures: forward kinematics of the files with the
    subject's geometry from its markers lands on the landmarks, also for a subject facing the lab's -Y."""
    markers, angles = tmp_path / "markers", tmp_path / "angles"
    arm = Arm(carrying_angle_deg=-10.0, heading_deg=heading_deg)
    rec = _recording(markers, "XYZ901", arm)
    write_v2_angle_files(angles, "XYZ901", arm, subject_reference(rec), flipped_lab=heading_deg == 270.0)
    report = run(CheckConfig(markers_dir=str(markers), angles_dir=str(angles), out=str(tmp_path / "r.json")))
    (s,) = report.subjects
    assert s.n_trials_aligned == 3 and s.alignment_lag_vs_onset_frames == CUT_DELAY_FRAMES
    fit = s.convention_fit
    assert fit is not None and fit.lab_faces_other_way == (heading_deg == 270.0)
    fk = fit.forward_kinematics["subject"]
    assert max(fk.elbow_cm, fk.wrist_cm, fk.fingertip_cm) < 0.1
    assert fit.scapula_rotation_error_deg < 0.05 and fit.humerus_rotation_error_deg < 0.05
    assert set(fit.forward_kinematics) == set(FK_VARIANTS) and report.fk_variants == FK_VARIANTS
    assert report.median["fk_v2_subject_fingertip_cm"] == fk.fingertip_cm
    assert report.schema_version == "1.1"


def test_population_reference_leaves_the_subject_out(tmp_path: Path):
    """Two subjects of different static postures: each one's population geometry is the other's."""
    markers, angles = tmp_path / "markers", tmp_path / "angles"
    arms = {"XYZ901": Arm(carrying_angle_deg=-5.0), "XYZ902": Arm(carrying_angle_deg=-15.0)}
    angles.mkdir()
    write_table(angles / "ADLinfo.xlsx", list(arms))
    for subject, arm in arms.items():
        rec = _recording(markers, subject, arm)
        write_v2_angle_files(angles, subject, arm, subject_reference(rec), table=False)
    report = run(CheckConfig(markers_dir=str(markers), angles_dir=str(angles), out=str(tmp_path / "r.json")))
    by = {s.subject: s.convention_fit for s in report.subjects}
    assert by["XYZ901"].reference["carrying_deg"] == pytest.approx(5.0, abs=0.05)
    assert by["XYZ902"].reference["carrying_deg"] == pytest.approx(15.0, abs=0.05)
    # with the other subject's carrying angle the wrist is 10 deg off at full extension
    for s in by.values():
        assert s.forward_kinematics["population"].wrist_cm > 10 * s.forward_kinematics["subject"].wrist_cm
    assert report.population_reference["carrying_deg"] == pytest.approx(10.0, abs=0.05)


REAL_MARKERS, REAL_ANGLES = real_markers_dir(), real_ue_adl_dir()
needs_real = pytest.mark.skipif(
    REAL_MARKERS is None or REAL_ANGLES is None,
    reason="real UE_ADL marker recordings or angle files not found (MOTIONSETS_UE_ADL_MARKERS_DIR, MOTIONSETS_UE_ADL_DIR)",
)


@pytest.fixture(scope="module")
def real_report(tmp_path_factory):
    out = tmp_path_factory.mktemp("check") / "report.json"
    return run(CheckConfig(markers_dir=str(REAL_MARKERS), angles_dir=str(REAL_ANGLES), out=str(out)))


@needs_real
def test_real_v2_rotation_sequences_match_the_clusters(real_report):
    for s in real_report.subjects:
        fit = s.convention_fit
        assert fit.scapula_rotation_error_deg < 1.0 and fit.humerus_rotation_error_deg < 2.0, s.subject
    assert [s.subject for s in real_report.subjects if s.convention_fit.lab_faces_other_way] == ["ADL009"]


@needs_real
def test_real_v2_forward_kinematics(real_report):
    """The issue's figures, per subject: v2 with the subject's geometry from its markers (never its angle
    files) puts the elbow within 2 cm in every subject; the fingertip is near 3 cm (median 3.4 cm, at the
    rigid-segment floor of 2.9 cm); v2 with the other subjects' geometry beats v1 everywhere."""
    tips = []
    for s in real_report.subjects:
        fk = s.convention_fit.forward_kinematics
        assert fk["subject"].elbow_cm < 2.0, s.subject
        assert fk["subject"].fingertip_cm < 5.0, s.subject
        assert fk["population"].fingertip_cm < s.forward_kinematics.fingertip_cm / 2, s.subject
        tips.append(fk["subject"].fingertip_cm)
    assert np.median(tips) < 3.6
    m = real_report.median
    assert m["fk_v2_subject_no_scapula_elbow_cm"] > 5 * m["fk_v2_subject_elbow_cm"]  # the scapula matters


@needs_real
def test_shipped_reference_is_the_mean_of_the_subjects():
    recordings, _ = load_recordings(REAL_MARKERS)
    mean = cv.mean_reference(list(population_references(recordings).values()))
    ref = cv.UE_ADL_V2_REFERENCE
    np.testing.assert_allclose(ref.humerus_static, mean.humerus_static, atol=1e-5)
    np.testing.assert_allclose(ref.forearm_static, mean.forearm_static, atol=1e-5)
    np.testing.assert_allclose(ref.fingertip_in_hand, mean.fingertip_in_hand, atol=1e-5)
    for name in ("carrying_deg", "carrying_slope", "hand_roll_deg"):
        assert getattr(ref, name) == pytest.approx(getattr(mean, name), abs=1e-5), name


@needs_real
def test_real_alignment_agrees_with_the_elbow_flexion():
    """The angle file's first row, found from the finger speed, is where the landmarks' elbow flexion matches
    the file's best (to 3 frames) in every trial; the lab cut up to 12 frames before our 3 % onset."""
    recordings, problems = load_recordings(REAL_MARKERS)
    subjects = read_subjects(REAL_ANGLES, problems)
    files = {p.name: p for p in trial_files(REAL_ANGLES)}
    n_trials = 0
    for rec in recordings:
        for t in rec.trials:
            f = t.file
            ep = read_trial(files[f"{f.subject}{f.task_code}R{f.trial}angles.csv"], subjects)
            theirs = ep.channels["elbow_flexion_deg"]
            start, r = align_to_angle_file(t.fingertip_speed_m_s, ep.channels["finger_speed"])
            windows = sliding_window_view(np.nan_to_num(elbow_flexion_deg(t.thorax_m)), len(theirs))
            centred = windows - windows.mean(axis=1, keepdims=True)
            by_elbow = int(np.argmin(np.sqrt(((centred - (theirs - theirs.mean())) ** 2).mean(axis=1))))
            assert r > MIN_ALIGNMENT_R and abs(by_elbow - start) <= 3, f.path.name
            assert -15 <= start - t.bounds.onset <= 5, f.path.name
            n_trials += 1
    assert n_trials == 120
