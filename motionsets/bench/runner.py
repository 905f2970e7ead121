"""Train and score one (scenario, model, reference) over its folds and seeds; build its result record."""

from __future__ import annotations

import hashlib
import importlib.util
import json
import multiprocessing as mp
import pickle
import time
from collections import defaultdict
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import numpy as np

from motionsets.bench.metrics import fingertip_position_m, pearson_r, reaching_error_cm, rmse_deg, summarize
from motionsets.bench.models import MODELS, get_model
from motionsets.bench.scenarios import BenchData, Fold, reach_ends
from motionsets.bench.windows import Windows, make_windows
from motionsets.channels import ELBOW_CHANNELS, SHOULDER_CHANNELS
from motionsets.provenance import code_revision, package_versions
from motionsets.store.errors import MotionsetsError
from schemas.benchmark import BenchmarkResult, Metric

__all__ = [
    "DIGEST_EXCLUDED",
    "DIGEST_MODULES",
    "FitError",
    "FoldWindows",
    "JobOutput",
    "code_digest",
    "code_files",
    "fold_windows",
    "input_hash",
    "memo_from_cache",
    "prediction_key",
    "run_job",
]

JOINTS = ("elbow_flexion", "forearm_pronation")
VAL_STRIDE = 5


@dataclass
class FoldWindows:
    fold: Fold
    train: Windows
    val: Windows
    test: Windows


def fold_windows(fold: Fold, window: int, reference: str) -> FoldWindows:
    def w(eps, stride):
        return make_windows(eps, window, stride, SHOULDER_CHANNELS, ELBOW_CHANNELS, reference)

    return FoldWindows(fold, w(fold.train, 1), w(fold.val, VAL_STRIDE), w(fold.test, 1))


#: The code a record's numbers depend on: a package stands for every ``.py`` file under it, so files added to it
#: later (an importer split in several) are covered without editing this list. Resolved with
#: :func:`importlib.util.find_spec`, which imports nothing.
DIGEST_MODULES = (
    "motionsets.bench",  # scenarios, windows, models, metrics, scoring, the leaderboard's job set-up
    "motionsets.real",  # the importers (the sign corrections of ue_adl, for instance)
    "motionsets.conventions",  # ue-adl-v1 -> simulator angles, forward kinematics of the reaching error
    "motionsets.channels",
    "motionsets.dataset",
    "motionsets.episode",
    "motionsets.kinematics",
    "motionsets.correlation",
    "motionsets.store",  # how the datasets' episodes are read
)
#: Files under :data:`DIGEST_MODULES` that decide no number: the report only renders the records, so rewording
#: it re-renders the leaderboard without re-running it.
DIGEST_EXCLUDED = ("motionsets/bench/report.py",)


def code_files(modules: tuple[str, ...] = DIGEST_MODULES) -> dict[str, Path]:
    """The source files of ``modules`` (a package: every ``.py`` under it), less :data:`DIGEST_EXCLUDED`, by
    their name from the top package on (``motionsets/real/ue_adl/importer.py``), not the checkout's path."""
    files = {}
    for name in modules:
        spec = importlib.util.find_spec(name)
        if spec is None or spec.origin is None:
            raise ModuleNotFoundError(f"code_digest: no module {name!r}", name=name)
        depth = len(name.split("."))
        if spec.submodule_search_locations:  # a package
            for folder in map(Path, spec.submodule_search_locations):
                root = folder.parents[depth - 1]
                files.update({p.relative_to(root).as_posix(): p for p in folder.rglob("*.py")})
        else:
            origin = Path(spec.origin)
            files[origin.relative_to(origin.parents[depth - 1]).as_posix()] = origin
    return {k: files[k] for k in sorted(files) if k not in DIGEST_EXCLUDED}


def code_digest(files: dict[str, Path] | None = None) -> str:
    """sha256 of the code that decides a result (:func:`code_files`), names and contents, so an edit, a new
    file or a renamed one re-runs the records."""
    h = hashlib.sha256()
    for name, path in (code_files() if files is None else files).items():
        h.update(name.encode() + b"\0" + path.read_bytes() + b"\0")
    return h.hexdigest()


def input_hash(config: dict[str, Any], checksums: dict[str, str]) -> str:
    """sha256 of a job's configuration, the checksums of the data it reads, and the benchmark code."""
    blob = json.dumps(
        {"config": config, "data": checksums, "code": code_digest()}, sort_keys=True, default=str
    )
    return hashlib.sha256(blob.encode()).hexdigest()


