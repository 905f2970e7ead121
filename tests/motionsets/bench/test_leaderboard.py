"""The leaderboard command on a tiny UE_ADL-like database: records, reuse, rendering, bad input."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from motionsets.bench import runner
from motionsets.bench.leaderboard import LeaderboardConfig, main, result_path, run
from motionsets.bench.models import MODELS, BenchModel, register_model
from motionsets.bench.scenarios import ScenarioError
from schemas.benchmark import read_benchmark_result

REPO = Path(__file__).resolve().parents[3]
QUICK = {
    "quick": True,
    "models": ["mean_posture", "ridge", "cnn_lstm"],
    "scenarios": ["human-avg", "human-sparse"],
}


def _quiet(*a, **k):
    pass


def test_quick_run_writes_valid_records_and_reuses_them(ue_adl_like, tmp_path, monkeypatch):
    # the code is an input too (test_runner.py tests that); fixed here, as colleagues may edit it meanwhile
    monkeypatch.setattr(runner, "code_digest", lambda: "fixed")
    out = tmp_path / "lb"
    cfg = LeaderboardConfig(real_dir=str(ue_adl_like), out=str(out), **QUICK)
    first = run(cfg, log=_quiet)
    assert not first["failed"]
    assert set(first["skipped"]) == set()  # only real scenarios were asked for
    names = {
        f"{s}__{m}__{r}" for s in QUICK["scenarios"] for m in QUICK["models"] for r in ("onset", "absolute")
    }
    assert set(first["results"]) == names
    rec = read_benchmark_result(result_path(out, "human-avg", "cnn_lstm", "onset"))
    assert rec.schema_version == "2.0"
    assert rec.test_subjects == ["QQB01", "QQB02", "QQB03"]
    assert rec.seeds == [0]
    for key in (
        "elbow_rmse_deg",
        "elbow_flexion_rmse_deg",
        "forearm_pronation_rmse_deg",
        "elbow_flexion_r",
        "reaching_error_cm",
    ):
        assert key in rec.metrics and np.isfinite(rec.metrics[key].mean)
    rmse = rec.metrics["elbow_rmse_deg"]
    assert set(rmse.per_subject) == {"QQB01", "QQB02", "QQB03"}
    assert rmse.mean == pytest.approx(np.mean(list(rmse.per_subject.values())))
    assert rmse.std_subjects == pytest.approx(np.std(list(rmse.per_subject.values())))
    sparse = read_benchmark_result(result_path(out, "human-sparse", "ridge", "onset"))
    cross = sparse.metrics["elbow_rmse_deg"].cross_subject
    assert set(cross["QQB01"]) == {"QQB02", "QQB03"}  # trained on QQB01, tested on each other subject
    assert sparse.metrics["elbow_rmse_deg"].per_subject["QQB01"] == pytest.approx(
        np.mean(list(cross["QQB01"].values()))
    )
    text = (out / "README.md").read_text()
    assert "## Results, onset angles" in text and "CNN-LSTM" in text
    assert (out / "figures" / "fig8_per_subject_rmse_onset.png").is_file()
    assert (out / "figures" / "fig10_cross_subject_box_onset.png").is_file()
    # a second run reuses every record: inputs unchanged
    lines = []
    second = run(cfg, log=lines.append)
    assert sum(line.startswith("reuse ") for line in lines) == len(names)
    assert second["results"]["human-avg__cnn_lstm__onset"].created_utc == rec.created_utc
    # --render-only trains nothing and renders from the records on disk
    lines.clear()
    third = run(cfg.model_copy(update={"render_only": True}), log=lines.append)
    assert set(third["results"]) == names and not any(line.startswith("run ") for line in lines)


def test_a_nan_model_fails_alone_and_finished_records_stay(ue_adl_like, tmp_path):
    @register_model("test_nan_lb")
    class NaNModel(BenchModel):
        def fit(self, train, val):
            self.check_fit_input(train, val)
            return {}

        def predict(self, X):
            return np.full((X.shape[0], 2), np.nan)

    try:
        out = tmp_path / "lb"
        cfg = LeaderboardConfig(
            real_dir=str(ue_adl_like),
            out=str(out),
            quick=True,
            references=["onset"],
            models=["ridge", "test_nan_lb"],
            scenarios=["human-avg"],
        )
        res = run(cfg, log=_quiet)
    finally:
        MODELS.pop("test_nan_lb")
    assert "human-avg__ridge__onset" in res["results"]
    msg = res["failed"]["human-avg__test_nan_lb__onset"]
    assert "NaN" in msg and "fold QQB01, seed 0" in msg
    assert result_path(out, "human-avg", "ridge", "onset").is_file()
    assert not result_path(out, "human-avg", "test_nan_lb", "onset").exists()
    assert "## Failed" in (out / "README.md").read_text()


def test_absent_subject_and_synthetic_scenarios_are_explained(ue_adl_like, tmp_path):
    cfg = LeaderboardConfig(
        real_dir=str(ue_adl_like), out=str(tmp_path / "lb"), quick=True, subjects=["ADL404"]
    )
    with pytest.raises(ScenarioError, match="ADL404 absent.*QQB01, QQB02, QQB03"):
        run(cfg, log=_quiet)
    cfg = LeaderboardConfig(
        real_dir=str(ue_adl_like),
        out=str(tmp_path / "lb2"),
        quick=True,
        models=["ridge"],
        references=["onset"],
        scenarios=["drl", "hybrid"],
    )
    res = run(cfg, log=_quiet)
    assert set(res["skipped"]) == {"drl", "hybrid"}  # --quick: no twin of these made-up subjects, skipped
    assert f"`python -m generators.twins --real-dir {ue_adl_like}`" in res["skipped"]["drl"]
    with pytest.raises(ValueError, match="unknown model"):
        LeaderboardConfig(models=["nope"])


def test_cli_quick_smoke(ue_adl_like, tmp_path):
    out = tmp_path / "cli"
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    p = subprocess.run(
        [
            sys.executable,
            "-m",
            "motionsets.bench.leaderboard",
            "--quick",
            "--real-dir",
            str(ue_adl_like),
            "--out",
            str(out),
            "--models",
            "mean_posture",
            "ridge",
            "--scenarios",
            "human-avg",
        ],
        capture_output=True,
        text=True,
        env=env,
        timeout=300,
        check=False,
    )
    assert p.returncode == 0, p.stderr
    config = json.loads(p.stdout.splitlines()[0])["config"]  # the resolved config comes first
    assert config["quick"] is True and config["subjects"] == ["QQB01", "QQB02", "QQB03"]
    assert config["versions"] == {"real": "0.0.0", "twins": None, "circle8": None}
    assert len(list((out / "results").glob("*.json"))) == 4


def _real_dir():
    p = Path(os.environ.get("MOTIONSETS_UE_ADL_DIR") or REPO.parent / "shared" / "realdata" / "ue_adl")
    return p if (p / "ADLinfo.xlsx").is_file() else None


@pytest.mark.slow
@pytest.mark.skipif(_real_dir() is None, reason="UE_ADLdatabase not present (set MOTIONSETS_UE_ADL_DIR)")
def test_quick_leaderboard_on_the_real_database(tmp_path):
    cfg = LeaderboardConfig(
        real_dir=str(_real_dir()),
        out=str(tmp_path / "lb"),
        quick=True,
        models=["mean_posture", "ridge"],
        scenarios=["human-avg"],
        references=["onset"],
    )
    res = run(cfg, log=_quiet)
    ridge = res["results"]["human-avg__ridge__onset"].metrics
    # --quick makes folds for 3 subjects (each trained on the 11 others, 1 seed)
    assert ridge["elbow_flexion_r"].mean > 0.8
    assert res["results"]["human-avg__ridge__onset"].test_subjects == ["ADL001", "ADL002", "ADL003"]


def test_shared_training_fits_once_workers_and_members_change_no_number(ue_adl_like, tmp_path):
    """drl-like folds (same training data, different test subject) share one fit; 2 worker processes give
    the numbers 1 gives; the ensemble computed from its members' predictions equals the ensemble refitted."""
    from motionsets.bench.data import load_bench_data
    from motionsets.bench.runner import _fit_units, fold_windows, run_job
    from motionsets.bench.scenarios import folds

    data = load_bench_data(ue_adl_like, synthetic=False)
    fs = folds("human-avg", data)
    shared = [type(f)(f.key, fs[0].train, fs[0].val, f.test, f.train_data, f.test_data) for f in fs]
    fws = [fold_windows(f, 20, "onset") for f in shared]
    assert len(_fit_units("cnn_lstm", [0, 1], fws)) == 2  # one per seed, not per test subject
    assert len(_fit_units("ridge", [0, 1], fws)) == 1  # deterministic: once in all
    cfg = LeaderboardConfig(quick=True)
    settings = {**cfg.settings("cnn_lstm"), "epochs": 2}
    one = run_job("human-avg", "cnn_lstm", "onset", fws, [0, 1], settings, data, {}, log=_quiet, workers=1)
    two = run_job("human-avg", "cnn_lstm", "onset", fws, [0, 1], settings, data, {}, log=_quiet, workers=2)
    for k, v in one.record.metrics.items():
        assert two.record.metrics[k].mean == pytest.approx(v.mean, rel=1e-9, abs=1e-9), k
        assert two.record.metrics[k].per_subject == pytest.approx(v.per_subject, rel=1e-9, abs=1e-9), k
    ens_settings = {"members": ["ridge", "cnn_lstm"], "member_settings": {"ridge": {}, "cnn_lstm": settings}}
    memo = {}
    for name, s in (("ridge", {}), ("cnn_lstm", settings)):
        run_job("human-avg", name, "onset", fws, [0], s, data, {}, log=_quiet, memo=memo)
    lines = []
    combined = run_job(
        "human-avg", "ensemble", "onset", fws, [0], ens_settings, data, {}, log=lines.append, memo=memo
    )
    assert any("no refit" in line for line in lines)
    refit = run_job("human-avg", "ensemble", "onset", fws, [0], ens_settings, data, {}, log=_quiet)
    assert combined.record.metrics["elbow_rmse_deg"].mean == pytest.approx(
        refit.record.metrics["elbow_rmse_deg"].mean, rel=1e-6
    )


