"""Benchmark records: the 2.0 metric model; every committed record reads; a 1.0 record (golden files, as the
leaderboard committed them before 2.0) still reads, numbers unchanged."""

import json
from pathlib import Path

import pytest

from schemas import ArtifactValidationError, dump_json
from schemas.benchmark import BenchmarkResult, Metric, read_benchmark_result, upgrade_v1

COMMITTED = sorted((Path(__file__).resolve().parents[3] / "leaderboard" / "results").glob("*.json"))
GOLDEN_V1 = sorted((Path(__file__).resolve().parent / "golden").glob("record_v1_*.json"))
BASE = {
    "model": "ridge",
    "scenario": "human-avg",
    "train_data": [{"dataset_id": "ue-adl", "version": "0.0.0"}],
    "seeds": [0, 1],
    "created_utc": "2026-01-01T00:00:00Z",
    "duration_s": 1.0,
}


def _flat_numbers(record: BenchmarkResult) -> dict[str, float]:
    """The 1.0 flat form of a 2.0 record's metrics."""
    out = {}
    for name, m in record.metrics.items():
        out |= {name: m.mean, f"{name}_std_subjects": m.std_subjects, f"{name}_std_seeds": m.std_seeds}
        out |= {f"{name}@{k}": v for k, v in m.per_subject.items()}
        out |= {f"{name}@{a}>{b}": v for a, tests in m.cross_subject.items() for b, v in tests.items()}
    return out


@pytest.mark.parametrize("path", GOLDEN_V1, ids=[p.stem for p in GOLDEN_V1])
def test_a_1_0_record_reads_with_every_number_kept(path):
    raw = json.loads(path.read_text())
    assert raw["schema_version"] == "1.0"
    record = read_benchmark_result(path)
    assert record.schema_version == "2.0"
    flat = {k: v for k, v in raw["metrics"].items() if k != "n_folds"}
    assert _flat_numbers(record) == flat
    assert len(raw["config"]["folds"]) == raw["metrics"]["n_folds"]  # n_folds left: config.folds has it


@pytest.mark.parametrize("path", COMMITTED, ids=[p.stem for p in COMMITTED])
def test_every_committed_record_reads_as_written(path):
    record = read_benchmark_result(path)
    assert record.schema_version == "2.0"
    assert json.loads(dump_json(record)) == json.loads(path.read_text())


def test_committed_records_exist():
    assert len(COMMITTED) >= 72


def test_a_record_round_trips_and_refuses_non_finite_values(tmp_path):
    metric = {
        "mean": 5.0,
        "std_subjects": 1.0,
        "std_seeds": 0.1,
        "per_subject": {"S1": 4.0, "S2": 6.0},
        "cross_subject": {"S1": {"S2": 6.0}},
    }
    record = BenchmarkResult(**BASE, metrics={"elbow_rmse_deg": metric})
    path = tmp_path / "r.json"
    path.write_text(dump_json(record))
    assert read_benchmark_result(path) == record
    assert json.loads(path.read_text())["schema_version"] == "2.0"
    for bad in ({"mean": float("nan")}, {"per_subject": {"S1": float("inf")}}, {"std_seeds": -1.0}):
        with pytest.raises(ValueError):
            Metric(**(metric | bad))
    path.write_text(json.dumps({**json.loads(dump_json(record)), "metrics": {"x": {"mean": "high"}}}))
    with pytest.raises(ArtifactValidationError, match="metrics.x"):
        read_benchmark_result(path)


def test_upgrade_gathers_the_flat_keys_of_one_metric():
    flat = {
        "elbow_rmse_deg": 5.0,
        "elbow_rmse_deg_std_subjects": 1.0,
        "elbow_rmse_deg_std_seeds": 0.2,
        "elbow_rmse_deg@S1": 4.0,
        "elbow_rmse_deg@S2": 6.0,
        "elbow_rmse_deg@S1>S2": 6.0,
        "elbow_flexion_r": 0.9,
        "n_folds": 2.0,
    }
    up = upgrade_v1({**BASE, "schema_version": "1.0", "metrics": flat})
    record = BenchmarkResult.model_validate(up)
    assert record.metrics["elbow_rmse_deg"] == Metric(
        mean=5.0,
        std_subjects=1.0,
        std_seeds=0.2,
        per_subject={"S1": 4.0, "S2": 6.0},
        cross_subject={"S1": {"S2": 6.0}},
    )
    assert record.metrics["elbow_flexion_r"] == Metric(mean=0.9, std_subjects=0.0, std_seeds=0.0)
    assert set(record.metrics) == {"elbow_rmse_deg", "elbow_flexion_r"}


def test_the_committed_leaderboard_tables_are_what_the_committed_records_give(tmp_path):
    from motionsets.bench.leaderboard import LeaderboardConfig
    from motionsets.bench.report import render
    from motionsets.bench.scenarios import BenchData
    from schemas import DatasetRef

    committed = COMMITTED[0].parents[1] / "README.md"
    results = {p.stem: read_benchmark_result(p) for p in COMMITTED}
    data = BenchData(real=[], real_ref=DatasetRef(dataset_id="ue-adl", version="0.0.0"), segments={})
    render(tmp_path, results, {}, {}, data, LeaderboardConfig())

    def numbers(text: str) -> list[str]:  # the results tables, the headline ratios, the hybrid table
        return [line for line in text.splitlines() if line.startswith(("|", "- absolute:", "- onset:"))]

    assert numbers((tmp_path / "README.md").read_text()) == numbers(committed.read_text())
