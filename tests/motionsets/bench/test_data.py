"""The benchmark's data: versions resolved once and never mixed; missing data named with what to run."""

import json

import pytest

from motionsets.bench.data import BenchDataError, DataVersions, data_versions, load_bench_data
from motionsets.bench.leaderboard import LeaderboardConfig, main, result_path, run
from motionsets.bench.metrics import MetricInputError
from motionsets.bench.models import ModelError
from motionsets.bench.scenarios import CIRCLE8_ID, ScenarioError, ScenarioUnavailable
from motionsets.bench.windows import WindowsError
from motionsets.store import list_datasets
from motionsets.store.errors import MotionsetsError
from schemas.benchmark import read_benchmark_result

SUBJECTS = ("QQB01", "QQB02", "QQB03")
RIDGE = {"quick": True, "models": ["ridge"], "references": ["onset"]}


def _quiet(*a, **k):
    pass


def _newest(dataset_id: str) -> str:
    """The newest version of a dataset in the store (here: the release shipped with the package)."""
    return [d.version for d in list_datasets() if d.dataset_id == dataset_id][-1]


def test_versions_default_to_what_is_present_and_can_be_pinned(ue_adl_like, make_twin):
    for s in SUBJECTS:
        make_twin(s, "1.0.0")
    make_twin("QQB01", "1.1.0")
    make_twin("QQB02", "1.1.0")
    with pytest.raises(
        BenchDataError,
        match=r"several versions .*1\.0\.0: QQB03; 1\.1\.0: QQB01, QQB02.*"
        "--twins-version",
    ):
        load_bench_data(ue_adl_like)  # newest of each differ: not mixed silently
    data = load_bench_data(ue_adl_like, DataVersions(twins="1.0.0"))
    assert {str(ref) for ref, _ in data.twins.values()} == {
        f"reaching-ue-adl-{s.lower()}@1.0.0" for s in SUBJECTS
    }
    assert data_versions(data) == DataVersions(real="0.0.0", twins="1.0.0", circle8=_newest(CIRCLE8_ID))
    with pytest.raises(
        BenchDataError,
        match=r"reaching-ue-adl-qqb03@1\.1\.0 is pinned but the store has "
        r"reaching-ue-adl-qqb03 only at 1\.0\.0",
    ):
        load_bench_data(ue_adl_like, DataVersions(twins="1.1.0"))


def test_a_pinned_version_that_is_not_there_is_an_error_not_another_version(ue_adl_like):
    with pytest.raises(
        BenchDataError,
        match=rf"{CIRCLE8_ID}@9\.9\.9 is pinned but the store has {CIRCLE8_ID} "
        rf"only at .*{_newest(CIRCLE8_ID)}",
    ):
        load_bench_data(ue_adl_like, DataVersions(circle8="9.9.9"))
    with pytest.raises(BenchDataError, match="imports the real data in memory"):
        load_bench_data(ue_adl_like, DataVersions(real="1.0.0"))


def test_the_run_logs_and_records_the_versions_it_resolved(ue_adl_like, make_twin, tmp_path):
    for s in SUBJECTS:
        make_twin(s, "1.2.0")
    lines = []
    cfg = LeaderboardConfig(real_dir=str(ue_adl_like), out=str(tmp_path / "lb"), scenarios=["drl"], **RIDGE)
    run(cfg, log=lines.append)
    logged = json.loads(lines[0])["config"]
    assert logged["versions"] == {"real": "0.0.0", "twins": "1.2.0", "circle8": _newest(CIRCLE8_ID)}
    assert any(line.startswith("data: ") and "reaching-ue-adl-qqb02@1.2.0" in line for line in lines)
    rec = read_benchmark_result(result_path(tmp_path / "lb", "drl", "ridge", "onset"))
    assert {str(r) for r in rec.train_data} == {f"reaching-ue-adl-{s.lower()}@1.2.0" for s in SUBJECTS}
    text = (tmp_path / "lb" / "README.md").read_text()
    assert "reaching-ue-adl-<subject>` @ 1.2.0" in text and "ue-adl@0.0.0" in text


def test_render_only_refuses_records_of_two_versions_of_one_dataset(ue_adl_like, make_twin, tmp_path):
    for s in SUBJECTS:
        make_twin(s, "1.0.0")
    out = tmp_path / "lb"
    run(
        LeaderboardConfig(real_dir=str(ue_adl_like), out=str(out), scenarios=["drl", "hybrid"], **RIDGE),
        log=_quiet,
    )
    path = result_path(out, "hybrid", "ridge", "onset")
    path.write_text(path.read_text().replace('"version": "1.0.0"', '"version": "1.3.0"'))
    cfg = LeaderboardConfig(real_dir=str(ue_adl_like), out=str(out), render_only=True, **RIDGE)
    with pytest.raises(
        BenchDataError,
        match=r"several versions of a dataset: reaching-ue-adl-<subject> at "
        r"1\.0\.0 \(drl__ridge__onset\), 1\.3\.0 \(hybrid__ridge__onset\)",
    ):
        run(cfg, log=_quiet)


def test_missing_twins_stop_a_full_run_with_the_command_to_run(ue_adl_like, tmp_path, capsys):
    argv = [
        "--real-dir",
        str(ue_adl_like),
        "--out",
        str(tmp_path / "lb"),
        "--models",
        "ridge",
        "--references",
        "onset",
        "--scenarios",
        "human-avg",
        "drl",
    ]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert f"make them with `python -m generators.twins --real-dir {ue_adl_like}`" in err
    assert "Traceback" not in err
    assert len(err.strip().splitlines()) == 1
    assert not (tmp_path / "lb").exists()  # stopped before any work
    assert main([*argv, "--quick"]) == 0  # --quick skips what it cannot run, and says so
    assert (
        f"python -m generators.twins --real-dir {ue_adl_like}" in (tmp_path / "lb" / "README.md").read_text()
    )


def test_report_describes_the_twins_from_their_manifests(ue_adl_like, make_twin, tmp_path):
    for s, x in zip(SUBJECTS, (0.4, 0.5, 0.9), strict=True):
        make_twin(s, "1.0.0", start_m=(x, 0.0, -0.03))
    out = tmp_path / "lb"
    run(LeaderboardConfig(real_dir=str(ue_adl_like), out=str(out), scenarios=["drl"], **RIDGE), log=_quiet)
    text = (out / "README.md").read_text()
    assert "made by `python -m generators.twins --subjects QQB01`" in text
    assert 'says: "Test twin of QQB01."' in text
    assert "the fingertip 0.50 m ahead of the shoulder and 3 cm below it" in text  # medians of the manifests
    assert "1.5 cm (reach_forward)" in text and "never trains on a human angle" in text
    assert "12 subjects" not in text and "the tested subject among them" not in text


@pytest.mark.parametrize(
    "error", [BenchDataError, ScenarioError, ScenarioUnavailable, WindowsError, MetricInputError, ModelError]
)
def test_the_bench_errors_are_motionsets_errors(error):
    assert issubclass(error, MotionsetsError)  # what the CLI catches to exit 2 without a traceback
