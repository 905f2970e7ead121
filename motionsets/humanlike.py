"""Human-likeness report: how closely a dataset's motion resembles real human motion.

1. **Joint-curve correlation** (the study's Figure 6). Each movement's joint curve is time-normalised to
   ``n_points`` samples (onset = 0 %, offset = 100 %). For every real subject, the mean of its curves of a
   (task, joint) is correlated (Pearson r) with the average of the *other* subjects' means (leave that subject
   out); for the synthetic data, the mean synthetic curve is correlated with the average of all real subjects.
   Goal (issue 4): for each elbow joint and task, the synthetic r is at least the median real subject's r.
2. **Kinematic signatures** per movement: fingertip speed profile (bell-shaped), SPARC (Balasubramanian et al.
   2015), path straightness (path length / chord), duration and peak speed, each next to a minimum-jerk movement
   (Flash and Hogan 1985) of the same duration and distance.

Where the movements come from:
- real (``ue-adl``): a trial is one movement (trimmed onset to offset by the database). The speed profile, SPARC,
  duration and peak speed use the database's ``finger_speed`` ("Finger Velocity") column, x 0.1 to m/s (mm per
  frame; forward kinematics of the angles gives 0.06-0.11 m/s per unit across the conventions tried). The
  fingertip itself is not given. Forward kinematics of the angles (``real_fk=True``: angles converted from
  ``ue-adl-v1`` to the simulator's convention, :func:`motionsets.conventions.fingertip_position`, the subject's
  measured upper-arm and forearm lengths, a hand of 0.108 x height) is available but off by default: under
  the estimated convention its speed correlates with the measured finger speed only at r = 0.77 and its
  paths are curved (median straightness 1.5), so it does not locate the fingertip well enough to judge
  straightness. Real straightness is therefore not reported by default; the minimum-jerk reference uses the
  real movements' median duration and path length (the integral of the finger speed).
- synthetic: each ``phase == 1`` (out) run is a movement when a ``phase`` channel exists, else the whole
  episode; speed from ``fingertip_pos_m``. Synthetic angles are converted to the real dataset's convention
  before correlating. The task of a synthetic episode is its ``task`` when the real data has it, else
  ``extra["ue_adl_task"]``, else ``task_map[target_id]`` (default: :data:`DEFAULT_TASK_MAP` when the dataset's
  ``variation["layout"]`` is ``"ue-adl"``, none otherwise); episodes of no real task are left out.

``humanlike_report(real, synthetic, out_dir)`` writes ``humanlike.json`` and PNG figures into ``out_dir``;
``python -m motionsets.humanlike --real ue-adl --synthetic <id>`` does the same from the command line.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
from collections import defaultdict
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from motionsets import kinematics as kin
from motionsets.conventions import SIM_CONVENTION, convert, fingertip_position

__all__ = [
    "DEFAULT_JOINTS",
    "ELBOW_JOINTS",
    "HumanlikeConfig",
    "HumanlikeReport",
    "JointCorrelation",
    "KinematicSignature",
    "Movement",
    "humanlike_report",
    "main",
    "movements",
    "pearson",
    "run",
    "time_normalise",
]

DEFAULT_JOINTS: tuple[str, ...] = (
    "shoulder_flexion_deg",
    "shoulder_abduction_deg",
    "shoulder_rotation_deg",
    "elbow_flexion_deg",
    "forearm_pronation_deg",
)
ELBOW_JOINTS: tuple[str, ...] = ("elbow_flexion_deg", "forearm_pronation_deg")
DEFAULT_TASKS: tuple[str, ...] = ("reach_forward", "reach_across")
#: target_id -> task of the synthetic twins of the UE_ADL protocol (target 1 forward, 2 across).
DEFAULT_TASK_MAP: dict[int, str] = {1: "reach_forward", 2: "reach_across"}
#: 'Finger Velocity' units -> m/s, assuming mm per frame at 100 Hz (see motionsets.real.ue_adl).
FINGER_SPEED_TO_M_S = 0.1


# --- numbers ---------------------------------------------------------------------------------------------


def time_normalise(x: np.ndarray, n_points: int = 101) -> np.ndarray:
    """Resample ``x`` (T, ...) linearly onto ``n_points`` equally spaced samples from first to last frame."""
    x = np.asarray(x, dtype=float)
    if len(x) < 2:
        raise ValueError("time_normalise needs at least 2 samples")
    src = np.linspace(0.0, 1.0, len(x))
    dst = np.linspace(0.0, 1.0, n_points)
    flat = x.reshape(len(x), -1)
    out = np.stack([np.interp(dst, src, flat[:, j]) for j in range(flat.shape[1])], axis=1)
    return out.reshape((n_points,) + x.shape[1:])


def pearson(a: np.ndarray, b: np.ndarray) -> float:
    """Pearson correlation of two curves; NaN when either is constant."""
    a = np.asarray(a, dtype=float).ravel()
    b = np.asarray(b, dtype=float).ravel()
    da, db = a - a.mean(), b - b.mean()
    den = np.sqrt(np.sum(da**2) * np.sum(db**2))
    return float(np.sum(da * db) / den) if den > 0 else float("nan")


# --- movements -------------------------------------------------------------------------------------------


@dataclass
class Movement:
    """One movement (onset to offset) of one episode."""

    source: Literal["real", "synthetic"]
    task: str
    subject: str | None
    episode_id: str
    fs: float
    angles: dict[str, np.ndarray]  # in the real dataset's convention
    speed: np.ndarray  # m/s (real: finger_speed x FINGER_SPEED_TO_M_S)
    fingertip: np.ndarray | None  # (T, 3) m, shoulder-centred (real: from FK, estimated)


def _fs(time_s: np.ndarray) -> float:
    dt = np.median(np.diff(np.asarray(time_s, dtype=float)))
    return float(1.0 / dt)


def _synthetic_task(meta, real_tasks: set[str], task_map: Mapping[int, str]) -> str | None:
    if meta.task in real_tasks:
        return meta.task
    t = meta.extra.get("ue_adl_task") if meta.extra else None
    if isinstance(t, str):
        return t
    if meta.target_id is not None and meta.target_id in task_map:
        return task_map[meta.target_id]
    return None


def _runs(mask: np.ndarray, min_len: int) -> list[tuple[int, int]]:
    edges = np.diff(np.concatenate([[0], mask.astype(np.int8), [0]]))
    starts, stops = np.nonzero(edges == 1)[0], np.nonzero(edges == -1)[0]
    return [(int(a), int(b)) for a, b in zip(starts, stops) if b - a >= min_len]


def movements(
    ds,
    joints: Sequence[str] = DEFAULT_JOINTS,
    side: str | None = "right",
    to_convention: str | None = None,
    real_tasks: set[str] | None = None,
    task_map: Mapping[int, str] | None = None,
    real_fk: bool = False,
) -> list[Movement]:
    """The movements of a dataset (see the module doc), angles in ``to_convention`` (default: the dataset's);
    ``real_fk`` computes real fingertip paths by forward kinematics (an estimate, see the module doc)."""
    manifest = ds.manifest
    conv = manifest.angle_convention
    target_conv = to_convention or conv
    is_real = any(e.meta.source == "real" for e in ds.episodes)
    variation = manifest.variation if isinstance(manifest.variation, dict) else {}
    subjects = variation.get("subjects", {})
    if task_map is None:
        task_map = DEFAULT_TASK_MAP if str(variation.get("layout", "")).replace("_", "-") == "ue-adl" else {}
    view = ds.filter(side=side) if side is not None and is_real else ds
    out: list[Movement] = []
    for ep in view.episodes:
        meta = ep.meta
        ch = ep.channels
        if meta.source == "real":
            task = meta.task
            if real_tasks is not None and task not in real_tasks:
                continue
            spans = [(0, meta.n_frames)]
        else:
            task = _synthetic_task(meta, real_tasks or set(DEFAULT_TASKS), task_map)
            if task is None:
                continue
            spans = _runs(np.asarray(ch["phase"]) == 1, 5) if "phase" in ch else [(0, meta.n_frames)]
        fs = _fs(ch["time_s"])
        raw = {j: np.asarray(ch[j], dtype=float) for j in joints if j in ch}
        angles_all = convert(raw, conv, target_conv) if set(DEFAULT_JOINTS) <= set(raw) else raw
        for a, b in spans:
            if b - a < 5:
                continue
            angles = {j: np.asarray(angles_all[j])[a:b] for j in joints if j in angles_all}
            tip = None
            if "fingertip_pos_m" in ch:
                tip = np.asarray(ch["fingertip_pos_m"], dtype=float)[a:b]
                speed = kin.speed(tip, fs)
            elif "finger_speed" in ch:
                speed = np.asarray(ch["finger_speed"], dtype=float)[a:b] * FINGER_SPEED_TO_M_S
                info = subjects.get(meta.subject or "")
                if real_fk and info and set(DEFAULT_JOINTS) <= set(raw):
                    sim = convert(raw, conv, SIM_CONVENTION)
                    s = meta.side or "right"
                    tip = fingertip_position(
                        {k: np.asarray(v)[a:b] for k, v in sim.items()},
                        info[f"{s}_upper_arm_m"],
                        info[f"{s}_forearm_m"],
                        0.108 * info["height_m"],
                    )
            else:
                continue
            out.append(Movement(meta.source, task, meta.subject, meta.episode_id, fs, angles, speed, tip))
    return out


# --- report models ---------------------------------------------------------------------------------------


class JointCorrelation(BaseModel):
    """Figure 6 numbers of one (task, joint)."""

    model_config = ConfigDict(extra="forbid")

    task: str
    joint: str
    real_subject_r: dict[str, float] = Field(
        description="each real subject's mean curve vs the others' average"
    )
    real_median_r: float
    synthetic_r: float | None = Field(
        default=None, description="mean synthetic curve vs the all-subject average"
    )
    synthetic_episode_r_median: float | None = Field(default=None, description="median r of single movements")
    n_synthetic: int = 0
    meets_goal: bool | None = Field(default=None, description="synthetic_r >= real_median_r (elbow joints)")


class KinematicSignature(BaseModel):
    """Medians (and interquartile ranges) of the kinematic signatures of one (source, task)."""

    model_config = ConfigDict(extra="forbid")

    source: Literal["real", "synthetic", "minimum_jerk"]
    task: str
    n_movements: int
    sparc_median: float
    sparc_iqr: tuple[float, float]
    straightness_median: float | None
    straightness_iqr: tuple[float, float] | None
    duration_s_median: float
    peak_speed_m_s_median: float
    speed_profile_r_vs_minimum_jerk: float = Field(
        description="r of the mean normalised speed profile vs min-jerk"
    )
    note: str = ""


class HumanlikeReport(BaseModel):
    """Everything the report computed; written as ``humanlike.json``."""

    model_config = ConfigDict(extra="forbid")

    schema_version: str = "1.0"
    real_dataset: str
    synthetic_dataset: str | None
    angle_convention: str
    side: str | None
    n_points: int
    tasks: list[str]
    joints: list[str]
    correlations: list[JointCorrelation]
    signatures: list[KinematicSignature]
    goal_failures: list[str] = Field(
        default_factory=list, description="(task, elbow joint) where synthetic < median"
    )
    figures: list[str] = Field(default_factory=list)
    notes: list[str] = Field(default_factory=list)

    def correlation(self, task: str, joint: str) -> JointCorrelation:
        for c in self.correlations:
            if c.task == task and c.joint == joint:
                return c
        raise KeyError(f"no correlation for task {task!r}, joint {joint!r}")


def _iqr(x: Sequence[float]) -> tuple[float, float]:
    q = np.percentile(np.asarray(x, dtype=float), [25, 75])
    return (round(float(q[0]), 4), round(float(q[1]), 4))


def _signature(source, task, moves: list[Movement], n_points: int, note: str = "") -> KinematicSignature:
    sp = [kin.sparc(m.speed, m.fs) for m in moves]
    st = []
    for m in moves:
        if m.fingertip is not None:
            try:
                st.append(kin.path_straightness(m.fingertip))
            except ValueError:
                pass
    profiles = np.mean([time_normalise(m.speed / m.speed.max(), n_points) for m in moves], axis=0)
    mj = kin.minimum_jerk_speed(1.0, 1.0, n_points)
    return KinematicSignature(
        source=source,
        task=task,
        n_movements=len(moves),
        sparc_median=round(float(np.median(sp)), 4),
        sparc_iqr=_iqr(sp),
        straightness_median=round(float(np.median(st)), 4) if st else None,
        straightness_iqr=_iqr(st) if st else None,
        duration_s_median=round(float(np.median([kin.duration(m.speed, m.fs) for m in moves])), 4),
        peak_speed_m_s_median=round(float(np.median([kin.peak_speed(m.speed) for m in moves])), 4),
        speed_profile_r_vs_minimum_jerk=round(pearson(profiles, mj), 4),
        note=note,
    )


def _minimum_jerk_signature(task: str, real: list[Movement], n_points: int) -> KinematicSignature:
    """A minimum-jerk movement with the real movements' median duration, distance and sampling rate."""
    fs = float(np.median([m.fs for m in real]))
    dur = float(np.median([kin.duration(m.speed, m.fs) for m in real]))
    dist = float(np.median([np.trapezoid(m.speed, dx=1.0 / m.fs) for m in real]))
    n = max(round(dur * fs) + 1, 5)
    pos = kin.minimum_jerk([0.0, 0.0, 0.0], [dist, 0.0, 0.0], n)
    move = Movement("synthetic", task, None, "minimum_jerk", fs, {}, kin.speed(pos, fs), pos)
    sig = _signature(
        "minimum_jerk",
        task,
        [move],
        n_points,
        note=f"straight minimum-jerk movement of {dist:.3f} m in {dur:.2f} s (real median path and duration)",
    )
    return sig


# --- the report ------------------------------------------------------------------------------------------


def _open(ds, root):
    if ds is None or hasattr(ds, "manifest"):
        return ds
    import motionsets

    return motionsets.load(ds, root=root) if root is not None else motionsets.load(ds)


def humanlike_report(
    real_ds,
    synthetic_ds=None,
    out_dir: str | Path | None = None,
    *,
    tasks: Sequence[str] | None = None,
    joints: Sequence[str] = DEFAULT_JOINTS,
    side: str | None = "right",
    n_points: int = 101,
    task_map: Mapping[int, str] | None = None,
    figures: bool = True,
    root: str | Path | None = None,
    real_fk: bool = False,
) -> HumanlikeReport:
    """Compare ``synthetic_ds`` (a Dataset, an id or a folder; None = real subjects only) with ``real_ds``;
    write ``humanlike.json`` and PNG figures into ``out_dir`` when given; return the report."""
    real_ds = _open(real_ds, root)
    synthetic_ds = _open(synthetic_ds, root)
    conv = real_ds.manifest.angle_convention
    real_tasks = set(tasks or DEFAULT_TASKS)
    real = movements(real_ds, joints, side=side, real_tasks=real_tasks, real_fk=real_fk)
    syn = (
        movements(
            synthetic_ds, joints, side=None, to_convention=conv, real_tasks=real_tasks, task_map=task_map
        )
        if synthetic_ds is not None
        else []
    )
    task_list = [t for t in (tasks or DEFAULT_TASKS) if any(m.task == t for m in real)]
    notes = [
        f"angles compared in the real dataset's convention {conv}",
        "real speed: 'Finger Velocity' x 0.1 (mm/frame -> m/s)",
        "real straightness: "
        + (
            "FK of the angles under the estimated ue-adl-v1 convention (estimate)"
            if real_fk
            else "not reported (the fingertip is not in the database; FK under the estimated "
            "convention is not reliable enough)"
        ),
    ]
    if synthetic_ds is None:
        notes.append("no synthetic dataset: real subjects only (leave-one-subject-out)")

    # curves[(task, joint)][subject] -> mean normalised curve
    curves: dict[tuple[str, str], dict[str, np.ndarray]] = {}
    syn_curves: dict[tuple[str, str], list[np.ndarray]] = defaultdict(list)
    for t in task_list:
        for j in joints:
            per_subject: dict[str, list[np.ndarray]] = defaultdict(list)
            for m in real:
                if m.task == t and j in m.angles:
                    per_subject[m.subject or "?"].append(time_normalise(m.angles[j], n_points))
            curves[(t, j)] = {s: np.mean(v, axis=0) for s, v in sorted(per_subject.items())}
            syn_curves[(t, j)] = [
                time_normalise(m.angles[j], n_points) for m in syn if m.task == t and j in m.angles
            ]

    correlations, failures = [], []
    for (t, j), subj in curves.items():
        if len(subj) < 2:
            continue
        r_subject = {}
        for s, c in subj.items():
            others = np.mean([v for o, v in subj.items() if o != s], axis=0)
            r_subject[s] = round(pearson(c, others), 4)
        med = float(np.nanmedian(list(r_subject.values())))
        entry = JointCorrelation(task=t, joint=j, real_subject_r=r_subject, real_median_r=round(med, 4))
        sc = syn_curves[(t, j)]
        if sc:
            avg = np.mean(list(subj.values()), axis=0)
            r_syn = pearson(np.mean(sc, axis=0), avg)
            r_eps = [pearson(c, avg) for c in sc]
            # compared at the 4 decimals the report shows, so that a tie counts as met
            meets = bool(round(r_syn, 4) >= round(med, 4)) if j in ELBOW_JOINTS else None
            entry = entry.model_copy(
                update={
                    "synthetic_r": round(r_syn, 4),
                    "synthetic_episode_r_median": round(float(np.nanmedian(r_eps)), 4),
                    "n_synthetic": len(sc),
                    "meets_goal": meets,
                }
            )
            if meets is False:
                failures.append(f"{t} {j}: synthetic r {r_syn:.3f} < median real subject r {med:.3f}")
        correlations.append(entry)

    signatures = []
    for t in task_list:
        rm = [m for m in real if m.task == t]
        signatures.append(
            _signature(
                "real",
                t,
                rm,
                n_points,
                note="speed from finger_speed" + ("; straightness from FK (estimate)" if real_fk else ""),
            )
        )
        sm = [m for m in syn if m.task == t]
        if sm:
            signatures.append(_signature("synthetic", t, sm, n_points))
        signatures.append(_minimum_jerk_signature(t, rm, n_points))

    report = HumanlikeReport(
        real_dataset=f"{real_ds.dataset_id}@{real_ds.version}",
        synthetic_dataset=f"{synthetic_ds.dataset_id}@{synthetic_ds.version}"
        if synthetic_ds is not None
        else None,
        angle_convention=conv,
        side=side,
        n_points=n_points,
        tasks=task_list,
        joints=list(joints),
        correlations=correlations,
        signatures=signatures,
        goal_failures=failures,
        notes=notes,
    )
    if out_dir is not None:
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        names = _figures(report, curves, syn_curves, real, syn, out, n_points) if figures else []
        report = report.model_copy(update={"figures": names})
        _write_atomic(out / "humanlike.json", json.dumps(report.model_dump(mode="json"), indent=2) + "\n")
    return report


def _write_atomic(path: Path, text: str) -> None:
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as fh:
            fh.write(text)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


_LABELS = {
    "shoulder_flexion_deg": "shoulder flexion",
    "shoulder_abduction_deg": "shoulder (horiz.) abduction",
    "shoulder_rotation_deg": "shoulder rotation",
    "elbow_flexion_deg": "elbow flexion",
    "forearm_pronation_deg": "forearm pronation",
}


def _figures(report, curves, syn_curves, real, syn, out: Path, n_points: int) -> list[str]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = []
    tasks, joints = report.tasks, report.joints
    pct = np.linspace(0, 100, n_points)

    # Figure 6: r per joint, real subjects (dots + median bar) and synthetic (red diamond), per task
    fig, axes = plt.subplots(1, len(tasks), figsize=(5.5 * len(tasks), 4.2), squeeze=False, sharey=True)
    for ax, t in zip(axes[0], tasks):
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
    names.append(_save(fig, out / "fig6_correlation.png", plt))

    # mean curves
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
    names.append(_save(fig, out / "joint_curves.png", plt))

    # speed profiles
    fig, axes = plt.subplots(1, len(tasks), figsize=(4.5 * len(tasks), 3.4), squeeze=False, sharey=True)
    mj = kin.minimum_jerk_speed(1.0, 1.0, n_points)
    for ax, t in zip(axes[0], tasks):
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
    names.append(_save(fig, out / "speed_profiles.png", plt))

    # signatures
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
                    try:
                        vals.append(fn(m))
                    except ValueError:
                        pass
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
    names.append(_save(fig, out / "kinematic_signatures.png", plt))
    return names


def _save(fig, path: Path, plt) -> str:
    tmp = path.with_name(f".{path.stem}.tmp.png")
    fig.savefig(tmp, dpi=110)
    plt.close(fig)
    os.replace(tmp, path)
    return path.name


# --- command ---------------------------------------------------------------------------------------------


class HumanlikeConfig(BaseModel):
    """Configuration of ``python -m motionsets.humanlike``."""

    model_config = ConfigDict(extra="forbid")

    real: str = Field(default="ue-adl", description="real dataset id or folder")
    synthetic: str | None = Field(
        default=None, description="synthetic dataset id or folder (none: real only)"
    )
    out: str = Field(default="humanlike", description="output folder for humanlike.json and the figures")
    root: str | None = Field(default=None, description="data root (default $MOTIONSETS_DATA_ROOT)")
    side: str = Field(default="right", description="arm side of the real trials")
    tasks: str = Field(default=",".join(DEFAULT_TASKS), description="comma-separated tasks")
    no_figures: bool = Field(default=False, description="write humanlike.json only")
    real_fk: bool = Field(default=False, description="real fingertip paths by forward kinematics (estimate)")


def run(config: HumanlikeConfig) -> HumanlikeReport:
    return humanlike_report(
        config.real,
        config.synthetic,
        config.out,
        tasks=config.tasks.split(","),
        side=config.side,
        root=config.root,
        figures=not config.no_figures,
        real_fk=config.real_fk,
    )


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m motionsets.humanlike", description=__doc__.split("\n\n")[0]
    )
    for name, f in HumanlikeConfig.model_fields.items():
        flag = "--" + name.replace("_", "-")
        if f.annotation is bool:
            parser.add_argument(flag, action="store_true", help=f.description)
        else:
            parser.add_argument(flag, default=f.default, help=f"{f.description} (default: {f.default})")
    config = HumanlikeConfig(**vars(parser.parse_args(argv)))
    print(json.dumps({"config": config.model_dump(mode="json")}), flush=True)
    report = run(config)
    for c in report.correlations:
        syn = f"  synthetic {c.synthetic_r:+.3f}" if c.synthetic_r is not None else ""
        print(f"{c.task:14s} {c.joint:24s} real median r {c.real_median_r:+.3f}{syn}")
    for s in report.signatures:
        st = f"{s.straightness_median:.3f}" if s.straightness_median is not None else "  -  "
        print(
            f"{s.task:14s} {s.source:12s} n={s.n_movements:3d} SPARC {s.sparc_median:+.3f} straightness {st} "
            f"duration {s.duration_s_median:.2f} s peak {s.peak_speed_m_s_median:.2f} m/s "
            f"profile r {s.speed_profile_r_vs_minimum_jerk:.3f}"
        )
    for f in report.goal_failures:
        print(f"goal not met: {f}", file=sys.stderr)
    print(f"wrote {Path(config.out) / 'humanlike.json'} and {len(report.figures)} figures")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
