"""Writers of small databases in the UE_ADL format (subjects never seen in the real one), for the tests."""

from __future__ import annotations

import csv
import os
from pathlib import Path

import numpy as np

HEADER = [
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
TABLE_HEADER = [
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

REPO = Path(__file__).resolve().parents[3]


def real_ue_adl_dir() -> Path | None:
    """The real database when present (env MOTIONSETS_UE_ADL_DIR or ../shared/realdata/ue_adl), else None."""
    p = Path(os.environ.get("MOTIONSETS_UE_ADL_DIR") or REPO.parent / "shared" / "realdata" / "ue_adl")
    return p if (p / "ADLinfo.xlsx").is_file() else None


def trial_curves(
    task: str, n: int, rng: np.random.Generator, flip_flexion: bool = False, flip_rotation: bool = False
) -> np.ndarray:
    """Plausible curves (T, 11) for one trial: a minimum-jerk blend from a start to an end posture."""
    tau = np.linspace(0, 1, n)
    s = 10 * tau**3 - 15 * tau**4 + 6 * tau**5
    v = 30 * tau**2 * (1 - tau) ** 2
    start = np.array([0, -13, -9, 5, -30, -40, -15, 70, -25, -40, 15], dtype=float)
    end = {
        "F": [0, 0, -9, 3, -5, -10, -5, 3, -22, -35, 15],
        "A": [0, 2, -8, 2, 15, -12, -5, 5, -25, -35, 15],
    }[task]
    out = start + s[:, None] * (np.asarray(end, dtype=float) - start) + rng.normal(0, 0.3, (n, 11))
    out[:, 0] = 10 * v / v.max() + rng.normal(0, 0.05, n)
    if flip_flexion:
        out[:, 5] *= -1
        out[:, 8] *= -1
    if flip_rotation:
        out[:, 6] *= -1
    return out


def write_trial(path: Path, values: np.ndarray, header=HEADER) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        w.writerows([[repr(float(x)) for x in row] for row in values])


def write_table(path: Path, subjects: list[str], extra_rows: list[list] = ()) -> None:
    import openpyxl

    wb = openpyxl.Workbook()
    ws = wb.active
    ws.append(TABLE_HEADER)
    for i, s in enumerate(subjects):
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
                "R" if i % 2 == 0 else "L",
                "Forward",
                "Across",
                "Drink",
                "Comb",
                None,
            ]
        )
    for row in extra_rows:
        ws.append(row)
    ws.append(
        ["XYZ999"] + [None] * 11 + ["R", "Comb", "Drink", "Forward", "Across", None]
    )  # planned, not measured
    wb.save(path)
