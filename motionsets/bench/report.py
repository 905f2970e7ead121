"""Render the leaderboard: Markdown tables from the result records, and the study's four figures.

Every number shown is read from the records (``results/*.json``), the cached predictions (``cache/*.npz``), the
real data read for the run, or the manifests of the synthetic datasets the records name (when the store has
those exact versions); a statement none of them supports is not made.
"""

from __future__ import annotations

import os
from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np

from motionsets.bench.data import HAND_PER_HEIGHT, manifests_of
from motionsets.bench.scenarios import REAL_TASKS, SCENARIOS, SPARSE_TASK, TWIN_PREFIX, BenchData
from motionsets.channels import TIME
from motionsets.conventions import SIM_CONVENTION
from schemas import DatasetManifest, DatasetRef
from schemas.benchmark import BenchmarkResult, Metric

__all__ = ["render"]

BEST_MODEL = "cnn_lstm"
#: The study's mean elbow RMSE of its CNN-LSTM (Biomimetics 2023, see DEVELOPERS.md), for the headline ratio.
STUDY_RMSE_DEG = {"human-avg": 4.03, "drl": 5.14}
#: Figures drawn from the cached predictions (``cache/``, not committed).
CACHE_FIGURES = ("fig7_curves", "fig9_polar_reaching_error")
SCENARIO_ORDER = list(SCENARIOS)
MODEL_LABEL = {
    "mean_posture": "mean posture",
    "ridge": "ridge",
    "mlp": "MLP",
    "rbf": "RBF network",
    "cnn_lstm": "CNN-LSTM",
    "ensemble": "ensemble (ridge+MLP+CNN-LSTM)",
}
SCEN_COLOR = {
    "human-avg": "#1f77b4",
    "drl": "#d62728",
    "human-sparse": "#7f7f7f",
    "hybrid": "#2ca02c",
    "hybrid-all": "#9467bd",
    "synthetic-circle8": "#ff7f0e",
}


def _fmt(m: dict[str, Metric], k: str, nd: int = 2) -> str:
    return f"{m[k].mean:.{nd}f}" if k in m else "—"


def _pm(m: dict[str, Metric], k: str) -> str:
    if k not in m:
        return "—"
    return f"{m[k].mean:.2f} ± {m[k].std_subjects:.2f} ({m[k].std_seeds:.2f})"


def _per_key(m: dict[str, Metric], metric: str) -> dict[str, float]:
    return dict(m[metric].per_subject) if metric in m else {}


def _rmse(rec: BenchmarkResult) -> float:
    return rec.metrics["elbow_rmse_deg"].mean if "elbow_rmse_deg" in rec.metrics else np.inf


def _by(results: dict[str, BenchmarkResult]):
    d = {}
    for rec in results.values():
        d[(rec.scenario, rec.model, rec.config.get("reference", "?"))] = rec
    return d


def _atomic_fig(fig, path: Path) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.stem + ".tmp.png")
    fig.savefig(tmp, dpi=110, bbox_inches="tight")
    os.replace(tmp, path)


