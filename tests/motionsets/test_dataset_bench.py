"""Smoke test of bench/bench_loading.py with a tiny dataset (the figures themselves come from the full run)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

SCRIPT = Path(__file__).parents[2] / "bench" / "bench_loading.py"


def test_bench_loading_runs_and_reports_both_figures():
    done = subprocess.run(
        [sys.executable, str(SCRIPT), "--frames", "3000", "--window", "20", "--epochs", "1", "--opens", "1"],
        check=False,
        capture_output=True,
        text=True,
        env=os.environ | {"OMP_NUM_THREADS": "1"},
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    assert "open + verify, repeat (checksum cache)" in done.stdout
    assert "ratio DataLoader / numpy:" in done.stdout
