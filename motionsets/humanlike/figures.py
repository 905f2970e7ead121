"""The report's figures: correlations (the study's Figure 6), mean joint curves, speed profiles and kinematic
signatures, one PNG each.

Matplotlib is imported inside :func:`draw_figures`: it is slow to import and only the figures need it."""

from __future__ import annotations

import contextlib
import os
from pathlib import Path

import numpy as np

from motionsets import kinematics as kin
from motionsets.humanlike.curves import time_normalise
from motionsets.humanlike.models import HumanlikeReport
from motionsets.humanlike.segmentation import Movement

_LABELS = {
    "shoulder_flexion_deg": "shoulder flexion",
    "shoulder_abduction_deg": "shoulder (horiz.) abduction",
    "shoulder_rotation_deg": "shoulder rotation",
    "elbow_flexion_deg": "elbow flexion",
    "forearm_pronation_deg": "forearm pronation",
}


def draw_figures(
    report: HumanlikeReport,
    curves: dict[tuple[str, str], dict[str, np.ndarray]],
    syn_curves: dict[tuple[str, str], list[np.ndarray]],
    real: list[Movement],
    syn: list[Movement],
    out: Path,
) -> list[str]:
    """Draw the four figures into ``out``; returns their file names."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    pct = np.linspace(0, 100, report.n_points)
    # each figure is saved and closed before the next is drawn: one open figure at a time
    return [
        _save(plt, _correlation_figure(plt, report), out / "fig6_correlation.png"),
        _save(plt, _curve_figure(plt, report, curves, syn_curves, pct), out / "joint_curves.png"),
        _save(plt, _speed_figure(plt, report, real, syn, pct), out / "speed_profiles.png"),
        _save(plt, _signature_figure(plt, report, real, syn), out / "kinematic_signatures.png"),
    ]


def _correlation_figure(plt, report: HumanlikeReport):
    """r per joint, real subjects (dots + median bar) and synthetic (red diamond), one panel per task."""
    tasks, joints = report.tasks, report.joints
    fig, axes = plt.subplots(1, len(tasks), figsize=(5.5 * len(tasks), 4.2), squeeze=False, sharey=True)
    for ax, t in zip(axes[0], tasks, strict=True):
        for k, j in enumerate(joints):
            try:
                c = report.correlation(t, j)
            except KeyError:
                continue
            rs = np.array(list(c.real_subject_r.values()))
            ax.scatter(
                np.full(len(rs), k) + np.linspace(-0.15, 0.15, len(rs)),
                rs,
                s=14,
                color="0.45",
                label="real subjects (LOSO)" if k == 0 else None,
            )
            ax.hlines(
                c.real_median_r, k - 0.25, k + 0.25, color="k", lw=2, label="real median" if k == 0 else None
            )
            if c.synthetic_r is not None:
                ax.scatter(
                    [k + 0.3],
                    [c.synthetic_r],
                    marker="D",
                    s=50,
                    color="tab:red",
                    label="synthetic" if k == 0 else None,
                )
        ax.set_xticks(
            range(len(joints)), [_LABELS.get(j, j) for j in joints], rotation=30, ha="right", fontsize=8
        )
        ax.set_title(t)
        ax.axhline(0, color="0.8", lw=0.8)
        ax.set_ylim(-1.05, 1.05)
        ax.grid(axis="y", alpha=0.3)
    axes[0][0].set_ylabel("Pearson r vs average real curve")
    axes[0][0].legend(fontsize=7, loc="lower left")
    fig.suptitle(
        f"Joint-curve correlation (cf. study Fig. 6): {report.real_dataset}"
        + (f" vs {report.synthetic_dataset}" if report.synthetic_dataset else ""),
        fontsize=10,
    )
    fig.tight_layout()
    return fig


def _curve_figure(plt, report: HumanlikeReport, curves, syn_curves, pct: np.ndarray):
    """Each subject's mean curve, the real average and the synthetic mean, per (task, joint)."""
    tasks, joints = report.tasks, report.joints
    fig, axes = plt.subplots(
        len(tasks), len(joints), figsize=(3.1 * len(joints), 2.6 * len(tasks)), squeeze=False
    )
    for a, t in enumerate(tasks):
        for b, j in enumerate(joints):
            ax = axes[a][b]
            subj = curves.get((t, j), {})
            for c in subj.values():
                ax.plot(pct, c, color="0.7", lw=0.8)
            if subj:
                ax.plot(pct, np.mean(list(subj.values()), axis=0), color="k", lw=2, label="real average")
            if syn_curves.get((t, j)):
                ax.plot(pct, np.mean(syn_curves[(t, j)], axis=0), color="tab:red", lw=2, label="synthetic")
            ax.set_title(f"{t}: {_LABELS.get(j, j)}", fontsize=8)
            ax.tick_params(labelsize=7)
            if a == len(tasks) - 1:
                ax.set_xlabel("% movement", fontsize=8)
            if b == 0:
                ax.set_ylabel(f"deg ({report.angle_convention})", fontsize=7)
    axes[0][0].legend(fontsize=7)
    fig.tight_layout()
    return fig