def _fig_per_subject(by, ref: str, marked: dict[str, str], path: Path) -> bool:
    import matplotlib.pyplot as plt

    bars = [(s, BEST_MODEL) for s in ("human-avg", "drl", "hybrid-all") if (s, BEST_MODEL, ref) in by]
    bars += [("human-avg", m) for m in ("ridge", "ensemble") if ("human-avg", m, ref) in by]
    if not bars:
        return False
    subjects = sorted(_per_key(by[(bars[0][0], bars[0][1], ref)].metrics, "elbow_rmse_deg"))
    fig, ax = plt.subplots(figsize=(max(7, 0.95 * len(subjects) + 2), 4.0))
    w = 0.8 / len(bars)
    colors = {("human-avg", "ridge"): "#bbbbbb", ("human-avg", "ensemble"): "#17becf"}
    for i, (s, m) in enumerate(bars):
        rec = by[(s, m, ref)].metrics
        per = _per_key(rec, "elbow_rmse_deg")
        x = np.arange(len(subjects)) + (i - (len(bars) - 1) / 2) * w
        ax.bar(
            x,
            [per.get(k, np.nan) for k in subjects],
            w,
            color=colors.get((s, m), SCEN_COLOR.get(s)),
            label=f"{s}, {MODEL_LABEL.get(m, m)} (mean {rec['elbow_rmse_deg'].mean:.2f})",
        )
    ax.set_xticks(
        np.arange(len(subjects)),
        [k + (" †" if k in marked else "") for k in subjects],
        rotation=45,
        ha="right",
    )
    ax.set_ylabel("elbow RMSE (deg, mean of 2 joints)")
    title = f"Per test subject, leave one subject out ({ref} angles) — cf. study Fig. 8"
    if marked:
        title += "\n† sign-corrected by the importer"
    ax.set_title(title, fontsize=10)
    ax.legend(frameon=False, fontsize=8, loc="upper right")
    ax.grid(axis="y", alpha=0.3)
    _atomic_fig(fig, path)
    plt.close(fig)
    return True


def _fig_cross_subject(by, ref: str, path: Path) -> bool:
    import matplotlib.pyplot as plt

    scen = [s for s in ("human-sparse", "hybrid") if (s, BEST_MODEL, ref) in by]
    if not scen:
        return False
    data = {}
    for s in scen:
        m = by[(s, BEST_MODEL, ref)].metrics
        cross = m["elbow_rmse_deg"].cross_subject if "elbow_rmse_deg" in m else {}
        data[s] = {train: list(tests.values()) for train, tests in cross.items()}
    trains = sorted(data[scen[0]])
    fig, ax = plt.subplots(figsize=(max(6, 0.9 * len(trains) + 2), 3.8))
    w = 0.8 / len(scen)
    for i, s in enumerate(scen):
        pos = np.arange(len(trains)) + (i - (len(scen) - 1) / 2) * w
        bp = ax.boxplot(
            [data[s].get(t, [np.nan]) for t in trains],
            positions=pos,
            widths=w * 0.9,
            patch_artist=True,
            showfliers=True,
            manage_ticks=False,
        )
        for b in bp["boxes"]:
            b.set_facecolor(SCEN_COLOR.get(s))
            b.set_alpha(0.6)
        ax.plot([], [], "s", color=SCEN_COLOR.get(s), alpha=0.6, label=s)
    ax.set_xticks(np.arange(len(trains)), [f"{t}" for t in trains], rotation=45, ha="right")
    ax.set_xlabel("training subject (its trial 1 of reach_forward)")
    ax.set_ylabel("elbow RMSE on each other subject (deg)")
    ax.set_title(f"Cross-subject test, CNN-LSTM ({ref} angles) — cf. study Fig. 10")
    ax.legend(frameon=False)
    ax.grid(axis="y", alpha=0.3)
    _atomic_fig(fig, path)
    plt.close(fig)
    return True


def _load_npz(out: Path, scenario: str, model: str, ref: str):
    p = out / "cache" / f"{scenario}__{model}__{ref}.npz"
    if not p.is_file():
        return None
    with np.load(p) as z:
        return {k: z[k] for k in z.files}


