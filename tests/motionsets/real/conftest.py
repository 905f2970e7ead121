"""Fixture: a small database in the UE_ADL format, written by the tests themselves."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from ue_adl_files import trial_curves, write_table, write_trial


@pytest.fixture
def fake_db(tmp_path: Path):
    """Six new subjects (XYZ901-XYZ906), tasks F and A, both sides, 3 trials; XYZ904 has flexion and pronation
    of the opposite sign in every task, XYZ905 rotation in the reach across only. Returns (folder, subjects, flipped subject)."""
    root = tmp_path / "ue_adl_like"
    root.mkdir()
    subjects = [f"XYZ90{i}" for i in range(1, 7)]
    write_table(root / "ADLinfo.xlsx", subjects)
    rng = np.random.default_rng(7)
    for s in subjects:
        for task in "FA":
            for side in "RL":
                for trial in (1, 2, 3):
                    n = int(rng.integers(60, 90))
                    write_trial(
                        root / s / f"{s}{task}{side}{trial}angles.csv",
                        trial_curves(
                            task,
                            n,
                            rng,
                            flip_flexion=(s == "XYZ904"),
                            flip_rotation=(s == "XYZ905" and task == "A"),
                        ),
                    )
    return root, subjects, "XYZ904"
