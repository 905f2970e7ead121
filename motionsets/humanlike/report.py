"""The report: joint-curve correlations (leave one subject out) and kinematic signatures of the movements of a
real and, optionally, a synthetic dataset; written as ``humanlike.json`` beside its figures."""

from __future__ import annotations

import contextlib
import json
import os
import tempfile
from collections import defaultdict
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from motionsets import kinematics as kin
from motionsets.dataset import load
from motionsets.humanlike.curves import pearson, time_normalise
from motionsets.humanlike.figures import draw_figures
from motionsets.humanlike.models import HumanlikeReport, JointCorrelation, KinematicSignature
from motionsets.humanlike.segmentation import (
    DEFAULT_JOINTS,
    DEFAULT_TASKS,
    FINGER_SPEED_TO_M_S,
    Movement,
    movements,
)
from motionsets.store.errors import MotionsetsError

ELBOW_JOINTS: tuple[str, ...] = ("elbow_flexion_deg", "forearm_pronation_deg")
#: Decimals of the numbers of the report (and of the goal's comparison, so that a shown tie counts as met).
DECIMALS = 4

#: curves[(task, joint)][subject] -> the subject's mean time-normalised curve
SubjectCurves = dict[tuple[str, str], dict[str, np.ndarray]]
#: syn_curves[(task, joint)] -> the time-normalised curve of each synthetic movement
SyntheticCurves = dict[tuple[str, str], list[np.ndarray]]


