"""Tiny synthetic episodes for the benchmark tests: the elbow is a known function of the shoulder."""

import numpy as np
import pytest

from motionsets.channels import ELBOW_CHANNELS, SHOULDER_CHANNELS
from motionsets.episode import Episode
from schemas import EpisodeMeta


def make_episode(
    subject: str,
    rep: int,
    task: str = "reach_forward",
    n: int = 60,
    offset: float = 0.0,
    seed: int = 0,
    source: str = "real",
) -> Episode:
    rng = np.random.default_rng(seed)
    s = np.linspace(0.0, 1.0, n)
    amp = 1.0 + 0.1 * rng.standard_normal()
    flex = -40 + 30 * amp * (10 * s**3 - 15 * s**4 + 6 * s**5)  # minimum-jerk rise
    abd = 10 + 5 * np.sin(np.pi * s) * (1 if task == "reach_forward" else -1)
    rot = 20 - 10 * s
    elbow = 80 - 1.5 * (flex + 40) + 0.5 * abd + offset
    pron = 10 + 0.2 * rot
    ch = dict(zip(SHOULDER_CHANNELS, (flex, abd, rot), strict=True))
    ch.update(dict(zip(ELBOW_CHANNELS, (elbow, pron), strict=True)))
    ch["time_s"] = np.arange(n) / 100.0
    meta = EpisodeMeta(
        episode_id=f"{subject or 'syn'}_{task}_{rep}_{seed}",
        task=task,
        subject=subject,
        side="right",
        rep=rep,
        trial=rep,
        source=source,
        extra={"upper_arm_length_m": 0.3, "forearm_length_m": 0.25, "hand_length_m": 0.18},
    )
    return Episode(meta=meta, channels=ch)


@pytest.fixture
def tiny_episodes():
    eps = []
    for k, subj in enumerate(["S01", "S02", "S03"]):
        for rep in range(1, 4):
            for task in ("reach_forward", "reach_across"):
                eps.append(make_episode(subj, rep, task, offset=2.0 * k, seed=10 * k + rep))
    return eps


@pytest.fixture(scope="session")
def episode_factory():
    return make_episode


UE_HEADER = [
    "Finger Velocity",
    "Scap_X",
    "Scap_Y",
    "Scap_Z",
    "Shoulder horiz abd-adduction",
    "Shoulder flexion-extension",
    "Shoulder internal-external rotation",
    "elbow flexion-extension",
    "forearm pronation-supination",
    "wrist flexion-extension",
    "wrist radial-ulnar deviation",
]
UE_TABLE = [
    "Participant",
    "Age",
    "Gender",
    "Height ",
    "Weight",
    "Injury",
    "Diagnosis",
    "HandednessScore",
    "LUA",
    "LLA",
    "RUA",
    "RLA",
    "HandtoStart",
    "Task1",
    "Task2",
    "Task3",
    "Task4",
    "Notes",
]


def write_ue_adl_like(root, subjects=("QQB01", "QQB02", "QQB03"), trials=5, seed=3):
    """A tiny database in the UE_ADL layout (subjects never seen in the real one): right arm, tasks F and A."""
    import csv

    import openpyxl

    root.mkdir(parents=True, exist_ok=True)
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.append(UE_TABLE)
    for s in subjects:
        ws.append(
            [
                s,
                25,
                "F",
                1.70,
                60.0,
                "No",
                "No",
                30,
                300,
                240,
                305,
                245,
                "R",
                "Forward",
                "Across",
                "Drink",
                "Comb",
                None,
            ]
        )
    wb.save(root / "ADLinfo.xlsx")
    rng = np.random.default_rng(seed)
    start = np.array([0, -13, -9, 5, -30, -40, -15, 70, -25, -40, 15], dtype=float)
    ends = {
        "F": [0, 0, -9, 3, -5, -10, -5, 3, -22, -35, 15],
        "A": [0, 2, -8, 2, 15, -12, -5, 5, -25, -35, 15],
    }
    for k, s in enumerate(subjects):
        for task in "FA":
            for trial in range(1, trials + 1):
                n = int(rng.integers(40, 60))
                tau = np.linspace(0, 1, n)
                sm = 10 * tau**3 - 15 * tau**4 + 6 * tau**5
                end = np.asarray(ends[task], dtype=float) * (1 + 0.05 * rng.standard_normal())
                v = start + sm[:, None] * (end - start) + rng.normal(0, 0.3, (n, 11))
                v[:, 7] += 3 * k  # subject offset of the elbow
                v[:, 0] = 10 * tau**2 * (1 - tau) ** 2 + 0.01
                path = root / s / f"{s}{task}R{trial}angles.csv"
                path.parent.mkdir(parents=True, exist_ok=True)
                with path.open("w", newline="") as fh:
                    w = csv.writer(fh)
                    w.writerow(UE_HEADER)
                    w.writerows([[repr(float(x)) for x in row] for row in v])
    return root


@pytest.fixture
def ue_adl_like(tmp_path):
    return write_ue_adl_like(tmp_path / "ue_adl_like")


def write_twin(subject: str, version: str = "1.0.0", start_m=(0.5, 0.02, -0.05), n_reps: int = 5):
    """A tiny synthetic twin of ``subject`` in the store (the test's data root), laid out as the generator's."""
    from datetime import UTC, datetime

    from motionsets.bench.scenarios import twin_id
    from motionsets.channels import ELBOW_CHANNELS, SHOULDER_CHANNELS, TIME, specs
    from motionsets.store import write_dataset
    from schemas import Provenance

    episodes = []
    for rep in range(n_reps):
        for task in ("reach_forward", "reach_across"):
            ep = make_episode(None, rep, task, seed=100 + rep, source="synthetic")
            meta = ep.meta.model_copy(update={"episode_id": f"{subject}_{task}_{rep}", "extra": {}})
            episodes.append(Episode(meta=meta, channels=ep.channels))
    command = f"python -m generators.twins --subjects {subject}"
    provenance = Provenance(
        command=command,
        config={},
        seeds=[0],
        package_versions={},
        code_revision="test",
        created_utc=datetime(2026, 1, 1, tzinfo=UTC),
    )
    variation = {
        "geometry": {"start_m": list(start_m)},
        "twin_of": subject,
        "final_tracking_error_cm": {"reach_forward": 1.5, "reach_across": 2.5},
    }
    return write_dataset(
        dataset_id=twin_id(subject),
        version=version,
        episodes=episodes,
        channels=specs((TIME, *SHOULDER_CHANNELS, *ELBOW_CHANNELS)),
        provenance=provenance,
        variation=variation,
        description=f"Test twin of {subject}.",
        angle_convention="motionsets-arm-v1",
    )


@pytest.fixture
def make_twin():
    """``make_twin(subject, version="1.0.0", start_m=(x, y, z)) -> folder`` in the test's data root."""
    return write_twin