@dataclass
class JobOutput:
    record: BenchmarkResult
    curves: dict[str, np.ndarray] = field(default_factory=dict)  # seed-0 predictions for the figures


def _score_subject(
    fw: FoldWindows, y_pred: np.ndarray, mask: np.ndarray, data: BenchData, ends_out: list | None
) -> dict[str, float]:
    """Metrics of the test windows in ``mask`` (one test subject)."""
    test = fw.test
    yt, yp = test.y_last[mask].astype(np.float64), y_pred[mask]
    rm = rmse_deg(yt, yp)
    r = pearson_r(yt, yp)
    out = {f"{j}_rmse_deg": float(rm[i]) for i, j in enumerate(JOINTS)}
    out["elbow_rmse_deg"] = float(rm.mean())
    for i, j in enumerate(JOINTS):
        if np.isfinite(r[i]):
            out[f"{j}_r"] = float(r[i])
    errs = []
    for e in np.unique(test.episode[mask]):
        ep = fw.fold.test[e]
        sel = test.episode == e
        order = np.argsort(test.t[sel])
        t_idx = test.t[sel][order]
        if not np.array_equal(t_idx, np.arange(len(t_idx))):
            continue  # not every sample scored: no curve
        subj = ep.meta.subject or "synthetic"
        seg = data.segments.get(subj)
        el_true = np.asarray(ep.channels["elbow_flexion_deg"], dtype=np.float64)
        el_pred = y_pred[sel][order][:, 0] + (el_true[0] if test.reference == "onset" else 0.0)
        sh = np.stack([np.asarray(ep.channels[c], dtype=np.float64) for c in SHOULDER_CHANNELS], 1)
        if seg is None:
            continue
        for end in reach_ends(ep):
            err = reaching_error_cm(
                sh[: end + 1],
                el_true[: end + 1],
                el_pred[: end + 1],
                seg.upper_arm_m,
                seg.forearm_m,
                seg.hand_m,
            )
            errs.append(err)
            if ends_out is not None:
                tip = fingertip_position_m(
                    sh[end : end + 1], el_true[end : end + 1], seg.upper_arm_m, seg.forearm_m, seg.hand_m
                )[0]
                ends_out.append((subj, ep.meta.task, float(np.degrees(np.arctan2(tip[1], tip[0]))), err))
    if errs:
        out["reaching_error_cm"] = float(np.mean(errs))
    return out


class FitError(MotionsetsError):
    """A fit in a worker process failed with an error that cannot be sent back as itself (its constructor
    takes other arguments than its message); its type, message and notes are kept in this one."""

    @classmethod
    def of(cls, err: BaseException) -> FitError:
        new = cls(f"{type(err).__qualname__}: {err}")
        for note in getattr(err, "__notes__", []):
            new.add_note(note)
        return new


def _survives_pickle(err: BaseException) -> bool:
    try:
        pickle.loads(pickle.dumps(err))
    except Exception:
        return False
    return True


#: What forked workers read (set just before the pool is made, so the children inherit it unpickled).
_WORK: dict[str, Any] = {}


def _fit_unit(unit: tuple[int, tuple[int, ...]]) -> tuple[dict[str, Any], dict[int, np.ndarray]]:
    """Fit one model (seed, training data) and predict the test windows of every fold that shares it."""
    seed, fold_idx = unit
    fws: list[FoldWindows] = _WORK["fold_ws"]
    first = fws[fold_idx[0]]
    m = get_model(_WORK["model"], seed=seed, **_WORK["settings"])
    try:
        info = m.fit(first.train, first.val)
        preds = {i: m.predict_windows(fws[i].test) for i in fold_idx}
    except Exception as err:
        # a note keeps the error's own type and arguments (re-making it breaks on other constructors)
        err.add_note(f"in {_WORK['name']}, fold {first.fold.key}, seed {seed}")
        if mp.parent_process() is not None and not _survives_pickle(err):
            raise FitError.of(err) from None  # a worker's error goes back pickled: send one that unpickles
        raise
    if "epochs" in info:
        _WORK["log"](
            f"    fold {first.fold.key} seed {seed}: {info['epochs']} epochs, {info.get('fit_s', 0):.0f} s"
        )
    return info, preds