def test_subjects_pick_the_test_folds_and_training_keeps_every_other_subject(
    ue_adl_like, make_twin, tmp_path
):
    for s in ("QQB01", "QQB02", "QQB03"):
        make_twin(s)
    seen = []  # (training subjects, test subjects) of every fit

    @register_model("test_spy")
    class Spy(BenchModel):
        deterministic = True

        def fit(self, train, val):
            self.check_fit_input(train, val)
            seen.append(set(train.subjects))
            return {}

        def predict(self, X):
            return np.zeros((X.shape[0], 2))

    try:
        cfg = LeaderboardConfig(
            real_dir=str(ue_adl_like),
            out=str(tmp_path / "lb"),
            models=["test_spy"],
            references=["onset"],
            seeds=[0],
            subjects=["QQB02"],
            workers=1,
            scenarios=["human-avg", "drl"],
        )
        res = run(cfg, log=_quiet)
    finally:
        MODELS.pop("test_spy")
    assert not res["failed"]
    human_avg, drl = seen
    assert human_avg == {"QQB01", "QQB03"}  # leave QQB02 out, train on everyone else
    assert drl == {None}  # the twins (no subject: synthetic) ...
    assert {str(r) for r in res["results"]["drl__test_spy__onset"].train_data} == {
        f"reaching-ue-adl-qqb0{i}@1.0.0" for i in (1, 2, 3)
    }  # ... of every subject, not of QQB02 only
    for rec in res["results"].values():
        assert rec.test_subjects == ["QQB02"] and rec.config["folds"] == ["QQB02"]


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--scenarios", "nope"], "scenarios: unknown scenario(s) ['nope']"),
        (["--models", "nope"], "models: unknown model(s) ['nope']"),
        (["--real-dir", "/no/such/folder"], "UE_ADLdatabase not found at /no/such/folder"),
        (["--twins-version", "one"], "versions.twins: String should match pattern"),
    ],
)
def test_bad_input_exits_2_with_one_message(argv, message, tmp_path, capsys):
    assert main([*argv, "--out", str(tmp_path / "lb"), "--quick"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("error: ") and message in err and "Traceback" not in err
    assert len(err.splitlines()) == 1


def test_quick_without_real_data_says_what_is_missing(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("MOTIONSETS_UE_ADL_DIR", str(tmp_path / "not_downloaded"))
    assert main(["--quick", "--out", str(tmp_path / "lb")]) == 2
    err = capsys.readouterr().err
    assert "UE_ADLdatabase not found" in err and "MOTIONSETS_UE_ADL_DIR" in err and "Traceback" not in err
    empty = tmp_path / "empty"
    empty.mkdir()
    assert main(["--quick", "--real-dir", str(empty), "--out", str(tmp_path / "lb")]) == 2
    assert "error: " in capsys.readouterr().err