def _fig_curves(out: Path, by, ref: str, path: Path) -> bool:
    import matplotlib.pyplot as plt

    scen = [s for s in ("human-avg", "drl", "hybrid-all") if (s, BEST_MODEL, ref) in by]
    if not scen:
        return False
    base = by[(scen[0], BEST_MODEL, ref)].metrics
    per = _per_key(base, "elbow_rmse_deg")
    if not per:
        return False
    median_subject = sorted(per, key=per.get)[len(per) // 2]
    curves = {s: _load_npz(out, s, BEST_MODEL, ref) for s in scen}
    ridge = _load_npz(out, scen[0], "ridge", ref)
    ens = _load_npz(out, scen[0], "ensemble", ref)
    z0 = curves[scen[0]]
    if z0 is None:
        return False
    eps = sorted({k.split("|")[1] for k in z0 if k.startswith(median_subject + "|")})
    chosen = []
    for task_code in ("F", "A"):
        hit = [e for e in eps if f"_{task_code}R" in e]
        if hit:
            chosen.append(hit[0])
    chosen = chosen or eps[:2]
    if not chosen:
        return False
    fig, axes = plt.subplots(2, len(chosen), figsize=(5.2 * len(chosen), 5.6), squeeze=False, sharex="col")
    joints = ["elbow flexion", "forearm pronation"]
    for c, ep in enumerate(chosen):
        key = f"{median_subject}|{ep}"
        true = z0[f"{key}|true"]
        t = np.arange(len(true)) / 100.0
        for j in range(2):
            ax = axes[j, c]
            ax.plot(t, true[:, j], "k-", lw=2.2, label="measured")
            for s in scen:
                z = curves[s]
                if z is not None and f"{key}|pred" in z:
                    ax.plot(
                        t, z[f"{key}|pred"][:, j], "-", color=SCEN_COLOR.get(s), lw=1.4, label=f"CNN-LSTM {s}"
                    )
            if ridge is not None and f"{key}|pred" in ridge:
                ax.plot(t, ridge[f"{key}|pred"][:, j], "--", color="0.5", lw=1.0, label=f"ridge {scen[0]}")
            if ens is not None and f"{key}|pred" in ens:
                ax.plot(
                    t, ens[f"{key}|pred"][:, j], "-.", color="#17becf", lw=1.2, label=f"ensemble {scen[0]}"
                )
            ax.set_ylabel(f"{joints[j]}{' change' if ref == 'onset' else ''} (deg)", fontsize=9)
            ax.grid(alpha=0.3)
            if j == 0:
                ax.set_title(f"{ep}", fontsize=10)
        axes[1, c].set_xlabel("time since movement onset (s)")
    axes[0, 0].legend(frameon=False, fontsize=7)
    what = "angles minus their value at movement onset" if ref == "onset" else "absolute angles"
    fig.suptitle(
        f"Predicted vs measured, test subject {median_subject} (median CNN-LSTM RMSE), {what} "
        "— cf. study Fig. 7",
        fontsize=11,
    )
    fig.tight_layout()
    _atomic_fig(fig, path)
    plt.close(fig)
    return True


def _fig_polar(out: Path, by, ref: str, path: Path) -> bool:
    import matplotlib.pyplot as plt

    scen = [s for s in SCENARIO_ORDER if (s, BEST_MODEL, ref) in by]
    got = {s: _load_npz(out, s, BEST_MODEL, ref) for s in scen}
    got = {s: z for s, z in got.items() if z is not None and "reach_ends" in z}
    if not got:
        return False
    fig = plt.figure(figsize=(7.4, 5.6))
    ax = fig.add_subplot(projection="polar")
    markers = {"reach_forward": "o", "reach_across": "^"}
    for s, z in got.items():
        a = np.radians(z["reach_ends"][:, 0])
        e = z["reach_ends"][:, 1]
        tasks = np.array([lbl.split("|")[1] for lbl in z["reach_ends_label"]])
        for task in sorted(set(tasks)):
            sel = tasks == task
            ax.scatter(
                a[sel],
                e[sel],
                s=16,
                alpha=0.55,
                color=SCEN_COLOR.get(s),
                marker=markers.get(task, "s"),
                label=f"{s}, {task} (mean {e[sel].mean():.1f} cm)",
            )
    ax.set_theta_zero_location("N")  # forward = up
    ax.set_theta_direction(1)  # counter-clockwise = to the left (y+)
    lo = min(-30.0, min(float(z["reach_ends"][:, 0].min()) for z in got.values()) - 10)
    hi = max(60.0, max(float(z["reach_ends"][:, 0].max()) for z in got.values()) + 10)
    ax.set_thetamin(max(lo, -180.0))
    ax.set_thetamax(min(hi, 180.0))
    ax.set_rlabel_position(lo + 5)
    ax.set_title(
        f"Reaching error at the end of each reach, CNN-LSTM, {ref} angles — cf. study Fig. 9\n"
        "radius = error (cm); angle = direction of the measured fingertip seen from the shoulder "
        "(0 = forward, + = to the left)",
        fontsize=9,
    )
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), frameon=False, fontsize=8)
    _atomic_fig(fig, path)
    plt.close(fig)
    return True