def _fit_units(model: str, seeds: list[int], fold_ws: list[FoldWindows]) -> list[tuple[int, tuple[int, ...]]]:
    """The distinct fits of a job: one per seed (one in all for a deterministic model) and training data.

    Folds with the same training and validation episodes (``drl``: the same twins for every test subject)
    share one fit, which then predicts each fold's test subject."""
    by_train: dict[tuple, list[int]] = {}
    for i, fw in enumerate(fold_ws):
        key = (tuple(e.meta.episode_id for e in fw.fold.train), tuple(e.meta.episode_id for e in fw.fold.val))
        by_train.setdefault(key, []).append(i)
    fit_seeds = seeds[:1] if MODELS[model].deterministic else seeds
    return [(seed, tuple(idx)) for seed in fit_seeds for idx in by_train.values()]


def _fit_all(
    name: str,
    model: str,
    settings: dict[str, Any],
    seeds: list[int],
    fold_ws: list[FoldWindows],
    workers: int,
    log,
) -> dict[tuple[int, int], tuple[dict[str, Any], np.ndarray]]:
    """(fold index, seed) -> (fit info, test predictions), fitting in ``workers`` forked processes."""
    units = _fit_units(model, seeds, fold_ws)
    _WORK.update(name=name, model=model, settings=settings, fold_ws=fold_ws, log=log)
    try:
        if workers > 1 and len(units) > 1 and "fork" in mp.get_all_start_methods():
            with ProcessPoolExecutor(min(workers, len(units)), mp_context=mp.get_context("fork")) as pool:
                done = list(pool.map(_fit_unit, units))
        else:
            done = [_fit_unit(u) for u in units]
    finally:
        _WORK.clear()
    out = {}
    for (seed, fold_idx), (info, preds) in zip(units, done, strict=True):
        for s in seeds if MODELS[model].deterministic else [seed]:
            for i in fold_idx:
                out[(i, s)] = (info, preds[i])
    return out


def prediction_key(fold: str, seed: int) -> str:
    """Key of a (fold, seed)'s test predictions in a job's cached arrays (``cache/*.npz``)."""
    return f"pred@{seed}@{fold}"


def memo_from_cache(arrays, record: BenchmarkResult, settings: dict[str, Any], memo: dict) -> bool:
    """Put a reused record's cached predictions into ``memo``; False when some are missing."""
    fit = record.config.get("fit", {})
    entries = {}
    for fold in record.config.get("folds", []):
        for seed in record.seeds:
            k = prediction_key(fold, seed)
            if k not in arrays:
                return False
            entries[
                _memo_key(record.scenario, record.config["reference"], record.model, settings, fold, seed)
            ] = (dict(fit.get(f"{fold}/{seed}", {})), np.asarray(arrays[k], dtype=np.float64))
    memo.update(entries)
    return True


def _memo_key(
    scenario: str, reference: str, model: str, settings: dict[str, Any], fold: str, seed: int
) -> str:
    return json.dumps([scenario, reference, model, settings, fold, seed], sort_keys=True, default=str)


def _from_members(
    scenario: str,
    model: str,
    reference: str,
    settings: dict[str, Any],
    seeds: list[int],
    fold_ws: list[FoldWindows],
    memo: dict | None,
):
    """A combined model's predictions from its members' predictions in ``memo``; None when one is missing."""
    cls = MODELS[model]
    specs = cls.member_specs(settings)
    if not specs or memo is None:
        return None
    out = {}
    for i, fw in enumerate(fold_ws):
        for seed in seeds:
            got = [memo.get(_memo_key(scenario, reference, n, s, fw.fold.key, seed)) for n, s in specs]
            if any(g is None for g in got):
                return None
            info = {
                f"{n}.{k}": v for (n, _), (inf, _) in zip(specs, got, strict=True) for k, v in inf.items()
            }
            out[(i, seed)] = (info, cls.combine([y for _, y in got]))
    return out


