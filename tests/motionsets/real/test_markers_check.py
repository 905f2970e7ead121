"""The check of the angle files against the markers: landmark elbow flexion, the alignment of a marker trial
with its angle file, and the command (``python -m motionsets.real.markers check``) on a database written here
from known geometry and on the real one when present."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from markers_files import (
    ACROSS_TARGET,
    FORWARD_TARGET,
    REPO,
    START,
    STATIC,
    Arm,
    minimum_jerk,
    posture_points,
    real_markers_dir,
    write_subject,
)
from ue_adl_files import real_ue_adl_dir, write_table, write_trial

from motionsets import conventions
from motionsets.real.markers.angles import align_to_angle_file, elbow_flexion_deg
from motionsets.real.markers.check import CheckConfig, run
from motionsets.real.markers.cli import main
from motionsets.real.markers.motion import movement_bounds, speed_m_s
from schemas import read_json_artifact
from schemas.reach_geometry import MarkerCheckReport


def arm_m(segments: list[str]) -> float:
    return sum(getattr(Arm(), name) for name in segments)


def _elbow_landmarks(arm: Arm, postures: np.ndarray) -> dict[str, np.ndarray]:
    lm, mk = posture_points(arm, postures)
    return {**lm, "lateral_epicondyle": mk["RLEP"], "medial_epicondyle": mk["RMEP"]}


def test_elbow_flexion_from_landmarks_leaves_the_carrying_angle_out():
    postures = np.array([[20.0, 40.0, 35.0, e] for e in (0.0, 10.0, 45.0, 90.0, 120.0)])
    arm = Arm(carrying_angle_deg=15.0)
    lm = _elbow_landmarks(arm, postures)
    np.testing.assert_allclose(elbow_flexion_deg(lm), postures[:, 3], atol=1e-9)
    # the plain angle between the two long axes reads the carrying angle at full extension
    u = lm["elbow_centre"] - lm["glenohumeral_centre"]
    f = lm["wrist_centre"] - lm["elbow_centre"]
    plain = np.degrees(np.arccos(np.sum(u * f, 1) / np.linalg.norm(u, axis=1) / np.linalg.norm(f, axis=1)))
    assert plain[0] == pytest.approx(15.0)


def test_alignment_finds_a_known_lag_whatever_the_unit():
    t = np.arange(300) / 100.0
    speed = np.exp(-(((t - 1.5) / 0.25) ** 2))
    start, r = align_to_angle_file(speed, 20.0 * speed[120:190])  # another unit, cut 120..189
    assert (start, r) == (120, pytest.approx(1.0))
    assert align_to_angle_file(speed[:50], speed[:60])[0] == -1  # a file longer than the trial


CUT_DELAY_FRAMES = 3  # the "lab" cuts 3 frames after our own 3 % onset


def _write_angle_database(root: Path, subject: str, arm: Arm) -> None:
    """Angle files that say exactly what the markers show: the true angles in ue-adl-v1, elbow flexion zeroed
    on the static posture (as the UE_ADL files are), cut from onset to offset, finger velocity in another unit."""
    root.mkdir(parents=True, exist_ok=True)
    write_table(root / "ADLinfo.xlsx", [subject])
    static_elbow = STATIC[3]
    for name, target in {"FR1": FORWARD_TARGET, "FR2": FORWARD_TARGET, "AR1": ACROSS_TARGET}.items():
        postures = minimum_jerk(START, target)
        lm, _ = posture_points(arm, postures)
        speed = speed_m_s(lm["fingertip"], 100.0)
        b = movement_bounds(speed)
        cut = slice(b.onset + CUT_DELAY_FRAMES, b.offset + 1)
        zeros = np.zeros(len(postures))
        sim = dict(zip(conventions.ANGLE_CHANNELS, [*postures.T, zeros, zeros, zeros], strict=True))
        ue = conventions.sim_to_ue_adl(sim)
        columns = [
            20.0 * speed,
            zeros,
            zeros,
            zeros,
            ue["shoulder_abduction_deg"],
            ue["shoulder_flexion_deg"],
            ue["shoulder_rotation_deg"],
            ue["elbow_flexion_deg"] - static_elbow,
            ue["forearm_pronation_deg"],
            ue["wrist_flexion_deg"],
            ue["wrist_deviation_deg"],
        ]
        write_trial(root / subject / f"{subject}{name}angles.csv", np.stack(columns, 1)[cut])


@pytest.fixture
def database(tmp_path: Path):
    markers, angles = tmp_path / "markers", tmp_path / "angles"
    arm = Arm()
    write_subject(markers, "XYZ901", arm)
    _write_angle_database(angles, "XYZ901", arm)
    return markers, angles


def test_check_command_on_known_geometry(database, tmp_path: Path, capsys):
    markers, angles = database
    out = tmp_path / "report.json"
    assert main(["check", "--markers-dir", str(markers), "--angles-dir", str(angles), "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert json.loads(printed.splitlines()[0])["config"]["convention"] == "ue-adl-v1"
    report = read_json_artifact(MarkerCheckReport, out)
    (s,) = report.subjects
    assert s.subject == "XYZ901" and s.n_trials_aligned == 3
    assert s.alignment_median_r > 0.999 and s.alignment_lag_vs_onset_frames == CUT_DELAY_FRAMES
    e = s.elbow_flexion
    assert e.r > 0.9999 and e.sign == 1 and e.slope == pytest.approx(1.0, abs=1e-3)
    assert e.static_flexion_deg == pytest.approx(STATIC[3], abs=0.01)
    assert e.offset_deg == pytest.approx(-STATIC[3], abs=0.05) and abs(e.offset_vs_static_deg) < 0.05
    # forward kinematics of ue-adl-v1 with the exact lengths: the elbow exact, the forearm and hand off by the
    # chord of the static posture's 5 deg that the files' elbow zero leaves out
    fk = s.forward_kinematics
    chord = 2 * np.sin(np.radians(STATIC[3] / 2))
    assert fk.elbow_cm < 0.05
    assert fk.wrist_cm == pytest.approx(100 * arm_m(["forearm_m"]) * chord, abs=0.05)
    assert fk.fingertip_cm == pytest.approx(100 * arm_m(["forearm_m", "hand_m"]) * chord, abs=0.05)
    assert report.median["elbow_flexion_r"] == e.r and report.problems == []
    assert report.reach_geometry.subjects[0].segment_lengths.table_upper_arm_m == pytest.approx(0.305)
    assert "XYZ901" in printed and "reach_forward" in printed


def test_geometry_command_runs_as_a_module(database, tmp_path: Path):
    markers, _ = database
    out = tmp_path / "geometry.json"
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "motionsets.real.markers",
            "geometry",
            "--markers-dir",
            str(markers),
            "--out",
            str(out),
        ],
        check=False,
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    assert "XYZ901" in proc.stdout and "population" in proc.stdout
    assert json.loads(out.read_text())["subjects"][0]["frame"]["forward_axis_lab"] == "+Y"


def test_check_command_refuses_a_folder_without_subjects(tmp_path: Path, capsys):
    (tmp_path / "markers").mkdir()
    (tmp_path / "angles").mkdir()
    args = ["check", "--markers-dir", str(tmp_path / "markers"), "--angles-dir", str(tmp_path / "angles")]
    assert main([*args, "--out", str(tmp_path / "r.json")]) == 1
    assert "no *.csv marker files" in capsys.readouterr().err


REAL_MARKERS, REAL_ANGLES = real_markers_dir(), real_ue_adl_dir()


@pytest.mark.skipif(
    REAL_MARKERS is None or REAL_ANGLES is None,
    reason="real UE_ADL marker recordings or angle files not found (MOTIONSETS_UE_ADL_MARKERS_DIR, MOTIONSETS_UE_ADL_DIR)",
)
def test_real_database_check(tmp_path: Path):
    report = run(
        CheckConfig(markers_dir=str(REAL_MARKERS), angles_dir=str(REAL_ANGLES), out=str(tmp_path / "r.json"))
    )
    assert report.problems == []
    assert len(report.subjects) == 12 and all(s.n_trials_aligned == 10 for s in report.subjects)
    for s in report.subjects:
        assert s.elbow_flexion.r > 0.98, s.subject  # the figure to reach
        assert s.elbow_flexion.sign == 1
        assert abs(s.elbow_flexion.offset_vs_static_deg) < 6.0, (
            s.subject
        )  # the files' zero: the static posture
    geometry = report.reach_geometry
    assert [s.subject for s in geometry.subjects if s.frame.faces_other_way] == ["ADL009"]
    stats = {(p.task, p.metric): p for p in geometry.population}
    assert 0.35 < stats[("reach_forward", "start_x_m")].median < 0.48
    assert 0.55 < stats[("reach_forward", "target_x_m")].median < 0.75
    assert (
        0.3
        < stats[("reach_forward", "peak_speed_m_s")].min
        < stats[("reach_across", "peak_speed_m_s")].max
        < 1.2
    )
