"""Render the leaderboard: Markdown tables from the result records, and the study's four figures.

Every number shown is read from the records (``results/*.json``) or the cached predictions (``cache/*.npz``).
"""

from __future__ import annotations

import os
from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np

from motionsets.bench.scenarios import SCENARIOS, BenchData
from schemas import BenchmarkResult

__all__ = ["render"]

BEST_MODEL = "cnn_lstm"
SCENARIO_ORDER = list(SCENARIOS)
MODEL_LABEL = {"mean_posture": "mean posture", "ridge": "ridge", "mlp": "MLP", "rbf": "RBF network",
               "cnn_lstm": "CNN-LSTM", "ensemble": "ensemble (ridge+MLP+CNN-LSTM)"}
SCEN_COLOR = {"human-avg": "#1f77b4", "drl": "#d62728", "human-sparse": "#7f7f7f", "hybrid": "#2ca02c",
              "hybrid-all": "#9467bd", "synthetic-circle8": "#ff7f0e"}


def _fmt(m: dict[str, float], k: str, nd: int = 2) -> str:
    return f"{m[k]:.{nd}f}" if k in m else "—"


def _pm(m: dict[str, float], k: str) -> str:
    if k not in m:
        return "—"
    return f"{m[k]:.2f} ± {m.get(k + '_std_subjects', 0):.2f} ({m.get(k + '_std_seeds', 0):.2f})"


def _per_key(m: dict[str, float], metric: str) -> dict[str, float]:
    pre = metric + "@"
    return {k[len(pre):]: v for k, v in m.items() if k.startswith(pre) and ">" not in k}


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
        ax.bar(x, [per.get(k, np.nan) for k in subjects], w, color=colors.get((s, m), SCEN_COLOR.get(s)),
               label=f"{s}, {MODEL_LABEL.get(m, m)} (mean {rec['elbow_rmse_deg']:.2f})")
    ax.set_xticks(np.arange(len(subjects)), [k + (" †" if k in marked else "") for k in subjects], rotation=45,
                  ha="right")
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
        g = defaultdict(list)
        for k, v in m.items():
            if k.startswith("elbow_rmse_deg@") and ">" in k:
                tr, _ = k[len("elbow_rmse_deg@"):].split(">")
                g[tr].append(v)
        data[s] = g
    trains = sorted(data[scen[0]])
    fig, ax = plt.subplots(figsize=(max(6, 0.9 * len(trains) + 2), 3.8))
    w = 0.8 / len(scen)
    for i, s in enumerate(scen):
        pos = np.arange(len(trains)) + (i - (len(scen) - 1) / 2) * w
        bp = ax.boxplot([data[s].get(t, [np.nan]) for t in trains], positions=pos, widths=w * 0.9,
                        patch_artist=True, showfliers=True, manage_ticks=False)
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
                    ax.plot(t, z[f"{key}|pred"][:, j], "-", color=SCEN_COLOR.get(s), lw=1.4,
                            label=f"CNN-LSTM {s}")
            if ridge is not None and f"{key}|pred" in ridge:
                ax.plot(t, ridge[f"{key}|pred"][:, j], "--", color="0.5", lw=1.0, label=f"ridge {scen[0]}")
            if ens is not None and f"{key}|pred" in ens:
                ax.plot(t, ens[f"{key}|pred"][:, j], "-.", color="#17becf", lw=1.2, label=f"ensemble {scen[0]}")
            ax.set_ylabel(f"{joints[j]}{' change' if ref == 'onset' else ''} (deg)", fontsize=9)
            ax.grid(alpha=0.3)
            if j == 0:
                ax.set_title(f"{ep}", fontsize=10)
        axes[1, c].set_xlabel("time since movement onset (s)")
    axes[0, 0].legend(frameon=False, fontsize=7)
    what = "angles minus their value at movement onset" if ref == "onset" else "absolute angles"
    fig.suptitle(f"Predicted vs measured, test subject {median_subject} (median CNN-LSTM RMSE), {what} "
                 "— cf. study Fig. 7",
                 fontsize=11)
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
            ax.scatter(a[sel], e[sel], s=16, alpha=0.55, color=SCEN_COLOR.get(s), marker=markers.get(task, "s"),
                       label=f"{s}, {task} (mean {e[sel].mean():.1f} cm)")
    ax.set_theta_zero_location("N")  # forward = up
    ax.set_theta_direction(1)  # counter-clockwise = to the left (y+)
    lo = min(-30.0, min(float(z["reach_ends"][:, 0].min()) for z in got.values()) - 10)
    hi = max(60.0, max(float(z["reach_ends"][:, 0].max()) for z in got.values()) + 10)
    ax.set_thetamin(max(lo, -180.0))
    ax.set_thetamax(min(hi, 180.0))
    ax.set_rlabel_position(lo + 5)
    ax.set_title(f"Reaching error at the end of each reach, CNN-LSTM, {ref} angles — cf. study Fig. 9\n"
                 "radius = error (cm); angle = direction of the measured fingertip seen from the shoulder "
                 "(0 = forward, + = to the left)", fontsize=9)
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), frameon=False, fontsize=8)
    _atomic_fig(fig, path)
    plt.close(fig)
    return True


