"""Synthetic twins of UE_ADL subjects (needs the real data: ../shared/realdata/ue_adl or MOTIONSETS_UE_ADL_DIR)."""

import numpy as np
import pytest

import motionsets
from generators.twins import main, subject_layout, twin_id
from motionsets.paths import RealDataNotFoundError, ue_adl_dir
from motionsets.real.ue_adl import read_subjects


@pytest.fixture(scope="module")
def real_dir():
    try:
        return ue_adl_dir()
    except RealDataNotFoundError as error:  # absent on a machine without the database
        pytest.skip(f"UE_ADL data not available: {error}")


def test_layout_uses_the_subjects_measured_arm(real_dir):
    info = read_subjects(real_dir)["ADL001"]
    layout, arm, notes = subject_layout(info)
    assert arm.upper_arm_m == pytest.approx(info.upper_arm_m("right"), abs=1e-4)
    assert arm.forearm_m == pytest.approx(info.forearm_m("right"), abs=1e-4)
    assert [t.id for t in layout.targets] == [1, 2]
    forward = np.array(layout.targets[0].offset_m)
    across = np.array(layout.targets[1].offset_m)
    assert forward[0] > 0.1  # forward reach goes away from the body
    assert across[1] > forward[1]  # across goes toward the midline (+y)
    assert set(notes["pulled_in_m"]) == {"reach_forward", "reach_across"}


def test_twins_start_from_the_databases_onset_posture_with_the_table_under_the_fingertip(real_dir):
    from generators.arm import JOINT_NAMES
    from generators.twins import TABLE_HEIGHT_M, start_fingertip_m
    from motionsets.real.protocol import START_POSTURE_DEG

    info = read_subjects(real_dir)["ADL003"]
    layout, arm, notes = subject_layout(info)
    posture = notes["start_posture_deg"]
    assert posture[:5] == tuple(START_POSTURE_DEG[f"{j}_deg"] for j in JOINT_NAMES[:5]) and posture[5:] == (0, 0)
    start = start_fingertip_m(arm, posture)
    assert np.allclose(start, notes["start_m"], atol=1e-4)
    assert (layout.centre_forward_m, layout.centre_left_m) == pytest.approx((start[0], start[1]))
    # the fingertip rests on the table: shoulder height = table + the fingertip's depth below the shoulder
    assert arm.shoulder_height_m == pytest.approx(TABLE_HEIGHT_M - start[2], abs=1e-3)
    assert start[0] > 0.1 and abs(start[1]) < 0.25  # in front of the body, not far out to the side


def test_twin_dataset_matches_the_real_protocol(real_dir, tmp_path):
    assert main(["--real-dir", str(real_dir), "--subjects", "ADL002", "--reps", "1", "--out", str(tmp_path)]) == 0
    twin = motionsets.load(twin_id("ADL002"), root=tmp_path)
    real = motionsets.load("ue-adl", root=tmp_path)
    assert {e.meta.task for e in twin.episodes} == {"reach_forward", "reach_across"}
    for episode in twin.episodes:
        assert episode.meta.subject == "ADL002" and episode.meta.source == "synthetic"
        assert set(np.unique(episode["phase"])) == {1}  # out phase only, like the trimmed real trials
        real_frames = [e.meta.n_frames for e in real.filter(subject="ADL002", task=episode.meta.task,
                                                             side="right").episodes]
        assert abs(episode.meta.n_frames - np.mean(real_frames)) <= 2  # the subject's own movement time
        # the arm straightens as it reaches out
        assert episode["elbow_flexion_deg"][-1] < episode["elbow_flexion_deg"][0]


def test_unknown_subject_is_refused(real_dir, tmp_path, capsys):
    assert main(["--real-dir", str(real_dir), "--subjects", "ADL999", "--out", str(tmp_path)]) == 2
    assert "ADL999" in capsys.readouterr().err