def _table(by, ref: str) -> list[str]:
    lines = [
        (
            "| scenario | model | elbow RMSE (deg) ± subjects (seeds) | flexion RMSE | pronation RMSE | "
            "flexion r | pronation r | reaching error (cm) |"
        ),
        "| --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for s in SCENARIO_ORDER:
        rows = [(m, rec) for (sc, m, r), rec in by.items() if sc == s and r == ref]
        rows.sort(key=lambda x: _rmse(x[1]))
        for m, rec in rows:
            mm = rec.metrics
            lines.append(
                f"| {s} | {MODEL_LABEL.get(m, m)} | {_pm(mm, 'elbow_rmse_deg')} | "
                f"{_fmt(mm, 'elbow_flexion_rmse_deg')} | {_fmt(mm, 'forearm_pronation_rmse_deg')} | "
                f"{_fmt(mm, 'elbow_flexion_r')} | {_fmt(mm, 'forearm_pronation_r')} | "
                f"{_fmt(mm, 'reaching_error_cm')} |"
            )
    return lines


def _recorded(results: dict[str, BenchmarkResult], key: str) -> list:
    """The distinct values of ``config[key]`` over the records, in order."""
    got = [r.config.get(key) for r in results.values()]
    return [v for i, v in enumerate(got) if v is not None and v not in got[:i]]


def _one(values: list, what: str) -> str:
    return str(values[0]) if len(values) == 1 else f"{what} {', '.join(map(str, values))} (records differ)"


def _sample_rate_hz(data: BenchData) -> float | None:
    dts = [np.median(np.diff(np.asarray(e.channels[TIME]))) for e in data.real if len(e.channels[TIME]) > 1]
    return float(1.0 / np.median(dts)) if dts else None


def _hop_note(results: dict[str, BenchmarkResult], windows: list) -> str:
    """How the CNN-LSTM was scored, from the settings its records were made with."""
    hops = sorted(
        {
            int((r.config.get("settings") or {}).get("predict_hop", 1))
            for r in results.values()
            if r.model == BEST_MODEL
        }
    )
    if hops in ([], [1]) or len(hops) > 1 or len(windows) != 1:
        return ""
    hop, window = hops[0], int(windows[0])
    return (
        f" The CNN-LSTM is scored with a hop of {hop}: its network runs on one window every {hop} samples "
        "and each sample's prediction is read at its own step inside that window, so it sees "
        f"{window - hop + 1} to {window} samples (`bench/bench_cnn_lstm_scoring.py` compares that with one "
        "window per sample; its last output is in `bench/results/cnn_lstm_scoring.txt`)."
    )


def _twin_lines(refs: list[DatasetRef], manifests: dict[str, DatasetManifest], make: str) -> list[str]:
    """What the twins the records used are, from their manifests (the generator's own description, variation
    and provenance); only how many there are when the store lacks those versions (``make`` makes them)."""
    if not refs:
        return []
    head = f"- Synthetic twins (the {len(refs)} `reaching-ue-adl-<subject>` above)"
    found = [manifests[str(r)] for r in refs if str(r) in manifests]
    if not found:
        return [
            head + ": their manifests are not in this store, so what they are made of is not described here "
            f"(`{make}` makes them; then re-render).",
            "",
        ]
    one = found[0]
    text = (
        head + f", made by `{one.provenance.command}` (for {one.dataset_id}@{one.version}; one run per "
        f'subject). Its manifest says: "{one.description}"'
    )
    starts = [(m.variation_mapping().get("geometry") or {}).get("start_m") for m in found]
    starts = np.array([x for x in starts if x is not None], dtype=float)
    if starts.size:
        ahead, below = np.median(starts[:, 0]), -np.median(starts[:, 2])
        text += (
            f" Their start puts the fingertip {ahead:.2f} m ahead of the shoulder and {100 * below:.0f} cm "
            f"below it (median of `variation.geometry.start_m` over {len(starts)} twin(s))."
        )
    tracking: dict[str, list[float]] = defaultdict(list)
    for m in found:
        for task, cm in (m.variation_mapping().get("final_tracking_error_cm") or {}).items():
            tracking[task].append(float(cm))
    if tracking:
        text += (
            " Final tracking error (median over the twins): "
            + ", ".join(f"{np.median(v):.1f} cm ({task})" for task, v in sorted(tracking.items()))
            + "."
        )
    sources = {e.source for m in found for e in m.episodes}
    if sources == {"synthetic"}:
        text += " Every episode of theirs is synthetic: the drl scenario never trains on a human angle."
    return [text, ""]


def _data_lines(results: dict[str, BenchmarkResult], data: BenchData) -> list[str]:
    """The exact dataset versions the records name, and what the synthetic ones are (from their manifests)."""
    refs = {str(r): r for rec in results.values() for r in rec.train_data + rec.test_data}
    twins = [r for k, r in sorted(refs.items()) if r.dataset_id.startswith(TWIN_PREFIX)]
    others = [k for k, r in sorted(refs.items()) if r not in twins]
    manifests = manifests_of(list(refs.values()))
    twin_versions = ", ".join(sorted({r.version for r in twins}))
    listed = others + ([f"{len(twins)} twins `reaching-ue-adl-<subject>` @ {twin_versions}"] if twins else [])
    lines = [f"- Dataset versions the records were made with: {', '.join(listed)}.", ""] if listed else []
    lines += _twin_lines(twins, manifests, data.twins_command)
    for k in others:
        if k in manifests and k != str(data.real_ref):
            m = manifests[k]
            lines += [f"- {k}: {m.description.rstrip('.')} (made by `{m.provenance.command}`).", ""]
    return lines


def render(
    out: Path,
    results: dict[str, BenchmarkResult],
    skipped: dict[str, str],
    failed: dict[str, str],
    data: BenchData,
    cfg: Any,
) -> Path:
    """Write ``<out>/README.md`` and ``<out>/figures/*.png``."""
    import matplotlib

    matplotlib.use("Agg")
    out = Path(out)
    by = _by(results)
    refs = [r for r in cfg.references if any(k[2] == r for k in by)]
    quick = any(_recorded(results, "quick")) or cfg.quick
    lines = [
        "# Elbow-from-shoulder benchmark: leaderboard",
        "",
        (
            f"Generated by `python -m motionsets.bench.leaderboard{' --quick' if quick else ''}` "
            f"from {len(results)} result record(s) in `results/` (one JSON per scenario x model x reference, "
            "schema `BenchmarkResult`). Do not edit by hand."
        ),
        "",
    ]
    n_sub = len(data.subjects)
    rate = _sample_rate_hz(data)
    hz = f"{rate:.0f} Hz" if rate else "unknown rate"
    seeds = [r.seeds for r in results.values()]
    seeds = [v for i, v in enumerate(seeds) if v not in seeds[:i]] or [cfg.seeds]
    windows = _recorded(results, "window") or [cfg.window]
    seconds = f" ({windows[0] / rate:.1f} s at {hz})" if rate and len(windows) == 1 else ""
    sign = {k: v for w in _recorded(results, "sign_corrected") for k, v in w.items()} or data.sign_corrected
    lines += [
        "## What was run (the study's protocol, adapted)",
        "",
        (
            f"- Real data: {data.real_ref}, {len(data.real)} right-arm trials of tasks "
            f"{' and '.join(REAL_TASKS)} from {n_sub} subject(s) ({', '.join(data.subjects)}), {hz}, onset to offset; "
            f"angles converted to the simulator's convention ({SIM_CONVENTION})."
        ),
        (
            f"- Seeds: {_one(seeds, 'seeds')}; window {_one(windows, 'windows')} samples{seconds} of the 3 "
            "shoulder angles -> the 2 elbow angles at the window's last sample; every sample of every test trial "
            "is scored." + _hop_note(results, windows)
        ),
        (
            "- RMSE is the mean of the per-joint RMSEs (elbow flexion, forearm pronation), averaged per test "
            "subject over seeds, then over subjects; ± is the std over subjects, (…) the std over seeds. "
            "r is Pearson's per joint. The reaching error is the distance between the fingertips computed "
            "by forward kinematics from the measured shoulder + predicted elbow and measured shoulder + "
            "measured elbow, at the end of each reach, with the subject's upper-arm and forearm lengths "
            f"(ADLinfo.xlsx) and a hand of {HAND_PER_HEIGHT} x height."
        ),
        (
            "- Two angle references: **absolute** angles, and angles **referenced to movement onset** (inputs and "
            "outputs minus their value at the trial's first sample: a prosthesis knows its own elbow angle "
            "when a reach starts; the reaching error adds the measured onset elbow angle back)."
        ),
        "",
    ]
    if sign:
        lines += [
            (
                f"- Sign anomalies: {', '.join(f'{s} ({c})' for s, c in sign.items())} read with "
                "the opposite sign to every other subject; the importer negates them (its default, "
                "`anomalies='correct'`) and the benchmark uses the corrected angles, keeping the subject in "
                "training and test."
            ),
            "",
        ]
    lines += _data_lines(results, data)
    lines += ["| scenario | what | ", "| --- | --- |"]
    lines += [f"| {s} | {d} |" for s, d in SCENARIOS.items()]
    other_task = [t for t in REAL_TASKS if t != SPARSE_TASK]
    lines += [
        "",
        (
            "Human-Sparse mirrors the study's sparse model (targets 1,3,5,7 of 8): one subject, one trial of "
            f"one task ({SPARSE_TASK}; its trial 2 is the validation part), tested on each other subject; Hybrid "
            "adds that subject's synthetic twin for the task left out "
            f"({', '.join(other_task)}). "
            "Human-Avg is leave one subject out: trials 1-4 of the other subjects train, their trial 5 "
            "validates (early stopping), every trial of the left-out subject tests."
        ),
        "",
    ]
    for n in data.notes:
        lines.append(f"- note: {n}")
    if results:
        total = sum(r.duration_s for r in results.values())
        lines.append(
            f"- compute: the {len(results)} records' jobs took {total / 60:.1f} min in all (the sum of "
            "their `duration_s`, i.e. a run from scratch)"
        )
    if skipped:
        lines += ["", "## Skipped", ""] + [f"- {v}" for v in skipped.values()]  # each names its scenario
    ran = {k[0] for k in by}
    not_run = [s for s in cfg.scenarios if s not in ran and s not in skipped and s not in failed]
    if not_run:
        lines += ["", f"Not run (no record in `results/`): {', '.join(not_run)}."]
    missing = [
        (s, m, r) for s in sorted(ran) for m in cfg.models for r in cfg.references if (s, m, r) not in by
    ]
    if missing:
        lines += [
            "",
            "Combinations without a record (not run): "
            + ", ".join(f"{s}/{m}/{r}" for s, m, r in missing)
            + ".",
        ]
    if failed:
        lines += ["", "## Failed", ""] + [f"- **{k}**: {v}" for k, v in failed.items()]
    for ref in refs:
        lines += ["", f"## Results, {ref} angles", "", *_table(by, ref)]
    # headline comparisons
    lines += ["", "## Headline comparisons (CNN-LSTM)", ""]
    for ref in refs:
        ha, drl = by.get(("human-avg", BEST_MODEL, ref)), by.get(("drl", BEST_MODEL, ref))
        if ha and drl:
            a, b = _rmse(ha), _rmse(drl)
            study_a, study_b = STUDY_RMSE_DEG["human-avg"], STUDY_RMSE_DEG["drl"]
            lines.append(
                f"- {ref}: DRL-Model / Human-Avg-Model RMSE = {b:.2f} / {a:.2f} = **{b / a:.2f}** "
                f"(study: {study_b:.2f} / {study_a:.2f} = {study_b / study_a:.2f})"
            )
        hall = by.get(("hybrid-all", BEST_MODEL, ref))
        if ha and hall:
            a, b = _rmse(ha), _rmse(hall)
            lines.append(
                f"- {ref}: Hybrid-all (human-avg + twins) / Human-Avg-Model RMSE = {b:.2f} / {a:.2f} = "
                f"**{b / a:.2f}** (below 1 would mean the twins help even when real data is plentiful)"
            )
        sp, hy = by.get(("human-sparse", BEST_MODEL, ref)), by.get(("hybrid", BEST_MODEL, ref))
        if sp and hy:
            a, b = _per_key(sp.metrics, "elbow_rmse_deg"), _per_key(hy.metrics, "elbow_rmse_deg")
            common = sorted(set(a) & set(b))
            lines += [
                "",
                (
                    f"Hybrid vs Human-Sparse per training subject ({ref}; RMSE averaged over the other "
                    "subjects):"
                ),
                "",
                "| subject | Human-Sparse | Hybrid | improvement |",
                "| --- | --- | --- | --- |",
            ]
            for s in common:
                lines.append(f"| {s} | {a[s]:.2f} | {b[s]:.2f} | {100 * (a[s] - b[s]) / a[s]:+.1f}% |")
            imp = [100 * (a[s] - b[s]) / a[s] for s in common]
            if imp:
                lines.append(
                    f"| mean | {np.mean([a[s] for s in common]):.2f} | {np.mean([b[s] for s in common]):.2f} "
                    f"| {np.mean(imp):+.1f}% ({sum(i > 0 for i in imp)}/{len(imp)} better) |"
                )
    # figures
    figs, kept = [], []
    fig_dir = out / "figures"
    for ref in refs:
        for name, fn, args in (
            (f"fig8_per_subject_rmse_{ref}.png", _fig_per_subject, (by, ref, data.sign_corrected)),
            (f"fig10_cross_subject_box_{ref}.png", _fig_cross_subject, (by, ref)),
            (f"fig7_curves_{ref}.png", _fig_curves, (out, by, ref)),
            (f"fig9_polar_reaching_error_{ref}.png", _fig_polar, (out, by, ref)),
        ):
            try:
                if fn(*args, fig_dir / name):
                    figs.append(name)
                elif (
                    name.startswith(CACHE_FIGURES)
                    and not (out / "cache").is_dir()
                    and (fig_dir / name).is_file()
                ):
                    kept.append(name)  # a render without the (uncommitted) predictions keeps the run's figure
                    figs.append(name)
            except Exception as err:
                lines.append(f"- figure {name} failed: {type(err).__name__}: {err}")
    if figs:
        lines += ["", "## Figures", ""] + [f"![{f}](figures/{f})" for f in figs]
    if kept:
        lines += [
            "",
            (
                f"{', '.join(kept)}: drawn by the run that made the records, from its predictions in "
                "`cache/`, which is not here to redraw them."
            ),
        ]
    text = "\n".join(lines) + "\n"
    path = out / "README.md"
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, path)
    return path
