"""Train and score one (scenario, model, reference) over its folds and seeds; build its result record."""

from __future__ import annotations

import hashlib
import json
import time
from collections import defaultdict
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import numpy as np

from motionsets.bench.metrics import fingertip_position_m, pearson_r, reaching_error_cm, rmse_deg, summarize
from motionsets.bench.models import get_model
from motionsets.bench.scenarios import BenchData, Fold, reach_ends
from motionsets.bench.windows import Windows, make_windows
from motionsets.channels import ELBOW_CHANNELS, SHOULDER_CHANNELS
from schemas import BenchmarkResult

__all__ = ["FoldWindows", "JobOutput", "code_digest", "fold_windows", "input_hash", "run_job"]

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


def code_digest() -> str:
    """sha256 of the benchmark's code that decides a result (so an edit re-runs it)."""
    here = Path(__file__).resolve().parent
    h = hashlib.sha256()
    for name in ("models.py", "windows.py", "scenarios.py", "metrics.py", "runner.py", "data.py"):
        h.update((here / name).read_bytes())
    return h.hexdigest()


def input_hash(config: dict[str, Any], checksums: dict[str, str]) -> str:
    """sha256 of a job's configuration, the checksums of the data it reads, and the benchmark code."""
    blob = json.dumps({"config": config, "data": checksums, "code": code_digest()}, sort_keys=True, default=str)
    return hashlib.sha256(blob.encode()).hexdigest()


@dataclass
class JobOutput:
    record: BenchmarkResult
    curves: dict[str, np.ndarray] = field(default_factory=dict)  # seed-0 predictions for the figures


def _score_subject(fw: FoldWindows, y_pred: np.ndarray, mask: np.ndarray, data: BenchData,
                   ends_out: list | None) -> dict[str, float]:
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
            err = reaching_error_cm(sh[: end + 1], el_true[: end + 1], el_pred[: end + 1], seg.upper_arm_m,
                                    seg.forearm_m, seg.hand_m)
            errs.append(err)
            if ends_out is not None:
                tip = fingertip_position_m(sh[end:end + 1], el_true[end:end + 1], seg.upper_arm_m, seg.forearm_m,
                                           seg.hand_m)[0]
                ends_out.append((subj, ep.meta.task, float(np.degrees(np.arctan2(tip[1], tip[0]))), err))
    if errs:
        out["reaching_error_cm"] = float(np.mean(errs))
    return out


def run_job(scenario: str, model: str, reference: str, fold_ws: list[FoldWindows], seeds: list[int],
            settings: dict[str, Any], data: BenchData, config: dict[str, Any], log=print) -> JobOutput:
    """Fit ``model`` on every fold and seed, score it per test subject, and build the validated record.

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
    once: dict[str, tuple] = {}  # deterministic models: fold key -> (info, predictions) of the first seed
    for seed in seeds:
        for fw in fold_ws:
            m = get_model(model, seed=seed, **settings)
            try:
                if m.deterministic and fw.fold.key in once:
                    info, y = once[fw.fold.key]
                else:
                    info = m.fit(fw.train, fw.val)
                    y = m.predict_windows(fw.test)
                    if m.deterministic:
                        once[fw.fold.key] = (info, y)
            except Exception as err:
                raise type(err)(f"{scenario}/{model}/{reference}, fold {fw.fold.key}, seed {seed}: {err}") from err
            fit_info[f"{fw.fold.key}/{seed}"] = {k: v for k, v in info.items() if isinstance(v, (int, float, bool))}
            if "epochs" in info:
                log(f"    fold {fw.fold.key} seed {seed}: {info['epochs']} epochs, {info.get('fit_s', 0):.0f} s")
            subj_of_window = np.array([fw.test.subjects[e] or "synthetic" for e in fw.test.episode])
            subjects = sorted(set(subj_of_window))
            scores = {}
            for s in subjects:
                scores[s] = _score_subject(fw, y, subj_of_window == s, data, ends if seed == seeds[0] else None)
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
            if seed == seeds[0]:
                for e, ep in enumerate(fw.fold.test):
                    sel = fw.test.episode == e
                    order = np.argsort(fw.test.t[sel])
                    curves[f"{fw.fold.key}|{ep.meta.episode_id}|true"] = fw.test.y_last[sel][order]
                    curves[f"{fw.fold.key}|{ep.meta.episode_id}|pred"] = y[sel][order].astype(np.float32)
        log(f"  {scenario:18s} {model:12s} {reference:8s} seed {seed}: "
            f"{np.mean([v for (k, sd), v in per_key['elbow_rmse_deg'].items() if sd == seed]):.2f} deg "
            f"({time.perf_counter() - t0:.0f} s)")
    metrics: dict[str, float] = {}
    for name, vals in per_key.items():
        complete = {k: v for k, v in vals.items()}
        keys = {k for k, _ in complete}
        if any((k, s) not in complete for k in keys for s in seeds):
            continue  # e.g. r of one subject undefined for some seed
        sm = summarize(complete)
        metrics[name] = sm["mean"]
        metrics[f"{name}_std_subjects"] = sm["std_subjects"]
        metrics[f"{name}_std_seeds"] = sm["std_seeds"]
        for k in sorted(keys):
            metrics[f"{name}@{k}"] = float(np.mean([complete[(k, s)] for s in seeds]))
    for pair, vals in cross.items():
        metrics[f"elbow_rmse_deg@{pair}"] = float(np.mean(vals))
    metrics["n_folds"] = float(len(fold_ws))
    if ends:
        curves["reach_ends"] = np.array([(a, e) for _, _, a, e in ends], dtype=np.float64)
        curves["reach_ends_label"] = np.array([f"{s}|{t}" for s, t, _, _ in ends])
    train_refs = {str(r): r for fw in fold_ws for r in fw.fold.train_data}
    test_refs = {str(r): r for fw in fold_ws for r in fw.fold.test_data}
    from motionsets.provenance import code_revision, package_versions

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
