"""The human-likeness report on small datasets written here: known curves give known correlations."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import motionsets
from motionsets import conventions as cv
from motionsets import humanlike as hl
from motionsets import kinematics as kin
from motionsets.episode import Episode
from motionsets.provenance import make_provenance
from motionsets.real import ue_adl
from schemas import EpisodeMeta

TASKS = ("reach_forward", "reach_across")
SUBJECTS = ("S01", "S02", "S03", "S04")


def real_curves(task: str, subject_k: int, n: int) -> dict[str, np.ndarray]:
    """UE_ADL-convention curves: a minimum-jerk blend between two postures, a per-subject offset/gain."""
    s = kin.minimum_jerk([0.0], [1.0], n)[:, 0]
    end_h = -5.0 if task == "reach_forward" else 15.0
    g = 1.0 + 0.1 * subject_k
    return {
        "shoulder_flexion_deg": -40 + 30 * g * s,
        "shoulder_abduction_deg": -25 + (end_h + 25) * s,
        "shoulder_rotation_deg": -15 + 10 * s + subject_k * np.sin(np.pi * s),
        "elbow_flexion_deg": 70 - 65 * g * s,
        "forearm_pronation_deg": -25 + 5 * np.sin(2 * np.pi * s) * (1 + subject_k),
        "wrist_flexion_deg": -40 + 5 * s,
        "wrist_deviation_deg": 15 + 0 * s,
    }


@pytest.fixture
def datasets(tmp_path):
    root = tmp_path / "data"
    eps = []
    for k, subj in enumerate(SUBJECTS):
        for task in TASKS:
            for trial in (1, 2):
                n = 80 + 10 * k + trial
                ch = real_curves(task, k, n)
                ch.update({f"scapula_{a}_deg": np.zeros(n) for a in "xyz"})
                ch["finger_speed"] = 10 * kin.minimum_jerk_speed(1.0, 1.0, n)
                ch["time_s"] = np.arange(n) / 100.0
                meta = EpisodeMeta(
                    episode_id=f"{subj}_{task}_{trial}",
                    task=task,
                    subject=subj,
                    side="right",
                    trial=trial,
                    source="real",
                    extra={"task_code": task[6].upper()},
                )
                eps.append(Episode(meta=meta, channels=ch))
    subjects = {s: {"height_m": 1.7, "right_upper_arm_m": 0.3, "right_forearm_m": 0.25} for s in SUBJECTS}
    real = motionsets.write_dataset(
        "real-test",
        "1.0.0",
        eps,
        ue_adl.channel_specs(),
        make_provenance("test"),
        variation={"subjects": subjects},
        root=root,
        angle_convention=cv.UE_ADL_CONVENTION,
    )
    return root, real


def write_synthetic(root, name, transform=lambda ch: ch):
    """Synthetic twins in the simulator's convention: the real average's posture, converted; a straight
    minimum-jerk fingertip path out (phase 1) then a pause (phase 0)."""
    eps = []
    for target, task in ((1, "reach_forward"), (2, "reach_across")):
        for rep in range(3):
            n = 100
            ue = {
                k: np.mean([hl.time_normalise(real_curves(task, j, 90)[k], n) for j in range(4)], axis=0)
                for k in real_curves(task, 0, 90)
            }
            sim = transform(cv.ue_adl_to_sim(ue))
            pause = 20
            ch = {k: np.concatenate([v, np.full(pause, v[-1])]) for k, v in sim.items()}
            tip = kin.minimum_jerk(
                [0.2, -0.1, -0.4], [0.5, 0.0 if task == "reach_forward" else 0.2, -0.35], n
            )
            ch["fingertip_pos_m"] = np.concatenate([tip, np.repeat(tip[-1:], pause, axis=0)])
            ch["phase"] = np.array([1] * n + [0] * pause)
            ch["target_id"] = np.full(n + pause, target)
            ch["time_s"] = np.arange(n + pause) / 50.0
            meta = EpisodeMeta(
                episode_id=f"syn_{target}_{rep}", task="ue_adl", target_id=target, rep=rep, source="synthetic"
            )
            eps.append(Episode(meta=meta, channels=ch))
    channels = [
        motionsets.channels.spec(c)
        for c in ("time_s", *cv.ANGLE_CHANNELS, "fingertip_pos_m", "phase", "target_id")
    ]
    return motionsets.write_dataset(
        name,
        "1.0.0",
        eps,
        channels,
        make_provenance("test"),
        root=root,
        variation={"layout": "ue-adl"},
    )


def test_real_only_report_gives_leave_one_subject_out_correlations(datasets, tmp_path):
    _root, real = datasets
    rep = hl.humanlike_report(real, None, tmp_path / "out", figures=False)
    c = rep.correlation("reach_forward", "forearm_pronation_deg")
    # hand computation for S02: its mean curve against the mean of the other three subjects' means
    curves = {
        s: np.mean(
            [
                hl.time_normalise(real_curves("reach_forward", k, 80 + 10 * k + t)["forearm_pronation_deg"])
                for t in (1, 2)
            ],
            axis=0,
        )
        for k, s in enumerate(SUBJECTS)
    }
    expected = hl.pearson(curves["S02"], np.mean([curves[s] for s in ("S01", "S03", "S04")], axis=0))
    assert c.real_subject_r["S02"] == pytest.approx(expected, abs=1e-3)
    assert rep.correlation("reach_forward", "elbow_flexion_deg").real_median_r > 0.999
    assert c.synthetic_r is None and rep.goal_failures == []
    real_sig = next(s for s in rep.signatures if s.source == "real" and s.task == "reach_across")
    assert real_sig.sparc_median == pytest.approx(-1.40, abs=0.02)  # the finger speed written is minimum jerk
    assert real_sig.straightness_median is None  # not from real data by default


def test_synthetic_twin_of_the_real_average_correlates_perfectly(datasets, tmp_path):
    root, real = datasets
    syn = write_synthetic(root, "syn-good")
    out = tmp_path / "out"
    rep = hl.humanlike_report(real, syn, out)
    for task in TASKS:
        for joint in hl.DEFAULT_JOINTS:
            c = rep.correlation(task, joint)
            assert c.synthetic_r == pytest.approx(1.0, abs=1e-4), (task, joint)
            assert c.n_synthetic == 3
    assert rep.goal_failures == []
    sig = next(s for s in rep.signatures if s.source == "synthetic" and s.task == "reach_forward")
    assert sig.n_movements == 3  # the pause after each out phase is not a movement
    assert sig.straightness_median == pytest.approx(1.0, abs=1e-9)
    assert sig.sparc_median == pytest.approx(-1.40, abs=0.02)
    assert sig.duration_s_median == pytest.approx(99 / 50.0)
    assert sig.speed_profile_r_vs_minimum_jerk > 0.999
    saved = hl.HumanlikeReport.model_validate(json.loads((out / "humanlike.json").read_text()))
    assert saved.figures == [
        "fig6_correlation.png",
        "joint_curves.png",
        "speed_profiles.png",
        "kinematic_signatures.png",
    ]
    for name in saved.figures:
        assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_reversed_elbow_curve_fails_the_goal_and_is_reported(datasets, tmp_path):
    root, real = datasets

    def reverse_elbow(ch):
        ch = dict(ch)
        ch["elbow_flexion_deg"] = ch["elbow_flexion_deg"][::-1].copy()
        return ch

    syn = write_synthetic(root, "syn-bad", reverse_elbow)
    rep = hl.humanlike_report(real, syn, None)
    c = rep.correlation("reach_forward", "elbow_flexion_deg")
    assert c.synthetic_r < 0 and c.meets_goal is False
    assert any(f.startswith("reach_forward elbow_flexion_deg") for f in rep.goal_failures)
    assert rep.correlation("reach_forward", "forearm_pronation_deg").meets_goal is True
    assert (
        rep.correlation("reach_forward", "shoulder_flexion_deg").meets_goal is None
    )  # goal is on elbow joints


def test_command_writes_the_report(datasets, tmp_path, capsys):
    _root, real = datasets
    rc = hl.main(["--real", str(real), "--out", str(tmp_path / "cli"), "--no-figures"])
    assert rc == 0
    assert "reach_forward  elbow_flexion_deg" in capsys.readouterr().out
    assert (tmp_path / "cli" / "humanlike.json").is_file()


def test_targets_of_other_layouts_are_not_taken_for_ue_adl_tasks(datasets, tmp_path):
    root, _ = datasets
    syn = write_synthetic(root, "syn-good")
    other = root / "circle8-like" / "1.0.0"
    shutil.copytree(syn, other)
    manifest = json.loads((other / "manifest.json").read_text())
    manifest["variation"] = {"layout": "circle8"}
    (other / "manifest.json").write_text(json.dumps(manifest))
    ds = motionsets.open_dataset(other, verify=False)
    assert hl.movements(ds, real_tasks=set(TASKS)) == []
    assert len(hl.movements(ds, real_tasks=set(TASKS), task_map={1: "reach_forward"})) == 3


@pytest.mark.parametrize(
    "args, message",
    [
        (["--real", "no-such-dataset"], "no dataset 'no-such-dataset'"),
        (["--tasks", "juggle"], "has no right-arm movements of the tasks ['juggle']"),
    ],
)
def test_command_mistakes_exit_2_with_one_message(datasets, tmp_path, capsys, args, message):
    _root, real = datasets
    rc = hl.main(["--real", str(real), *args, "--out", str(tmp_path / "cli")])
    err = capsys.readouterr().err
    assert rc == 2 and err.startswith("python -m motionsets.humanlike: error: ") and message in err
    assert err.count("\n") == 1 and not (tmp_path / "cli").exists()


def test_report_without_movements_of_the_tasks_is_an_error(datasets):
    _root, real = datasets
    with pytest.raises(hl.NoMovementsError, match=r"its tasks: reach_across, reach_forward"):
        hl.humanlike_report(real, None, None, side="left")
    assert issubclass(hl.NoMovementsError, motionsets.MotionsetsError)


def test_module_runs_as_a_command_without_traceback(tmp_path):
    p = subprocess.run(
        [sys.executable, "-m", "motionsets.humanlike", "--real", str(tmp_path / "nowhere")],
        capture_output=True,
        text=True,
        check=False,
        cwd=Path(__file__).resolve().parents[2],
    )
    assert p.returncode == 2 and "Traceback" not in p.stderr
    assert p.stderr.startswith("python -m motionsets.humanlike: error: ")
