"""``python -m motionsets.bench.leaderboard``: run the benchmark's scenarios, write one validated JSON record per
(scenario, model, reference), and render the Markdown leaderboard and its figures.

    python -m motionsets.bench.leaderboard [--real-dir DIR] [--quick] [--out DIR] [--force] [--render-only]

A record is reused when its inputs did not change: the hash of its configuration, of the checksums of the
data it reads and of the benchmark's code is stored in ``config.input_hash``. A job that fails (a model that
produces NaN, an empty split, ...) is reported and the others go on; records already written stay.

The dataset versions are resolved once at the start (pinned with ``--real-version``, ``--twins-version``,
``--circle8-version``, else the newest present), logged with the rest of the configuration and recorded in every
record (``train_data``, ``test_data``). The benchmark makes no data: when the synthetic twins are missing it
stops and names the command that makes them (``--quick`` skips the scenarios that need them instead).
Exit status: 0 done, 1 some job failed, 2 bad input or missing data (one message, no traceback).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
import traceback
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pydantic
from pydantic import BaseModel, ConfigDict, Field, field_validator

import motionsets.bench.ensemble  # noqa: F401 - registers the "ensemble" model
from motionsets.bench.data import REAL_ID, BenchDataError, DataVersions, data_versions, load_bench_data
from motionsets.bench.models import MODELS
from motionsets.bench.report import render
from motionsets.bench.runner import fold_windows, input_hash, memo_from_cache, run_job
from motionsets.bench.scenarios import (
    SCENARIOS,
    SYNTHETIC_SCENARIOS,
    TWIN_PREFIX,
    BenchData,
    ScenarioError,
    ScenarioUnavailable,
    folds,
    twin_id,
)
from motionsets.bench.windows import REFERENCES
from motionsets.store.errors import MotionsetsError
from schemas import ArtifactError, dump_json
from schemas.benchmark import BenchmarkResult, read_benchmark_result

__all__ = ["FULL_SETTINGS", "QUICK_SETTINGS", "LeaderboardConfig", "main", "result_path", "run"]

RESULTS_DIR = "results"
CACHE_DIR = "cache"
FIGURES_DIR = "figures"
LEADERBOARD_FILE = "README.md"
RESULT_TEMPLATE = "{scenario}__{model}__{reference}.json"

#: Model settings of the full leaderboard (sized for the 30-minute budget on 2 cores).
FULL_SETTINGS: dict[str, dict[str, Any]] = {
    "cnn_lstm": {
        "epochs": 20,
        "patience": 4,
        "batch_size": 32,
        "lr": 3e-3,
        "max_train_windows": 320,
        "predict_hop": 10,
    },
    "mlp": {"epochs": 40, "patience": 5, "batch_size": 512},
    "rbf": {"kmeans_iters": 10},
}
#: Model settings of ``--quick`` (minutes, for CI): a small CNN-LSTM.
QUICK_SETTINGS: dict[str, dict[str, Any]] = {
    "cnn_lstm": {
        "hidden": 32,
        "conv_channels": 16,
        "epochs": 4,
        "patience": 2,
        "batch_size": 32,
        "lr": 3e-3,
        "max_train_windows": 200,
        "predict_hop": 10,
    },
    "mlp": {"hidden": 32, "epochs": 20, "patience": 5},
    "rbf": {"n_centres": 16, "kmeans_iters": 5},
}


class LeaderboardConfig(BaseModel):
    """Configuration of ``python -m motionsets.bench.leaderboard``."""

    model_config = ConfigDict(extra="forbid")

    real_dir: str | None = Field(
        default=None,
        description="UE_ADLdatabase folder (default: the store's ue-adl, else $MOTIONSETS_UE_ADL_DIR)",
    )
    out: str = Field(default="leaderboard", description="output folder (results/, figures/, README.md)")
    quick: bool = Field(
        default=False,
        description="small version for CI: 1 seed, folds for 3 subjects, small "
        "models; a scenario whose synthetic data are missing is skipped instead of stopping the run",
    )
    scenarios: list[str] = Field(default_factory=lambda: list(SCENARIOS), description="scenarios to run")
    models: list[str] = Field(
        default_factory=lambda: ["mean_posture", "ridge", "mlp", "rbf", "cnn_lstm", "ensemble"],
        description="registered models to run",
    )
    references: list[str] = Field(default_factory=lambda: list(REFERENCES), description="angle references")
    seeds: list[int] = Field(default_factory=lambda: [0, 1, 2], description="seeds (3 for the leaderboard)")
    subjects: list[str] | None = Field(
        default=None,
        description="subjects to make folds for (default all; "
        "--quick: the first 3); training always uses every other subject",
    )
    window: int = Field(default=50, ge=1, description="window length in samples (100 Hz)")
    threads: int = Field(default=1, ge=1, description="torch threads per worker")
    workers: int = Field(
        default_factory=lambda: min(2, os.cpu_count() or 1),
        ge=1,
        description="processes that fit folds and seeds in parallel (default: 2, or 1 on a 1-core machine)",
    )
    force: bool = Field(default=False, description="recompute results even when their inputs did not change")
    render_only: bool = Field(
        default=False,
        description="train nothing: render README.md and the figures from the records already in results/",
    )
    versions: DataVersions = Field(
        default_factory=DataVersions,
        description="dataset versions to read (default: the newest present, resolved once at the start)",
    )

    @field_validator("scenarios")
    @classmethod
    def _scenarios(cls, v):
        bad = [s for s in v if s not in SCENARIOS]
        if bad:
            raise ValueError(f"unknown scenario(s) {bad}; known: {list(SCENARIOS)}")
        return v

    @field_validator("models")
    @classmethod
    def _models(cls, v):
        bad = [m for m in v if m not in MODELS]
        if bad:
            raise ValueError(f"unknown model(s) {bad}; registered: {sorted(MODELS)}")
        return v

    @field_validator("references")
    @classmethod
    def _refs(cls, v):
        bad = [r for r in v if r not in REFERENCES]
        if bad:
            raise ValueError(f"unknown reference(s) {bad}; known: {list(REFERENCES)}")
        return v

    def effective(self) -> LeaderboardConfig:
        """``--quick`` applied: 1 seed (its 3 subjects are picked once the data are read)."""
        if not self.quick:
            return self
        return self.model_copy(update={"seeds": self.seeds[:1]})

    def with_data(self, data: BenchData) -> LeaderboardConfig:
        """The subjects and dataset versions resolved from ``data`` (what a run logs and uses)."""
        subjects = self.subjects or (data.subjects[:3] if self.quick else data.subjects)
        return self.model_copy(update={"subjects": list(subjects), "versions": data_versions(data)})

    def settings(self, model: str) -> dict[str, Any]:
        base = (QUICK_SETTINGS if self.quick else FULL_SETTINGS).get(model, {})
        if model in ("cnn_lstm", "mlp"):
            base = {**base, "threads": self.threads}
        if model == "ensemble":
            members = base.get("members", MODELS["ensemble"].defaults["members"])
            base = {
                **base,
                "members": list(members),
                "member_settings": {m: self.settings(m) for m in members},
            }
        return dict(base)


def _plugin_source_sha256(model: str) -> str | None:
    """sha256 of the source file of a model registered outside ``motionsets.bench.models`` (else None: that
    file is part of the benchmark code every record's hash already covers)."""
    import hashlib
    import inspect

    cls = MODELS[model]
    if cls.__module__ == "motionsets.bench.models":
        return None
    path = inspect.getsourcefile(cls)
    return hashlib.sha256(Path(path).read_bytes()).hexdigest() if path else None


def result_path(out: Path, scenario: str, model: str, reference: str) -> Path:
    return out / RESULTS_DIR / RESULT_TEMPLATE.format(scenario=scenario, model=model, reference=reference)


def _atomic_write(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, path)


def _atomic_npz(path: Path, arrays: dict[str, np.ndarray]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp.npz")
    np.savez_compressed(tmp, **arrays)
    os.replace(tmp, path)


def _cached(path: Path, digest: str) -> BenchmarkResult | None:
    """The record at ``path`` when its inputs are unchanged. The predictions in ``cache/`` (not committed:
    several MB) only feed the curve and polar figures; without them those figures are left out."""
    if not path.is_file():
        return None
    try:
        rec = read_benchmark_result(path)
    except ArtifactError:  # an unreadable record (or one of an unknown major) is simply recomputed
        return None
    return rec if rec.config.get("input_hash") == digest else None


def _failure(err: Exception) -> str:
    """One line: the error and the notes that say where it happened (fold, seed)."""
    notes = getattr(err, "__notes__", [])
    return f"{type(err).__name__}: {err}" + (f" ({'; '.join(notes)})" if notes else "")


def _versions_of(results: dict[str, BenchmarkResult]) -> dict[str, str]:
    """dataset id -> the one version the records used (the twins count as one dataset: they are made together);
    :class:`BenchDataError` when records mix versions."""
    seen: dict[str, dict[str, str]] = {}
    for name, rec in results.items():
        for ref in rec.train_data + rec.test_data:
            family = twin_id("<subject>") if ref.dataset_id.startswith(TWIN_PREFIX) else ref.dataset_id
            seen.setdefault(family, {}).setdefault(ref.version, name)
    mixed = {d: v for d, v in seen.items() if len(v) > 1}
    if mixed:
        raise BenchDataError(
            "results/ holds records made with several versions of a dataset: "
            + "; ".join(
                f"{d} at {', '.join(f'{ver} ({rec})' for ver, rec in v.items())}"
                for d, v in sorted(mixed.items())
            )
            + ". Re-run those records (--force), or move the stale ones away."
        )
    return {d: next(iter(v)) for d, v in seen.items()}


def _render_only(cfg: LeaderboardConfig, log) -> dict[str, Any]:
    """Render from the records in ``results/``; the real data are read at the records' version for the counts
    the text gives (the synthetic datasets are described from their manifests, see :mod:`.report`)."""
    out = Path(cfg.out)
    results = {}
    for path in sorted((out / RESULTS_DIR).glob("*.json")):
        rec = read_benchmark_result(path)
        wanted = rec.scenario in cfg.scenarios and rec.model in cfg.models
        if wanted and rec.config.get("reference") in cfg.references:
            results[path.stem] = rec
    versions = _versions_of(results)
    data = load_bench_data(cfg.real_dir, DataVersions(real=versions.get(REAL_ID)), synthetic=False)
    recorded = {rec.config.get("data_checksums", {}).get(str(data.real_ref)) for rec in results.values()} - {
        None
    }
    if recorded and recorded != {data.checksums[str(data.real_ref)]}:
        data.notes.append(
            f"the real data read now (sha256 {data.checksums[str(data.real_ref)][:12]}) differ from "
            f"those the records were made with ({', '.join(sorted(c[:12] for c in recorded))}): the "
            "trial counts above are of the data read now"
        )
    render(out, results, {}, {}, data, cfg)
    log(f"leaderboard: rendered {len(results)} record(s) -> {out / LEADERBOARD_FILE}")
    return {"results": results, "skipped": {}, "failed": {}, "elapsed_s": 0.0}


def _plan(cfg: LeaderboardConfig, data, log) -> tuple[dict[str, list], dict[str, str], dict[str, str]]:
    """The folds of every scenario, before any work: (folds, skipped, failed). Missing synthetic data stop a
    full run (:class:`BenchDataError`, naming what to run); ``--quick`` skips those scenarios."""
    absent = [s for s in cfg.subjects if s not in data.subjects]
    if absent:
        raise ScenarioError(
            f"subject(s) {', '.join(absent)} absent from {data.real_ref} "
            f"(it has {', '.join(data.subjects) or 'no subjects'})"
        )
    plans, skipped, failed = {}, {}, {}
    for scenario in cfg.scenarios:
        try:
            plans[scenario] = folds(scenario, data, cfg.subjects)
        except ScenarioUnavailable as err:
            skipped[scenario] = str(err)
        except ScenarioError as err:
            failed[scenario] = str(err)
            log(f"FAIL {scenario}: {err}")
    if skipped and not cfg.quick:
        raise BenchDataError(
            "missing data (the benchmark makes none): "
            + " | ".join(skipped.values())
            + ". Or leave those scenarios out (--scenarios), or run --quick, which skips them."
        )
    for why in skipped.values():
        log(f"skip {why}")  # the message starts with the scenario's name
    return plans, skipped, failed


def run(config: LeaderboardConfig, log=print) -> dict[str, Any]:
    """Run the leaderboard; returns ``{"results": {name: record}, "skipped": {...}, "failed": {...}}``.

    Raises :class:`motionsets.store.errors.MotionsetsError` subclasses (before any training) for bad input or
    missing data: an absent subject, no real data, missing twins (unless ``quick``), mixed dataset versions.
    """
    cfg = config.effective()
    if cfg.render_only:
        return _render_only(cfg, log)
    out = Path(cfg.out)
    t_start = time.perf_counter()
    data = load_bench_data(
        cfg.real_dir, cfg.versions, synthetic=bool(set(cfg.scenarios) & set(SYNTHETIC_SCENARIOS))
    )
    cfg = cfg.with_data(data)
    log(json.dumps({"config": cfg.model_dump(mode="json")}))
    log("data: " + ", ".join(sorted(data.checksums)))
    for n in data.notes:
        log(f"note: {n}")
    plans, skipped, failed = _plan(cfg, data, log)
    results: dict[str, BenchmarkResult] = {}
    memo: dict = {}  # (scenario, reference, model, settings, fold, seed) -> predictions, for combined models
    # only the members of a combined model (the ensemble) need their predictions kept in memory or read back
    members = {n for m in cfg.models for n, _ in MODELS[m].member_specs(cfg.settings(m))}
    for scenario, fs in plans.items():
        refs = sorted({str(r) for f in fs for r in f.train_data + f.test_data})
        checks = {r: data.checksums.get(r, "unknown") for r in refs}
        for reference in cfg.references:
            fws = None
            for model in cfg.models:
                name = f"{scenario}__{model}__{reference}"
                job_cfg = {
                    "scenario": scenario,
                    "model": model,
                    "reference": reference,
                    "seeds": cfg.seeds,
                    "window": cfg.window,
                    "settings": cfg.settings(model),
                    "folds": [f.key for f in fs],
                    "quick": cfg.quick,
                }
                src = _plugin_source_sha256(model)
                if src:  # a model registered outside the benchmark's own code: its source is an input too
                    job_cfg["model_source_sha256"] = src
                digest = input_hash(job_cfg, checks)
                path = result_path(out, scenario, model, reference)
                npz = out / CACHE_DIR / f"{name}.npz"
                rec = None if cfg.force else _cached(path, digest)
                if rec is not None:
                    results[name] = rec
                    log(f"reuse {name} (inputs unchanged)")
                    if model in members and npz.is_file():
                        with np.load(npz) as arrays:
                            memo_from_cache(arrays, rec, cfg.settings(model), memo)
                    continue
                try:
                    if fws is None:
                        fws = [fold_windows(f, cfg.window, reference) for f in fs]
                    log(f"run {name}: {len(fws)} fold(s) x {len(cfg.seeds)} seed(s)")
                    job = run_job(
                        scenario,
                        model,
                        reference,
                        fws,
                        cfg.seeds,
                        cfg.settings(model),
                        data,
                        {
                            **job_cfg,
                            "input_hash": digest,
                            "data_checksums": checks,
                            "sign_corrected": data.sign_corrected,
                        },
                        log=log,
                        workers=cfg.workers,
                        memo=memo
                        if model in members or MODELS[model].member_specs(cfg.settings(model))
                        else None,
                    )
                except Exception as err:
                    failed[name] = _failure(err)
                    log(f"FAIL {name}: {failed[name]}")
                    if os.environ.get("MOTIONSETS_DEBUG"):
                        traceback.print_exc()
                    continue
                _atomic_npz(npz, job.curves)
                _atomic_write(path, dump_json(job.record))
                results[name] = job.record
    elapsed = time.perf_counter() - t_start
    summary = {"results": results, "skipped": skipped, "failed": failed, "elapsed_s": elapsed}
    render(out, results, skipped, failed, data, cfg)
    log(
        f"leaderboard: {len(results)} result(s), {len(skipped)} skipped, {len(failed)} failed, "
        f"{elapsed:.0f} s -> {out / LEADERBOARD_FILE}"
    )
    return summary


def _one_line(err: pydantic.ValidationError) -> str:
    return "; ".join(
        f"{'.'.join(map(str, e['loc'])) or 'config'}: {e['msg'].removeprefix('Value error, ')}"
        for e in err.errors(include_url=False)
    )


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(
        prog="python -m motionsets.bench.leaderboard", description=__doc__.split("\n\n")[0]
    )
    f = LeaderboardConfig.model_fields
    v = DataVersions.model_fields
    p.add_argument("--real-dir", default=None, help=f["real_dir"].description)
    p.add_argument("--out", default=f["out"].default, help=f["out"].description)
    p.add_argument("--quick", action="store_true", help=f["quick"].description)
    p.add_argument("--scenarios", nargs="+", default=None, help=f["scenarios"].description)
    p.add_argument("--models", nargs="+", default=None, help=f["models"].description)
    p.add_argument("--references", nargs="+", default=None, help=f["references"].description)
    p.add_argument("--seeds", nargs="+", type=int, default=None, help=f["seeds"].description)
    p.add_argument("--subjects", nargs="+", default=None, help=f["subjects"].description)
    p.add_argument("--threads", type=int, default=1, help=f["threads"].description)
    p.add_argument("--workers", type=int, default=None, help=f["workers"].description)
    p.add_argument("--force", action="store_true", help=f["force"].description)
    p.add_argument("--render-only", action="store_true", help=f["render_only"].description)
    for key in v:
        p.add_argument(f"--{key}-version", dest=f"version_{key}", metavar="VERSION", help=v[key].description)
    args = {k: a for k, a in vars(p.parse_args(argv)).items() if a is not None}
    args["versions"] = {
        k.removeprefix("version_"): args.pop(k) for k in list(args) if k.startswith("version_")
    }
    try:
        config = LeaderboardConfig(**args)
    except pydantic.ValidationError as err:
        print(f"error: {_one_line(err)}", file=sys.stderr)
        return 2
    try:
        summary = run(config)
    except MotionsetsError as err:  # bad input or missing data: said in one message, no traceback
        print(f"error: {err}", file=sys.stderr)
        return 2
    return 1 if summary["failed"] else 0


if __name__ == "__main__":
    sys.exit(main())
