"""The runner: the code digest covers the code the records depend on; a failing fit keeps its own error."""

import shutil

import pytest

from motionsets.bench import runner
from motionsets.bench.data import load_bench_data
from motionsets.bench.models import MODELS, BenchModel, register_model
from motionsets.bench.runner import FitError, code_digest, code_files, fold_windows, run_job
from motionsets.bench.scenarios import folds


def test_code_files_cover_the_modules_results_depend_on():
    names = set(code_files())
    for name in (
        "motionsets/conventions.py",
        "motionsets/channels.py",
        "motionsets/dataset.py",
        "motionsets/kinematics.py",
        "motionsets/bench/runner.py",
        "motionsets/bench/leaderboard.py",
    ):
        assert name in names, name
    package = code_files(("motionsets.real",))
    assert package and set(package) <= names  # every file of the importers' package, however it is split
    assert "motionsets/bench/report.py" not in names  # wording only: re-rendering needs no re-run


def test_digest_changes_with_any_covered_file_and_picks_up_new_files(tmp_path, monkeypatch):
    copies = {}
    for name, path in code_files().items():
        copies[name] = tmp_path / name
        copies[name].parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(path, copies[name])
    before = code_digest(copies)
    assert before == code_digest()  # the names, not where the checkout lies, enter the digest
    real_file = next(p for n, p in copies.items() if n.startswith("motionsets/real/"))
    real_file.write_text(real_file.read_text() + "\n# sign correction changed\n")
    assert code_digest(copies) != before
    # a package stands for all its files: one added later (an importer split in two) is covered
    pkg = tmp_path / "extra" / "pkg_digest_test"
    pkg.mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    monkeypatch.syspath_prepend(str(tmp_path / "extra"))
    first = code_digest(code_files(("pkg_digest_test",)))
    (pkg / "split.py").write_text("X = 1\n")
    assert "pkg_digest_test/split.py" in code_files(("pkg_digest_test",))
    assert code_digest(code_files(("pkg_digest_test",))) != first


class TwoArgError(Exception):
    """An error whose constructor takes two arguments (re-raising it as ``type(err)(msg)`` fails)."""

    def __init__(self, what: str, value: int):
        super().__init__(f"{what} = {value}")
        self.what, self.value = what, value


def test_a_fit_error_keeps_its_type_and_says_where(ue_adl_like):
    @register_model("test_two_arg_error")
    class Broken(BenchModel):
        def fit(self, train, val):
            raise TwoArgError("learning rate", 7)

    data = load_bench_data(ue_adl_like, synthetic=False)
    fws = [fold_windows(f, 20, "onset") for f in folds("human-avg", data)[:2]]
    job = ("human-avg", "test_two_arg_error", "onset", fws, [3], {}, data, {})
    try:
        with pytest.raises(TwoArgError) as got:
            run_job(*job, log=lambda *a: None)
        # from a worker process it cannot come back as itself (unpickling calls TwoArgError(message)): a
        # FitError says what it was and where, instead of a broken process pool
        with pytest.raises(FitError, match=r"TwoArgError: learning rate = 7") as from_worker:
            run_job(*job, log=lambda *a: None, workers=2)
    finally:
        MODELS.pop("test_two_arg_error")
    assert (got.value.what, got.value.value) == ("learning rate", 7)
    assert got.value.__notes__ == ["in human-avg/test_two_arg_error/onset, fold QQB01, seed 3"]
    assert from_worker.value.__notes__[0].startswith("in human-avg/test_two_arg_error/onset, fold QQB0")


def test_input_hash_covers_the_code(monkeypatch):
    before = runner.input_hash({"a": 1}, {"d@1.0.0": "x"})
    monkeypatch.setattr(runner, "code_digest", lambda: "other code")
    assert runner.input_hash({"a": 1}, {"d@1.0.0": "x"}) != before


def test_a_pydantic_error_in_a_fit_comes_out_as_itself(ue_adl_like):
    import pydantic

    class Settings(pydantic.BaseModel):
        lr: float

    @register_model("test_pydantic_error")
    class BadSettings(BenchModel):
        def fit(self, train, val):
            Settings(lr="fast")

    data = load_bench_data(ue_adl_like, synthetic=False)
    fws = [fold_windows(f, 20, "onset") for f in folds("human-avg", data)[:1]]
    try:
        with pytest.raises(pydantic.ValidationError, match="lr") as got:
            run_job("human-avg", "test_pydantic_error", "onset", fws, [0], {}, data, {}, log=lambda *a: None)
    finally:
        MODELS.pop("test_pydantic_error")
    assert got.value.__notes__ == ["in human-avg/test_pydantic_error/onset, fold QQB01, seed 0"]