def _speed_figure(plt, report: HumanlikeReport, real: list[Movement], syn: list[Movement], pct: np.ndarray):
    """Mean (+- SD) speed profile normalised to its peak, real and synthetic, against minimum jerk."""
    tasks, n_points = report.tasks, report.n_points
    fig, axes = plt.subplots(1, len(tasks), figsize=(4.5 * len(tasks), 3.4), squeeze=False, sharey=True)
    mj = kin.minimum_jerk_speed(1.0, 1.0, n_points)
    for ax, t in zip(axes[0], tasks, strict=True):
        for src, moves, color in (("real", real, "k"), ("synthetic", syn, "tab:red")):
            prof = [time_normalise(m.speed / m.speed.max(), n_points) for m in moves if m.task == t]
            if not prof:
                continue
            mean, sd = np.mean(prof, axis=0), np.std(prof, axis=0)
            ax.plot(pct, mean, color=color, lw=2, label=f"{src} (n={len(prof)})")
            ax.fill_between(pct, mean - sd, mean + sd, color=color, alpha=0.15)
        ax.plot(pct, mj / mj.max(), color="tab:blue", ls="--", label="minimum jerk")
        ax.set_title(f"{t}: fingertip speed")
        ax.set_xlabel("% movement")
    axes[0][0].set_ylabel("speed / peak")
    axes[0][0].legend(fontsize=7)
    fig.tight_layout()
    return fig


def _signature_figure(plt, report: HumanlikeReport, real: list[Movement], syn: list[Movement]):
    """Box plots of SPARC, straightness, duration and peak speed per task, the minimum-jerk value as a line."""
    tasks = report.tasks
    metrics = [
        ("SPARC", lambda m: kin.sparc(m.speed, m.fs)),
        ("straightness", lambda m: kin.path_straightness(m.fingertip) if m.fingertip is not None else np.nan),
        ("duration (s)", lambda m: kin.duration(m.speed, m.fs)),
        ("peak speed (m/s)", lambda m: kin.peak_speed(m.speed)),
    ]
    fig, axes = plt.subplots(
        len(tasks), len(metrics), figsize=(3.2 * len(metrics), 2.8 * len(tasks)), squeeze=False
    )
    for a, t in enumerate(tasks):
        mj_sig = next(s for s in report.signatures if s.task == t and s.source == "minimum_jerk")
        mj_vals = [
            mj_sig.sparc_median,
            mj_sig.straightness_median,
            mj_sig.duration_s_median,
            mj_sig.peak_speed_m_s_median,
        ]
        for b, (label, fn) in enumerate(metrics):
            ax = axes[a][b]
            data, labels = [], []
            for src, moves in (("real", real), ("synthetic", syn)):
                vals = []
                for m in moves:
                    if m.task != t:
                        continue
                    with contextlib.suppress(ValueError):  # a path that does not move has no straightness
                        vals.append(fn(m))
                vals = [v for v in vals if np.isfinite(v)]
                if vals:
                    data.append(vals)
                    labels.append(src)
            if data:
                ax.boxplot(data, tick_labels=labels)
            else:
                ax.text(
                    0.5, 0.5, "not available", ha="center", va="center", transform=ax.transAxes, fontsize=8
                )
            if mj_vals[b] is not None:
                ax.axhline(mj_vals[b], color="tab:blue", ls="--", lw=1, label="minimum jerk")
            ax.set_title(f"{t}: {label}", fontsize=8)
            ax.tick_params(labelsize=7)
    axes[0][0].legend(fontsize=7)
    fig.tight_layout()
    return fig


def _save(plt, fig, path: Path) -> str:
    """Save ``fig`` to a temporary name beside ``path`` and rename it (a reader never sees half a PNG)."""
    tmp = path.with_name(f".{path.stem}.tmp.png")
    fig.savefig(tmp, dpi=110)
    plt.close(fig)
    os.replace(tmp, path)
    return path.name