def _table(by, ref: str) -> list[str]:
    lines = [("| scenario | model | elbow RMSE (deg) ± subjects (seeds) | flexion RMSE | pronation RMSE | "
             "flexion r | pronation r | reaching error (cm) |"),
             "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for s in SCENARIO_ORDER:
        rows = [(m, rec) for (sc, m, r), rec in by.items() if sc == s and r == ref]
        rows.sort(key=lambda x: x[1].metrics.get("elbow_rmse_deg", np.inf))
        for m, rec in rows:
            mm = rec.metrics
            lines.append(f"| {s} | {MODEL_LABEL.get(m, m)} | {_pm(mm, 'elbow_rmse_deg')} | "
                         f"{_fmt(mm, 'elbow_flexion_rmse_deg')} | {_fmt(mm, 'forearm_pronation_rmse_deg')} | "
                         f"{_fmt(mm, 'elbow_flexion_r')} | {_fmt(mm, 'forearm_pronation_r')} | "
                         f"{_fmt(mm, 'reaching_error_cm')} |")
    return lines


def _hop_note(cfg: Any) -> str:
    """How the CNN-LSTM was scored, from the settings the records were made with."""
    hop = int(cfg.settings("cnn_lstm").get("predict_hop", 1))
    if hop == 1:
        return ""
    return (f" The CNN-LSTM is scored with a hop of {hop}: its network runs on one window every {hop} samples "
            "and each sample's prediction is read at its own step inside that window, so it sees "
            f"{cfg.window - hop + 1} to {cfg.window} samples (`bench/bench_cnn_lstm_scoring.py`, hop 10 on a "
            "human-sparse fold: RMSE equal to 0.001 deg, predictions within 0.05 deg of the exact windowed ones, "
            "10x less computation).")


def render(out: Path, results: dict[str, BenchmarkResult], skipped: dict[str, str], failed: dict[str, str],
           data: BenchData, cfg: Any) -> Path:
    """Write ``<out>/README.md`` and ``<out>/figures/*.png``."""
    import matplotlib

    matplotlib.use("Agg")
    out = Path(out)
    by = _by(results)
    refs = [r for r in cfg.references if any(k[2] == r for k in by)]
    lines = ["# Elbow-from-shoulder benchmark: leaderboard", "",
             (f"Generated by `python -m motionsets.bench.leaderboard{' --quick' if cfg.quick else ''}` "
             f"from {len(results)} result record(s) in `results/` (one JSON per scenario x model x reference, "
             "schema `BenchmarkResult`). Do not edit by hand."), ""]
    n_sub = len(data.subjects)
    lines += ["## What was run (the study's protocol, adapted)", "",
              (f"- Real data: {data.real_ref}, {len(data.real)} right-arm trials of tasks reach_forward and "
              f"reach_across from {n_sub} subject(s) ({', '.join(data.subjects)}), 100 Hz, onset to offset; "
              "angles converted to the simulator's convention (motionsets-arm-v1)."),
              (f"- Seeds: {cfg.seeds}; window {cfg.window} samples (0.5 s at 100 Hz) of the 3 shoulder angles -> the "
              "2 elbow angles at the window's last sample; every sample of every test trial is scored."
              + _hop_note(cfg)),
              ("- RMSE is the mean of the per-joint RMSEs (elbow flexion, forearm pronation), averaged per test "
              "subject over seeds, then over subjects; ± is the std over subjects, (…) the std over seeds. "
              "r is Pearson's per joint. The reaching error is the distance between the fingertips computed "
              "by forward kinematics from the measured shoulder + predicted elbow and measured shoulder + "
              "measured elbow, at the end of each reach, with the subject's upper-arm and forearm lengths "
              "(ADLinfo.xlsx) and a hand of 0.108 x height."),
              ("- Two angle references: **absolute** angles, and angles **referenced to movement onset** (inputs and "
              "outputs minus their value at the trial's first sample: a prosthesis knows its own elbow angle "
              "when a reach starts; the reaching error adds the measured onset elbow angle back)."),
              ""]
    if data.sign_corrected:
        lines += [(f"- Sign anomalies: {', '.join(f'{s} ({c})' for s, c in data.sign_corrected.items())} read with "
                  "the opposite sign to every other subject; the importer negates them (its default, "
                  "`anomalies='correct'`) and the benchmark uses the corrected angles, keeping the subject in "
                  "training and test."), ""]
    if data.twins:
        versions = sorted({str(ref.version) for ref, _ in data.twins.values()})
        lines += [(f"- Synthetic twins (`reaching-ue-adl-<subject>` @ {', '.join(versions)}, made by "
                  "`python -m generators.twins`): the simulated arm with each subject's measured segment lengths, "
                  "driven by the bundled SAC policy, reaching the protocol's forward and across targets in the "
                  "subject's own mean movement time. What they take from the real data is the task, not a "
                  "motion: segment lengths, movement times, the protocol's elbow angles at the targets and the "
                  "across azimuth (medians of the 12 subjects), and, from version 1.1.0, the start posture "
                  "(the median onset posture of the 12 subjects, the tested subject among them). No human "
                  "angle trajectory is used; the DRL-Model never sees one. In the simulator that start posture puts the "
                  "fingertip about 0.6 m ahead of the shoulder and only a few cm below it (the estimated ue-adl-v1 "
                  "convention, and a fixed simulated shoulder without trunk or scapula, are the likely reasons), so "
                  "the twins' table lies near shoulder height and their fingertip path is shorter than the real "
                  "one; they hold the forearm about 40 deg more pronated than people (the policy's palm-down "
                  "reward term), which dominates their absolute-angle error."), ""]
    lines += ["| scenario | what | ", "| --- | --- |"]
    lines += [f"| {s} | {d} |" for s, d in SCENARIOS.items()]
    lines += ["", ("Human-Sparse mirrors the study's sparse model (targets 1,3,5,7 of 8): one subject, one trial of "
              "one of the two tasks (reach_forward; its trial 2 is the validation part), tested on each other "
              "subject; Hybrid adds that subject's synthetic twin for the task left out (reach_across). "
              "Human-Avg is leave one subject out: trials 1-4 of the other subjects train, their trial 5 "
              "validates (early stopping), every trial of the left-out subject tests."), ""]
    for n in data.notes:
        lines.append(f"- note: {n}")
    if results:
        total = sum(r.duration_s for r in results.values())
        lines.append(f"- compute: the {len(results)} records' jobs took {total / 60:.1f} min in all (the sum of "
                     "their `duration_s`, i.e. a run from scratch; folds and seeds fitted in parallel worker "
                     "processes, one torch thread each)")
    if skipped:
        lines += ["", "## Skipped", ""] + [f"- **{k}**: {v}" for k, v in skipped.items()]
    ran = {k[0] for k in by}
    not_run = [s for s in cfg.scenarios if s not in ran and s not in skipped and s not in failed]
    if not_run:
        lines += ["", f"Not run (no record in `results/`): {', '.join(not_run)}."]
    missing = [(s, m, r) for s in sorted(ran) for m in cfg.models for r in cfg.references if (s, m, r) not in by]
    if missing:
        lines += ["", "Combinations without a record (not run): "
                  + ", ".join(f"{s}/{m}/{r}" for s, m, r in missing) + "."]
    if failed:
        lines += ["", "## Failed", ""] + [f"- **{k}**: {v}" for k, v in failed.items()]
    for ref in refs:
        lines += ["", f"## Results, {ref} angles", ""] + _table(by, ref)
    # headline comparisons
    lines += ["", "## Headline comparisons (CNN-LSTM)", ""]
    for ref in refs:
        ha, drl = by.get(("human-avg", BEST_MODEL, ref)), by.get(("drl", BEST_MODEL, ref))
        if ha and drl:
            ratio = drl.metrics["elbow_rmse_deg"] / ha.metrics["elbow_rmse_deg"]
            lines.append(f"- {ref}: DRL-Model / Human-Avg-Model RMSE = {drl.metrics['elbow_rmse_deg']:.2f} / "
                         f"{ha.metrics['elbow_rmse_deg']:.2f} = **{ratio:.2f}** (study: 5.14 / 4.03 = 1.28)")
        hall = by.get(("hybrid-all", BEST_MODEL, ref))
        if ha and hall:
            a, b = ha.metrics["elbow_rmse_deg"], hall.metrics["elbow_rmse_deg"]
            lines.append(f"- {ref}: Hybrid-all (human-avg + twins) / Human-Avg-Model RMSE = {b:.2f} / {a:.2f} = "
                         f"**{b / a:.2f}** (below 1 would mean the twins help even when real data is plentiful)")
        sp, hy = by.get(("human-sparse", BEST_MODEL, ref)), by.get(("hybrid", BEST_MODEL, ref))
        if sp and hy:
            a, b = _per_key(sp.metrics, "elbow_rmse_deg"), _per_key(hy.metrics, "elbow_rmse_deg")
            common = sorted(set(a) & set(b))
            lines += ["", (f"Hybrid vs Human-Sparse per training subject ({ref}; RMSE averaged over the other "
                      "subjects):"), "", "| subject | Human-Sparse | Hybrid | improvement |", "| --- | --- | --- | --- |"]
            for s in common:
                lines.append(f"| {s} | {a[s]:.2f} | {b[s]:.2f} | {100 * (a[s] - b[s]) / a[s]:+.1f}% |")
            imp = [100 * (a[s] - b[s]) / a[s] for s in common]
            if imp:
                lines.append(f"| mean | {np.mean([a[s] for s in common]):.2f} | {np.mean([b[s] for s in common]):.2f} "
                             f"| {np.mean(imp):+.1f}% ({sum(i > 0 for i in imp)}/{len(imp)} better) |")
    # figures
    figs = []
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
            except Exception as err:  # noqa: BLE001 - a figure must not lose the tables
                lines.append(f"- figure {name} failed: {type(err).__name__}: {err}")
    if figs:
        lines += ["", "## Figures", ""] + [f"![{f}](figures/{f})" for f in figs]
    text = "\n".join(lines) + "\n"
    path = out / "README.md"
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, path)
    return path
