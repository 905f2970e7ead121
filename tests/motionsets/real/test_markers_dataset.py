"""The ``ue-adl-markers`` dataset: published from markers and angle files written from known geometry, its
episodes hold the known landmarks and angles, whole and aligned frame by frame with the angle files; the
command refuses a user's mistakes with exit status 2; the real database publishes whole."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pytest
from markers_angles import CUT_DELAY_FRAMES, TRIALS, write_v2_angle_files
from markers_files import START, Arm, minimum_jerk, posture_points, real_markers_dir, write_subject
from ue_adl_files import real_ue_adl_dir

import motionsets
from motionsets.real.markers.cli import main
from motionsets.real.markers.dataset import ALIGNED_SPLIT, WHOLE_SPLIT
from motionsets.real.markers.files import find_subject_files
from motionsets.real.markers.publish import DATASET_ID, PublishConfig, run
from motionsets.real.markers.reference import subject_reference
from motionsets.real.markers.subject import load_subject
from motionsets.real.ue_adl import import_ue_adl

SUBJECT = "XYZ901"


@pytest.fixture
def database(tmp_path: Path):
    markers, angles = tmp_path / "markers", tmp_path / "angles"
    arm = Arm()
    write_subject(markers, SUBJECT, arm)
    files, _ = find_subject_files(markers)
    rows = write_v2_angle_files(angles, SUBJECT, arm, subject_reference(load_subject(files[SUBJECT])))
    return markers, angles, arm, rows


def _publish(tmp_path: Path, markers: Path, angles: Path, **kw) -> Path:
    return run(
        PublishConfig(markers_dir=str(markers), angles_dir=str(angles), root=str(tmp_path / "root"), **kw)
    )


def test_dataset_holds_the_known_landmarks_whole_and_aligned(database, tmp_path: Path):
    markers, angles, arm, rows = database
    path = _publish(tmp_path, markers, angles)
    ds = motionsets.load(path)
    assert ds.manifest.dataset_id == DATASET_ID and ds.manifest.angle_convention == "motionsets-arm-v1"
    whole = {e.meta.episode_id: e for e in ds.filter(split=WHOLE_SPLIT).episodes}
    aligned = {e.meta.episode_id: e for e in ds.filter(split=ALIGNED_SPLIT).episodes}
    assert sorted(aligned) == sorted(f"{SUBJECT}_{name}" for name in TRIALS)  # the ue-adl episode ids
    assert sorted(whole) == sorted(f"{SUBJECT}_{name}_whole" for name in TRIALS)
    for name, target in TRIALS.items():
        w, a = whole[f"{SUBJECT}_{name}_whole"], aligned[f"{SUBJECT}_{name}"]
        assert a.meta.n_frames == rows[f"{SUBJECT}{name}angles.csv"]
        start = int(a.meta.extra["start_frame_in_whole"])
        assert start == w.meta.extra["onset_frame"] + CUT_DELAY_FRAMES == w.meta.extra["aligned_start_frame"]
        for c in a.channels:
            if c != "time_s":
                np.testing.assert_array_equal(a.channels[c], w.channels[c][start : start + a.meta.n_frames])
        postures = minimum_jerk(START, target)
        truth, _ = posture_points(arm, postures)
        # the origin is the shoulder centre at rest: here it never moves
        np.testing.assert_allclose(w.channels["shoulder_centre_pos_m"], 0.0, atol=1e-6)
        for landmark, channel in (
            ("elbow_centre", "elbow_centre_pos_m"),
            ("fingertip", "index_fingertip_pos_m"),
        ):
            np.testing.assert_allclose(w.channels[channel], truth[landmark], atol=2e-3)
        # the measured angles are the simulator's angles of the postures (the 10 Hz filter aside)
        for k, c in enumerate(("shoulder_flexion_deg", "shoulder_abduction_deg", "shoulder_rotation_deg")):
            np.testing.assert_allclose(w.channels[c], postures[:, k], atol=0.5, err_msg=c)
        np.testing.assert_allclose(w.channels["elbow_flexion_deg"], postures[:, 3], atol=0.5)
        # the written styloids lie 36.9 deg off the forearm's x axis (markers_files): a constant pronation
        np.testing.assert_allclose(
            w.channels["forearm_pronation_deg"], np.degrees(np.arctan2(-0.03, 0.04)), atol=0.5
        )
        np.testing.assert_allclose(w.channels["wrist_flexion_deg"], 0.0, atol=0.5)
        assert w.meta.extra["pronation_from"] == "hand cluster"
    card = (path / "card.md").read_text()
    assert "reach_geometry.reach_forward.target_x_m" in card and "index_fingertip_pos_m" in card


def test_dataset_is_rebuilt_byte_for_byte_wherever_it_goes(database, tmp_path: Path):
    markers, angles, _, _ = database
    first = _publish(tmp_path / "a", markers, angles)
    second = _publish(tmp_path / "b", markers, angles)
    for name in ("data.h5", "manifest.json", "card.md"):
        assert (first / name).read_bytes() == (second / name).read_bytes(), name


def test_publish_command_refuses_mistakes_with_status_2(database, tmp_path: Path, capsys):
    markers, angles, _, _ = database
    root = tmp_path / "root"
    args = ["publish", "--markers-dir", str(markers), "--angles-dir", str(angles), "--root", str(root)]
    assert main(args) == 0
    assert "wrote" in capsys.readouterr().out
    for extra, message in (
        ([], "exists"),  # published versions are immutable
        (["--version", "1.0"], "version"),
    ):
        assert main([*args, *extra]) == 2
        err = capsys.readouterr().err
        assert message in err and "Traceback" not in err
    (tmp_path / "empty").mkdir()
    bad_folders = (
        ["--markers-dir", str(tmp_path / "empty")],
        ["--markers-dir", str(tmp_path / "absent")],
        ["--angles-dir", str(tmp_path / "absent")],
    )
    for folder in bad_folders:
        assert main([*args, "--version", "2.0.0", *folder]) == 2
        assert "error" in capsys.readouterr().err


def test_publish_strict_refuses_input_problems(database, tmp_path: Path):
    markers, angles, _, _ = database
    (angles / SUBJECT / f"{SUBJECT}AR1angles.csv").unlink()  # one trial without its angle file
    with pytest.raises(motionsets.store.MotionsetsError, match="no angle file"):
        _publish(tmp_path, markers, angles, strict=True)
    ds = motionsets.load(_publish(tmp_path, markers, angles))
    assert (
        len(ds.filter(split=WHOLE_SPLIT).episodes) == 3 and len(ds.filter(split=ALIGNED_SPLIT).episodes) == 2
    )
    assert any("no angle file" in p for p in ds.manifest.variation_mapping()["import_problems"])


REAL_MARKERS, REAL_ANGLES = real_markers_dir(), real_ue_adl_dir()


@pytest.mark.skipif(
    REAL_MARKERS is None or REAL_ANGLES is None,
    reason="real UE_ADL marker recordings or angle files not found (MOTIONSETS_UE_ADL_MARKERS_DIR, MOTIONSETS_UE_ADL_DIR)",
)
def test_real_database_publishes_every_trial(tmp_path: Path):
    started = time.perf_counter()
    ds = motionsets.load(
        run(PublishConfig(markers_dir=str(REAL_MARKERS), angles_dir=str(REAL_ANGLES), root=str(tmp_path)))
    )
    assert time.perf_counter() - started < 60
    aligned = ds.filter(split=ALIGNED_SPLIT).episodes
    assert len(ds.filter(split=WHOLE_SPLIT).episodes) == len(aligned) == 120
    assert ds.manifest.variation_mapping()["import_problems"] == []
    ue_adl = {
        e.meta.episode_id: len(e.channels["time_s"])
        for e in import_ue_adl(REAL_ANGLES).episodes
        if e.meta.side == "right" and e.meta.task in ("reach_forward", "reach_across")
    }
    assert {e.meta.episode_id: e.meta.n_frames for e in aligned} == ue_adl
    # hands flat on the table at the start: pronated, by the hand cluster
    onset = [float(e.channels["forearm_pronation_deg"][0]) for e in aligned]
    assert 60 < np.median(onset) < 100