def run_job(
    scenario: str,
    model: str,
    reference: str,
    fold_ws: list[FoldWindows],
    seeds: list[int],
    settings: dict[str, Any],
    data: BenchData,
    config: dict[str, Any],
    log=print,
    workers: int = 1,
    memo: dict | None = None,
) -> JobOutput:
    """Fit ``model`` on every fold and seed, score it per test subject, and build the validated record.

    Fits run in ``workers`` processes; folds that share their training data share a fit. ``memo`` (a dict
    kept across jobs) receives every (fold, seed)'s predictions, and a model made of members
    (``member_specs``) is computed from them when they are all there, without refitting.

    Raises :class:`motionsets.bench.models.ModelError` (NaN predictions, mismatched channels) naming the fold.
    """
    t0 = time.perf_counter()
    # per (key, seed) -> metric -> value ; key = test subject (LOSO) or training subject (sparse)
    per_key: dict[str, dict[tuple[str, int], float]] = defaultdict(dict)
    cross: dict[str, list[float]] = defaultdict(list)  # "train>test" -> RMSE over seeds (sparse scenarios)
    curves: dict[str, np.ndarray] = {}
    ends: list = []
    fit_info = {}
    cross_subject = scenario in ("human-sparse", "hybrid")
    fitted = _from_members(scenario, model, reference, settings, seeds, fold_ws, memo)
    if fitted is not None:
        log(f"    {model}: combined from its members' predictions (no refit)")
    else:
        fitted = _fit_all(f"{scenario}/{model}/{reference}", model, settings, seeds, fold_ws, workers, log)
    for seed in seeds:
        for i, fw in enumerate(fold_ws):
            info, y = fitted[(i, seed)]
            if memo is not None:
                memo[_memo_key(scenario, reference, model, settings, fw.fold.key, seed)] = (info, y)
            fit_info[f"{fw.fold.key}/{seed}"] = {
                k: v for k, v in info.items() if isinstance(v, (int, float, bool))
            }
            subj_of_window = np.array([fw.test.subjects[e] or "synthetic" for e in fw.test.episode])
            subjects = sorted(set(subj_of_window))
            scores = {}
            for s in subjects:
                scores[s] = _score_subject(
                    fw, y, subj_of_window == s, data, ends if seed == seeds[0] else None
                )
            if cross_subject:
                for s, sc in scores.items():
                    cross[f"{fw.fold.key}>{s}"].append(sc["elbow_rmse_deg"])
                names = set().union(*(sc.keys() for sc in scores.values()))
                for name in names:
                    vals = [sc[name] for sc in scores.values() if name in sc]
                    per_key[name][(fw.fold.key, seed)] = float(np.mean(vals))
            else:
                for s, sc in scores.items():
                    for name, v in sc.items():
                        per_key[name][(s, seed)] = v
            curves[prediction_key(fw.fold.key, seed)] = np.asarray(y, dtype=np.float64)
            if seed == seeds[0]:
                for e, ep in enumerate(fw.fold.test):
                    sel = fw.test.episode == e
                    order = np.argsort(fw.test.t[sel])
                    curves[f"{fw.fold.key}|{ep.meta.episode_id}|true"] = fw.test.y_last[sel][order]
                    curves[f"{fw.fold.key}|{ep.meta.episode_id}|pred"] = y[sel][order].astype(np.float32)
        log(
            f"  {scenario:18s} {model:12s} {reference:8s} seed {seed}: "
            f"{np.mean([v for (_, sd), v in per_key['elbow_rmse_deg'].items() if sd == seed]):.2f} deg "
            f"({time.perf_counter() - t0:.0f} s)"
        )
    cross_subject: dict[str, dict[str, float]] = defaultdict(dict)
    for pair, vals in cross.items():
        train, test = pair.split(">")
        cross_subject[train][test] = float(np.mean(vals))
    metrics: dict[str, Metric] = {}
    for name, vals in per_key.items():
        keys = sorted({k for k, _ in vals})
        if any((k, s) not in vals for k in keys for s in seeds):
            continue  # e.g. r of one subject undefined for some seed
        sm = summarize(vals)
        metrics[name] = Metric(
            mean=sm["mean"],
            std_subjects=sm["std_subjects"],
            std_seeds=sm["std_seeds"],
            per_subject={k: float(np.mean([vals[(k, s)] for s in seeds])) for k in keys},
            cross_subject=dict(cross_subject) if name == "elbow_rmse_deg" else {},
        )
    if ends:
        curves["reach_ends"] = np.array([(a, e) for _, _, a, e in ends], dtype=np.float64)
        curves["reach_ends_label"] = np.array([f"{s}|{t}" for s, t, _, _ in ends])
    train_refs = {str(r): r for fw in fold_ws for r in fw.fold.train_data}
    test_refs = {str(r): r for fw in fold_ws for r in fw.fold.test_data}
    record = BenchmarkResult(
        model=model,
        scenario=scenario,
        train_data=list(train_refs.values()),
        test_data=list(test_refs.values()),
        test_subjects=sorted({s or "synthetic" for fw in fold_ws for s in fw.test.subjects}),
        seeds=list(seeds),
        metrics=metrics,
        config={**config, "fit": fit_info},
        package_versions=package_versions(("motionsets", "torch", "numpy", "scipy", "pydantic")),
        code_revision=code_revision(),
        created_utc=datetime.now(UTC),
        duration_s=time.perf_counter() - t0,
    )
    return JobOutput(record, curves)
