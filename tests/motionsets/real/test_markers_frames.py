"""Laboratory frame -> thorax frame from each subject's own data: a subject recorded facing the other way is
detected and turned; a reach that disagrees with the static trial, or a missing static trial, is reported."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from markers_files import ACROSS_TARGET, Arm, real_markers_dir, write_subject

from motionsets.real import RealDataImportError
from motionsets.real.markers.files import find_subject_files
from motionsets.real.markers.frames import heading_deg, lab_up_axis
from motionsets.real.markers.geometry import reach_geometry
from motionsets.real.markers.subject import load_subject


def test_a_subject_facing_the_other_way_is_detected_and_turned(tmp_path: Path):
    truth = write_subject(tmp_path, "XYZ901")  # thorax x along lab +Y
    write_subject(tmp_path, "XYZ902")
    write_subject(tmp_path, "XYZ903", Arm(heading_deg=270.0, origin_lab_m=(-0.2, 0.8, 0.3)))  # along -Y
    files, problems = find_subject_files(tmp_path)
    assert problems == []
    recs = {s: load_subject(f) for s, f in files.items()}
    assert recs["XYZ901"].frame.forward_axis_lab == "+Y"
    assert recs["XYZ903"].frame.forward_axis_lab == "-Y"
    for r in recs.values():
        assert r.frame.up_axis_lab == "+Z" and r.frame.forward_off_axis_deg < 1e-6
    # turned: the same arm reads the same in its thorax frame, whichever way it faced the cameras
    for a, b in zip(recs["XYZ901"].trials, recs["XYZ903"].trials, strict=True):
        np.testing.assert_allclose(a.thorax_m["fingertip"], b.thorax_m["fingertip"], atol=1e-6)
        np.testing.assert_allclose(a.thorax_m["fingertip"], truth[a.file.path.name]["fingertip"], atol=1e-4)
    flags = {s.subject: s.frame.faces_other_way for s in reach_geometry(list(recs.values()), "x").subjects}
    assert flags == {"XYZ901": False, "XYZ902": False, "XYZ903": True}


def test_a_reach_in_the_wrong_direction_is_reported_and_left_out(tmp_path: Path):
    # a "forward" reach file holding the across movement: 69 deg to the left of the static trial's forward
    write_subject(tmp_path, "XYZ901", trials={"FR1": ACROSS_TARGET, "AR1": ACROSS_TARGET})
    files, _ = find_subject_files(tmp_path)
    rec = load_subject(files["XYZ901"])
    (problem,) = rec.problems
    assert problem.file.endswith("XYZ901FR1.csv") and problem.line is not None
    assert "reach direction disagrees with the static trial (XYZ901_static.csv)" in problem.message
    assert "reach_forward expects 0 +- 45 deg" in problem.message
    (geometry,) = reach_geometry([rec], "x").subjects
    assert [t.trial_id for t in geometry.trials] == ["XYZ901_AR1"]


def test_a_missing_static_trial_is_reported_and_its_subject_left_out(tmp_path: Path):
    write_subject(tmp_path, "XYZ901")
    write_subject(tmp_path, "XYZ902", static=False)
    files, problems = find_subject_files(tmp_path)
    (problem,) = problems
    assert problem.file.endswith("XYZ902/XYZ902_static.csv")
    assert "static trial missing: the 3 trial(s) of XYZ902 cannot be calibrated" in problem.message
    with pytest.raises(RealDataImportError, match="static trial of XYZ902 missing"):
        load_subject(files["XYZ902"])
    assert load_subject(files["XYZ901"]).problems == []


def test_unexpected_file_names_are_reported(tmp_path: Path):
    write_subject(tmp_path, "XYZ901")
    (tmp_path / "XYZ901" / "notes.csv").write_text("x\n", encoding="utf-8")
    _, problems = find_subject_files(tmp_path)
    (problem,) = problems
    assert problem.file.endswith("notes.csv") and "neither" in problem.message


def test_lab_up_axis_from_the_table_plane():
    rng = np.random.default_rng(0)
    table = np.column_stack([rng.uniform(-0.3, 0.3, 20), np.full(20, 0.02), rng.uniform(0.2, 0.7, 20)])
    up, name, tilt = lab_up_axis(table, shoulder_lab_m=np.array([0.0, 0.35, 0.0]))  # a lab with Y up
    assert name == "+Y" and tilt < 1e-6
    np.testing.assert_array_equal(up, [0.0, 1.0, 0.0])
    _, name, tilt = lab_up_axis(table[:2], shoulder_lab_m=np.zeros(3))  # too few points: Vicon's +Z
    assert name == "+Z" and tilt is None
    assert heading_deg(np.array([1.0, 1.0, 0.0])) == pytest.approx(45.0)


REAL = real_markers_dir()


@pytest.mark.skipif(
    REAL is None, reason="real UE_ADL marker recordings not found (MOTIONSETS_UE_ADL_MARKERS_DIR)"
)
def test_real_subjects_frames_adl009_faces_the_other_way():
    files, problems = find_subject_files(REAL)
    assert problems == [] and len(files) == 12
    axes = {}
    for s in ("ADL001", "ADL009"):
        rec = load_subject(files[s])
        assert rec.problems == []
        axes[s] = rec.frame.forward_axis_lab
        assert rec.frame.up_axis_lab == "+Z" and rec.frame.table_tilt_deg < 2.0
        for t in rec.trials:  # every reach agrees with the static trial's frame
            assert t.direction_ok
    assert axes == {"ADL001": "+Y", "ADL009": "-Y"}
