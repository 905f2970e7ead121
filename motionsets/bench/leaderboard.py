"""``python -m motionsets.bench.leaderboard``: run the benchmark's scenarios, write one validated JSON record per
(scenario, model, reference), and render the Markdown leaderboard and its figures.

    python -m motionsets.bench.leaderboard [--real-dir DIR] [--quick] [--out DIR] [--force]

A record is reused when its inputs did not change: the hash of its configuration, of the checksums of the
data it reads and of the benchmark's code is stored in ``config.input_hash``. A job that fails (a model that
produces NaN, an empty split, ...) is reported and the others go on; records already written stay.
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
from pydantic import BaseModel, ConfigDict, Field, field_validator

import motionsets.bench.ensemble  # noqa: F401 - registers the "ensemble" model
from motionsets.bench.models import MODELS
from motionsets.bench.scenarios import SCENARIOS, ScenarioError, ScenarioUnavailable, folds
from motionsets.bench.windows import REFERENCES
from schemas import BenchmarkResult, dump_json, read_json_artifact

__all__ = ["FULL_SETTINGS", "QUICK_SETTINGS", "LeaderboardConfig", "main", "result_path", "run"]

RESULTS_DIR = "results"
CACHE_DIR = "cache"
FIGURES_DIR = "figures"
LEADERBOARD_FILE = "README.md"
RESULT_TEMPLATE = "{scenario}__{model}__{reference}.json"

#: Model settings of the full leaderboard (sized for the 30-minute budget on 2 cores).
FULL_SETTINGS: dict[str, dict[str, Any]] = {
    "cnn_lstm": {"epochs": 20, "patience": 4, "batch_size": 32, "lr": 3e-3, "max_train_windows": 320,
                 "predict_hop": 10},
    "mlp": {"epochs": 40, "patience": 5, "batch_size": 512},
    "rbf": {"kmeans_iters": 10},
}
#: Model settings of ``--quick`` (minutes, for CI): a small CNN-LSTM.
QUICK_SETTINGS: dict[str, dict[str, Any]] = {
    "cnn_lstm": {"hidden": 32, "conv_channels": 16, "epochs": 4, "patience": 2, "batch_size": 32, "lr": 3e-3,
                 "max_train_windows": 200, "predict_hop": 10},
    "mlp": {"hidden": 32, "epochs": 20, "patience": 5},
    "rbf": {"n_centres": 16, "kmeans_iters": 5},
}


class LeaderboardConfig(BaseModel):
    """Configuration of ``python -m motionsets.bench.leaderboard``."""

    model_config = ConfigDict(extra="forbid")

    real_dir: str | None = Field(default=None, description="UE_ADLdatabase folder (default: the store's ue-adl, "
                                 "else $MOTIONSETS_UE_ADL_DIR)")
    out: str = Field(default="leaderboard", description="output folder (results/, figures/, README.md)")
    quick: bool = Field(default=False, description="small version for CI: 1 seed, 3 subjects, small models")
    scenarios: list[str] = Field(default_factory=lambda: list(SCENARIOS), description="scenarios to run")
    models: list[str] = Field(default_factory=lambda: ["mean_posture", "ridge", "mlp", "rbf", "cnn_lstm",
                                                        "ensemble"],
                              description="registered models to run")
    references: list[str] = Field(default_factory=lambda: list(REFERENCES), description="angle references")
    seeds: list[int] = Field(default_factory=lambda: [0, 1, 2], description="seeds (3 for the leaderboard)")
    subjects: list[str] | None = Field(default=None, description="subjects to make folds for (default all)")
    window: int = Field(default=50, ge=1, description="window length in samples (100 Hz)")
    threads: int = Field(default=1, ge=1, description="torch threads per worker")
    workers: int = Field(default_factory=lambda: min(2, os.cpu_count() or 1), ge=1,
                         description="processes that fit folds and seeds in parallel (default: 2, or 1 on a "
                         "1-core machine)")
    generate: bool = Field(default=False, description="make missing synthetic twins with the generator command")
    force: bool = Field(default=False, description="recompute results even when their inputs did not change")
    render_only: bool = Field(default=False, description="train nothing: render README.md and the figures from "
                              "the records already in results/")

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
        """``--quick`` applied: 1 seed, at most 3 subjects."""
        if not self.quick:
            return self
        return self.model_copy(update={"seeds": self.seeds[:1]})

    def settings(self, model: str) -> dict[str, Any]:
        base = (QUICK_SETTINGS if self.quick else FULL_SETTINGS).get(model, {})
        if model in ("cnn_lstm", "mlp"):
            base = {**base, "threads": self.threads}
        if model == "ensemble":
            members = base.get("members", MODELS["ensemble"].defaults["members"])
            base = {**base, "members": list(members),
                    "member_settings": {m: self.settings(m) for m in members}}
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
        rec = read_json_artifact(BenchmarkResult, path)
    except Exception:  # noqa: BLE001 - an unreadable old record is simply recomputed
        return None
    return rec if rec.config.get("input_hash") == digest else None


def run(config: LeaderboardConfig, log=print) -> dict[str, Any]:
    """Run the leaderboard; returns ``{"results": {name: record}, "skipped": {...}, "failed": {...}}``."""
    from motionsets.bench.data import load_bench_data
    from motionsets.bench.report import render
    from motionsets.bench.runner import fold_windows, input_hash, memo_from_cache, run_job

    cfg = config.effective()
    out = Path(cfg.out)
    t_start = time.perf_counter()
    data = load_bench_data(cfg.real_dir, generate=cfg.generate)
    for n in data.notes:
        log(f"note: {n}")
    subjects = cfg.subjects
    if subjects is None and cfg.quick:
        subjects = data.subjects[:3]
    if subjects is not None:
        absent = [s for s in subjects if s not in data.subjects]
        if absent:
            raise ScenarioError(f"subject(s) {', '.join(absent)} absent from {data.real_ref} "
                                f"(it has {', '.join(data.subjects) or 'no subjects'})")
        keep = set(subjects)
        # --quick/--subjects: the whole benchmark on those subjects only (train and test)
        data.real = [e for e in data.real if e.meta.subject in keep]
        data.twins = {s: v for s, v in data.twins.items() if s in keep}
    results: dict[str, BenchmarkResult] = {}
    skipped: dict[str, str] = {}
    failed: dict[str, str] = {}
    memo: dict = {}  # (scenario, reference, model, settings, fold, seed) -> predictions, for combined models
    # only the members of a combined model (the ensemble) need their predictions kept in memory or read back
    members = {n for m in cfg.models for n, _ in MODELS[m].member_specs(cfg.settings(m))}
    if cfg.render_only:
        for path in sorted((out / RESULTS_DIR).glob("*.json")):
            rec = read_json_artifact(BenchmarkResult, path)
            if rec.scenario in cfg.scenarios and rec.model in cfg.models:
                results[path.stem] = rec
        for scenario in cfg.scenarios:
            try:
                folds(scenario, data)
            except ScenarioUnavailable as err:
                skipped[scenario] = str(err)
            except ScenarioError as err:
                failed[scenario] = str(err)
    for scenario in [] if cfg.render_only else cfg.scenarios:
        try:
            fs = folds(scenario, data)
        except ScenarioUnavailable as err:
            skipped[scenario] = str(err)
            log(f"skip {scenario}: {err}")
            continue
        except ScenarioError as err:
            failed[scenario] = str(err)
            log(f"FAIL {scenario}: {err}")
            continue
        refs = sorted({str(r) for f in fs for r in f.train_data + f.test_data})
        checks = {r: data.checksums.get(r, "unknown") for r in refs}
        for reference in cfg.references:
            fws = None
            for model in cfg.models:
                name = f"{scenario}__{model}__{reference}"
                job_cfg = {"scenario": scenario, "model": model, "reference": reference, "seeds": cfg.seeds,
                           "window": cfg.window, "settings": cfg.settings(model),
                           "folds": [f.key for f in fs], "quick": cfg.quick}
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
                    job = run_job(scenario, model, reference, fws, cfg.seeds, cfg.settings(model), data,
                                  {**job_cfg, "input_hash": digest, "data_checksums": checks,
                                   "sign_corrected": data.sign_corrected}, log=log,
                                  workers=cfg.workers,
                                  memo=memo if model in members or MODELS[model].member_specs(cfg.settings(model))
                                  else None)
                except Exception as err:  # noqa: BLE001 - one failing job must not lose the others
                    failed[name] = f"{type(err).__name__}: {err}"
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
    log(f"leaderboard: {len(results)} result(s), {len(skipped)} skipped, {len(failed)} failed, "
        f"{elapsed:.0f} s -> {out / LEADERBOARD_FILE}")
    return summary


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m motionsets.bench.leaderboard", description=__doc__.split("\n\n")[0])
    f = LeaderboardConfig.model_fields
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
    p.add_argument("--generate", action="store_true", help=f["generate"].description)
    p.add_argument("--force", action="store_true", help=f["force"].description)
    p.add_argument("--render-only", action="store_true", help=f["render_only"].description)
    args = {k: v for k, v in vars(p.parse_args(argv)).items() if v is not None}
    try:
        config = LeaderboardConfig(**args)
    except Exception as err:  # noqa: BLE001 - pydantic's message lists every problem
        print(f"error: {err}", file=sys.stderr)
        return 2
    print(json.dumps({"config": config.model_dump(mode="json")}), flush=True)
    try:
        summary = run(config)
    except (ScenarioError, FileNotFoundError, ValueError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 1
    return 1 if summary["failed"] else 0


if __name__ == "__main__":
    sys.exit(main())