class NoMovementsError(MotionsetsError, ValueError):
    """The real dataset has no movement of the tasks asked for: there is nothing to compare with."""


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
    write ``humanlike.json`` and PNG figures into ``out_dir`` when given; return the report.

    Raises :class:`motionsets.DatasetNotFoundError` for a dataset that is not there and
    :class:`NoMovementsError` when the real dataset has no movement of ``tasks`` (on ``side``)."""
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
    if not task_list:
        has = sorted({e.meta.task for e in real_ds.episodes})
        arm = f"{side}-arm " if side is not None else ""
        raise NoMovementsError(
            f"{real_ds.dataset_id}@{real_ds.version} has no {arm}movements of the tasks {sorted(real_tasks)} "
            f"(its tasks: {', '.join(has) or 'none'})"
        )
    curves, syn_curves = _mean_curves(real, syn, task_list, joints, n_points)
    correlations, failures = _correlations(curves, syn_curves)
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
        signatures=_signatures(real, syn, task_list, n_points, real_fk),
        goal_failures=failures,
        notes=_notes(conv, real_fk, synthetic_ds is None),
    )
    if out_dir is not None:
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        names = draw_figures(report, curves, syn_curves, real, syn, out) if figures else []
        report = report.model_copy(update={"figures": names})
        _write_atomic(out / "humanlike.json", json.dumps(report.model_dump(mode="json"), indent=2) + "\n")
    return report


def _open(ds, root):
    """A loaded dataset as it is; an id or a folder loaded (from ``root`` when given)."""
    if ds is None or hasattr(ds, "manifest"):
        return ds
    return load(ds, root=root) if root is not None else load(ds)


def _notes(conv: str, real_fk: bool, real_only: bool) -> list[str]:
    notes = [
        f"angles compared in the real dataset's convention {conv}",
        f"real speed: 'Finger Velocity' x {FINGER_SPEED_TO_M_S} (mm/frame -> m/s)",
        "real straightness: "
        + (
            "FK of the angles under the estimated ue-adl-v1 convention (estimate)"
            if real_fk
            else "not reported (the fingertip is not in the database; FK under the estimated "
            "convention is not reliable enough)"
        ),
    ]
    if real_only:
        notes.append("no synthetic dataset: real subjects only (leave-one-subject-out)")
    return notes


def _mean_curves(
    real: list[Movement], syn: list[Movement], task_list: list[str], joints: Sequence[str], n_points: int
) -> tuple[SubjectCurves, SyntheticCurves]:
    """Each real subject's mean time-normalised curve, and every synthetic movement's, per (task, joint)."""
    curves: SubjectCurves = {}
    syn_curves: SyntheticCurves = {}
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
    return curves, syn_curves


def _correlations(
    curves: SubjectCurves, syn_curves: SyntheticCurves
) -> tuple[list[JointCorrelation], list[str]]:
    """Figure 6: each real subject against the others' average, the synthetic mean against all subjects'
    average; and the goal failures (an elbow joint whose synthetic r is below the median subject's)."""
    correlations, failures = [], []
    for (t, j), subj in curves.items():
        if len(subj) < 2:
            continue
        r_subject = {}
        for s, c in subj.items():
            others = np.mean([v for o, v in subj.items() if o != s], axis=0)
            r_subject[s] = round(pearson(c, others), DECIMALS)
        med = float(np.nanmedian(list(r_subject.values())))
        entry = JointCorrelation(
            task=t, joint=j, real_subject_r=r_subject, real_median_r=round(med, DECIMALS)
        )
        sc = syn_curves[(t, j)]
        if sc:
            avg = np.mean(list(subj.values()), axis=0)
            r_syn = pearson(np.mean(sc, axis=0), avg)
            r_eps = [pearson(c, avg) for c in sc]
            meets = bool(round(r_syn, DECIMALS) >= round(med, DECIMALS)) if j in ELBOW_JOINTS else None
            entry = entry.model_copy(
                update={
                    "synthetic_r": round(r_syn, DECIMALS),
                    "synthetic_episode_r_median": round(float(np.nanmedian(r_eps)), DECIMALS),
                    "n_synthetic": len(sc),
                    "meets_goal": meets,
                }
            )
            if meets is False:
                failures.append(f"{t} {j}: synthetic r {r_syn:.3f} < median real subject r {med:.3f}")
        correlations.append(entry)
    return correlations, failures


def _signatures(
    real: list[Movement], syn: list[Movement], task_list: list[str], n_points: int, real_fk: bool
) -> list[KinematicSignature]:
    """Per task: the real movements', the synthetic ones' (when any) and a minimum-jerk movement's."""
    out = []
    for t in task_list:
        rm = [m for m in real if m.task == t]
        note = "speed from finger_speed" + ("; straightness from FK (estimate)" if real_fk else "")
        out.append(_signature("real", t, rm, n_points, note=note))
        sm = [m for m in syn if m.task == t]
        if sm:
            out.append(_signature("synthetic", t, sm, n_points))
        out.append(_minimum_jerk_signature(t, rm, n_points))
    return out


def _iqr(x: Sequence[float]) -> tuple[float, float]:
    q = np.percentile(np.asarray(x, dtype=float), [25, 75])
    return (round(float(q[0]), DECIMALS), round(float(q[1]), DECIMALS))


def _signature(source, task, moves: list[Movement], n_points: int, note: str = "") -> KinematicSignature:
    sp = [kin.sparc(m.speed, m.fs) for m in moves]
    st = []
    for m in moves:
        if m.fingertip is not None:
            with contextlib.suppress(ValueError):  # a path that does not move has no straightness
                st.append(kin.path_straightness(m.fingertip))
    profiles = np.mean([time_normalise(m.speed / m.speed.max(), n_points) for m in moves], axis=0)
    mj = kin.minimum_jerk_speed(1.0, 1.0, n_points)
    return KinematicSignature(
        source=source,
        task=task,
        n_movements=len(moves),
        sparc_median=round(float(np.median(sp)), DECIMALS),
        sparc_iqr=_iqr(sp),
        straightness_median=round(float(np.median(st)), DECIMALS) if st else None,
        straightness_iqr=_iqr(st) if st else None,
        duration_s_median=round(float(np.median([kin.duration(m.speed, m.fs) for m in moves])), DECIMALS),
        peak_speed_m_s_median=round(float(np.median([kin.peak_speed(m.speed) for m in moves])), DECIMALS),
        speed_profile_r_vs_minimum_jerk=round(pearson(profiles, mj), DECIMALS),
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
    return _signature(
        "minimum_jerk",
        task,
        [move],
        n_points,
        note=f"straight minimum-jerk movement of {dist:.3f} m in {dur:.2f} s (real median path and duration)",
    )


def _write_atomic(path: Path, text: str) -> None:
    """Write ``text`` to a temporary file beside ``path`` and rename it: a reader never sees half a report."""
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as fh:
            fh.write(text)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
